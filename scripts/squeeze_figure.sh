#!/usr/bin/env bash
# Regenerates docs/squeeze.png and docs/squeeze_table.md: the squeeze scene
# (data/scenes/squeeze.ini) for kappa_b/kappa_s in {0, 0.2, 1}, contact
# energy dE(delta/r) on log-log axes with the paper's 1.4, Hertz's 2.5 and
# the slope 2 for reference.
#   scripts/squeeze_figure.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
out="${2:-out/squeeze_figure}"
exe="$build/rheocap"
test -x "$exe" || { echo "build first: $exe not found" >&2; exit 1; }
mkdir -p "$out"
ks=0.1
for ratio in 0 0.2 1; do
  kb=$(awk -v r="$ratio" -v k="$ks" 'BEGIN { printf "%.10g", r * k }')
  # the figure is remade whole: earlier results in OUT_DIR are replaced
  "$exe" run data/scenes/squeeze.ini -q -o "$out/ratio_$ratio" --overwrite \
    --set membrane.kappa_s=$ks --set membrane.kappa_b="$kb"
done
# Table (markdown) from the three summaries.
/usr/bin/python3 - "$out" > docs/squeeze_table.md <<'PY'
import json, sys
out = sys.argv[1]
rows = []
for r in ("0", "0.2", "1"):
    d = json.load(open(f"{out}/ratio_{r}/summary.json"))
    rows.append((r, d))
print("| kappa_b/kappa_s | small-delta exponent x (delta/r <= %g) | fit points | nodes | all converged | seconds |" % rows[0][1]["fit_max"])
print("|---|---|---|---|---|---|")
for r, d in rows:
    print("| %s | %.3f +- %.3f | %d | %d | %s | %.1f |" % (r, d["exponent"], d["exponent_err"],
          d["fit_points"], d["nodes"], "yes" if d["converged"] else "no", d["wall_seconds"]))
print()
print("| delta/r | " + " | ".join("dE (kB/kS = %s)" % r for r, _ in rows) + " | " +
      " | ".join("local x (%s)" % r for r, _ in rows) + " |")
print("|---" * (1 + 2 * len(rows)) + "|")
n = len(rows[0][1]["table"])
for i in range(n):
    cells = ["%.4f" % rows[0][1]["table"][i]["delta_r_nominal"]]
    cells += ["%.4e" % d["table"][i]["dE"] for _, d in rows]
    for _, d in rows:
        le = d["table"][i].get("local_exponent")
        cells.append("%.2f" % le if le is not None else "")
    print("| " + " | ".join(cells) + " |")
PY
gnuplot <<GP
set terminal pngcairo size 800,600 font ",11"
set output "docs/squeeze.png"
set datafile separator ","
set logscale xy
set format y "10^{%L}"
set format x "%g"
set xlabel "delta / r"
set ylabel "dE  (lattice units, r = 9, kappa_s = $ks)"
set key top left
set title "Capsule squeezed between two plates (rheocap, sphere, Skalak + bending + area + volume)"
set xrange [0.004:0.35]
f(x) = 1e-1 * (x/0.1)**2
g(x) = 3e-3 * (x/0.1)**1.4
h(x) = 1e-4 * (x/0.1)**2.5
plot "$out/ratio_0/contact.csv" using 1:2 with linespoints pt 7 title "kappa_b/kappa_s = 0", \
     "$out/ratio_0.2/contact.csv" using 1:2 with linespoints pt 5 title "kappa_b/kappa_s = 0.2 (paper)", \
     "$out/ratio_1/contact.csv" using 1:2 with linespoints pt 9 title "kappa_b/kappa_s = 1", \
     g(x) with lines dt 2 lc rgb "gray40" title "slope 1.4 (paper)", \
     f(x) with lines dt 3 lc rgb "gray40" title "slope 2", \
     h(x) with lines dt 4 lc rgb "gray40" title "slope 2.5 (Hertz)"
GP
echo "wrote docs/squeeze.png and docs/squeeze_table.md from $out" >&2

#!/usr/bin/env bash
# Regenerates the effective-medium work-precision report:
#   docs/plots/effmed_wp.csv   rheocap predict --work-precision
#   docs/plots/effmed_wp.png   error against RHS evaluations and wall time
#   docs/effmed.md             the table between the wp-table markers
# Usage: scripts/effmed_wp.sh [BUILD_DIR]   (default build/; needs gnuplot,
# apt-get install gnuplot-nox).  Wall times depend on the machine and its
# load; the counts and errors do not.
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${1:-build}/rheocap"
csv=docs/plots/effmed_wp.csv
"$exe" predict --work-precision --out "$csv"

# Markdown table (rtol, error, evaluations, steps, wall) from the CSV.
table=$(awk -F, '
  /^#/ { next }
  !hdr { hdr = 1; print "| method | rtol | max rel. error | error / rtol | RHS evals | Jacobians | steps | wall s |";
         print "|---|---|---|---|---|---|---|---|"; next }
  { printf "| %s | %s | %.2e | %.2g | %d | %d | %d | %.4f |\n", $1, $2, $3, $3 / $2, $4, $5, $6, $8 }' "$csv")
awk -v table="$table" '
  /<!-- wp-table-begin -->/ { print; print table; skip = 1; next }
  /<!-- wp-table-end -->/ { skip = 0 }
  !skip { print }' docs/effmed.md > docs/effmed.md.tmp && mv docs/effmed.md.tmp docs/effmed.md

gnuplot <<GP
set terminal pngcairo size 1200,480 font ",11"
set output "docs/plots/effmed_wp.png"
set datafile separator ","
set logscale xy
set format x "10^{%L}"; set format y "10^{%L}"
set grid
set key top right
set multiplot layout 1,2 title "effmed work-precision: closed-form suite (5 cases, 8 Ca x 20 phi each)"
set xlabel "max relative error of eta"
set ylabel "RHS evaluations"
plot "$csv" u (strcol(1) eq "bdf" ? \$3 : 1/0):4 w lp pt 7 t "CVODE BDF", \
     "" u (strcol(1) eq "adams" ? \$3 : 1/0):4 w lp pt 5 t "CVODE Adams", \
     "" u (strcol(1) eq "rk8pd" ? \$3 : 1/0):4 w lp pt 9 t "GSL rk8pd"
set ylabel "wall seconds (best of 3)"
plot "$csv" u (strcol(1) eq "bdf" ? \$3 : 1/0):8 w lp pt 7 t "CVODE BDF", \
     "" u (strcol(1) eq "adams" ? \$3 : 1/0):8 w lp pt 5 t "CVODE Adams", \
     "" u (strcol(1) eq "rk8pd" ? \$3 : 1/0):8 w lp pt 9 t "GSL rk8pd"
unset multiplot
GP
echo "wrote $csv, docs/plots/effmed_wp.png, docs/effmed.md"

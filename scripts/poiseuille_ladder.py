#!/usr/bin/python3
"""Error against run time for the fluid solver: the Poiseuille ladder.

Runs data/scenes/poiseuille.ini for nz = 8, 16, 32, 64, 128 with BGK and
TRT (magic 3/16), tau = 1, each to steady state (the slowest mode decayed
by 1e-12), and writes
  docs/data/poiseuille_ladder.csv   nz, collision, L2 error, steps, seconds, MLUPS
  docs/plots/poiseuille_ladder.png  L2 error against wall seconds (gnuplot)
Usage: scripts/poiseuille_ladder.py [--commit SHA | --allow-dirty]   (from the repo root)
The runs use a frozen copy of build/rheocap (RHEOCAP_BUILD=D or RHEOCAP=EXE
for another; scripts/rc_record.py: a dirty one is refused, exit 2, unless
--allow-dirty keeps its diff as docs/data/diffs/SHA12.diff); the commit in
the header is the one every run's summary.json names.
"""
import json, math, os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record

exe, ident = rc_record.data_binary()  # frozen for the whole run; exit 2 if refused
tau, umax = 1.0, 0.01
nu = (tau - 0.5) / 3
rows = []
with tempfile.TemporaryDirectory() as tmp:
    for coll in ("bgk", "trt"):
        for nz in (8, 16, 32, 64, 128):
            steps = int(math.log(1e12) * nz * nz / (math.pi ** 2 * nu)) + 2
            force = 8 * nu * umax / nz ** 2
            out = os.path.join(tmp, f"{coll}{nz}")
            cmd = [exe, "run", "data/scenes/poiseuille.ini", "-q", "-o", out,
                   "--set", f"box.nz={nz}", "--set", f"fluid.collision={coll}",
                   "--set", f"fluid.body_force_x={force:.10e}",
                   "--set", f"run.steps={steps}"]
            if coll == "trt":
                cmd += ["--set", "fluid.magic=0.1875"]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            s = json.load(open(os.path.join(out, "summary.json")))
            rc_record.check_point(s, ident)  # the frozen binary made it
            rows.append((nz, coll, s["poiseuille_l2_error"], s["steps"],
                         s["wall_seconds"], s["mlups"], s["threads"]))
            print(f"{coll} nz={nz:4d} L2={rows[-1][2]:.3e} "
                  f"steps={steps} {rows[-1][4]:.2f} s {rows[-1][5]:.1f} MLUPS",
                  flush=True)
commit = rc_record.cite({"build": ident})
os.makedirs("docs/data", exist_ok=True)
rc_record.keep_diff(ident, "docs/data/poiseuille_ladder.csv")
with open("docs/data/poiseuille_ladder.csv", "w") as f:
    f.write(f"# scripts/poiseuille_ladder.py, commit {commit}, tau = {tau}, "
            f"u_max = {umax}, box 16 x 1 x nz, steady state to 1e-12\n")
    f.write("nz,collision,l2_error,steps,wall_seconds,mlups,threads\n")
    for r in rows:
        f.write(f"{r[0]},{r[1]},{r[2]:.6e},{r[3]},{r[4]:.4f},{r[5]:.2f},{r[6]}\n")
gp = """set terminal pngcairo size 900,420 font ',10'
set output 'docs/plots/poiseuille_ladder.png'
set datafile separator ','
set multiplot layout 1,2 title noenhanced 'Poiseuille ladder nz = 8..128, tau = 1 (scripts/poiseuille_ladder.py)'
set logscale xy
set format y '10^{%L}'
set key top right
set xlabel 'nz'; set ylabel 'relative L2 error'; 
bgk(c) = strcol(2) eq 'bgk' ? column(c) : NaN
trt(c) = strcol(2) eq 'trt' ? column(c) : NaN
plot 'docs/data/poiseuille_ladder.csv' using 1:(bgk(3)) with linespoints pt 7 title 'BGK', \\
     '' using 1:(trt(3)) with linespoints pt 5 title 'TRT, magic 3/16', \\
     [8:128] 0.02*(x/8)**-2 dt 2 title 'slope -2'
set xlabel 'wall seconds'; set ylabel 'relative L2 error'
plot 'docs/data/poiseuille_ladder.csv' using 5:(bgk(3)) with linespoints pt 7 title 'BGK', \\
     '' using 5:(trt(3)) with linespoints pt 5 title 'TRT, magic 3/16'
unset multiplot
"""
subprocess.run(["gnuplot"], input=gp, text=True, check=True)
print("wrote docs/data/poiseuille_ladder.csv and docs/plots/poiseuille_ladder.png")

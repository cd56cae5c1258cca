#!/usr/bin/python3
"""phi_eff / phi_bare of the immersed boundary at each resolution.

Runs data/scenes/sphere_rigid.ini (a quasi-rigid sphere, Ca = 1e-3) for
r = 4.5, 6, 9 l.u. in a box of 8r between walls (chi = 0.25) at particle
Re 0.1 (rate = 4.6e-4 (6/r)^2), mesh subdivision round(1.5 r) (edge
~0.8 l.u.), with the 2-point stencil (the paper's; or the 3- or 4-point one
given as the argument), and writes data/eta_in/ibm_volume_factor.csv
(2 points; ibm_volume_factor_s3.csv, _s4.csv for the others):
factor = eta_in / 2.5 (Einstein), the factor the paper divides phi_bare by
("phi = (1.20 +- 0.05) phi_bare" at r = 9), and the effective radius
r factor^(1/3).  The walls at H = 8r are part of the factor, as they are of
the single-cell tables it corrects.  Resumes: radii in the file are kept.

  scripts/ibm_volume_factor.py [2|3|4] [--commit SHA | --allow-dirty]
The runs use a frozen copy of build/rheocap (scripts/rc_record.py; a dirty
one is refused, exit 2, unless --allow-dirty keeps its diff beside the
record); a row's commit is read from its summary.json, which is kept as
data/eta_in/summaries/ibm_sN/rR.json (the summary column).
"""
import json, os, subprocess, sys, time

import rc_record

exe, ident = rc_record.data_binary()  # frozen for the whole run; exit 2 if refused
stencil = int(sys.argv[1]) if len(sys.argv) > 1 else 2
if stencil not in (2, 3, 4):
    sys.exit("ibm_volume_factor.py: the stencil is 2, 3 or 4 points (got %s)" % sys.argv[1])
path = rc_record.VOLUME_FACTORS if stencil == 2 else rc_record.VOLUME_FACTORS.replace(
    ".csv", f"_s{stencil}.csv")
rows = {r: ",".join(v) for r, v in rc_record.rows_by_first_column(path).items()}
for r in [4.5, 6.0, 9.0]:
    if r in rows:
        continue
    n, sub, rate = round(8 * r), round(1.5 * r), 4.6e-4 * (6 / r) ** 2
    out = f"out/ibm_volume_factor/s{stencil}_r{r:g}"
    t0 = time.time()
    rc_record.fresh_dir(out)  # not in the record: an earlier try's leftovers
    subprocess.run([exe, "run", "data/scenes/sphere_rigid.ini", "-q", "-o", out,
                    "--set", f"capsule.radius={r:g}", "--set", f"capsule.subdivision={sub}",
                    "--set", f"box.nx={n}", "--set", f"box.ny={n}", "--set", f"box.nz={n}",
                    "--set", f"walls.shear_rate={rate:.6g}", "--set", f"ibm.stencil={stencil}"],
                   check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    s = json.load(open(f"{out}/summary.json"))
    rc_record.check_point(s, ident)  # the frozen binary made it
    rc_record.keep_diff(ident, path)
    keep = f"summaries/ibm_s{stencil}/r{r:g}.json"
    os.makedirs(f"data/eta_in/summaries/ibm_s{stencil}", exist_ok=True)
    with open(f"data/eta_in/{keep}", "w") as fh:
        json.dump(s, fh, indent=1)
    f = s["eta_in_wall"] / 2.5
    rows[r] = (f"{r:g},{n},{sub},{s['nodes_per_cell']},{rate:.6g},{s['eta_in_wall']:.5f},"
               f"{s['eta_in_stresslet']:.5f},{s['taylor_D_xz']:.5f},{f:.5f},{r * f ** (1 / 3):.4f},"
               f"{s['wall_seconds']:.0f},{rc_record.cite(s)},{keep}")
    print(rows[r], flush=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(f"# phi_eff/phi_bare of the {stencil}-point immersed boundary: a quasi-rigid sphere (Ca = 1e-3, Skalak,\n"
                 "#   kappa_alpha = kappa_A = kappa_V = 1, no bending) in a box (8r)^3 between walls (chi = 0.25),\n"
                 "#   rate 4.6e-4 (6/r)^2 (particle Re 0.1), tau = 1, strain 6 after 3, 1 thread\n"
                 "# scene data/scenes/sphere_rigid.ini; produced by scripts/ibm_volume_factor.py\n"
                 "# factor = eta_in / 2.5 (Einstein); effective radius = r factor^(1/3)\n"
                 "# commit: of the binary that made the row (from its summary.json); summary: the kept summary.json\n"
                 "r,n,subdivision,nodes,shear_rate,eta_in,eta_in_stresslet,taylor_D_xz,factor,effective_radius,seconds,commit,summary\n")
        for k in sorted(rows):
            fh.write(rows[k] + "\n")
    os.replace(tmp, path)

#!/usr/bin/python3
"""Resolution error of the single-cell intrinsic viscosity: error against run time.

One RBC (the paper's 812-node mesh), major plane perpendicular to the shear
plane, at one capillary number, for cell radii r = 4.5, 6, 9 l.u.: the box
is 8r on a side between walls (chi = 0.25, the perpendicular table's
scene), the shear rate keeps the particle Reynolds number at 0.1
(rate = 4.6e-4 (6/r)^2), strain 40 after 10 discarded, tau = 1, 2-point
stencil.  Writes data/eta_in/resolution_caCA.csv: eta_in (wall and
stresslet), Taylor D, wall seconds (one thread), and the relative
difference to the finest radius; provenance in '#' lines.  Resumes: radii
already in the file are skipped.

  scripts/eta_in_resolution.py [CA]        # default CA = 0.01
  scripts/eta_in_resolution.py [CA] --commit SHA | --allow-dirty   (scripts/rc_record.py)
The runs use a frozen copy of build/rheocap (RHEOCAP_BUILD=D for another
build folder); a dirty one is refused (exit 2) unless --allow-dirty, which
keeps its diff as data/eta_in/diffs/SHA12.diff.  A row's commit is read from
its summary.json, its summary column names the kept summary.
  RC_WORKERS=N  processes at once (default 1: the seconds are timings)
"""
import json, os, subprocess, sys, time
from concurrent.futures import ThreadPoolExecutor

import rc_record

exe, ident = rc_record.data_binary()  # frozen for the whole sweep; exit 2 if refused
ca = float(sys.argv[1]) if len(sys.argv) > 1 else 0.01
radii = [4.5, 6.0, 9.0]
path = f"data/eta_in/resolution_ca{ca:g}.csv"
rows = rc_record.rows_by_first_column(path)


def run(r):
    n = round(8 * r)
    rate = 4.6e-4 * (6 / r) ** 2
    out = f"out/eta_in_resolution/ca{ca:g}_r{r:g}"
    t0 = time.time()
    rc_record.fresh_dir(out)  # not in the record: an earlier try's leftovers
    subprocess.run([exe, "run", "data/scenes/rbc_single.ini", "-q", "-o", out,
                    "--set", f"capsule.radius={r:g}", "--set", f"box.nx={n}",
                    "--set", f"box.ny={n}", "--set", f"box.nz={n}",
                    "--set", f"walls.shear_rate={rate:.6g}",
                    "--set", f"membrane.capillary_number={ca:g}"],
                   check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    s = json.load(open(f"{out}/summary.json"))
    rc_record.check_point(s, ident)  # the frozen binary made it
    rc_record.keep_diff(ident, path)
    keep = f"summaries/resolution/ca{ca:g}_r{r:g}.json"
    os.makedirs("data/eta_in/summaries/resolution", exist_ok=True)
    with open(f"data/eta_in/{keep}", "w") as f:
        json.dump(s, f, indent=1)
    rows[r] = [f"{r:g}", str(n), f"{rate:.6g}", str(s["steps"]), f"{s['eta_in_wall']:.6f}",
               f"{s['eta_rel_err'] / s['volume_fraction']:.6f}", f"{s['eta_in_stresslet']:.6f}",
               f"{s['taylor_D']:.6f}", f"{s['wall_seconds']:.0f}", f"{time.time() - t0:.0f}",
               rc_record.cite(s), keep]
    write()
    print(",".join(rows[r]), flush=True)


def write():
    ref = rows.get(max(radii))
    fac = rc_record.volume_factors()
    ref_eff = float(ref[4]) / fac[max(radii)] if ref and max(radii) in fac else None
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"# resolution error of eta_in at Ca = {ca:g}: one RBC (812 nodes), axis z, box (8r)^3 between walls,\n"
                "#   rate = 4.6e-4 (6/r)^2 (particle Re 0.1), tau = 1, strain 40 after 10, 2-point stencil, 1 thread\n"
                "# scene data/scenes/rbc_single.ini --set capsule.radius=R --set box.n?=8R --set walls.shear_rate=RATE\n"
                "# produced by scripts/eta_in_resolution.py; rel_diff = eta_in / eta_in(r = 9) - 1\n"
                "# commit: of the binary that made the row (from its summary.json); summary: the kept summary.json\n"
                "# seconds: the run's own wall time (summary.json wall_seconds); process_seconds: with start-up and output\n"
                "# factor: phi_eff/phi_bare of the quasi-rigid sphere at the same r (data/eta_in/ibm_volume_factor.csv);\n"
                "#   eta_in_eff = eta_in / factor (per effective volume fraction, the paper's); rel_diff_eff likewise\n"
                "r,n,shear_rate,steps,eta_in,eta_in_err,eta_in_stresslet,taylor_D,seconds,process_seconds,commit,summary,rel_diff,"
                "factor,eta_in_eff,rel_diff_eff\n")
        for r in sorted(rows):
            v = rows[r][:12]
            rel = float(v[4]) / float(ref[4]) - 1 if ref else float("nan")
            e = float(v[4]) / fac[r] if r in fac else float("nan")
            rel_e = e / ref_eff - 1 if ref_eff else float("nan")
            f.write(",".join(v) + f",{rel:.4f},{fac.get(r, float('nan')):.5f},{e:.4f},{rel_e:.4f}\n")
    os.replace(tmp, path)


todo = [r for r in radii if r not in rows]
with ThreadPoolExecutor(max_workers=int(os.environ.get("RC_WORKERS", "1"))) as pool:
    list(pool.map(run, sorted(todo, reverse=True)))
write()
print(f"{path}: {len(radii) - len(todo)} radii were there, {len(todo)} computed")

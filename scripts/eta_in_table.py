#!/usr/bin/python3
"""Single-cell intrinsic viscosity table eta_in(Ca) from direct simulations.

Runs data/scenes/rbc_single.ini for each Ca (one process per core, one
thread each) and appends one row per finished point to the run record
data/eta_in/rbc_ORIENT_r6_runs.csv (provenance in '#' lines: scene,
overrides, commit, resolution, runtime per point).  After every point the
table `rheocap predict` reads, data/eta_in/rbc_ORIENT_r6.csv (ca,eta_in,
sorted by Ca, same provenance), is rewritten from the record.  Points
already in the record are skipped, so the script resumes where a previous
session stopped.

  scripts/eta_in_table.py perpendicular   # axis z: major plane perpendicular to the shear plane
  scripts/eta_in_table.py inplane         # axis y: major plane in the shear plane
  scripts/eta_in_table.py confined        # axis z between walls at H = 2r/chi (table ca,chi,eta_in)
  scripts/eta_in_table.py ORIENT --table-only   # rewrite the predict table from the record
  scripts/eta_in_table.py ORIENT --commit SHA   # run a clean build of SHA (out/frozen/src-SHA)
  scripts/eta_in_table.py ORIENT --allow-dirty  # accept a dirty build/rheocap, its diff kept
The sweep runs a frozen copy of build/rheocap (out/frozen/rheocap-COMMIT/;
scripts/rc_record.py freeze_binary): a binary built from a tree with
uncommitted changes is refused (exit 2) unless --allow-dirty, which keeps its
diff as data/eta_in/diffs/SHA12.diff.  Each row's commit column is read from
the point's summary.json (rc_record.cite), its summary column names the
kept summary.
The confined predict table holds only chi blocks whose Ca sweep is complete;
its chi = 0.25 block is the perpendicular record (the same scene: 48^3 box).
Walls closer than 2r (chi > 1) press the cell against them: the node-wall
repulsion ([cells] kappa_wall, on by default) keeps the nodes inside.
chi = 1.8 asks for H = 6.67; the lattice has H = nz = 7 (chi = 1.714), so
chi = 2.0 (nz = 6) is run too and the table brackets 1.8.
Every new point also leaves its summary.json (the resolved scene, all
averages) under data/eta_in/summaries/ORIENT/.
  RC_WORKERS=N     processes at once (default: the number of cores)
  RHEOCAP_BUILD=D  the build folder whose rheocap is frozen (default build)
  RC_RADIUS=R      cell radius (default 6): box 8R x 8R (x H), shear rate
                   4.6e-4 (6/R)^2 (particle Re 0.1), files rbc_ORIENT_rR*.csv;
                   the predict default tables are the r = 6 ones
"""
import json, os, shutil, subprocess, sys, time

import rc_record
from concurrent.futures import ThreadPoolExecutor

rc_record.help_if_asked()
orient = sys.argv[1] if len(sys.argv) > 1 else "perpendicular"
AXES = {"perpendicular": "z", "inplane": "y", "confined": "z"}
if orient not in AXES:
    print(f"eta_in_table.py: unknown orientation '{orient}': perpendicular, inplane or confined "
          "(--help)", file=sys.stderr)
    sys.exit(2)
axis = AXES[orient]
radius = float(os.environ.get("RC_RADIUS", "6"))
tag = f"r{radius:g}"
nbox = round(8 * radius)
rate = 4.6e-4 * (6 / radius) ** 2
scale = [] if radius == 6 else ["--set", f"capsule.radius={radius:g}", "--set", f"box.nx={nbox}",
                                "--set", f"box.ny={nbox}", "--set", f"walls.shear_rate={rate:.6g}"]
# confined: walls at H = nz (halfway bounce-back), nz = round(2 r / chi)
chis = [0.5, 0.9, 1.2, 1.5, 1.8, 2.0] if orient == "confined" else [None]
cas = [1e-3, 2.5e-3, 5e-3, 1e-2, 2.5e-2, 5e-2, 1e-1, 3e-1]
points = [(ca, chi) for chi in chis for ca in cas]
table = f"data/eta_in/rbc_{orient}_{tag}_runs.csv"
predict_table = f"data/eta_in/rbc_{orient}_{tag}.csv"
work = f"out/eta_in_{orient}"
# The binary of the whole sweep, frozen before anything is written; exit 2 if refused.
exe, ident = (None, None) if "--table-only" in sys.argv else rc_record.data_binary()
done = set()
if os.path.exists(table):
    for line in open(table):
        if line[0].isdigit():
            v = line.split(",")
            done.add((float(v[0]), float(v[2]) if orient == "confined" else None))
else:
    os.makedirs(os.path.dirname(table), exist_ok=True)
    with open(table, "w") as f:
        f.write(f"# eta_in(Ca) of one RBC, axis {axis} (" + ("major plane in the shear plane" if axis == "y" else "major plane perpendicular to the shear plane") + (", between walls at H = 2r/chi" if orient == "confined" else "") + ")\n"
                f"# scene data/scenes/rbc_single.ini --set cells.axis={axis} --set membrane.capillary_number=CA {' '.join(scale[1::2])}\n"
                + (f"# resolution: r = {radius:g} l.u., 812 nodes, box {nbox} x {nbox} x H between walls (H = nz), tau = 1,\n" if orient == "confined" else f"# resolution: r = {radius:g} l.u., 812 nodes, box {nbox}^3 between walls (chi = 2r/H = 0.25), tau = 1,\n")
                + f"#   shear rate {rate:.6g} (particle Re 0.1), strain 40 after 10 discarded, 2-point IBM stencil,\n"
                "#   kappa_b = 2.47e-3 r^2 kappa_s (tab_param; 0.0889 kappa_s at r = 6), kappa_alpha = kappa_A = kappa_V = 1,\n"
                "#   node-wall repulsion kappa_wall = 1e-3 (acts only within 1 l.u. of a wall)\n"
                "# eta_in = (eta_rel - 1)/phi_bare from the wall stress; eta_in_err from 10-block averaging\n"
                "# produced by scripts/eta_in_table.py; one row per point with its wall seconds, the commit of the binary\n"
                "#   that made it (from its summary.json; +diff.SHA: with the kept diff diffs/SHA.diff) and its kept summary\n"
                + ("# confined: walls at H = nz = round(2 r / chi_target); chi = 2 r / nz is the one simulated\n"
                   if orient == "confined" else "")
                + ("ca,chi,chi_target," if orient == "confined" else "ca,")
                + "eta_in,eta_in_err,eta_in_stresslet,taylor_D,seconds,commit,summary\n")

def run(point):
    ca, chi = point
    out = f"{work}/ca{ca:g}" + (f"_chi{chi:g}" if chi else "") + ("" if radius == 6 else f"_{tag}")
    extra, lead = ([] if radius == 6 else ["--set", f"box.nz={nbox}"]), f"{ca:g},"
    if chi:
        nz = round(2 * radius / chi)
        extra = ["--set", f"box.nz={nz}", "--set", f"cells.center_z={(nz - 1) / 2}"]
        lead = f"{ca:g},{2 * radius / nz:.6g},{chi:g},"
    t0 = time.time()
    rc_record.fresh_dir(out)  # not in the record: an earlier try's leftovers
    subprocess.run([exe, "run", "data/scenes/rbc_single.ini", "-q", "-o", out] + scale + [
                    "--set", f"cells.axis={axis}", "--set", f"membrane.capillary_number={ca:g}"]
                   + extra, check=True, stdout=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    s = json.load(open(f"{out}/summary.json"))
    rc_record.check_point(s, ident)  # the frozen binary made it
    rc_record.keep_diff(ident, table)
    keep = f"summaries/{orient}/{os.path.basename(out)}.json"
    os.makedirs(f"data/eta_in/summaries/{orient}", exist_ok=True)
    shutil.copyfile(f"{out}/summary.json", f"data/eta_in/{keep}")
    row = (lead + f"{s['eta_in_wall']:.6f},{s['eta_rel_err'] / s['volume_fraction']:.6f},"
           f"{s['eta_in_stresslet']:.6f},{s['taylor_D']:.6f},{time.time() - t0:.0f},"
           f"{rc_record.cite(s)},{keep}\n")
    with open(table, "a") as f:
        f.write(row)
    write_predict_table()
    print(row, end="", flush=True)


STUCK = 0.05


def write_predict_table():
    """The table for `rheocap predict`, sorted, from the record.

    Like the paper, the table is per EFFECTIVE volume fraction: the bare
    eta_in of the record divided by phi_eff/phi_bare of the quasi-rigid
    sphere at the same resolution (data/eta_in/ibm_volume_factor.csv)."""
    fac = rc_record.volume_factors().get(radius)
    eff = lambda text: f"{float(text) / fac:.6f}" if fac else text
    head, rows = [], []
    for line in open(table):
        if line.startswith("#"):
            head.append(line)
        elif line[0].isdigit():
            v = line.split(",")
            if orient == "confined":  # sorted by chi, then Ca
                rows.append((float(v[1]), float(v[0]), f"{float(v[0]):g},{v[1]},{eff(v[3])}"))
            else:
                rows.append((0.0, float(v[0]), f"{float(v[0]):g},{eff(v[1])}"))
    free = f"data/eta_in/rbc_perpendicular_{tag}_runs.csv"
    if orient == "confined" and os.path.exists(free):
        head.append(f"# chi = 0.25 block: {os.path.basename(free)} (the same scene, box {nbox}^3)\n")
        for line in open(free):
            if line[0].isdigit():
                v = line.split(",")
                rows.append((0.25, float(v[0]), f"{float(v[0]):g},0.25,{eff(v[1])}"))
    if orient == "confined":
        # Complete chi blocks only, so the table reads the same while a sweep
        # runs.  Then, like the paper ("not included ... chi close to 1: the
        # cell assumes a static orientation ... a spurious rise"), points
        # where the cell is stuck across the gap are left out: the marked
        # node turns at less than STUCK shear rates (a free cell tumbles at
        # 0.2-0.4, tank-treads at ~0.2; the stuck ones at 0.0005-0.012).
        # predict holds eta_in constant beyond a block's ends, as the paper
        # extrapolates.  A block needs 3 points left.
        count, left_out = {}, []
        for chi, _, _ in rows:
            count[chi] = count.get(chi, 0) + 1
        rows = [r for r in rows if r[0] == 0.25 or count[r[0]] == len(cas)]
        kept = []
        for r in rows:
            ca, chi = r[1], r[0]
            if chi != 0.25:
                target = min(chis, key=lambda t: abs(round(2 * radius / round(2 * radius / t), 6) - chi))
                path = f"data/eta_in/summaries/confined/ca{ca:g}_chi{target:g}" + (
                    "" if radius == 6 else f"_{tag}") + ".json"
                rate = json.load(open(path)).get("marked_node_rate_cell0") if os.path.exists(path) else None
                if rate is not None and abs(rate) < STUCK:
                    left_out.append(f"({ca:g}, {chi:g})")
                    continue
            kept.append(r)
        n = {}
        for r in kept:
            n[r[0]] = n.get(r[0], 0) + 1
        rows = [r for r in kept if n[r[0]] >= 3]
        if left_out:
            head.append(f"# left out, the cell stuck across the gap (marked node slower than {STUCK:g} shear rate;\n"
                        "#   the paper's spurious rise near chi = 1; kept in the record): (Ca, chi) = "
                        + " ".join(left_out) + "\n")
    rows.sort()
    tmp = predict_table + ".tmp"
    with open(tmp, "w") as f:
        f.writelines(head)
        f.write(f"# derived from {os.path.basename(table)} (all columns and per-point commits there)\n")
        f.write(f"# eta_in per effective volume fraction (the paper's convention): record / {fac:.5f} = phi_eff/phi_bare\n"
                f"#   of the quasi-rigid sphere at r = {radius:g} (ibm_volume_factor.csv)\n" if fac else
                "# eta_in per BARE volume fraction (data/eta_in/ibm_volume_factor.csv has no r = 6 row yet)\n")
        f.write("ca,chi,eta_in\n" if orient == "confined" else "ca,eta_in\n")
        for _, _, text in rows:
            f.write(text + "\n")
    os.replace(tmp, predict_table)

if "--table-only" in sys.argv:
    write_predict_table()
    sys.exit(0)
todo = [p for p in points if p not in done]
with ThreadPoolExecutor(max_workers=int(os.environ.get("RC_WORKERS", os.cpu_count() or 1))) as pool:
    list(pool.map(run, todo))
write_predict_table()
print(f"{table}: {len(points) - len(todo)} points were there, {len(todo)} computed; "
      f"{predict_table} rewritten")

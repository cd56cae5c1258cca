#!/usr/bin/python3
"""Error against run time of [cells] force_every (membrane forces held for
N steps) on the sphere validation: the Skalak capsule of
tests/coupled/scene_capsule_r9.ini (r = 9, 72^3, Ca = 0.01, strain 6 after
3) for N = 1, 2, 4, 8; Taylor D and viscosity against N = 1, wall seconds
on all threads; a run the held forces make unstable (exit 3) is a row
"unstable".  Writes docs/data/force_every_sphere.csv.

  /usr/bin/python3 scripts/force_every_sphere.py [--commit SHA | --allow-dirty]
The runs use a frozen copy of build/rheocap (scripts/rc_record.py; a dirty
one is refused, exit 2, unless --allow-dirty keeps its diff as
docs/data/diffs/SHA12.diff); a row's commit is read from its summary.json
(an unstable run's from the frozen binary's identity).
"""
import json, os, subprocess

import rc_record

exe, ident = rc_record.data_binary()  # frozen for the whole run; exit 2 if refused
out = "docs/data/force_every_sphere.csv"
rc_record.keep_diff(ident, out)
rows, ref = [], None
for n in (1, 2, 4, 8):
    d = rc_record.fresh_dir(os.path.abspath(f"out/force_every/N{n}"))  # every point is made again
    r = subprocess.run([exe, "run", "scene_capsule_r9.ini", "-q", "-o", d, "--set",
                        "membrane.capillary_number=0.01", "--set", f"cells.force_every={n}"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                       cwd="tests/coupled")
    if r.returncode == 3:  # the held forces made the explicit coupling unstable
        rows.append(f"{n},unstable,,,,,,,{rc_record.cite({'build': ident})}")
        print(rows[-1], r.stderr.strip(), flush=True)
        continue
    r.check_returncode()
    s = json.load(open(f"{d}/summary.json"))
    rc_record.check_point(s, ident)  # the frozen binary made it
    if ref is None:
        ref = s
    rows.append(f"{n},{s['taylor_D_xz']:.6f},{s['taylor_D_xz_err']:.2g},"
                f"{s['taylor_D_xz'] / ref['taylor_D_xz'] - 1:+.2e},{s['eta_in_wall']:.5f},"
                f"{s['eta_in_wall'] / ref['eta_in_wall'] - 1:+.2e},{s['wall_seconds']:.1f},"
                f"{s['threads']},{rc_record.cite(s)}")
    print(rows[-1], flush=True)
with open(out + ".tmp", "w") as fh:
    fh.write("# [cells] force_every on the sphere validation: Skalak capsule, r = 9, 72^3 between walls,\n"
             "#   Ca = 0.01, rate 2e-4, strain 6 after 3 (tests/coupled/scene_capsule_r9.ini)\n"
             "# produced by scripts/force_every_sphere.py; errors relative to force_every = 1\n"
             "force_every,taylor_D_xz,taylor_D_xz_err,D_rel_error,eta_in_wall,eta_in_rel_error,wall_seconds,threads,commit\n")
    fh.write("\n".join(rows) + "\n")
os.replace(out + ".tmp", out)

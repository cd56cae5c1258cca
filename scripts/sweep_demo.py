#!/usr/bin/python3
"""The smallest data sweep that follows the provenance rules (scripts/rc_record.py):
the bare-fluid shear flow of data/scenes/default.ini at nz = 8 and 12
(8 x 8 x nz, strain 0.5 after 0.25; well under a second each), one row per
point in DIR/sweep_demo_runs.csv with the commit of the binary that made it
(read from its summary.json) and its kept summary DIR/summaries/nzN.json.

  /usr/bin/python3 scripts/sweep_demo.py DIR [--commit SHA | --allow-dirty]

It freezes build/rheocap (RHEOCAP_BUILD=D for another build folder) before
the first point, so a rebuild during the sweep does not change what runs,
and refuses a dirty binary (exit 2) unless --allow-dirty, which keeps the
diff as DIR/diffs/SHA12.diff.  tests/data/test_freeze.py runs it and then
checks the record with tests/data/check_records.py.  Run from the
repository root.
"""
import json, os, shutil, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record

HEADER = ("# demo sweep: data/scenes/default.ini, box 8 x 8 x nz, strain 0.5 after 0.25\n"
          "# produced by scripts/sweep_demo.py; commit: of the binary that made the row (from its\n"
          "#   summary.json); summary: the kept summary.json\n"
          "nz,shear_rate,steps,eta_rel,commit,summary\n")


def run_point(exe, ident, record, nz, scene="data/scenes/default.ini"):
    d = os.path.dirname(record)
    out = rc_record.fresh_dir(os.path.join(d, "work", f"nz{nz}"))  # not in the record yet
    subprocess.run([exe, "run", scene, "-q", "-o", out, "--set", "box.nx=8", "--set", "box.ny=8",
                    "--set", f"box.nz={nz}", "--set", "run.strain=0.5",
                    "--set", "run.transient_strain=0.25", "--set", "output.fields=none"],
                   check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    s = json.load(open(f"{out}/summary.json"))
    rc_record.check_point(s, ident)  # the frozen binary made it
    rc_record.keep_diff(ident, record)
    keep = f"summaries/nz{nz}.json"
    os.makedirs(os.path.join(d, "summaries"), exist_ok=True)
    shutil.copyfile(f"{out}/summary.json", os.path.join(d, keep))
    if not os.path.exists(record):
        with open(record, "w") as f:
            f.write(HEADER)
    with open(record, "a") as f:
        f.write(f"{nz},{s['shear_rate']:.6g},{s['steps']},{s['eta_rel']:.6f},{rc_record.cite(s)},{keep}\n")


def sweep(exe, ident, record, points=(8, 12), between=None):
    for i, nz in enumerate(points):
        run_point(exe, ident, record, nz)
        if between and i + 1 < len(points):
            between()


if __name__ == "__main__":
    exe, ident = rc_record.data_binary()  # frozen before the first point; exit 2 if refused
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    os.makedirs(sys.argv[1], exist_ok=True)
    sweep(exe, ident, os.path.join(sys.argv[1], "sweep_demo_runs.csv"))
    print(f"{sys.argv[1]}/sweep_demo_runs.csv written by {exe}")

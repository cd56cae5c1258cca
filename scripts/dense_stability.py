#!/usr/bin/python3
"""Which settings keep a dense suspension stable for 2 strain units?

The paper runs its dense suspensions with the stiff moduli
kappa_alpha = kappa_A = kappa_V = 1, "close to the upper limit of numerical
stability".  This script shears the campaign's densest packing
(scripts/dense_campaign.py: its scale, r, box and rate; phi_eff 0.9,
RC_DENSE_PHI) under a list of settings, one `rheocap run` per setting, and
keeps for each whether the run finished 2 strain units or which guard
stopped it, at what strain, and its wall seconds:

  /usr/bin/python3 scripts/dense_stability.py [--commit SHA | --allow-dirty]
      RC_STABILITY_ONLY=NAME,...   only these settings (names in SETTINGS below)

Record: data/dense/stability_runs.csv (`#` provenance lines; one row per
setting with the commit of the binary that made it; a run that finished
keeps its summary.json under data/dense/summaries/stability/, a run stopped
by a guard has none and keeps the guard's message).  Settings already in the
record are skipped, so the script resumes.  The packing is the campaign's
(out/dense_campaign/pack_phiX, made here if missing, by the same frozen
binary).  It freezes build/rheocap first (scripts/rc_record.py) and refuses
a dirty binary unless --allow-dirty.  Run from the repository root.
"""
import json, os, re, shutil, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record
import dense_campaign as C

SCENE = C.SCENE
PHI = float(os.environ.get("RC_DENSE_PHI", "0.9"))
# name: overrides on top of dense.ini at the campaign's scale (K_g 1.5, kappa_int 1e-3)
SETTINGS = [
    ("ca0.1", ["membrane.capillary_number=0.1"]),
    ("ca0.001", ["membrane.capillary_number=0.001"]),
    ("ca0.1_kint1e-2", ["membrane.capillary_number=0.1", "cells.kappa_int=0.01"]),
    ("ca0.001_kint1e-2", ["membrane.capillary_number=0.001", "cells.kappa_int=0.01"]),
    ("ca0.1_karea0.5", ["membrane.capillary_number=0.1", "membrane.kappa_alpha=0.5",
                        "membrane.kappa_a=0.5", "membrane.kappa_v=0.5"]),
    # the same Ca at half the rate (kappa_s halved with it): twice the steps
    ("ca0.1_rate0.5", ["membrane.capillary_number=0.1", f"walls.shear_rate={C.RATE / 2:.6g}"]),
    # the glue lag stopped ca0.1 at K_g 1.5; at r = 9 the 3-point stencil held the
    # single-node swing the 2-point one let grow (docs/dense.md); the packing's
    # 2-point volume factor keeps its cell count
    ("ca0.1_glue6", ["membrane.capillary_number=0.1", "walls.glue_stiffness=6"]),
    ("ca0.1_glue6_s3", ["membrane.capillary_number=0.1", "walls.glue_stiffness=6", "ibm.stencil=3",
                        "cells.ibm_volume_factor=1.29491"]),
]
STRAIN, TRANSIENT = 2.0, 1.0
RECORD = "data/dense/stability_runs.csv"
KEEP = "data/dense/summaries/stability"


def header(ident, pack_summary):
    nx, ny, nz = C.BOX
    p = pack_summary
    return ("# dense-suspension stability map: data/scenes/dense.ini sheared for 2 strain units\n"
            f"# packing: r = {C.R:g}, box {nx} x {ny} x {nz}, shear rate {C.RATE:.6g}, phi_eff {PHI:g}, "
            f"{p.get('cells')} cells, phi_bare {p.get('phi_bare', float('nan')):.4f} measured, "
            f"packed by the same binary ({ident['describe']}) with `rheocap pack`\n"
            f"# each row: `rheocap run` of the packing (placement = file) with the overrides named, "
            f"strain {STRAIN:g} after {TRANSIENT:g} discarded\n"
            "# status: finished, or the guard that stopped the run (exit 3) and the strain it reached;\n"
            "#   rows of runs stopped by a guard: no summary kept (a stopped run writes none)\n"
            "# produced by scripts/dense_stability.py; commit: of the binary that made the row\n"
            "name,overrides,status,strain_reached,eta_rel_bulk,seconds,commit,summary\n")


def main():
    exe, ident = rc_record.data_binary()  # frozen before anything runs; exit 2 if refused
    work = "out/dense_stability"
    pack_dir = C.ensure_packing(exe, PHI, dict(os.environ, OMP_NUM_THREADS=C.THREADS))
    pack = json.load(open(f"{pack_dir}/summary.json"))
    packing = pack.get("packing", pack)
    done = set()
    if os.path.exists(RECORD):
        done = {l.split(",")[0] for l in open(RECORD) if l[0] != "#" and not l.startswith("name,")}
    if not os.path.exists(RECORD):
        os.makedirs(os.path.dirname(RECORD), exist_ok=True)
        with open(RECORD, "w") as f:
            f.write(header(ident, packing))
    only = os.environ.get("RC_STABILITY_ONLY")  # a comma list of setting names
    for name, over in SETTINGS:
        if name in done or (only and name not in only.split(",")):
            continue
        out = f"{work}/{name}"
        sets = []
        for o in over + [f"run.strain={STRAIN:g}", f"run.transient_strain={TRANSIENT:g}",
                         "cells.placement=file", f"cells.file={pack_dir}/packing.h5"]:
            sets += ["--set", o]
        rc_record.fresh_dir(out)  # a setting not in the record starts afresh
        t0 = time.time()
        r = subprocess.run([exe, "run", SCENE, "-q", "-o", out] + C.scale_args(PHI) + sets,
                           capture_output=True, text=True,
                           env=dict(os.environ, OMP_NUM_THREADS=C.THREADS))
        secs = time.time() - t0
        rate = next((float(o.split("=")[1]) for o in over if o.startswith("walls.shear_rate=")),
                    C.RATE)
        if r.returncode == 0:
            s = json.load(open(f"{out}/summary.json"))
            rc_record.check_point(s, ident)
            rc_record.keep_diff(ident, RECORD)
            os.makedirs(KEEP, exist_ok=True)
            keep = f"summaries/stability/{name}.json"
            shutil.copyfile(f"{out}/summary.json", f"data/dense/{keep}")
            row = (f"{name},{' '.join(over) or '-'},finished,{STRAIN:g},{s['eta_rel_bulk']:.4f},"
                   f"{secs:.0f},{rc_record.cite(s)},{keep}\n")
        elif r.returncode == 3:
            msg = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "exit 3"
            m = re.search(r"at step (\d+)", msg)
            reached = f"{int(m.group(1)) * rate:.3g}" if m else ""
            status = msg.replace(",", ";")  # one CSV field
            rc_record.keep_diff(ident, RECORD)
            row = f"{name},{' '.join(over) or '-'},{status},{reached},,{secs:.0f},{rc_record.cite_ident(ident)},\n"
        else:
            sys.exit(f"dense_stability: {name}: rheocap exit {r.returncode}: {r.stderr.strip()}")
        with open(RECORD, "a") as f:
            f.write(row)
        print(row, end="", flush=True)


if __name__ == "__main__":
    main()

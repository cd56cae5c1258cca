#!/usr/bin/python3
"""One campaign point run by hand with extra overrides: a probe of a stop.

  RC_CAMPAIGN_...=... /usr/bin/python3 scripts/dense_probe.py PHI CA OUT
      [--commit SHA | --allow-dirty] [--set SEC.KEY=V ...] [--restart CKPT]

Runs the command scripts/dense_campaign.py runs for the point (phi_eff PHI,
nominal Ca CA, with the same RC_CAMPAIGN_* environment and its packing,
which must exist already) into OUT, with the --set overrides added (e.g.
--set membrane.bending_weights=uniform) or from a checkpoint (--restart
CKPT: a stopped point's OUT.stopped/checkpoint.h5).  The binary is frozen
as for the campaign (--commit SHA: a clean build of SHA).  Prints the
command, then rheocap's exit status, wall time and last line.  Nothing is
recorded: a probe is a diagnosis, reported by hand in docs/dense.md.  OUT
must not exist (rheocap refuses earlier results there), except with
--restart into the checkpoint's own folder.  RC_THREADS sets the threads
[1].
"""
import os, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record

rc_record.help_if_asked()


def refuse(msg):
    """Bad input: the line, exit 2 (as every rheocap command)."""
    print(f"dense_probe.py: {msg}", file=sys.stderr)
    sys.exit(2)


argv = list(sys.argv)
exe, _ = rc_record.data_binary(argv)
extra, pos, i = [], [], 1
while i < len(argv):
    if argv[i] in ("--set", "--restart") and i + 1 < len(argv):
        extra += argv[i:i + 2]
        i += 2
    elif argv[i].startswith("-"):
        refuse(f"unknown option {argv[i]} (see --help)")
    else:
        pos.append(argv[i])
        i += 1
if len(pos) != 3:
    refuse("PHI CA OUT expected (see --help)")
try:
    phi, ca = float(pos[0]), float(pos[1])
except ValueError:
    refuse(f"PHI and CA are numbers (got {pos[0]}, {pos[1]})")
out = pos[2]
sys.argv = sys.argv[:1]  # the campaign module reads its settings from the environment only
import dense_campaign as campaign

pack = f"{campaign.PACK_WORK}/pack_phi{phi:g}"
if not os.path.exists(f"{pack}/packing.h5"):
    refuse(f"no packing {pack}/packing.h5 (run the point with scripts/dense_campaign.py first)")
cmd = campaign.point_command(exe, phi, ca, out, pack) + extra
print(" ".join(cmd), flush=True)
t0 = time.time()
r = subprocess.run(cmd, capture_output=True, text=True,
                   env=dict(os.environ, OMP_NUM_THREADS=os.environ.get("RC_THREADS", "1")))
last = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
print(f"exit {r.returncode} after {time.time() - t0:.0f} s: {last}", flush=True)
sys.exit(r.returncode)

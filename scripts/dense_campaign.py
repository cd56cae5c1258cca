#!/usr/bin/python3
"""The dense-suspension rheology campaign: eta, Pi, N1, N2 over phi_eff and Ca.

One `rheocap run data/scenes/dense.ini` per point (phi_eff, Ca), each on a
packing made once per phi_eff by the same binary (`rheocap pack`, dry, no
fluid), sheared between glued wall layers.  Finished points are kept in
the record data/dense/rheology.csv (the campaign format of docs/dense.md:
`#` provenance lines, one row per point with the commit of the binary that
made it, read from its summary.json) and their summaries under
data/dense/summaries/campaign/.  Points already in the record are skipped,
so the script resumes where a previous session stopped.  A point a guard
stops (exit 3) gets a row in data/dense/rheology_stops.csv (the step,
strain and check, rheocap's line, the commit) and is tried again on the
next call; its folder, with the last good checkpoint rheocap's line names,
is kept as out/.../phiX_caY.stopped/ for a probe.  A point also resumes mid-run: every run writes a checkpoint
every 1/RC_CAMPAIGN_PARTS of its steps, and a point whose folder holds a
checkpoint but no summary (its process was killed: a session's end) goes
on from it (`rheocap run --restart`, bitwise the uninterrupted run); its
wall_seconds is the sum over its parts, each earlier part counted from
its start to its last checkpoint (the work after it is done again).

  /usr/bin/python3 scripts/dense_campaign.py [--commit SHA | --allow-dirty] [--list]

--list prints the points still to run, and for a point with a checkpoint
whether it is running or will go on, and from which step (with h5py).

Scale (environment, defaults in brackets):
  RC_CAMPAIGN_R=6          cell radius [6], 812-node cells
  RC_CAMPAIGN_BOX=40x40x80 the box [40x40x80: dense.ini's 60x60x120 at r = 9
                           (the paper's box / 3) scaled to r = 6; the same
                           cell count]; another r or box (the resolution
                           check: RC_CAMPAIGN_R=9 RC_CAMPAIGN_BOX=60x60x120) has
                           its own record data/dense/rheology_r9_60x60x120.csv
  RC_CAMPAIGN_STENCIL=2    [ibm] stencil [2, the paper's]; 3 or 4 (a lower node
                           mobility: past the explicit coupling's limit at large
                           Ca, docs/dense.md) has its own packings and record
                           (..._s3.csv): the stencil is part of the model
  RC_CAMPAIGN_KALPHA=K     [membrane] kappa_alpha = kappa_a (local and global area
                           moduli) [the scene's 1, the paper's]; a lower one (past
                           the explicit coupling's limit at large Ca: a node's
                           area stiffness times its IBM mobility, docs/dense.md;
                           the paper finds the rheology insensitive to ka/kS) has
                           its own record (..._ka0.25.csv) on the same packings
  RC_CAMPAIGN_SEED=S       [cells] seed of the packings [the scene's 1]; another
                           seed packs other starting boxes (its own packings
                           and record, ..._seed2.csv): whether a stop belongs
                           to one packing's flow or to its phi_eff
  RC_CAMPAIGN_KINT=K       [cells] kappa_int, the node-node repulsion of
                           eq_mem_force_int [the scene's 0.001]; a stronger one
                           (the paper's interaction share reaches ~20 % at its
                           densest, the 0.001 record's 2.5 %: docs/dense.md) has
                           its own record (..._kint0.01.csv) on the same packings
  RC_CAMPAIGN_STRAIN=4     strain per point [4], of which
  RC_CAMPAIGN_TRANSIENT=1  [1] are discarded; errors from block averages
  RC_CAMPAIGN_PHI=...      comma list [0.3,0.5,0.66,0.75,0.85,0.9]
  RC_CAMPAIGN_CA=...       comma list [0.001,0.003,0.01,0.03,0.1]
  RC_CAMPAIGN_GLUE=K       [walls] glue_stiffness [the scene's, 1.5]; at phi_eff 0.5
                           and Ca <= 0.003 a glued cell lagged 0.5 l.u. with 1.5
                           (docs/dense.md): a stiffer glue for those points
  RC_CAMPAIGN_RAMP=S       [0.5] strain of the moduli ramp ([membrane] ramp_strain,
                           within the discarded transient): kappa_s and kappa_b
                           start at the packing's (the scene's Ca, pack_stiffen
                           10x) and reach the point's geometrically; 0: none
                           (the points before 2026-12-22 had none: at Ca 0.001
                           the 81x jump tripped the density check at step 2)
  RC_CAMPAIGN_PARTS=16     [16] checkpoints per point (the most work a killed
                           process loses is one part)
  RC_CAMPAIGN_KS_MAX=K     [0.04 r/6] the largest kappa_s: below Ca = K r / (6 eta0
                           rate) the shear rate is lowered instead, as tab_param
                           does (kappa_s <= 0.2 at r = 9, the rate down to 5.6e-6)
The shear rate is 1.6e-4 (9/r)^2 (the particle Reynolds number of the
paper's largest rate at r = 9, 0.078) down to the Ca where kappa_s reaches
KS_MAX, and lower below it; the wall Mach number is printed in each row.
Ca is set through kappa_s = eta0 rate r / Ca with kappa_b / (kappa_s r^2)
fixed and kappa_alpha = kappa_A = kappa_V = 1, as tab_param does.  Why the
cap: a membrane's elastic pressure, ~ kappa_s / r, must stay small against
rho c_s^2 = 1/3; at kappa_s 0.12 and 0.36 (r = 6) the dense boxes tripped
the 5 % density check (docs/dense.md).  It freezes build/rheocap before the first point
(scripts/rc_record.py) and refuses a dirty binary unless --allow-dirty.
Run from the repository root; one point at a time, 2 OpenMP threads
(RC_THREADS).
"""
import fcntl, json, os, re, shutil, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign_row
import rc_record

SCENE = "data/scenes/dense.ini"

def env_list(name, default):
    return [float(v) for v in os.environ.get(name, default).split(",")]


R = float(os.environ.get("RC_CAMPAIGN_R", "6"))
BOX = tuple(int(v) for v in os.environ.get("RC_CAMPAIGN_BOX", "40x40x80").split("x"))
STRAIN = float(os.environ.get("RC_CAMPAIGN_STRAIN", "4"))
TRANSIENT = float(os.environ.get("RC_CAMPAIGN_TRANSIENT", "1"))
PHIS = env_list("RC_CAMPAIGN_PHI", "0.3,0.5,0.66,0.75,0.85,0.9")
CAS = env_list("RC_CAMPAIGN_CA", "0.001,0.003,0.01,0.03,0.1")
RATE = 1.6e-4 * (9 / R) ** 2
ETA0 = 1 / 6  # dense.ini's tau = 1
# tab_param lowers the rate at small Ca rather than raise kappa_s past 0.2 at
# r = 9: a membrane's elastic pressure ~ kappa_s / r has to stay small
# against rho c_s^2 = 1/3, or the density check trips (docs/dense.md)
KS_MAX = float(os.environ.get("RC_CAMPAIGN_KS_MAX", f"{0.04 * R / 6:g}"))
THREADS = os.environ.get("RC_THREADS", "2")
STENCIL = int(os.environ.get("RC_CAMPAIGN_STENCIL", "2"))
if STENCIL not in (2, 3, 4):
    print(f"dense_campaign.py: RC_CAMPAIGN_STENCIL={STENCIL}: allowed 2, 3, 4", file=sys.stderr)
    sys.exit(2)
def env_modulus(name):
    """An optional positive number from the environment (None if unset);
    exit 2 naming the variable otherwise."""
    v = os.environ.get(name)
    try:
        x = None if v is None else float(v)
    except ValueError:
        x = -1.0
    if x is not None and not 0 < x <= 1e6:
        print(f"dense_campaign.py: {name}={v}: allowed a number in (0, 1e6]", file=sys.stderr)
        sys.exit(2)
    return x


KALPHA = env_modulus("RC_CAMPAIGN_KALPHA")
KINT = env_modulus("RC_CAMPAIGN_KINT")
# the campaign's scale (r = 6, 40 x 40 x 80) has the record the docs and
# fits read; another scale (the resolution check) has its own record,
# summaries and work folder, named by it
SCALE = "" if (R, BOX) == (6.0, (40, 40, 80)) else f"_r{R:g}_{BOX[0]}x{BOX[1]}x{BOX[2]}"
SCALE += f"_s{STENCIL}" if STENCIL != 2 else ""
# another packing seed is another set of starting boxes: its own packings
SEED = os.environ.get("RC_CAMPAIGN_SEED")
if SEED is not None and not (SEED.isdigit() and 1 <= int(SEED) <= 2**31 - 1):
    print(f"dense_campaign.py: RC_CAMPAIGN_SEED={SEED}: allowed an integer in [1, 2^31 - 1]",
          file=sys.stderr)
    sys.exit(2)
SEED = None if SEED is None or int(SEED) == 1 else int(SEED)  # 1: the scene's
SCALE += f"_seed{SEED}" if SEED is not None else ""
# the packer does not use the area moduli: a lower kappa_alpha shears the
# same packings (the same starting boxes, so the two series differ only in
# the moduli)
PACK_WORK = f"out/dense_campaign{SCALE}"
SCALE += f"_ka{KALPHA:g}" if KALPHA is not None else ""
# nor the run's repulsion (the packer has its own, pack_cutoff)
SCALE += f"_kint{KINT:g}" if KINT is not None else ""
RECORD = f"data/dense/rheology{SCALE}.csv"
# points a guard stopped: what stopped them, where, with which binary
STOPS = f"data/dense/rheology{SCALE}_stops.csv"
KEEP_REL = f"summaries/campaign{SCALE}"
KEEP = f"data/dense/{KEEP_REL}"
WORK = f"out/dense_campaign{SCALE}"


PARTS = int(os.environ.get("RC_CAMPAIGN_PARTS", "16"))
if PARTS < 1:
    print(f"dense_campaign.py: RC_CAMPAIGN_PARTS={PARTS}: allowed an integer >= 1", file=sys.stderr)
    sys.exit(2)
GLUE = os.environ.get("RC_CAMPAIGN_GLUE")
RAMP = float(os.environ.get("RC_CAMPAIGN_RAMP", "0.5"))
PACK_STIFFEN = 10


def scale_args(phi):
    return (["--set", f"walls.glue_stiffness={float(GLUE):g}"] if GLUE else []) + ["--set", f"box.nx={BOX[0]}", "--set", f"box.ny={BOX[1]}", "--set", f"box.nz={BOX[2]}",
            "--set", f"capsule.radius={R:g}", "--set", f"walls.shear_rate={RATE:.6g}",
            "--set", f"cells.volume_fraction_effective={phi:g}"] + (
                ["--set", f"ibm.stencil={STENCIL}"] if STENCIL != 2 else [])


def moduli_args():
    """The area moduli of RC_CAMPAIGN_KALPHA and the repulsion of
    RC_CAMPAIGN_KINT (none: the scene's)."""
    a = []
    if KALPHA is not None:
        a += ["--set", f"membrane.kappa_alpha={KALPHA:g}", "--set", f"membrane.kappa_a={KALPHA:g}"]
    if KINT is not None:
        a += ["--set", f"cells.kappa_int={KINT:g}"]
    return a


def header():
    return (f"# dense-suspension rheology: data/scenes/dense.ini at r = {R:g} l.u. (812-node RBCs), "
            f"{STENCIL}-point IBM stencil, "
            f"box {BOX[0]} x {BOX[1]} x {BOX[2]} between walls, glued layers as in the scene (K_g in column glue_stiffness)\n"
            f"# shear rate {RATE:.6g} (particle Re {RATE * R * R * 6:.3g}), kappa_s = eta0 rate r / Ca, "
            f"from 2026-12-22 on with the rate lowered where kappa_s would pass RC_CAMPAIGN_KS_MAX ({KS_MAX:g} here; tab_param; the row's shear_rate and kappa_s), "
            "kappa_b = 2.47e-3 r^2 kappa_s (tab_param), "
            + (f"kappa_alpha = kappa_A = {KALPHA:g} (RC_CAMPAIGN_KALPHA; the paper's 1), kappa_V = 1\n"
               if KALPHA is not None else "kappa_alpha = kappa_A = kappa_V = 1\n")
            + (f"# [cells] kappa_int = {KINT:g} (RC_CAMPAIGN_KINT; the scene's 0.001)\n" if KINT is not None else "")
            + (f"# packings with [cells] seed = {SEED} (RC_CAMPAIGN_SEED; the scene's 1)\n" if SEED is not None else "")
            + f"# strain {STRAIN:g} per point after {TRANSIENT:g} discarded; errors from block averages of "
            "the time series (summary.json *_err); wall_seconds: a run resumed from its checkpoint "
            "(RC_CAMPAIGN_PARTS) sums its parts\n"
            "# rows from 2026-12-22 on: kappa_s, kappa_b ramped from the packing's over the first "
            "RC_CAMPAIGN_RAMP strain of the transient (their summary's scene: membrane.ramp_*)\n"
            "# each phi_eff packed once by the same binary (rheocap pack; its acceptance figures are in "
            "each summary's \"placement\")\n"
            "# eta_rel: wall stress / (eta0 nominal rate); eta_rel_bulk: against the bulk rate (slope of "
            "the profile between the glued layers); ca, ca_eff: at the bulk rate (eq_Ca, eq_Caeff);\n"
            "#   shares: particle shear stress by mechanism over the whole box; Pi, N1, N2 over the box\n"
            "# produced by scripts/dense_campaign.py; commit: of the binary that made the row (from its "
            "summary.json); summary: the kept summary.json\n"
            + ",".join(campaign_row.COLUMNS) + "\n")


def pack_args(phi):
    """The packer's repulsion range scales with the cell: its 2 l.u. at r = 9
    is a shell as thick as an r = 6 cell's dimple (1.5 l.u.), which then cannot
    be packed to phi_bare 0.70 without folding (66c61cb, exit 3 after 40 min).
    The membranes are packed 10x stiffer (pack_stiffen: soft ones fold when
    squeezed; the run relaxes the shapes in its transient).  From phi_eff 0.8
    on the node-triangle repulsion acts too (without it nodes are pushed
    through triangles, and the growth's force cap squashed cells by 45 % at
    phi_eff 0.9): range 0.4 l.u. at r = 6 and 0.5 at r = 9, the values tried
    (docs/dense.md); below 0.8 it is off (the scene's 0.5 is for its 0.9)."""
    args = ["--set", f"cells.pack_cutoff={2 * R / 9:.6g}", "--set", f"cells.pack_stiffen={PACK_STIFFEN:g}"]
    face = (0.4 if R <= 6 else 0.5 * R / 9) if phi >= 0.8 else 0
    seed = ["--set", f"cells.seed={SEED}"] if SEED is not None else []
    return args + ["--set", f"cells.pack_face_range={face:.6g}"] + seed


def ensure_packing(exe, phi, env):
    """The packing of phi_eff `phi` (made once, by the frozen binary); its
    progress lines go to WORK/pack_phiX.log, so a long one can be watched."""
    pack = f"{PACK_WORK}/pack_phi{phi:g}"
    os.makedirs(PACK_WORK, exist_ok=True)
    lk = open(f"{pack}.lock", "w")
    fcntl.flock(lk, fcntl.LOCK_EX)  # another process packing it: wait, then use its packing
    if not os.path.exists(f"{pack}/packing.h5"):
        log = f"{pack}.log"
        print(f"packing phi_eff {phi:g} ... (progress: {log})", flush=True)
        rc_record.fresh_dir(pack)
        os.makedirs(PACK_WORK, exist_ok=True)
        with open(log, "w") as f:
            subprocess.run([exe, "pack", SCENE, "-o", pack] + scale_args(phi) + pack_args(phi), check=True,
                           env=env, stdout=f, stderr=subprocess.STDOUT)
    lk.close()
    return pack


def point_lock(phi, ca):
    """An exclusive lock on the point (held until this process ends), or None."""
    os.makedirs(WORK, exist_ok=True)
    f = open(f"{WORK}/phi{phi:g}_ca{ca:g}.lock", "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        return None
    _locks.append(f)
    return f


_locks = []


def done_points():
    # the record's ca is at the bulk rate: a point is its nominal Ca, eta0 rate r / kappa_s
    return {(float(v["phi_eff_nominal"]), ETA0 * float(v["shear_rate"]) * float(v["cell_radius"])
             / float(v["kappa_s"])) for v in rc_record.record_rows(RECORD)}


def is_done(phi, ca, done):
    return any(abs(phi - q) < 1e-9 and abs(ca / k - 1) < 1e-4 for q, k in done)


def rate(ca):
    """The point's shear rate: RATE, lowered where kappa_s would pass KS_MAX."""
    return min(RATE, 6 * ca * KS_MAX / R)


def kappa_s(ca, at=None):
    """eq_Ca: kappa_s = eta0 rate r / Ca, at the point's rate unless `at` is given."""
    return ETA0 * (rate(ca) if at is None else at) * R / ca


def scene_ca():
    """The Ca the packer's moduli come from: the scene's [membrane] capillary_number."""
    import configparser
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
    cp.read(SCENE)
    return float(cp["membrane"]["capillary_number"])


def ramp_args(ca):
    """kappa_s, kappa_b from the packing's (scene Ca, pack_stiffen) to the point's."""
    if RAMP <= 0:
        return []
    if RAMP > TRANSIENT:
        sys.exit(f"dense_campaign.py: RC_CAMPAIGN_RAMP={RAMP:g} is longer than the transient "
                 f"({TRANSIENT:g})")
    start = PACK_STIFFEN * kappa_s(scene_ca(), at=RATE) / kappa_s(ca)
    return ["--set", f"membrane.ramp_strain={RAMP:g}", "--set", f"membrane.ramp_start={start:.6g}"]


def point_steps(ca):
    """The steps of a point: STRAIN at its rate."""
    return round(STRAIN / rate(ca))


def checkpoint_every(ca):
    """Steps between a point's checkpoints: PARTS per run."""
    return max(1, round(point_steps(ca) / PARTS))


PARTS_LOG = "parts.log"


def parts_log(out, line):
    """Appends LINE to OUT/parts.log: `start T` (Unix time) as a part
    starts, `part S` (its wall seconds) once a later call resumes after it."""
    os.makedirs(out, exist_ok=True)
    with open(f"{out}/{PARTS_LOG}", "a") as f:
        f.write(line + "\n")


def killed(out):
    """The checkpoint of a point whose run was killed (one there, no
    summary yet), or None."""
    ckpt = f"{out}/checkpoint.h5"
    return ckpt if os.path.exists(ckpt) and not os.path.exists(f"{out}/summary.json") else None


def resume_point(out):
    """(earlier wall seconds, checkpoint to go on from or None) for the
    point's folder OUT.  A folder with a checkpoint and no summary is a
    killed run: it goes on from the checkpoint, and its last part counts
    from its start to the checkpoint's time (the work after it is redone).
    Anything else (no checkpoint, or a folder without a parts log, made by
    a version before resuming) is cleared for a fresh run."""
    ckpt = killed(out)
    log = f"{out}/{PARTS_LOG}"
    if ckpt and os.path.exists(log):
        words = open(log).read().split()
        pairs = list(zip(words[0::2], words[1::2]))
        done = sum(float(v) for k, v in pairs if k == "part")
        starts = [float(v) for k, v in pairs if k == "start"]
        if len(starts) > sum(1 for k, _ in pairs if k == "part"):  # the killed part's length
            last = max(0.0, os.path.getmtime(ckpt) - starts[-1])
            parts_log(out, f"part {last:.3f}")
            done += last
        return done, ckpt
    rc_record.fresh_dir(out)
    return 0.0, None


def progress(out, ca):
    """For --list: how far a point killed mid-run got (its checkpoint's
    step, read with h5py where it is installed), or ''."""
    ckpt = killed(out)
    if not ckpt:
        return ""
    total = point_steps(ca)
    running = False
    if os.path.exists(f"{out}.lock"):
        with open(f"{out}.lock") as lk:
            try:
                fcntl.flock(lk, fcntl.LOCK_EX | fcntl.LOCK_NB)
                fcntl.flock(lk, fcntl.LOCK_UN)
            except OSError:
                running = True
    what = "running, last checkpoint at" if running else "goes on from"
    try:
        import h5py
        with h5py.File(ckpt, "r") as f:
            return f": {what} step {int(f.attrs['step'][0])} of {total}"
    except Exception:  # no h5py, or a checkpoint being replaced: say what is known
        return f": {what} its checkpoint ({total} steps in all)"


def point_command(exe, phi, ca, out, pack):
    """The `rheocap run` of point (phi_eff PHI, nominal Ca CA) into OUT on
    the packing folder PACK (scripts/dense_probe.py runs it by hand)."""
    return [exe, "run", SCENE, "-q", "-o", out] + scale_args(phi) + [
        "--set", f"membrane.capillary_number={ca:g}", "--set", f"run.strain={STRAIN:g}",
        "--set", f"run.transient_strain={TRANSIENT:g}", "--set", f"walls.shear_rate={rate(ca):.6g}"] \
        + moduli_args() + ramp_args(ca) + ["--set", "cells.placement=file",
        "--set", f"cells.file={pack}/packing.h5", "--set", "output.cells=none",
        "--set", f"output.checkpoint_every={checkpoint_every(ca)}"]


def keep_stopped(out):
    """Moves the folder of a point a guard stopped to OUT.stopped (an
    earlier one there is replaced), without its unfinished run.h5.tmp*: the
    point is tried afresh on the next call, while the last good checkpoint
    that rheocap's line names (as OUT/checkpoint.h5) stays for a probe
    (`rheocap run --restart OUT.stopped/checkpoint.h5` with the point's
    command).  Returns the folder it kept."""
    kept = out + ".stopped"
    rc_record.fresh_dir(kept)
    if os.path.isdir(out):
        for name in os.listdir(out):
            if name.startswith("run.h5.tmp"):
                os.remove(os.path.join(out, name))
        os.replace(out, kept)
    return kept


STOP_COLUMNS = ("phi_eff_nominal,ca_nominal,kappa_s,shear_rate,glue_stiffness,ks_max,"
                "step,strain,check,wall_seconds,commit,summary,message")


def record_stop(phi, ca, msg, seconds, ident):
    """One row of STOPS for a point a guard stopped (exit 3): the step and
    strain it reached and the check that tripped, parsed from rheocap's one
    line, which is kept whole (commas as semicolons: one CSV field)."""
    m = re.search(r"at step (\d+)", msg)
    step = int(m.group(1)) if m else -1
    c = re.search(r"unstable: (.+?) (?:check )?tripped", msg)
    check = c.group(1).replace(",", ";") if c else ("NaN" if "not finite" in msg else "other")
    if not os.path.exists(STOPS):
        with open(STOPS, "w") as f:
            f.write(f"# dense-suspension campaign points stopped by a guard (exit 3), r = {R:g}, box "
                    f"{BOX[0]} x {BOX[1]} x {BOX[2]}: the settings of scripts/dense_campaign.py's record "
                    f"{RECORD}; a stopped run writes no summary, so: no summary kept\n"
                    "# step: where the guard tripped; strain: step x shear_rate; check: the guard; "
                    "message: rheocap's line (commas as semicolons)\n"
                    "# produced by scripts/dense_campaign.py; commit: of the frozen binary that ran it\n"
                    + STOP_COLUMNS + "\n")
    g = f"{float(GLUE):g}" if GLUE else "scene"
    strain = f"{step * rate(ca):.4g}" if step >= 0 else ""
    rc_record.keep_diff(ident, STOPS)
    with open(STOPS, "a") as f:
        f.write(f"{phi:g},{ca:g},{kappa_s(ca):.6g},{rate(ca):.6g},{g},{KS_MAX:g},{step},{strain},"
                f"{check},{seconds:.0f},{rc_record.cite_ident(ident)},,{msg.replace(',', ';')}\n")


def main():
    rc_record.help_if_asked()
    todo = [(phi, ca) for phi in PHIS for ca in CAS]
    done = done_points()
    todo = [(p, c) for p, c in todo if not is_done(p, c, done)]
    if "--list" in sys.argv:
        for p, c in todo:
            print(f"phi_eff {p:g}  Ca {c:g}  (kappa_s {kappa_s(c):.4g}, shear rate {rate(c):.4g})"
                  + progress(f"{WORK}/phi{p:g}_ca{c:g}", c))
        return
    exe, ident = rc_record.data_binary()  # frozen before the first point; exit 2 if refused
    env = dict(os.environ, OMP_NUM_THREADS=THREADS)
    for phi, ca in todo:
        # several campaign processes may share the record: a point another
        # one has finished, or is running (its lock held), is skipped
        if is_done(phi, ca, done_points()):
            continue
        lock = point_lock(phi, ca)
        if lock is None:
            print(f"phi_eff {phi:g} Ca {ca:g}: running in another process, skipped", flush=True)
            continue
        pack = ensure_packing(exe, phi, env)
        out = f"{WORK}/phi{phi:g}_ca{ca:g}"
        earlier, restart = resume_point(out)
        if restart:
            print(f"phi_eff {phi:g} Ca {ca:g}: going on from {restart} ({earlier:.0f} s of earlier "
                  f"parts)", flush=True)
        t0 = time.time()
        parts_log(out, f"start {t0:.3f}")
        r = subprocess.run(point_command(exe, phi, ca, out, pack)
                           + (["--restart", restart] if restart else []),
                           capture_output=True, text=True, env=env)
        if r.returncode != 0:
            msg = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
            print(f"phi_eff {phi:g} Ca {ca:g}: exit {r.returncode} after {time.time() - t0:.0f} s: "
                  f"{msg}", flush=True)
            if r.returncode == 3:  # a guard: kept in the stops record, retried on the next call
                record_stop(phi, ca, msg, earlier + time.time() - t0, ident)
                keep_stopped(out)  # tried afresh next time; its last good checkpoint kept for a probe
            continue
        s = json.load(open(f"{out}/summary.json"))
        rc_record.check_point(s, ident)  # the frozen binary made it
        rc_record.keep_diff(ident, RECORD)
        keep = f"{KEEP_REL}/phi{phi:g}_ca{ca:g}.json"
        os.makedirs(KEEP, exist_ok=True)
        shutil.copyfile(f"{out}/summary.json", f"data/dense/{keep}")
        line = campaign_row.row(f"data/dense/{keep}", "data/dense", rc_record.cite(s),
                                wall=earlier + s["wall_seconds"] if restart else None)
        if not os.path.exists(RECORD):
            os.makedirs(os.path.dirname(RECORD), exist_ok=True)
            with open(RECORD, "w") as f:
                f.write(header())
        with open(RECORD, "a") as f:
            f.write(line + "\n")
        print(line, flush=True)


if __name__ == "__main__":
    main()

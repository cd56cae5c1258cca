#!/usr/bin/python3
"""A referee's check of every shipped record and summary under data/.

  check_records.py SOURCE_DIR [DATA_DIR]     (DATA_DIR default SOURCE_DIR/data)

A record is a CSV whose column header has a `commit` column.  For each row:
- the cited commit exists in the git history of SOURCE_DIR
  (`git cat-file -e SHA^{commit}`; needs a full clone);
- the citation is SHA (clean binary), SHA+diff.H (dirty binary, its diff kept
  beside the record as diffs/H.diff, which must hash to H...) or SHA-dirty
  (dirty binary, no diff kept), allowed only where the record says so
  ("made by a dirty binary, no diff kept") and docs/eta_in.md too;
- its summary (the `summary` column, relative to the record) agrees with it:
  the same commit, dirty flag and diff, and the same values for every column
  the summary holds (rounded as printed); a row without a summary only in a
  record that says "no summary kept".
Every summary (*.json with a "commit") must be cited by a record row, and a
derived predict table (# derived from X_runs.csv) must be what
scripts/eta_in_table.py --table-only writes from its record.
Exit 0 when all holds, 1 with one line per failure.
"""
import glob, hashlib, json, os, re, shutil, subprocess, sys, tempfile

src = os.path.abspath(sys.argv[1])
data = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else os.path.join(src, "data")
fails = []
DIRTY_MARK = "made by a dirty binary, no diff kept"
NOSUM_MARK = "no summary kept"
CITE = re.compile(r"([0-9a-f]{7,40})(?:(-dirty)|\+diff\.([0-9a-f]{12,64}))?")


def fail(msg):
    fails.append(msg)


r = subprocess.run(["git", "-C", src, "rev-parse", "--git-dir"], capture_output=True, text=True)
if r.returncode != 0:
    print(f"check_records: {src} is not a git checkout; this check needs the git history "
          "(a full clone) to verify the cited commits")
    sys.exit(1)
known = {}


def commit_exists(sha):
    if sha not in known:
        known[sha] = subprocess.run(["git", "-C", src, "cat-file", "-e", sha + "^{commit}"],
                                    capture_output=True).returncode == 0
    return known[sha]


def sha256(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def scene(s, *keys):
    v = s.get("scene", {})
    for k in keys:
        v = v.get(k, {}) if isinstance(v, dict) else {}
    return v if isinstance(v, (int, float)) else None


def ratio(a, b):
    return a / b if isinstance(a, (int, float)) and isinstance(b, (int, float)) and b else None


# Column -> the value the summary holds for it (None: the summary does not have it).
EXTRACT = {
    # the summary's ca is at the rate eta refers to (the bulk rate with glued layers);
    # summaries older than it hold only the scene's capillary number
    "ca": lambda s: s.get("ca", scene(s, "membrane", "capillary_number")),
    "r": lambda s: scene(s, "capsule", "radius"),
    "n": lambda s: scene(s, "box", "nx"),
    "nz": lambda s: scene(s, "box", "nz"),
    "subdivision": lambda s: scene(s, "capsule", "subdivision"),
    "chi": lambda s: ratio(2 * (scene(s, "capsule", "radius") or 0), scene(s, "box", "nz")),
    "shear_rate": lambda s: s.get("shear_rate", scene(s, "walls", "shear_rate")),
    "steps": lambda s: s.get("steps"),
    "nodes": lambda s: s.get("nodes_per_cell"),
    "eta_rel": lambda s: s.get("eta_rel"),
    "eta_in": lambda s: s.get("eta_in_wall"),
    "eta_in_err": lambda s: ratio(s.get("eta_rel_err"), s.get("volume_fraction")),
    "eta_in_stresslet": lambda s: s.get("eta_in_stresslet"),
    "taylor_D": lambda s: s.get("taylor_D"),
    "taylor_D_xz": lambda s: s.get("taylor_D_xz"),
}


def agrees(text, v):
    """The row's text is v as printed (half a unit of its last digit)."""
    try:
        x = float(text)
    except ValueError:
        return False
    m = re.fullmatch(r"[-+]?\d*\.?(\d*)(?:[eE]([-+]?\d+))?", text)
    dec = len(m.group(1)) if m else 6
    exp = int(m.group(2)) if m and m.group(2) else 0
    return abs(x - v) <= 0.5 * 10.0 ** (exp - dec) * (1 + 1e-9) + 1e-12 * abs(v)


def summary_build(s):
    """(sha prefix, dirty, diff sha256 or None) of the binary that wrote s."""
    b = s.get("build")
    if b:
        return b["commit"], bool(b["dirty"]), b.get("diff_sha256")
    c = s.get("commit", "")
    return c.split("-")[0], c.endswith("-dirty"), None


cited = set()
dirty_records = []
for path in sorted(glob.glob(os.path.join(data, "**", "*.csv"), recursive=True)):
    rel = os.path.relpath(path, src)
    lines = open(path).read().splitlines()
    head = [ln for ln in lines if ln.startswith("#")]
    body = [(i + 1, ln) for i, ln in enumerate(lines) if ln and not ln.startswith("#")]
    if not body or "commit" not in body[0][1].split(","):
        continue
    cols = body[0][1].split(",")
    notes = " ".join(" ".join(h.lstrip("#").split()) for h in head)
    ci, si = cols.index("commit"), cols.index("summary") if "summary" in cols else None
    for no, ln in body[1:]:
        where = f"{rel}:{no}"
        v = ln.split(",")
        if len(v) != len(cols):
            fail(f"{where}: {len(v)} fields, the header has {len(cols)}")
            continue
        m = CITE.fullmatch(v[ci])
        if not m:
            fail(f"{where}: commit '{v[ci]}' is not SHA, SHA+diff.HASH or SHA-dirty")
            continue
        sha, dirty_nodiff, diff = m.groups()
        if not commit_exists(sha):
            fail(f"{where}: commit {sha} is not in the git history of {src} "
                 "(a shallow clone? this check needs the full history)")
        if dirty_nodiff:
            if DIRTY_MARK not in notes:
                fail(f"{where}: {v[ci]}: a dirty binary without its kept diff, and the record "
                     f"does not say '{DIRTY_MARK}'")
            elif path not in dirty_records:
                dirty_records.append(path)
        if diff:
            dp = os.path.join(os.path.dirname(path), "diffs", diff[:12] + ".diff")
            if not os.path.isfile(dp):
                fail(f"{where}: {v[ci]}: the diff {os.path.relpath(dp, src)} is not kept")
            elif not sha256(dp).startswith(diff):
                fail(f"{where}: {os.path.relpath(dp, src)} does not hash to {diff}")
        sp = v[si] if si is not None else ""
        if not sp:
            if NOSUM_MARK not in notes:
                fail(f"{where}: no summary, and the record does not say '{NOSUM_MARK}'")
            continue
        full = os.path.normpath(os.path.join(os.path.dirname(path), sp))
        if not os.path.isfile(full):
            fail(f"{where}: summary {sp} is missing")
            continue
        if full in cited:
            fail(f"{where}: summary {sp} is cited twice")
        cited.add(full)
        s = json.load(open(full))
        bsha, bdirty, bdiff = summary_build(s)
        if not bsha.startswith(sha) or bdirty != bool(dirty_nodiff or diff) or \
                (diff and not (bdiff or "").startswith(diff)) or (dirty_nodiff and bdiff):
            fail(f"{where}: cites {v[ci]}, its summary {sp} was made by "
                 f"{bsha[:12]}{'-dirty' if bdirty else ''}"
                 + (f" with diff {bdiff[:12]}" if bdiff else ""))
        for c, text in zip(cols, v):
            want = EXTRACT[c](s) if c in EXTRACT else None
            if want is not None and not agrees(text, want):
                fail(f"{where}: {c} = {text}, its summary {sp} says {want!r}")

for path in sorted(glob.glob(os.path.join(data, "**", "*.json"), recursive=True)):
    rel = os.path.relpath(path, src)
    try:
        s = json.load(open(path))
    except ValueError:
        fail(f"{rel}: not JSON")
        continue
    if not isinstance(s, dict) or "commit" not in s:
        continue
    bsha, bdirty, _ = summary_build(s)
    if not re.fullmatch(r"[0-9a-f]{7,40}", bsha) or not commit_exists(bsha):
        fail(f"{rel}: its binary's commit '{bsha}' is not in the git history")
    if path not in cited:
        fail(f"{rel}: a summary no record row cites")

docs = os.path.join(src, "docs", "eta_in.md")
if dirty_records and (not os.path.isfile(docs) or DIRTY_MARK not in " ".join(open(docs).read().split())):
    fail(f"docs/eta_in.md does not say which points were {DIRTY_MARK} "
         f"({', '.join(os.path.relpath(p, src) for p in dirty_records)})")

# The predict tables are functions of their records.
tables = [p for p in glob.glob(os.path.join(data, "eta_in", "rbc_*_r*.csv"))
          if not p.endswith("_runs.csv")]
if tables:
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(data, os.path.join(tmp, "data"))
        for p in sorted(tables):
            m = re.fullmatch(r"rbc_(\w+?)_r([0-9.]+)\.csv", os.path.basename(p))
            if not m:
                continue
            r = subprocess.run([sys.executable, os.path.join(src, "scripts", "eta_in_table.py"),
                                m.group(1), "--table-only"], cwd=tmp, capture_output=True, text=True,
                               env=dict(os.environ, RC_RADIUS=m.group(2)))
            new = os.path.join(tmp, os.path.relpath(p, os.path.dirname(data)))
            if r.returncode != 0:
                fail(f"{os.path.relpath(p, src)}: eta_in_table.py --table-only failed: {r.stderr.strip()}")
            elif open(new).read() != open(p).read():
                fail(f"{os.path.relpath(p, src)}: not what eta_in_table.py {m.group(1)} --table-only "
                     "writes from its record")

for f in fails:
    print(f)
n_rows = len(cited)
print(f"check_records: {len(fails)} problem(s); {n_rows} rows checked against their summaries, "
      f"{len(known)} commits looked up, {len(tables)} predict tables regenerated")
sys.exit(1 if fails else 0)

"""Shared pieces of the data-producing scripts: the binary a sweep runs and
the commit each record row cites, the rows already in a resumable CSV
record, and the immersed-boundary volume factors (scripts/ibm_volume_factor.py).

Provenance rules (docs/eta_in.md, "Provenance"; checked by
tests/data/check_records.py):
- A sweep runs a FROZEN copy of the binary, out/frozen/rheocap-<commit12>/rheocap
  (freeze_binary), or one built from a clean clone of a named commit
  (clean_build): rebuilding the tree during the sweep cannot change what runs.
- A binary built from a tree with changes against its commit (untracked files
  included) is refused (exit 2) unless allow_dirty: then the diff it was built
  from (BUILD/generated/rc_build.diff, whose SHA-256 the binary reports) is
  frozen with it and kept beside the record as diffs/<sha12>.diff.
- Each row cites the binary that made it, read from that point's
  summary.json (cite), never from the script's working tree:
    abc1234               clean binary of commit abc1234
    abc1234+diff.<sha12>  binary of abc1234 plus the kept diff diffs/<sha12>.diff
    abc1234-dirty         (old rows only) dirty binary, no diff kept
"""
import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CACHE = "out/frozen"


class Refused(Exception):
    """A binary that must not produce data (dirty without its diff, unknown)."""


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def identity(exe):
    """The build identity `EXE --version --json` prints (commit, dirty,
    diff_sha256, compiler, flags, libraries) plus binary_sha256 and path."""
    r = subprocess.run([exe, "--version", "--json"], capture_output=True, text=True)
    try:
        ident = json.loads(r.stdout)
    except ValueError:
        ident = None
    if r.returncode != 0 or not isinstance(ident, dict) or "dirty" not in ident:
        raise Refused(f"{exe} does not report its build identity (`--version --json`); "
                      "it predates the provenance rules: rebuild it")
    ident["binary_sha256"] = sha256_file(exe)
    ident["path"] = os.path.abspath(exe)
    return ident


def _exe_and_diff(build):
    exe = build if os.path.isfile(build) else os.path.join(build, "rheocap")
    return exe, os.path.join(os.path.dirname(exe), "generated", "rc_build.diff")


def freeze_binary(build_dir="build", allow_dirty=False, cache=CACHE):
    """Copies BUILD_DIR/rheocap (or the executable BUILD_DIR names) to
    CACHE/rheocap-<commit12>[-diff<sha12>]/rheocap, read-only, with its
    identity.json (and rc_build.diff when dirty), and returns
    (path of the frozen copy, identity).

    A dirty binary is refused (Refused) unless allow_dirty; then the diff it
    was built from must be beside it and hash to the diff_sha256 it reports
    (a tree rebuilt since would not).  An existing frozen copy of the same
    identity is reused, one of the same name but another binary refused."""
    exe, diff = _exe_and_diff(build_dir)
    if not os.path.isfile(exe):
        raise Refused(f"no executable {exe}: build it first (scripts/build.sh)")
    ident = identity(exe)
    name = "rheocap-" + ident["commit"][:12]
    if ident["dirty"]:
        if not allow_dirty:
            raise Refused(
                f"{exe} was built from a tree with uncommitted changes ({ident['describe']}): "
                "data made with it cannot be rebuilt from a commit.  Commit and rebuild, build "
                "a clean checkout (--commit SHA), or pass --allow-dirty to keep the diff beside "
                "the record")
        if not ident.get("diff_sha256") or not os.path.isfile(diff) \
                or sha256_file(diff) != ident["diff_sha256"]:
            raise Refused(f"{exe} is dirty and the diff it was built from is not beside it "
                          f"({diff} missing or of another build): rebuild, then freeze")
        name += "-diff" + ident["diff_sha256"][:12]
    dest = os.path.abspath(os.path.join(cache, name))
    frozen = os.path.join(dest, "rheocap")
    if os.path.exists(frozen):
        if sha256_file(frozen) != ident["binary_sha256"]:
            raise Refused(f"{frozen} exists and is another binary of the same identity "
                          f"(built twice with other flags?): remove {dest} or use another cache")
    else:
        os.makedirs(dest, exist_ok=True)
        tmp = frozen + f".tmp{os.getpid()}"
        shutil.copy2(exe, tmp)
        os.chmod(tmp, 0o555)
        if ident["dirty"]:
            shutil.copyfile(diff, os.path.join(dest, "rc_build.diff"))
        with open(os.path.join(dest, "identity.json"), "w") as f:
            json.dump(ident, f, indent=1)
        os.replace(tmp, frozen)
    again = identity(frozen)
    for k in ("commit", "dirty", "diff_sha256", "binary_sha256"):
        if again.get(k) != ident.get(k):
            raise Refused(f"{frozen}: frozen copy reports {k} = {again.get(k)}, "
                          f"not {ident.get(k)}")
    again["frozen_from"] = os.path.abspath(exe)
    return frozen, again


def clean_build(commit="HEAD", cache=CACHE):
    """Builds COMMIT in a clean clone (CACHE/src-<commit12>, sharing this
    repository's objects) and freezes its binary: (path, identity)."""
    r = subprocess.run(["git", "-C", REPO, "rev-parse", "--verify", "-q", commit + "^{commit}"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise Refused(f"{commit} is not a commit of {REPO}")
    sha = r.stdout.strip()
    src = os.path.abspath(os.path.join(cache, "src-" + sha[:12]))
    os.makedirs(cache, exist_ok=True)
    # Two data scripts started together on one commit would build the same
    # clone at once: one build saw the other's half-written files and
    # called the tree dirty, the other failed in the version step.  One
    # at a time; the second finds the build done.
    with open(src + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not os.path.isdir(os.path.join(src, ".git")):
            subprocess.run(["git", "clone", "-q", "--shared", "--no-checkout", REPO, src], check=True)
            subprocess.run(["git", "-C", src, "checkout", "-q", "--detach", sha], check=True)
        subprocess.run([os.path.join(src, "scripts", "build.sh")], check=True,
                       env=dict(os.environ, BUILD_DIR="build"), cwd=src)
        path, ident = freeze_binary(os.path.join(src, "build"), cache=cache)
    if ident["dirty"] or ident["commit"] != sha:
        raise Refused(f"the clean clone {src} built {ident['describe']}, not {sha}")
    return path, ident


def help_if_asked(argv=None):
    """-h or --help anywhere on the command line: print the running script's
    docstring and exit 0, before anything is built, frozen or read."""
    argv = sys.argv if argv is None else argv
    if "-h" in argv or "--help" in argv:
        print((sys.modules["__main__"].__doc__ or "").strip())
        sys.exit(0)


def data_binary(argv=None, default_build="build"):
    """The binary a data script runs, from its command line: --commit SHA
    (clean build of SHA), else RHEOCAP (an executable) or RHEOCAP_BUILD (a
    build folder, default build/) frozen; --allow-dirty accepts a dirty one
    with its diff.  Prints what runs; exits 2 with the reason when refused.
    Removes the options it used from argv (sys.argv by default); --help
    prints the script's docstring first (help_if_asked)."""
    argv = sys.argv if argv is None else argv
    help_if_asked(argv)
    allow = "--allow-dirty" in argv
    while "--allow-dirty" in argv:
        argv.remove("--allow-dirty")
    commit = None
    if "--commit" in argv:
        i = argv.index("--commit")
        if i + 1 >= len(argv):
            sys.exit(f"{os.path.basename(argv[0])}: --commit needs a commit")
        commit = argv[i + 1]
        del argv[i:i + 2]
    try:
        if commit:
            path, ident = clean_build(commit)
        else:
            build = os.environ.get("RHEOCAP") or os.environ.get("RHEOCAP_BUILD", default_build)
            path, ident = freeze_binary(build, allow_dirty=allow)
    except Refused as e:
        print(f"{os.path.basename(argv[0])}: refused: {e}", file=sys.stderr)
        sys.exit(2)
    print(f"# running {path} ({ident['describe']}"
          + (f", diff {ident['diff_sha256'][:12]} kept" if ident["dirty"] else "") + ")",
          file=sys.stderr, flush=True)
    return path, ident


def cite(summary):
    """The commit column of a row, from the summary.json of the point."""
    b = summary.get("build")
    if b:
        c = b["commit"][:7]
        return c + ("+diff." + b["diff_sha256"][:12] if b["dirty"] else "")
    c = summary.get("commit", "unknown")  # before the build identity existed
    return c[:7] + ("-dirty" if c.endswith("-dirty") else "")


def cite_ident(ident):
    """The commit column of a row made by the frozen binary of IDENT, for a
    point that wrote no summary (a run stopped by a guard)."""
    return ident["commit"][:7] + ("+diff." + ident["diff_sha256"][:12] if ident["dirty"] else "")


def check_point(summary, ident):
    """Raises Refused unless the point's summary.json was written by the
    frozen binary of IDENT (same commit, dirty flag and diff)."""
    b = summary.get("build") or {}
    for k in ("commit", "dirty", "diff_sha256"):
        if b.get(k) != ident.get(k):
            raise Refused(f"summary.json names {k} = {b.get(k)}, the frozen binary {ident.get(k)}")


def keep_diff(ident, record):
    """Keeps the diff of a dirty frozen binary beside RECORD as
    diffs/<sha12>.diff (nothing for a clean one); returns its path or None."""
    if not ident["dirty"]:
        return None
    src = os.path.join(os.path.dirname(ident["path"]), "rc_build.diff")
    dest = os.path.join(os.path.dirname(record) or ".", "diffs",
                        ident["diff_sha256"][:12] + ".diff")
    if not os.path.exists(dest):
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copyfile(src, dest + ".tmp")
        os.replace(dest + ".tmp", dest)
    if sha256_file(dest) != ident["diff_sha256"]:
        raise Refused(f"{dest} does not hash to the binary's diff_sha256")
    return dest


def fresh_dir(out):
    """Removes OUT, the output folder of a point the record does not hold
    (an earlier try killed before its row was written), so that the point
    runs afresh: `rheocap run -o DIR` refuses a DIR holding earlier results
    unless --overwrite, which binaries frozen before that option do not know.
    Returns OUT."""
    if os.path.isdir(out):
        shutil.rmtree(out)
    return out


def record_rows(path):
    """The data lines of a CSV record as dicts by column name ('#' lines
    skipped, the first other line is the header); [] if there is no file yet."""
    rows, cols = [], None
    if os.path.exists(path):
        for line in open(path):
            if line.startswith("#"):
                continue
            f = line.strip().split(",")
            if cols is None:
                cols = f
            else:
                rows.append(dict(zip(cols, f)))
    return rows


def rows_by_first_column(path):
    """{float(first field): list of fields} of the data lines of a CSV record
    ('#' provenance and the header skipped); {} if there is no file yet."""
    rows = {}
    if os.path.exists(path):
        for line in open(path):
            if line[0].isdigit():
                v = line.strip().split(",")
                rows[float(v[0])] = v
    return rows


VOLUME_FACTORS = "data/eta_in/ibm_volume_factor.csv"


def volume_factors():
    """{r: phi_eff/phi_bare} from data/eta_in/ibm_volume_factor.csv ({} if absent)."""
    return {r: float(v[8]) for r, v in rows_by_first_column(VOLUME_FACTORS).items()}

#!/usr/bin/python3
"""The frozen-binary rules of scripts/rc_record.py, end to end.

  test_freeze.py SOURCE_DIR RHEOCAP     (ctest passes the tree and the built binary)

1. A dirty binary is refused (rc_record.Refused; a data script exits 2 before
   writing anything), accepted with allow_dirty only with the diff it was
   built from, whose hash must match; a clean one is frozen as
   rheocap-COMMIT12.
2. A tiny sweep (scripts/sweep_demo.py, two bare-fluid points) with the
   real binary: the build folder's binary is replaced between the points (a
   rebuild), both points are still made by the frozen copy, the rows cite the
   commit their summaries name, and tests/data/check_records.py accepts the
   record; a tampered value, a tampered commit and a lost diff are caught.
"""
import json, os, shutil, subprocess, sys, tempfile

src, real = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
sys.path.insert(0, os.path.join(src, "scripts"))
import rc_record  # noqa: E402
import sweep_demo  # noqa: E402

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def fake_build(d, dirty, diff_text=b"diff --git a/x b/x\n", commit="0" * 40):
    """A build folder whose 'rheocap' reports an identity (a shell script)."""
    os.makedirs(os.path.join(d, "generated"), exist_ok=True)
    h = rc_record.hashlib.sha256(diff_text).hexdigest()
    ident = {"version": "0.1.0", "commit": commit, "describe": commit[:12] + ("-dirty" if dirty else ""),
             "dirty": dirty, "diff_sha256": h if dirty else None}
    exe = os.path.join(d, "rheocap")
    with open(exe, "w") as f:
        f.write("#!/bin/sh\ncat <<'EOF'\n" + json.dumps(ident) + "\nEOF\n")
    os.chmod(exe, 0o755)
    if dirty:
        open(os.path.join(d, "generated", "rc_build.diff"), "wb").write(diff_text)
    return exe


with tempfile.TemporaryDirectory() as tmp:
    cache = os.path.join(tmp, "frozen")
    # 1. the rules on fake binaries
    dirty = os.path.join(tmp, "dirty")
    fake_build(dirty, True)
    try:
        rc_record.freeze_binary(dirty, cache=cache)
        check(False, "a dirty binary is refused")
    except rc_record.Refused as e:
        check("uncommitted changes" in str(e) and "--allow-dirty" in str(e),
              f"a dirty binary is refused: {e}")
    path, ident = rc_record.freeze_binary(dirty, allow_dirty=True, cache=cache)
    check(os.path.basename(os.path.dirname(path)) == "rheocap-000000000000-diff" + ident["diff_sha256"][:12]
          and os.path.isfile(os.path.join(os.path.dirname(path), "rc_build.diff")),
          "allow_dirty freezes it with its diff: " + os.path.relpath(path, tmp))
    open(os.path.join(dirty, "generated", "rc_build.diff"), "ab").write(b"+edited after the build\n")
    try:
        rc_record.freeze_binary(dirty, allow_dirty=True, cache=cache)
        check(False, "a diff that is not the binary's is refused")
    except rc_record.Refused as e:
        check("diff" in str(e), f"a diff that is not the binary's is refused: {e}")
    clean = os.path.join(tmp, "clean")
    fake_build(clean, False, commit="1" * 40)
    path, ident = rc_record.freeze_binary(clean, cache=cache)
    check(path.endswith("rheocap-111111111111/rheocap") and not (os.stat(path).st_mode & 0o222),
          "a clean binary is frozen read-only as rheocap-COMMIT12")
    for script, args in (("eta_in_table.py", ["perpendicular"]), ("sweep_demo.py", ["demo"]),
                         ("eta_in_resolution.py", []), ("ibm_volume_factor.py", [])):
        work = os.path.join(tmp, "refuse_" + script)
        os.makedirs(work)
        r = subprocess.run([sys.executable, os.path.join(src, "scripts", script)] + args, cwd=work,
                           capture_output=True, text=True, env=dict(os.environ, RHEOCAP_BUILD=dirty))
        check(r.returncode == 2 and "refused" in r.stderr and "uncommitted changes" in r.stderr
              and os.listdir(work) == [],
              f"{script} refuses a dirty build with exit 2 and writes nothing "
              f"(rc {r.returncode}: {r.stderr.strip()[:100]}...)")

    # 2. a tiny sweep with the real binary, rebuilt between its points
    build = os.path.join(tmp, "build")
    os.makedirs(os.path.join(build, "generated"))
    shutil.copy2(real, os.path.join(build, "rheocap"))
    real_diff = os.path.join(os.path.dirname(real), "generated", "rc_build.diff")
    if os.path.exists(real_diff):
        shutil.copy2(real_diff, os.path.join(build, "generated", "rc_build.diff"))
    real_ident = rc_record.identity(real)
    exe, ident = rc_record.freeze_binary(build, allow_dirty=real_ident["dirty"], cache=cache)
    print(f"     the real binary is {ident['describe']}; frozen as {os.path.relpath(exe, tmp)}")
    check(ident["commit"] == real_ident["commit"] and ident["binary_sha256"] == real_ident["binary_sha256"],
          "the frozen copy reports the identity of the binary it copies")
    for k in ("compiler", "c_flags", "compile_options", "libraries"):
        check(bool(ident.get(k)), f"the identity has {k}: {ident.get(k)}")

    def rebuild():  # what scripts/build.sh does to build/rheocap mid-sweep
        fake_build(build, False, commit="2" * 40)

    rec_dir = os.path.join(tmp, "data", "demo")
    os.makedirs(rec_dir)
    record = os.path.join(rec_dir, "sweep_demo_runs.csv")
    cwd = os.getcwd()
    os.chdir(src)
    try:
        sweep_demo.sweep(exe, ident, record, between=rebuild)
    finally:
        os.chdir(cwd)
    shutil.rmtree(os.path.join(rec_dir, "work"))
    check(rc_record.identity(os.path.join(build, "rheocap"))["commit"] == "2" * 40,
          "the build folder's binary was replaced between the points")
    rows = [ln.split(",") for ln in open(record) if ln[0].isdigit()]
    sums = [json.load(open(os.path.join(rec_dir, r[-1].strip()))) for r in rows]
    check(len(rows) == 2 and all(s["build"]["commit"] == ident["commit"] for s in sums),
          "both points were made by the frozen binary")
    check(all(r[-2] == rc_record.cite(s) for r, s in zip(rows, sums))
          and rows[0][-2].startswith(ident["commit"][:7]),
          f"the rows cite the commit of their summaries: {rows[0][-2]}")
    if ident["dirty"]:
        kept = os.path.join(rec_dir, "diffs", ident["diff_sha256"][:12] + ".diff")
        check(os.path.isfile(kept), "the diff of the dirty binary is kept beside the record")
        # ... and it applies to the binary's commit (over a throw-away index)
        env = dict(os.environ, GIT_INDEX_FILE=os.path.join(tmp, "index"))
        r1 = subprocess.run(["git", "-C", src, "read-tree", ident["commit"]], env=env)
        r2 = subprocess.run(["git", "-C", src, "apply", "--cached", "--check", kept], env=env,
                            capture_output=True, text=True)
        check(r1.returncode == 0 and r2.returncode == 0,
              f"the kept diff applies to {ident['commit'][:12]} {r2.stderr.strip()[:200]}")

    def walk():
        return subprocess.run([sys.executable, os.path.join(src, "tests", "data", "check_records.py"),
                               src, os.path.join(tmp, "data")], capture_output=True, text=True)

    r = walk()
    check(r.returncode == 0, "check_records accepts the demo record: " + r.stdout.strip().splitlines()[-1])
    text = open(record).read()
    for what, bad in (("value", text.replace(f",{rows[1][3]},", ",0.5,")),
                      ("commit", text.replace(rows[0][-2], "30c2267" if not rows[0][-2].startswith("30c2267")
                                                else "0082271"))):
        open(record, "w").write(bad)
        r = walk()
        check(r.returncode == 1 and "summary" in r.stdout,
              f"check_records catches a tampered {what}: {r.stdout.strip().splitlines()[0]}")
    open(record, "w").write(text.replace(rows[0][-2], "ffffffffffff"))
    r = walk()
    check(r.returncode == 1 and "not in the git history" in r.stdout,
          "check_records catches a commit missing from the history")
    if ident["dirty"]:
        open(record, "w").write(text)
        shutil.rmtree(os.path.join(rec_dir, "diffs"))
        r = walk()
        check(r.returncode == 1 and "is not kept" in r.stdout, "check_records catches a lost diff")

print(f"test_freeze: {len(failures)} failure(s)")
sys.exit(1 if failures else 0)

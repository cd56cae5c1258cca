#!/usr/bin/env python3
"""Every command under scripts/ answers -h and --help with its docstring and
exit 0, before it builds, freezes, reads or writes anything: run from an
empty folder (so no repository file is in reach), it must print the first
line of its docstring and leave the folder empty.  rc_record.py is a
module, not a command.  Fails listing each script that does not."""
import ast, os, subprocess, sys, tempfile

root = sys.argv[1] if len(sys.argv) > 1 else "."
scripts = sorted(f for f in os.listdir(os.path.join(root, "scripts"))
                 if f.endswith(".py") and f != "rc_record.py")
bad = []
for name in scripts:
    path = os.path.abspath(os.path.join(root, "scripts", name))
    doc = ast.get_docstring(ast.parse(open(path).read()))
    if not doc:
        bad.append(f"{name}: no docstring")
        continue
    first = doc.strip().splitlines()[0]
    for flag in ("-h", "--help"):
        with tempfile.TemporaryDirectory() as cwd:
            p = subprocess.run([sys.executable, path, flag], cwd=cwd, capture_output=True, text=True,
                               timeout=60)
            left = os.listdir(cwd)
        if p.returncode != 0 or first not in p.stdout or left:
            bad.append(f"{name} {flag}: exit {p.returncode}, "
                       f"{'docstring printed' if first in p.stdout else 'no docstring'}, "
                       f"left {left}; stderr: {p.stderr.strip()[-200:]}")
print(f"{len(scripts)} scripts, {len(bad)} without a clean --help")
for b in bad:
    print("  " + b)
sys.exit(1 if bad else 0)

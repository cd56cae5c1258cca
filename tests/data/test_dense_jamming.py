#!/usr/bin/python3
"""scripts/dense_jamming.py on a synthetic campaign record with a known answer.

  test_dense_jamming.py SOURCE_DIR RHEOCAP

The record has the campaign's columns; at phi_eff 0.70-0.90 the stress
follows Herschel-Bulkley, sigma-hat = sigma_y(phi) + 2 Ca^0.55 with
sigma_y = 3 (phi - 0.62)^2.5, 1 % errors; two fluid phi below, and a
jammed phi (0.95) with only 2 Ca, as a campaign has while it runs.  The
script must recover p (each phi with enough Ca), phi_c and n from the record
alone (and n again with phi_c held at 0.66, which must come out below
2.5), leave the short phi out of the grouped fit and say so, report c from
the example dE table, say why a fit it cannot make failed, and write the
JSON it was asked for."""
import json, os, subprocess, sys, tempfile

src, exe = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


d = tempfile.mkdtemp(prefix="rc_test_jamming_")
rec = os.path.join(d, "rheology.csv")
with open(rec, "w") as f:
    f.write("# synthetic campaign record (test_dense_jamming.py)\n")
    f.write("phi_eff_nominal,phi_eff,ca,ca_eff,ca_eff_err,eta_rel_bulk,eta_rel_bulk_err,commit\n")
    for phi in (0.3, 0.5, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95):
        for ca in (1e-3, 3e-3, 1e-2, 3e-2, 1e-1) if phi < 0.95 else (1e-2, 3e-2):
            sy = 3 * (phi - 0.62) ** 2.5 if phi > 0.62 else 0.0
            s = sy + 2 * ca ** 0.55 if phi > 0.62 else ca * (1 + 10 * phi) * ca ** -0.2
            f.write(f"{phi},{phi + 0.001},{ca},{s:.8g},{0.01 * s:.4g},{s / ca:.8g},{0.01 * s / ca:.4g},abc1234\n")
out = os.path.join(d, "fits.json")
p = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts", "dense_jamming.py"), rec,
                    "--rheocap", exe, "--squeeze",
                    os.path.join(src, "data", "examples", "jamming", "squeeze_dE.csv"), "-o", out],
                   capture_output=True, text=True, cwd=src)
print(p.stdout, p.stderr)
check(p.returncode == 0, f"exit 0 (got {p.returncode})")
table = {}
for line in p.stdout.splitlines():
    cells = [c.strip() for c in line.strip("|").split("|")]
    if len(cells) == 4 and cells[0] not in ("quantity", "---"):
        table.setdefault(cells[0], []).append(cells)


def num(cell):
    try:
        return float(cell.split("±")[0])
    except ValueError:
        return None


ps = [num(r[2]) for r in table.get("p", []) if r[2] != "-"]
check(len(ps) == 5 and all(v is not None and abs(v - 0.55) < 0.02 for v in ps),
      f"p of each of the 5 jammed phi with 5 Ca within 0.02 of 0.55: {ps}")
check(any("0.95" in r[3] and "left out" in r[3] for r in table.get("p", [])),
      "the phi with 2 Ca is named as left out of the hb fit")
phic = [num(r[2]) for r in table.get("phi_c", [])]
check(len(phic) == 1 and phic[0] is not None and abs(phic[0] - 0.62) < 0.02,
      f"phi_c from fit yield within 0.02 of 0.62: {phic}")
n = [num(r[2]) for r in table.get("n", [])]
check(len(n) == 1 and n[0] is not None and abs(n[0] - 2.5) < 0.3, f"n within 0.3 of 2.5: {n}")
c = [num(r[2]) for r in table.get("c", [])]
check(len(c) == 1 and c[0] is not None and c[0] > 0, f"c reported from the dE table: {c}")
check(all(r[1] for rows in table.values() for r in rows), "every row has the paper's value")
j = json.load(open(out)) if os.path.exists(out) else {}
check(set(j.get("fits", {})) >= {"hb", "yield", "yield_phic", "contact", "powerlaw", "collapse",
                                 "collapse_phic"},
      f"the JSON holds every fit: {sorted(j.get('fits', {}))}")
cp = j.get("fits", {}).get("collapse_phic", {})
check(cp.get("params", {}).get("phi_c", {}).get("fixed") is True
      and cp.get("params", {}).get("phi_c", {}).get("value") == 0.66,
      f"the second collapse holds phi_c at the paper's 0.66: {cp.get('params', cp.get('failed'))}")
# sigma_y = 3 (phi - 0.62)^2.5 read with phi_c held at 0.66: a later onset
# that must rise as steeply, so a smaller n (1.97 +- 0.06 on these rows)
yp = j.get("fits", {}).get("yield_phic", {})
check(yp.get("params", {}).get("phi_c", {}).get("fixed") is True
      and yp.get("params", {}).get("phi_c", {}).get("value") == 0.66,
      f"the second yield fit holds phi_c at 0.66: {yp.get('params', yp.get('failed'))}")
nh = [num(r[2]) for r in table.get("n (phi_c 0.66)", [])]
check(len(nh) == 1 and nh[0] is not None and 1.5 < nh[0] < 2.4,
      f"n with phi_c held at 0.66 below the true 2.5 (1.5..2.4): {nh}")
pcrit = [num(r[2]) for r in table.get("p = Delta/(beta+Delta) (phi_c 0.66)", [])]
check(len(pcrit) == 1 and pcrit[0] is not None and 0 < pcrit[0] < 1,
      f"p from the held collapse reported, in (0, 1): {pcrit}")
bad = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts", "dense_jamming.py"),
                      os.path.join(d, "missing.csv"), "--rheocap", exe], capture_output=True, text=True)
check(bad.returncode == 2 and "no such record" in bad.stderr, f"a missing record: exit 2 ({bad.returncode})")
if failures:
    print(f"{len(failures)} failed")
    sys.exit(1)
print("all passed")

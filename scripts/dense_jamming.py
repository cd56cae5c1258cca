#!/usr/bin/python3
"""The jamming analysis of the campaign record, the paper's numbers beside ours.

  /usr/bin/python3 scripts/dense_jamming.py [RECORD.csv ...] [--rheocap EXE]
      [--squeeze TABLE.csv] [--phic-min PHI] [-o OUT.json]

RECORD defaults to data/dense/rheology.csv (scripts/dense_campaign.py);
several records with the same columns (a campaign's series: another
kappa_alpha, RC_CAMPAIGN_KALPHA) are fitted as one table (rheocap fit reads
them together).
Every number comes from a `rheocap fit` run on the record itself (columns
chosen by name, no intermediate file made by hand):
  q      fit powerlaw: eta_rel_bulk ~ Ca^q at the three largest Ca of each
         phi_eff >= --phic-min (fig_visc; paper q ~ -0.5), one fit per phi_eff
  p      fit hb per phi_eff >= --phic-min on sigma-hat = Ca* (ca_eff) against
         Ca (eq_HB; paper p = 0.56 +- 0.05); its group table holds sigma_y;
         a phi_eff with fewer than 4 Ca is left out of it and named
  phi_c, n   fit yield on those sigma_y (sec_yieldstress; paper 0.66, 2.5 +- 0.5)
  c      fit contact on the same sigma_y with the squeeze scene's dE table
         (data/scenes/squeeze.ini, run here unless --squeeze; paper c ~ 4.7,
         with dE ~ (delta/r)^1.4 where ours goes as (delta/r)^2)
  phi_c, beta, Delta   fit collapse on (phi_eff, ca, ca_eff) (fig_critscal)
  collapse at phi_c 0.66   the same with phi_c held at the paper's 0.66, as
         its fig_critscal does: beta, Delta and p = Delta/(beta + Delta)
A fit the data cannot support (too few phi or Ca) is reported with the
line rheocap gave, and the others go on.  Prints a markdown table and, with
-o, writes every fit's JSON into one file.  --phic-min (default 0.66) is
the smallest phi_eff treated as jammed.
"""
import json, os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record

PAPER = {"q": "-0.5", "p": "0.56 ± 0.05", "phi_c": "0.66", "n": "2.5 ± 0.5", "c": "4.7",
         "collapse phi_c": "0.66", "beta": "-", "Delta": "-"}


def option(name, default):
    if name in sys.argv:
        i = sys.argv.index(name)
        if i + 1 >= len(sys.argv):
            sys.exit(f"dense_jamming.py: {name} needs a value")
        v = sys.argv[i + 1]
        del sys.argv[i:i + 2]
        return v
    return default


rc_record.help_if_asked()
exe = option("--rheocap", "build/rheocap")
squeeze = option("--squeeze", None)
phic_min = float(option("--phic-min", "0.66"))
out_json = option("-o", None)
args = [a for a in sys.argv[1:]]
records = args or ["data/dense/rheology.csv"]
for record in records:
    if not os.path.exists(record):
        print(f"dense_jamming.py: {record}: no such record", file=sys.stderr)
        sys.exit(2)
work = tempfile.mkdtemp(prefix="rc_jamming_")
results = {}


def fit(name, kind, data, *opts):
    """One `rheocap fit` of DATA (a file, or the list of records); its
    JSON, or None with the reason kept."""
    data = data if isinstance(data, list) else [data]
    p = subprocess.run([exe, "fit", kind] + data + list(opts), capture_output=True, text=True)
    if p.returncode != 0:
        why = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"
        # the intermediate tables live in a temporary folder: name what they hold instead
        why = why.replace(os.path.join(work, "hb_groups.csv"), "the hb fits' yield stresses")
        results[name] = {"failed": why, "command": ["fit", kind] + data + list(opts)}
        return None
    j = json.loads(p.stdout)
    results[name] = j
    return j


def pm(v, e):
    """v ± e as the table prints it (v alone when there is no error)."""
    return f"{v:.3g} ± {e:.2g}" if e is not None else f"{v:.3g}"


def value(j, par):
    v = j["params"][par]
    return v["value"], v.get("err")


where = f"phi_eff_nominal>={phic_min:g}"
rows = []  # (quantity, paper, ours, note)

cas = {}  # the Ca of each jammed phi_eff
for r in (r for record in records for r in rc_record.record_rows(record)):
    if float(r["phi_eff_nominal"]) >= phic_min - 1e-9:
        cas.setdefault(r["phi_eff_nominal"], []).append(float(r["ca"]))
# Herschel-Bulkley per jammed phi with enough Ca for its 3 parameters (a
# phi with fewer is left out of the grouped fit by --where and named below)
HB_MIN = 4
short = sorted((phi for phi in cas if len(cas[phi]) < HB_MIN), key=float)
hbtab = os.path.join(work, "hb_groups.csv")
hb = fit("hb", "hb", records, "--columns", "ca,ca_eff,ca_eff_err", "--where", where,
         *[a for phi in short for a in ("--where", f"phi_eff_nominal!={phi}")],
         "--group", "phi_eff_nominal", "--group-table", hbtab)
for phi in short:
    rows.append(("p", PAPER["p"], "-", f"phi_eff {phi}: {len(cas[phi])} Ca, the hb fit needs "
                 f"{HB_MIN}; left out of the fit"))
# q per jammed phi over its three largest Ca (the window starts at the third)
if not cas:
    fit("powerlaw", "powerlaw", records, "--columns", "ca,eta_rel_bulk,eta_rel_bulk_err",
        "--where", where)  # keeps rheocap's reason
    rows.append(("q", PAPER["q"], "-", results["powerlaw"]["failed"]))
for phi in sorted(cas, key=float):
    top = sorted(cas[phi])[-3:]
    key = f"powerlaw phi_eff {phi}"
    j = fit(key, "powerlaw", records, "--columns", "ca,eta_rel_bulk,eta_rel_bulk_err",
            "--where", f"phi_eff_nominal={phi}", "--window", f"{top[0] * (1 - 1e-9):.10g}:")
    # one "powerlaw" entry in the JSON, a fit per phi_eff under it
    results.setdefault("powerlaw", {"per_phi_eff": {}})["per_phi_eff"][phi] = results.pop(key)
    if j is None:
        rows.append(("q", PAPER["q"], "-", f"phi_eff {phi}: " + results["powerlaw"]["per_phi_eff"][phi]["failed"]))
        continue
    v, e = value(j, "q")
    rows.append(("q", PAPER["q"], pm(v, e),
                 f"eta ~ Ca^q over the 3 largest Ca ({top[0]:.3g}..{top[-1]:.3g}), phi_eff {phi}"))
if hb is None:
    rows.append(("p", PAPER["p"], "-", results["hb"]["failed"]))
for g in hb.get("groups", [hb]) if hb is not None else []:
    v, e = value(g, "p")
    rows.append(("p", PAPER["p"], pm(v, e),
                 f"Herschel-Bulkley exponent, phi_eff {g.get('group_value', '')}"))

# phi_c and n from the Herschel-Bulkley yield stresses
if hb is not None:
    y = fit("yield", "yield", hbtab, "--columns", "phi_eff_nominal,sigma_y,sigma_y_err")
    if y is None:
        rows.append(("phi_c, n", "0.66, 2.5 ± 0.5", "-", results["yield"]["failed"]))
    else:
        for par in ("phi_c", "n"):
            v, e = value(y, par)
            rows.append((par, PAPER[par], pm(v, e), "fit yield on sigma_y(phi) of fit hb"))
    # as the collapse below: with phi_c held at the paper's, n is what the
    # sigma_y above it can say (rows at or below phi_c are left out)
    y = fit("yield_phic", "yield", hbtab, "--columns", "phi_eff_nominal,sigma_y,sigma_y_err",
            "--phic", PAPER["collapse phi_c"])
    if y is None:
        rows.append(("n (phi_c 0.66)", PAPER["n"], "-", results["yield_phic"]["failed"]))
    else:
        v, e = value(y, "n")
        rows.append(("n (phi_c 0.66)", PAPER["n"], pm(v, e),
                     f"fit yield with phi_c held at the paper's 0.66 ({y.get('n', '?')} sigma_y, "
                     f"{y.get('n_excluded', 0)} at or below it left out)"))
    if squeeze is None:
        sq = os.path.join(work, "squeeze")
        p = subprocess.run([exe, "run", "data/scenes/squeeze.ini", "-q", "-o", sq],
                           capture_output=True, text=True)
        squeeze = os.path.join(sq, "contact.csv") if p.returncode == 0 else None
        if squeeze is None:
            results["contact"] = {"failed": "the squeeze scene: " + p.stderr.strip()}
    if squeeze is not None:
        c = fit("contact", "contact", hbtab, "--columns", "phi_eff_nominal,sigma_y,sigma_y_err",
                "--table", squeeze)
        if c is not None:
            v, e = value(c, "c")
            rows.append(("c", PAPER["c"], pm(v, e),
                         "fit contact, our dE ~ (delta/r)^2 (docs/squeeze_table.md), the paper's ^1.4"))
    if "contact" in results and "failed" in results["contact"]:
        rows.append(("c", PAPER["c"], "-", results["contact"]["failed"]))
else:
    rows.append(("phi_c, n, c", "0.66, 2.5, 4.7", "-", "no sigma_y: " + results["hb"]["failed"]))

col = fit("collapse", "collapse", records, "--columns", "phi_eff,ca,ca_eff,ca_eff_err")
if col is None:
    rows.append(("collapse", "phi_c 0.66", "-", results["collapse"]["failed"]))
else:
    for par, key in (("phi_c", "collapse phi_c"), ("beta", "beta"), ("Delta", "Delta")):
        v, e = value(col, par)
        rows.append((key, PAPER[key], pm(v, e), "Olsson-Teitel collapse of sigma-hat"))

# the paper's collapse takes phi_c (and n, p) as known: with phi_c held,
# the exponents are what the data can say (a free phi_c moves as rows come in)
col = fit("collapse_phic", "collapse", records, "--columns", "phi_eff,ca,ca_eff,ca_eff_err",
          "--phic", PAPER["collapse phi_c"])
if col is None:
    rows.append(("collapse at phi_c 0.66", "p 0.56", "-", results["collapse_phic"]["failed"]))
else:
    for par in ("beta", "Delta"):
        v, e = value(col, par)
        rows.append((f"{par} (phi_c 0.66)", "-", pm(v, e),
                     "Olsson-Teitel collapse, phi_c held at the paper's 0.66"))
    pc, pe = col.get("p_critical"), col.get("p_critical_err")
    if pc is not None:
        rows.append(("p = Delta/(beta+Delta) (phi_c 0.66)", PAPER["p"],
                     pm(pc, pe),
                     "the critical Herschel-Bulkley exponent of that collapse"))

print(f"{' + '.join(records)}: jamming fits (rheocap fit, phi_eff >= {phic_min:g} as jammed)\n")
print("| quantity | paper | rheocap | how / why not |")
print("|---|---|---|---|")
for q, paper, ours, note in rows:
    print(f"| {q} | {paper} | {ours} | {note.replace('|', '/')} |")
if out_json:
    tmp = out_json + ".tmp"
    with open(tmp, "w") as f:
        json.dump({"record": " + ".join(records), "records": records, "phic_min": phic_min, "fits": results}, f, indent=1)
    os.replace(tmp, out_json)

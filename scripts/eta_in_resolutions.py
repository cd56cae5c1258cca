#!/usr/bin/python3
"""The single-cell tables at two resolutions, point by point, from their records.

  /usr/bin/python3 scripts/eta_in_resolutions.py [ORIENT] [R_LO R_HI]

ORIENT: perpendicular (default), inplane or confined; R_LO, R_HI: 6 9
(default).  Prints a Markdown table for docs/eta_in.md: per Ca (confined:
per target chi and Ca; the simulated chi = 2r/H differs between radii
where H rounds, e.g. 0.923 at r = 6 and 0.9 at r = 9), eta_in per effective
phi at both radii (record / phi_eff/phi_bare of data/eta_in/ibm_volume_factor.csv),
their errors, the excess of R_LO over R_HI, the wall seconds of each point
and the commit of the binary that made it; then the sums of the wall
times (error against run time).  Reads only the records
(data/eta_in/rbc_ORIENT_rR_runs.csv); nothing is typed in.
"""
import os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record

rc_record.help_if_asked()

orient = sys.argv[1] if len(sys.argv) > 1 else "perpendicular"
lo, hi = (float(sys.argv[2]), float(sys.argv[3])) if len(sys.argv) > 3 else (6.0, 9.0)


def record(r):
    path = f"data/eta_in/rbc_{orient}_r{r:g}_runs.csv"
    if not os.path.exists(path):
        sys.exit(f"eta_in_resolutions: {path} is not there (scripts/eta_in_table.py {orient})")
    key = ((lambda v: (float(v["chi_target"]), float(v["ca"]))) if orient == "confined"
           else (lambda v: float(v["ca"])))
    return {key(v): v for v in rc_record.record_rows(path)}


fac = rc_record.volume_factors()
for r in (lo, hi):
    if r not in fac:
        sys.exit(f"eta_in_resolutions: no phi_eff/phi_bare for r = {r:g} in data/eta_in/ibm_volume_factor.csv")
a, b = record(lo), record(hi)
conf = orient == "confined"
print(("| chi |" if conf else "|") + f" Ca | eta_in r = {lo:g} | eta_in r = {hi:g} | r = {lo:g} over r = {hi:g} "
      f"| wall s r = {lo:g} | wall s r = {hi:g} | binaries |")
print("|---" * (8 if conf else 7) + "|")
tl = th = 0.0
for key in sorted(set(a) | set(b)):
    cells = []
    for rec, r in ((a, lo), (b, hi)):
        v = rec.get(key)
        cells.append(None if v is None else (float(v["eta_in"]) / fac[r], float(v["eta_in_err"]) / fac[r],
                                             float(v["seconds"]), v["commit"]))
    text = lambda c: "–" if c is None else f"{c[0]:.3f} ± {c[1]:.3f}"
    excess = f"{100 * (cells[0][0] / cells[1][0] - 1):+.1f} %" if all(cells) else "–"
    secs = ["–" if c is None else f"{c[2]:.0f}" for c in cells]
    tl += cells[0][2] if cells[0] else 0
    th += cells[1][2] if cells[1] else 0
    bins = " / ".join("–" if c is None else c[3] for c in cells)
    lead = f"| {key[0]:g} | {key[1]:g}" if conf else f"| {key:g}"
    print(f"{lead} | {text(cells[0])} | {text(cells[1])} | {excess} | {secs[0]} | {secs[1]} | {bins} |")
print(f"\nwall time of the table: r = {lo:g}: {tl:.0f} s ({len(a)} points), "
      f"r = {hi:g}: {th:.0f} s ({len(b)} points), one core per point")

#!/usr/bin/python3
"""The paper's dense-suspension figures from the campaign record.

  /usr/bin/python3 scripts/dense_campaign_figures.py [RECORD.csv ...] [OUTDIR] [--rheocap EXE]

RECORD defaults to data/dense/rheology.csv (scripts/dense_campaign.py),
OUTDIR to docs/.  Several records (a campaign's series, e.g. another
kappa_alpha: RC_CAMPAIGN_KALPHA) are drawn together, the points of the
second and later ones as open squares (the figures' titles name them).
Writes, beside the paper's figure each stands for:
  dense_visc.png         eta_rel (bulk rate) against Ca, one curve per phi_eff,
                         and against phi_eff, one curve per Ca (fig_visc)
  dense_visc_caeff.png   eta_rel against Ca* = Ca eta_rel (fig_visc_Caeff)
  dense_stress.png       share of the particle shear stress by mechanism
                         against phi_eff at the smallest and largest Ca
                         (fig_stress_contrib)
  dense_normal.png       Pi, N1, N2 over eta0 rate against phi_eff, one curve
                         per Ca (fig_normstress)
  dense_models.png       simulated eta_rel against the dilute, Krieger and
                         confined models (`rheocap predict`, shipped tables)
                         over phi_eff at each Ca (sec_effmed)
and prints the paper's statements with what the data say: the shear-
thinning exponent q (eta ~ Ca^q at the largest Ca and phi >= 0.66; paper
q ~ -0.5), the shear share (> 2/3 of the particle stress), the interaction
share (< 20 %), the sign of Pi and of N1 below and above phi ~ 0.4.  Every
line is computed here from the record, nothing is typed in.
"""
import csv, math, os, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rc_record

rc_record.help_if_asked()

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

args = [a for a in sys.argv[1:] if not a.startswith("--")]
exe = "build/rheocap"
if "--rheocap" in sys.argv:
    exe = sys.argv[sys.argv.index("--rheocap") + 1]
    args = [a for a in args if a != exe]
records = [a for a in args if a.endswith(".csv")] or ["data/dense/rheology.csv"]
dirs = [a for a in args if not a.endswith(".csv")]
outdir = dirs[0] if dirs else "docs"
record = " + ".join(records)
ETA0 = 1 / 6


def load(path):
    rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]
    if not rows:
        sys.exit(f"{path}: no data rows")
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except ValueError:
                pass
    return rows


rows = []
for i, path in enumerate(records):
    for r in load(path):
        r["_series"] = i
        rows.append(r)
HOLLOW = "open squares: " + ", ".join(os.path.basename(p) for p in records[1:]) if len(records) > 1 else ""


def hollow(ax, rs, x, y, color):
    """Overdraws the points of the second and later records as open squares."""
    pts = [(a, b) for r, a, b in zip(rs, x, y) if r["_series"] > 0]
    if pts:
        ax.plot([a for a, _ in pts], [b for _, b in pts], "s", mfc="white", mec=color, ms=6, zorder=5)


def titled(ax):
    if HOLLOW:
        ax.set_title(HOLLOW, fontsize=7)
phis = sorted({r["phi_eff_nominal"] for r in rows})
def series_key(r):
    """A Ca series: one nominal Ca, eta0 rate r / kappa_s; the key is 1/Ca
    (it grows with kappa_s at one rate: the largest is the smallest Ca).
    Rows with the rate lowered below a kappa_s cap share kappa_s, not Ca."""
    return float(f"{r['kappa_s'] / ((1 / 6) * r['shear_rate'] * r['cell_radius']):.6g}")


cas_all = sorted({series_key(r) for r in rows})
cmap = plt.get_cmap("viridis")


def eta(r):
    return r["eta_rel_bulk"], r["eta_rel_bulk_err"]


def by_phi(phi):
    return sorted((r for r in rows if r["phi_eff_nominal"] == phi), key=lambda r: r["ca"])


def by_series(ks):
    return sorted((r for r in rows if series_key(r) == ks), key=lambda r: r["phi_eff"])


def label_ca(ks):
    rs = by_series(ks)
    return f"Ca ~ {sum(r['ca'] for r in rs) / len(rs):.2g}"


# fig_visc
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for i, phi in enumerate(phis):
    rs = by_phi(phi)
    c = cmap(i / max(1, len(phis) - 1))
    ax[0].errorbar([r["ca"] for r in rs], [eta(r)[0] for r in rs], [eta(r)[1] for r in rs],
                   marker="o", color=c, label=f"phi_eff {phi:g}")
    hollow(ax[0], rs, [r["ca"] for r in rs], [eta(r)[0] for r in rs], c)
ax[0].set(xscale="log", yscale="log", xlabel="Ca (bulk rate)", ylabel="eta / eta0")
titled(ax[0])
ax[0].legend(fontsize=7)
for i, ks in enumerate(sorted(cas_all, reverse=True)):
    rs = by_series(ks)
    c = cmap(i / max(1, len(cas_all) - 1))
    ax[1].errorbar([r["phi_eff"] for r in rs], [eta(r)[0] for r in rs], [eta(r)[1] for r in rs],
                   marker="o", color=c, label=label_ca(ks))
    hollow(ax[1], rs, [r["phi_eff"] for r in rs], [eta(r)[0] for r in rs], c)
ax[1].set(yscale="log", xlabel="phi_eff", ylabel="eta / eta0")
ax[1].legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(outdir, "dense_visc.png"), dpi=110)

# fig_visc_Caeff
fig, ax = plt.subplots(figsize=(5, 4))
for i, phi in enumerate(phis):
    rs = by_phi(phi)
    c = cmap(i / max(1, len(phis) - 1))
    ax.errorbar([r["ca_eff"] for r in rs], [eta(r)[0] for r in rs], [eta(r)[1] for r in rs],
                marker="o", color=c, label=f"phi_eff {phi:g}")
    hollow(ax, rs, [r["ca_eff"] for r in rs], [eta(r)[0] for r in rs], c)
ax.set(xscale="log", yscale="log", xlabel="Ca* = Ca eta/eta0", ylabel="eta / eta0")
titled(ax)
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(outdir, "dense_visc_caeff.png"), dpi=110)

# fig_stress_contrib
mech = ["shear", "bending", "area", "volume", "int"]
series = sorted(cas_all)
pick = [series[-1], series[0]] if len(series) > 1 else series  # smallest Ca (stiffest), largest
fig, ax = plt.subplots(1, len(pick), figsize=(5 * len(pick), 4), squeeze=False)
for j, ks in enumerate(pick):
    rs = by_series(ks)
    for m in mech:
        ln = ax[0][j].plot([r["phi_eff"] for r in rs], [r["share_" + m] for r in rs], marker="o", label=m)
        hollow(ax[0][j], rs, [r["phi_eff"] for r in rs], [r["share_" + m] for r in rs], ln[0].get_color())
    ax[0][j].set(xlabel="phi_eff", ylabel="share of the particle shear stress",
                 title=label_ca(ks) + (f" ({HOLLOW})" if HOLLOW else ""))
    ax[0][j].axhline(2 / 3, color="grey", lw=0.5)
    ax[0][j].legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(outdir, "dense_stress.png"), dpi=110)

# fig_normstress
fig, ax = plt.subplots(1, 3, figsize=(13, 4))
for i, ks in enumerate(sorted(cas_all, reverse=True)):
    rs = by_series(ks)
    c = cmap(i / max(1, len(cas_all) - 1))
    for a, (k, name) in zip(ax, (("particle_pressure", "Pi"), ("N1", "N1"), ("N2", "N2"))):
        y = [r[k] / (ETA0 * r["shear_rate"]) for r in rs]
        a.errorbar([r["phi_eff"] for r in rs], y,
                   [r[k + "_err"] / (ETA0 * r["shear_rate"]) for r in rs], marker="o",
                   color=c, label=label_ca(ks))
        hollow(a, rs, [r["phi_eff"] for r in rs], y, c)
        a.set(xlabel="phi_eff", ylabel=f"{name} / (eta0 rate)")
        a.axhline(0, color="grey", lw=0.5)
ax[0].legend(fontsize=7)
titled(ax[1])
fig.tight_layout()
fig.savefig(os.path.join(outdir, "dense_normal.png"), dpi=110)

# sec_effmed: the three models at each simulated Ca over phi
models = {}
fig, ax = plt.subplots(figsize=(6, 4.5))
for i, ks in enumerate(sorted(cas_all, reverse=True)):
    rs = by_series(ks)
    c = cmap(i / max(1, len(cas_all) - 1))
    ax.errorbar([r["phi_eff"] for r in rs], [eta(r)[0] for r in rs], [eta(r)[1] for r in rs],
                marker="o", ls="none", color=c, label=label_ca(ks) + " (simulated)")
    hollow(ax, rs, [r["phi_eff"] for r in rs], [eta(r)[0] for r in rs], c)
    ca = sum(r["ca"] for r in rs) / len(rs)
    for model, ls in (("dilute", ":"), ("krieger", "-"), ("confined", "--")):
        p = subprocess.run([exe, "predict", "--model", model, "--ca", f"{ca:.6g}",
                            "--phi", f"0.02:{max(phis) + 0.02:.3g}:40"],
                           capture_output=True, text=True)
        if p.returncode != 0:
            print(f"predict --model {model}: {p.stderr.strip()}", file=sys.stderr)
            continue
        pts = [l.split(",") for l in p.stdout.splitlines() if l and l[0].isdigit()]
        ax.plot([float(v[0]) for v in pts], [float(v[2]) for v in pts], ls=ls, color=c, lw=0.8,
                label=model if i == 0 else None)
ax.set(yscale="log", xlabel="phi_eff", ylabel="eta / eta0", ylim=(1, None))
titled(ax)
ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(os.path.join(outdir, "dense_models.png"), dpi=110)

# The paper's statements, checked on the data.
print(f"{record}: {len(rows)} points, phi_eff {', '.join(f'{p:g}' for p in phis)}")
for phi in (p for p in phis if p >= 0.66):
    rs = by_phi(phi)[-3:]
    if len(rs) >= 2:
        x = [math.log(r["ca"]) for r in rs]
        y = [math.log(eta(r)[0]) for r in rs]
        mx, my = sum(x) / len(x), sum(y) / len(y)
        q = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)
        print(f"q (eta ~ Ca^q, the {len(rs)} largest Ca) at phi_eff {phi:g}: {q:.2f} (paper ~ -0.5)")
for r in rows:
    if r["share_shear"] <= 2 / 3 or r["share_int"] >= 0.2:
        print(f"phi_eff {r['phi_eff_nominal']:g} Ca {r['ca']:.3g}: shear share {r['share_shear']:.2f}, "
              f"interaction share {r['share_int']:.2f} (paper: shear > 2/3, interaction < 20 %)")
print(f"shear share > 2/3 at {sum(r['share_shear'] > 2 / 3 for r in rows)} of {len(rows)} points; "
      f"interaction share < 20 % at {sum(r['share_int'] < 0.2 for r in rows)} of {len(rows)}")
low = by_series(series[-1])  # the smallest Ca
print("smallest Ca: Pi > 0 at phi_eff " + ", ".join(f"{r['phi_eff']:.2f}" for r in low if r["particle_pressure"] > 0)
      + "; N1 < 0 at " + ", ".join(f"{r['phi_eff']:.2f}" for r in low if r["N1"] < 0)
      + "; N1 > 0 at " + ", ".join(f"{r['phi_eff']:.2f}" for r in low if r["N1"] > 0)
      + " (paper: Pi > 0 from phi ~ 12 %; N1 < 0 below ~40 %, > 0 above)")

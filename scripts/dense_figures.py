#!/usr/bin/python3
"""Figures of docs/dense.md from the outputs of a dense packing and run.

usage: scripts/dense_figures.py [--name NAME] PACK_DIR [RUN_DIR]

PACK_DIR holds packing.h5 and summary.json of `rheocap pack` (or of a run
that packed); RUN_DIR, if given, the summary.json and profile.csv of the
sheared run.  Writes docs/dense_packing.png (the packed box rendered
headless from packing.h5, cells coloured by height; a cut-away front half
and a slice), docs/dense_phi_z.png (phi(z) in slabs of r/2) and, with
RUN_DIR, docs/dense_profile.png (<u_x>(z), the fitted bulk rate and the
glued layers).  Needs python3-matplotlib, python3-numpy, python3-h5py
(scripts/setup.sh --plots).  --name NAME writes docs/NAME_packing.png,
NAME_phi_z.png, NAME_profile.png instead (default NAME: dense).
"""
import json
import os
import sys

if "-h" in sys.argv or "--help" in sys.argv:  # before the plotting imports
    print(__doc__.strip())
    sys.exit(0)

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
DOCS = os.path.join(ROOT, "docs")
NAME = "dense"


def load_packing(d):
    with h5py.File(os.path.join(d, "packing.h5"), "r") as f:
        x = f["/cells/positions"][...]
        tri = f["/cells/triangles"][...]
        a = dict(f["/cells"].attrs)
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    return x, tri, {k: float(np.ravel(v)[0]) for k, v in a.items()}, s


def wrap_cells(x, ncell, nper, box):
    """Each cell shifted by whole periods in x, y so its centroid is in the box."""
    y = x.reshape(ncell, nper, 3).copy()
    c = y.mean(axis=1)
    for a in (0, 1):
        y[:, :, a] -= np.floor((c[:, a] + 0.5) / box[a])[:, None] * box[a]
    return y


def packing_figure(d):
    x, tri, a, s = load_packing(d)
    n, nper = int(a["ncell"]), int(a["nper"])
    box = (a["nx"], a["ny"], a["nz"])
    y = wrap_cells(x, n, nper, box)
    local = tri[: len(tri) // n] - 0  # the first cell's faces, local indices
    cen = y.mean(axis=1)
    p = s["packing"]
    fig = plt.figure(figsize=(11, 6.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    front = np.argsort(cen[:, 1])[: n // 2]  # the half nearest the viewer
    cmap = plt.get_cmap("viridis")
    polys, cols = [], []
    for k in front:
        v = y[k][local]
        polys.append(v)
        cols.append(np.repeat([cmap(cen[k, 2] / box[2])], len(local), axis=0))
    pc = Poly3DCollection(np.concatenate(polys), facecolors=np.concatenate(cols),
                          edgecolors="none", linewidths=0)
    ax.add_collection3d(pc)
    ax.set_xlim(-0.5, box[0] - 0.5)
    ax.set_ylim(-0.5, box[1] - 0.5)
    ax.set_zlim(-0.5, box[2] - 0.5)
    ax.set_box_aspect(box)
    ax.view_init(elev=12, azim=-70)
    ax.set_xlabel("x (flow)")
    ax.set_ylabel("y")
    ax.set_zlabel("z (gradient)")
    ax.set_title("front half: %d of %d cells" % (len(front), n), fontsize=10)
    # slice y = Ly/2: the triangles that cross it, as segments
    ax2 = fig.add_subplot(1, 2, 2)
    y0 = 0.5 * (box[1] - 1)
    for k in range(n):
        v = y[k][local]
        s0 = v[:, :, 1] - y0
        cross = (s0.min(axis=1) < 0) & (s0.max(axis=1) > 0)
        for t in np.nonzero(cross)[0]:
            pts = []
            for i, j in ((0, 1), (1, 2), (2, 0)):
                if (s0[t, i] < 0) != (s0[t, j] < 0):
                    w = s0[t, i] / (s0[t, i] - s0[t, j])
                    pts.append(v[t, i] + w * (v[t, j] - v[t, i]))
            if len(pts) == 2:
                ax2.plot([pts[0][0], pts[1][0]], [pts[0][2], pts[1][2]], "-",
                         color=cmap(cen[k, 2] / box[2]), lw=0.8)
    for zw in (-0.5, box[2] - 0.5):
        ax2.axhline(zw, color="k", lw=2)
    ax2.set_aspect("equal")
    ax2.set_xlim(-0.5, box[0] - 0.5)
    ax2.set_ylim(-1.5, box[2] + 0.5)
    ax2.set_xlabel("x (l.u.)")
    ax2.set_ylabel("z (l.u.)")
    ax2.set_title("slice y = %.1f" % y0, fontsize=10)
    phi_eff = p.get("phi_eff")
    fig.suptitle("packed box %gx%gx%g: %d RBCs (r = 9, 812 nodes), phi_bare %.3f, phi_eff %s, "
                 "%d intersections, min gap %.2f l.u." %
                 (box[0], box[1], box[2], n, p["phi_bare"],
                  "%.3f" % phi_eff if phi_eff is not None else "-", p["intersections"],
                  p["min_gap"]), fontsize=10)
    fig.tight_layout()
    out = os.path.join(DOCS, f"{NAME}_packing.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)
    # phi(z)
    pz = p["phi_z"]
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.step(pz["z_center"], pz["phi_bare"], where="mid", label="phi_bare(z), slabs of r/2")
    ax.axhline(p["phi_bare"], color="k", ls=":", label="box mean %.3f" % p["phi_bare"])
    ax.set_xlabel("z (l.u.)")
    ax.set_ylabel("phi_bare")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=8)
    ax.set_title("orientation order S_x %.2f, S_y %.2f, S_z %.2f" %
                 (p["orientation_order"]["S_x"], p["orientation_order"]["S_y"],
                  p["orientation_order"]["S_z"]), fontsize=9)
    fig.tight_layout()
    out = os.path.join(DOCS, f"{NAME}_phi_z.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


def profile_figure(d):
    prof = np.genfromtxt(os.path.join(d, "profile.csv"), delimiter=",", names=True,
                         comments="#")
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    b = s.get("bulk", {})
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(prof["ux_mean"], prof["z"], ".", ms=3, label="<u_x>(z)")
    rate = s.get("shear_rate_bulk")
    if rate and "fit_z_lo" in b:
        z = np.array([b["fit_z_lo"], b["fit_z_hi"]])
        zm = 0.5 * (z[0] + z[1])
        um = np.interp(zm, prof["z"], prof["ux_mean"])
        ax.plot(um + rate * (z - zm), z, "r-",
                label="bulk fit: rate %.3g (nominal %.3g)" % (rate, s.get("shear_rate_nominal", 0)))
    for key, lab in (("slab_z_lo", "bulk slab (between the glued layers)"), ("slab_z_hi", None)):
        if key in b:
            ax.axhline(b[key], color="gray", ls="--", lw=1, label=lab)
    ax.set_xlabel("u_x (l.u./step)")
    ax.set_ylabel("z (l.u.)")
    ax.legend(fontsize=8)
    ax.set_title("eta_rel (wall stress / nominal rate) %.2f, over the bulk rate %.2f" %
                 (s.get("eta_rel", float("nan")), s.get("eta_rel_bulk", float("nan"))), fontsize=9)
    fig.tight_layout()
    out = os.path.join(DOCS, f"{NAME}_profile.png")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print("wrote", out)


def main():
    global NAME
    if len(sys.argv) > 2 and sys.argv[1] == "--name":
        NAME = sys.argv[2]
        del sys.argv[1:3]
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    packing_figure(sys.argv[1])
    if len(sys.argv) > 2:
        profile_figure(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())

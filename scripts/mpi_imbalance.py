#!/usr/bin/python3
"""Load imbalance of cells owned by centroid (mpi.md sec. 4) on real packings.

  /usr/bin/python3 scripts/mpi_imbalance.py PACKING.h5 [--tile TX,TY] [--ranks 2,4,8,...]

For each rank count P, the process grid rheocap's MPI build picks for the
box (lbm_mpi_choose_dims: the factorisation with the smallest halo of the
widest subdomain, z first, then y, then x on ties; cuts at floor(r n / d))
and, with every cell owned by the rank holding floor(centroid) (x and y
wrapped, z clamped into the box), the imbalance I = max / mean of the cells
per rank (all cells have the same nodes, so also of the membrane nodes):
the factor by which the busiest rank's membrane work exceeds an even split.
--tile TX,TY repeats the packing periodically in x and y (a wider box of
the same structure: the paper's 180 x 180 from a 60 x 60 packing is 3,3).
Needs h5py (scripts/setup.sh --plots).  Prints one line per P: P, grid,
cells per rank (mean), max, I.
"""
import sys

import h5py
import numpy as np

MIN_EXTENT = 2  # LBM_MPI_MIN_EXTENT (lbm/lbm_mpi.h)


def choose_dims(box, p):
    best, cost = None, None
    for dz in range(p, 0, -1):
        if p % dz:
            continue
        for dy in range(p // dz, 0, -1):
            if (p // dz) % dy:
                continue
            d = (p // dz // dy, dy, dz)
            if any(d[a] > 1 and box[a] // d[a] < MIN_EXTENT for a in range(3)):
                continue
            w = [(box[a] + d[a] - 1) / d[a] for a in range(3)]
            c = sum(2 * w[(a + 1) % 3] * w[(a + 2) % 3] for a in range(3) if d[a] > 1)
            if best is None or c < cost:
                best, cost = d, c
    return best


def main(argv):
    if not argv or "-h" in argv or "--help" in argv:
        print(__doc__)
        return 0 if argv else 2
    path = argv[0]
    if path.startswith("-"):
        print(f"mpi_imbalance.py: unknown option {path!r}; the first argument is a packing.h5 "
              "(see --help)", file=sys.stderr)
        return 2
    tile = (1, 1)
    ranks = [2, 4, 8, 16, 27, 32, 64]
    i = 1
    while i < len(argv):
        if argv[i] == "--tile" and i + 1 < len(argv):
            tile = tuple(int(v) for v in argv[i + 1].split(","))
            i += 2
        elif argv[i] == "--ranks" and i + 1 < len(argv):
            ranks = [int(v) for v in argv[i + 1].split(",")]
            i += 2
        else:
            print(f"mpi_imbalance.py: unknown argument {argv[i]!r} (see --help)", file=sys.stderr)
            return 2
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print(f"mpi_imbalance.py: {path}: cannot be read as HDF5 ({e})", file=sys.stderr)
        return 2
    with f:
        g = f["cells"]
        ncell, nper = int(g.attrs["ncell"]), int(g.attrs["nper"])
        box = [int(g.attrs["nx"]), int(g.attrs["ny"]), int(g.attrs["nz"])]
        x = g["positions"][:].reshape(ncell, nper, 3)
    cen = x.mean(axis=1)
    tiles = [cen + np.array([ix * box[0], iy * box[1], 0.0])
             for ix in range(tile[0]) for iy in range(tile[1])]
    cen = np.concatenate(tiles)
    box = [box[0] * tile[0], box[1] * tile[1], box[2]]
    site = np.floor(cen).astype(int)
    for a in range(2):
        site[:, a] %= box[a]
    site[:, 2] = np.clip(site[:, 2], 0, box[2] - 1)
    print(f"# {path}: {len(cen)} cells ({ncell} tiled {tile[0]} x {tile[1]}), box "
          f"{box[0]} x {box[1]} x {box[2]}")
    print("# P  grid      cells/rank  max  I=max/mean")
    for p in ranks:
        d = choose_dims(box, p)
        if d is None:
            print(f"{p:4d}  (no grid fits the box)")
            continue
        coord = [np.searchsorted([r * box[a] // d[a] for r in range(d[a] + 1)], site[:, a],
                                 side="right") - 1 for a in range(3)]
        rank = (coord[2] * d[1] + coord[1]) * d[0] + coord[0]
        count = np.bincount(rank, minlength=p)
        mean = len(cen) / p
        print(f"{p:4d}  {d[0]}x{d[1]}x{d[2]:<4d} {mean:9.1f}  {count.max():4d}  {count.max() / mean:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

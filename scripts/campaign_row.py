#!/usr/bin/env python3
"""Rows of the campaign table (docs/dense.md, "Campaign data format") from
run summaries: `campaign_row.py [--header] SUMMARY.json...` prints the
header (with --header) and one row per summary.json, every column named
after the summary key it copies.  The campaign script writes
data/dense/rheology.csv with it; a test table is made the same way.
Missing values are written nan; text columns carry no commas."""
import json
import math
import os
import sys

COLUMNS = [
    "phi_eff_nominal", "phi_eff", "phi_bare", "ca", "ca_err", "ca_eff", "ca_eff_err", "shear_rate",
    "shear_rate_bulk", "shear_rate_bulk_err", "cells", "cells_glued", "glue_stiffness", "cell_radius",
    "kappa_s",
    "eta_rel", "eta_rel_err", "eta_rel_bulk", "eta_rel_bulk_err", "eta_rel_stresslet",
    "eta_rel_stresslet_err", "share_shear", "share_bending", "share_area", "share_volume",
    "share_int", "particle_pressure", "particle_pressure_err", "N1", "N1_err", "N2", "N2_err",
    "taylor_D", "taylor_D_err", "inclination_xz", "inclination_xz_err", "marked_node_rate_cell0",
    "body_rotation_rate_cell0", "motion_cell0", "mach", "reynolds", "steps", "strain",
    "transient_strain", "wall_seconds", "commit", "summary"]
MECHANISMS = ("shear", "bending", "area", "volume", "int")
TEXT = ("motion_cell0", "commit", "summary")


def row(path, rel_to, commit=None, wall=None):
    """One row from the summary at PATH (its path written relative to
    REL_TO); COMMIT, if given, replaces the summary's own commit (a data
    record cites the binary as scripts/rc_record.cite does); WALL, if given,
    replaces the summary's wall_seconds (a run resumed from a checkpoint:
    the summary holds its last part's only)."""
    s = json.load(open(path))
    scene = s.get("scene", {})
    v = {k: s.get(k) for k in COLUMNS}
    v["phi_eff_nominal"] = scene.get("cells", {}).get("volume_fraction_effective")
    v["phi_bare"] = s.get("volume_fraction")
    glued = s.get("cells_glued")
    v["cells_glued"] = sum(glued) if isinstance(glued, list) else (glued or 0)
    v["glue_stiffness"] = scene.get("walls", {}).get("glue_stiffness")
    mech = s.get("particle_stress_xz_by_mechanism", {})
    total = s.get("particle_stress_xz")
    for m in MECHANISMS:
        x = mech.get(m)
        v["share_" + m] = x / total if x is not None and total else None
    v["strain"] = scene.get("run", {}).get("strain")
    v["transient_strain"] = scene.get("run", {}).get("transient_strain")
    v["summary"] = os.path.relpath(path, rel_to)
    if commit is not None:
        v["commit"] = commit
    if wall is not None:
        v["wall_seconds"] = wall
    out = []
    for k in COLUMNS:
        x = v[k]
        if k in TEXT:
            out.append(str(x if x is not None else "nan").replace(",", ";"))
        elif isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x):
            out.append(f"{x:.10g}")
        else:
            out.append("nan")
    return ",".join(out)


def main(argv):
    if "-h" in argv or "--help" in argv:
        print(__doc__)
        return
    header = "--header" in argv
    paths = [a for a in argv if a != "--header"]
    rel_to = os.environ.get("RC_CAMPAIGN_DIR", os.getcwd())
    if header:
        print(",".join(COLUMNS))
    for p in paths:
        print(row(p, rel_to))


if __name__ == "__main__":
    main(sys.argv[1:])

"""Shared pieces of the data-producing scripts: the commit a record cites,
the rows already in a resumable CSV record, and the immersed-boundary
volume factors (scripts/ibm_volume_factor.py)."""
import os
import subprocess


def commit():
    """`git describe --always --dirty` of the working tree."""
    return subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True,
                          text=True).stdout.strip()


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

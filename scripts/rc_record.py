"""Shared pieces of the data-producing scripts: the commit a record cites
and the rows already in a resumable CSV record."""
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

"""Digests of a run directory's numbers, for the stored-hash regression test.

``data_digest`` hashes every column of ``trajectory.parquet`` (names, then values) and
``events_digest`` every row of ``events.csv`` with its time as a whole step count, so
metadata or the textual rounding of event times may change without changing a digest,
while any change of a recorded number does.
"""

from __future__ import annotations

import csv
import hashlib
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq


def data_digest(run_dir: Path) -> str:
    """SHA-256 of the trajectory's columns in order: name, then the values' bytes."""
    table = pq.read_table(run_dir / "trajectory.parquet")
    h = hashlib.sha256()
    for name in table.column_names:
        h.update(name.encode())
        column = table.column(name).combine_chunks()
        if name == "robot":
            h.update("\0".join(str(v) for v in column.to_pylist()).encode())
        else:
            h.update(np.ascontiguousarray(column.to_numpy(), dtype="<f8").tobytes())
    return h.hexdigest()


def events_digest(run_dir: Path, dt: float) -> str:
    """SHA-256 of ``events.csv``: every row, its time as ``round(t / dt)`` steps."""
    h = hashlib.sha256()
    with open(run_dir / "events.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    h.update(",".join(rows[0]).encode())
    for row in rows[1:]:
        step = round(float(row[0]) / dt)
        h.update(("\n" + ",".join([str(step), *row[1:]])).encode())
    return h.hexdigest()

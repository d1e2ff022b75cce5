"""Digests of a run directory's numbers, for the stored-hash regression test.

``data_digest`` hashes every column of ``trajectory.parquet`` (names, then values) and
``events_digest`` every row of ``events.csv`` with its time as a whole step count, so
metadata or the textual rounding of event times may change without changing a digest,
while any change of a recorded number does.
"""

from __future__ import annotations

import csv
import hashlib
import math
import platform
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


def machine_kind() -> str:
    """The kind of machine the stored digests are keyed by, ``<os>-<arch>-<math>``:
    ``<math>`` is ``libm`` where numpy's float64 ``arctan2``, ``sin`` and ``cos`` give the C
    library's results bit for bit, as :mod:`math` does, and ``simd`` where numpy's own
    vectorised functions differ from them at some inputs (on x86-64 Linux: Intel's SVML, on
    CPUs with AVX512_SKX); chaotic scenarios such as a pile-up carry that last bit into every
    later number. Decided by comparing the two on 100,000 seeded random arguments each, not
    by reading CPU flags."""
    rng = np.random.default_rng(20261222)
    y, x = rng.normal(size=(2, 100_000))
    t = rng.uniform(-20.0, 20.0, 100_000)
    ys, xs, ts = y.tolist(), x.tolist(), t.tolist()
    same = (np.arctan2(y, x).tolist() == list(map(math.atan2, ys, xs))
            and np.sin(t).tolist() == list(map(math.sin, ts))
            and np.cos(t).tolist() == list(map(math.cos, ts)))
    system = platform.system().lower() or "unknown"
    machine = platform.machine().lower() or "unknown"
    return f"{system}-{machine}-{'libm' if same else 'simd'}"


def golden_path(kind: str) -> Path:
    """The stored digests of machines of ``kind`` (see :func:`machine_kind`)."""
    return Path(__file__).resolve().parent / "golden" / f"trajectories-{kind}.json"

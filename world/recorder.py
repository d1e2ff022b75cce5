"""Streaming recorders: the trajectory as Parquet row groups, events as CSV.

Memory stays bounded however long the run: rows are buffered for a fixed
number of record ticks and then written as one Parquet row group.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import IO

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from numpy.typing import NDArray

TRAJECTORY_COLUMNS = ("t", "x", "y", "theta", "v", "w", "force", "torque", "target_x",
                      "target_y")
"""Float64 columns of ``trajectory.parquet`` (besides ``robot``, a string)."""

EVENT_KINDS = ("contact_begin", "contact_end", "waypoint_reached", "completed", "stalled",
               "diverged")

SCHEMA = pa.schema([("t", pa.float64()), ("robot", pa.string())]
                   + [(name, pa.float64()) for name in TRAJECTORY_COLUMNS[1:]])


class TrajectoryRecorder:
    """Writes one row per robot per record tick to a Parquet file.

    Rows are ordered by tick, then by robot in scenario order. ``ticks_per_group``
    ticks are buffered (``ticks_per_group * N`` rows) before a row group is written.
    """

    def __init__(self, path: Path, names: Sequence[str], ticks_per_group: int = 0) -> None:
        self.path = path
        self.n = len(names)
        if ticks_per_group <= 0:
            ticks_per_group = max(1, 200_000 // max(1, self.n))
        self.ticks_per_group = ticks_per_group
        self._buf = np.zeros((ticks_per_group, len(TRAJECTORY_COLUMNS), self.n))
        self._fill = 0
        self._names_full = pa.array(list(names) * ticks_per_group, type=pa.string())
        self._writer: pq.ParquetWriter | None = pq.ParquetWriter(
            str(path), SCHEMA, compression="zstd", use_dictionary=["robot"])
        self.rows_written = 0

    def record(self, t: float, columns: Sequence[NDArray[np.float64]]) -> None:
        """Buffer one tick: ``columns`` are the arrays after ``t`` in TRAJECTORY_COLUMNS order."""
        row = self._buf[self._fill]
        row[0] = t
        for index, values in enumerate(columns, start=1):
            row[index] = values
        self._fill += 1
        if self._fill == self.ticks_per_group:
            self.flush()

    def flush(self) -> None:
        """Write the buffered ticks as one row group."""
        if self._writer is None or self._fill == 0:
            return
        ticks = self._fill
        block = self._buf[:ticks]
        arrays: list[pa.Array] = []
        for index, name in enumerate(TRAJECTORY_COLUMNS):
            arrays.append(pa.array(block[:, index, :].reshape(-1)))
            if name == "t":
                arrays.append(self._names_full.slice(0, ticks * self.n))
        self._writer.write_table(pa.Table.from_arrays(arrays, schema=SCHEMA))
        self.rows_written += ticks * self.n
        self._fill = 0

    def close(self) -> None:
        """Flush and close the file (safe to call twice)."""
        if self._writer is not None:
            self.flush()
            self._writer.close()
            self._writer = None


class EventRecorder:
    """Appends events to ``events.csv``: t, kind, robot, other, impulse."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._file: IO[str] | None = path.open("w", newline="", encoding="utf-8")
        self._csv = csv.writer(self._file, lineterminator="\n")
        self._csv.writerow(["t", "kind", "robot", "other", "impulse"])
        self.count = 0

    def add(self, t: float, kind: str, robot: str, other: str = "", impulse: float = 0.0) -> None:
        """Record one event at time ``t`` (s); ``impulse`` in N s."""
        if self._file is None:
            raise RuntimeError("EventRecorder is closed")
        self._csv.writerow([repr(float(t)), kind, robot, other, repr(float(impulse))])
        self.count += 1

    def close(self) -> None:
        """Close the file (safe to call twice)."""
        if self._file is not None:
            self._file.close()
            self._file = None

"""Streaming recorders: the trajectory as Parquet row groups, events as CSV.

Memory stays bounded however long the run: rows are buffered for a fixed
number of record ticks and then written as one Parquet row group. Every column's
unit and meaning travel in the Parquet schema (field metadata ``unit`` and
``description``; see :mod:`robotarena.world.data_dictionary` and ``docs/DATA.md``).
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

from robotarena.world.data_dictionary import (
    EVENT_FIELDS,
    EVENT_KINDS,
    TRAJECTORY_FIELDS,
    field_metadata,
    format_time,
    schema_metadata,
    time_decimals,
)

TRAJECTORY_COLUMNS = ("t", "x", "y", "theta", "v", "w", "force", "torque", "target_x",
                      "target_y")
"""Float64 columns of ``trajectory.parquet`` (besides ``robot``, a string)."""

EVENT_COLUMNS = tuple(EVENT_FIELDS)
"""Header of ``events.csv``."""

__all__ = ["EVENT_COLUMNS", "EVENT_KINDS", "SCHEMA", "TRAJECTORY_COLUMNS",
           "EventRecorder", "TrajectoryRecorder"]


def _field(name: str, kind: pa.DataType) -> pa.Field:
    return pa.field(name, kind, metadata=field_metadata(TRAJECTORY_FIELDS[name]))


SCHEMA = pa.schema(
    [_field("t", pa.float64()), _field("robot", pa.string())]
    + [_field(name, pa.float64()) for name in TRAJECTORY_COLUMNS[1:]],
    metadata=schema_metadata("robotarena trajectory: one row per robot per record tick",
                             TRAJECTORY_FIELDS),
)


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
    """Appends events to ``events.csv``: t, kind, robot, other, impulse.

    Event times are multiples of the physics step ``dt`` (s); they are written rounded to
    dt's decimals (``2.558``, not ``2.5580000000000003``). Without ``dt`` they are written
    as given.
    """

    def __init__(self, path: Path, dt: float | None = None) -> None:
        self.path = path
        self._decimals = None if dt is None else time_decimals(dt)
        self._file: IO[str] | None = path.open("w", newline="", encoding="utf-8")
        self._csv = csv.writer(self._file, lineterminator="\n")
        self._csv.writerow(EVENT_COLUMNS)
        self.count = 0

    def add(self, t: float, kind: str, robot: str, other: str = "", impulse: float = 0.0) -> None:
        """Record one event at time ``t`` (s); ``impulse`` in N s."""
        if self._file is None:
            raise RuntimeError("EventRecorder is closed")
        when = repr(float(t)) if self._decimals is None else format_time(t, self._decimals)
        self._csv.writerow([when, kind, robot, other, repr(float(impulse))])
        self.count += 1

    def close(self) -> None:
        """Close the file (safe to call twice)."""
        if self._file is not None:
            self._file.close()
            self._file = None

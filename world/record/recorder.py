"""Streaming recorders: the trajectory as Parquet row groups, events as CSV.

Memory stays bounded however long the run, and a run that is killed (SIGKILL, a crash,
a full disk) loses at most the last few simulated seconds. While it runs, the trajectory
is a directory ``trajectory.parquet/`` of complete Parquet files ``part-NNNNNN.parquet``:
the first holds the first tick alone, each later one at most :data:`FLUSH_SECONDS`
simulated seconds and :data:`FLUSH_BYTES` of rows (``pyarrow.parquet.read_table`` and
pandas read the directory as one table); ``events.csv`` is appended at the same moments,
whole lines only. Closing the recorder rewrites the parts into the single file
``trajectory.parquet`` (row groups of about 200,000 rows, as if written in one go); if
that fails, the directory stays. Every column's unit and meaning travel in the Parquet
schema (field metadata ``unit`` and ``description``; see
:mod:`robotarena.world.record.data_dictionary` and ``docs/DATA.md``).
"""

from __future__ import annotations

import contextlib
import csv
import errno
import io
import os
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import IO

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from numpy.typing import NDArray

from robotarena.world.record.data_dictionary import (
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
           "EventRecorder", "TrajectoryRecorder", "float_column", "string_column"]


def string_column(names: Sequence[str], repeat: int = 1) -> pa.Array:
    """``names`` repeated ``repeat`` times as an Arrow string array, built from its buffers.

    Equal to ``pa.array(list(names) * repeat, type=pa.string())``; ``pa.array`` imports
    pandas whenever it is installed (half a second of every run's start-up, measured), so
    the recorders build their columns from buffers.
    """
    data = [name.encode("utf-8") for name in names]
    lengths = np.tile(np.fromiter(map(len, data), dtype=np.int64, count=len(data)), repeat)
    ends = np.cumsum(lengths)
    if ends.size and ends[-1] >= 2**31:  # beyond 32-bit offsets: let pyarrow chunk it
        return pa.array(list(names) * repeat, type=pa.string())
    offsets = np.zeros(lengths.size + 1, dtype=np.int32)
    offsets[1:] = ends
    return pa.StringArray.from_buffers(int(lengths.size), pa.py_buffer(offsets),
                                       pa.py_buffer(b"".join(data) * repeat))


def float_column(values: NDArray[np.float64]) -> pa.Array:
    """A float64 array (1-d) as an Arrow float64 array on the same numbers, NaN kept as NaN.

    Equal to ``pa.array(values)``, which imports pandas whenever it is installed.
    """
    data = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
    return pa.Array.from_buffers(pa.float64(), int(data.size), [None, pa.py_buffer(data)])


def _field(name: str, kind: pa.DataType) -> pa.Field:
    return pa.field(name, kind, metadata=field_metadata(TRAJECTORY_FIELDS[name]))


SCHEMA = pa.schema(
    [_field("t", pa.float64()), _field("robot", pa.string())]
    + [_field(name, pa.float64()) for name in TRAJECTORY_COLUMNS[1:]],
    metadata=schema_metadata("robotarena trajectory: one row per robot per record tick",
                             TRAJECTORY_FIELDS),
)


FLUSH_SECONDS = 2.0
"""Simulated seconds of rows a trajectory part holds at most (s)."""

FLUSH_BYTES = 4 * 2**20
"""Bytes of buffered rows (float64 columns) after which a part is written."""

GROUP_ROWS = 200_000
"""Rows per row group of the final ``trajectory.parquet`` (whole ticks, at least one)."""

WRITE_OPTIONS = {"compression": "zstd", "use_dictionary": ["robot"]}


class PartedParquet:
    """A Parquet file written as it grows: complete part files in the directory ``path``
    while recording, merged into the one file ``path`` (row groups of ``group_rows`` rows)
    by :meth:`close`. A failed write raises OSError once; the parts written before it stay
    readable, and nothing more is written."""

    def __init__(self, path: Path, schema: pa.Schema, group_rows: int) -> None:
        self.path = path
        self.schema = schema
        self.group_rows = max(1, group_rows)
        path.mkdir()
        self.parts = 0
        self.rows_written = 0
        self.closed = False
        self.failed: OSError | None = None
        self.segmented = True
        """True while (or if, after a failed close) ``path`` is a directory of parts."""

    def write_part(self, table: pa.Table) -> None:
        """Write ``table`` as the next part (written hidden, then renamed)."""
        name = f"part-{self.parts:06d}.parquet"
        hidden = self.path / f".{name}"
        try:
            pq.write_table(table, hidden, **WRITE_OPTIONS)
            os.rename(hidden, self.path / name)
        except OSError as exc:
            self.failed = exc
            with contextlib.suppress(OSError):
                hidden.unlink()
            raise
        self.parts += 1
        self.rows_written += table.num_rows

    def flush(self) -> None:
        """Write what is buffered as the next part (subclasses buffer their rows)."""

    def close(self) -> None:
        """Write what is buffered and merge the parts into one file (safe to call twice).

        After an earlier failure nothing more is written and nothing is raised; the parts
        stay as they are. Otherwise an OSError of the last part or of the merge is raised
        once, and the parts (all but a failed last one) stay readable in ``path``.
        """
        if self.closed:
            return
        if self.failed is None:
            try:
                self.flush()
            except OSError:
                self.closed = True
                raise
        self.closed = True
        if self.failed is None:
            self._merge()
            self.segmented = False

    def _merge(self) -> None:
        parts = [self.path / f"part-{k:06d}.parquet" for k in range(self.parts)]
        merged = self.path.with_name(f".{self.path.name}.merged")
        aside = self.path.with_name(f".{self.path.name}.parts")
        group = self.group_rows
        writer = pq.ParquetWriter(str(merged), self.schema, **WRITE_OPTIONS)
        try:
            pending: list[pa.Table] = []
            rows = 0
            for part in parts:
                with pq.ParquetFile(part) as source:  # read_table imports pandas
                    table = source.read()
                pending.append(pa.Table.from_arrays(table.columns, schema=self.schema))
                rows += table.num_rows
                while rows >= group:
                    combined = pa.concat_tables(pending)
                    writer.write_table(combined.slice(0, group))
                    pending, rows = [combined.slice(group)], rows - group
            if rows:
                writer.write_table(pa.concat_tables(pending))
            writer.close()
            os.rename(self.path, aside)
        except BaseException:
            with contextlib.suppress(Exception):
                writer.close()
            with contextlib.suppress(OSError):
                merged.unlink()
            raise
        os.rename(merged, self.path)
        shutil.rmtree(aside, ignore_errors=True)


class TrajectoryRecorder(PartedParquet):
    """Writes one row per robot per record tick to ``path`` (``trajectory.parquet``).

    Rows are ordered by tick, then by robot in scenario order. While recording, ``path``
    is a directory of parts (see the module docstring); :meth:`close` turns it into one
    file with row groups of ``ticks_per_group`` ticks (``ticks_per_group * N`` rows).
    A failed write raises OSError once; the parts written before it stay readable.
    """

    def __init__(self, path: Path, names: Sequence[str], ticks_per_group: int = 0,
                 flush_seconds: float = FLUSH_SECONDS, flush_bytes: int = FLUSH_BYTES) -> None:
        n = len(names)
        if ticks_per_group <= 0:
            ticks_per_group = max(1, GROUP_ROWS // max(1, n))
        super().__init__(path, SCHEMA, ticks_per_group * n)
        self.n = n
        self.ticks_per_group = ticks_per_group
        tick_bytes = 8 * len(TRAJECTORY_COLUMNS) * max(1, self.n)
        self.ticks_per_part = max(1, min(ticks_per_group, flush_bytes // tick_bytes))
        self.flush_seconds = flush_seconds
        self._buf = np.zeros((self.ticks_per_part, len(TRAJECTORY_COLUMNS), self.n))
        self._fill = 0
        self._names = list(names)
        self._names_full = string_column(self._names, self.ticks_per_part)

    def record(self, t: float, columns: Sequence[NDArray[np.float64]]) -> None:
        """Buffer one tick: ``columns`` are the arrays after ``t`` in TRAJECTORY_COLUMNS order.

        Writes a part when the buffer is full or spans ``flush_seconds``; OSError if that
        fails (the recorder then records nothing more).
        """
        if self.closed or self.failed is not None:
            return
        row = self._buf[self._fill]
        row[0] = t
        for index, values in enumerate(columns, start=1):
            row[index] = values
        self._fill += 1
        span = t - self._buf[0, 0, 0] + 1e-9  # s; the tolerance keeps 4.1 - 2.1 = 2 whole
        if self._fill == self.ticks_per_part or span >= self.flush_seconds or self.parts == 0:
            self.flush()  # the first tick at once: from then on the folder always reads

    def _table(self, ticks: int) -> pa.Table:
        block = self._buf[:ticks]
        arrays: list[pa.Array] = []
        for index, name in enumerate(TRAJECTORY_COLUMNS):
            arrays.append(float_column(block[:, index, :]))
            if name == "t":
                arrays.append(self._names_full.slice(0, ticks * self.n))
        return pa.Table.from_arrays(arrays, schema=SCHEMA)

    def flush(self) -> None:
        """Write the buffered ticks as the next part (written hidden, then renamed)."""
        if not self.closed and self.failed is None and self._fill:
            self.write_part(self._table(self._fill))
            self._fill = 0


class EventRecorder:
    """Appends events to ``events.csv``: t, kind, robot, other, impulse.

    Event times are multiples of the physics step ``dt`` (s); they are written rounded to
    dt's decimals (``2.558``, not ``2.5580000000000003``). Without ``dt`` they are written
    as given. Lines are buffered and appended by :meth:`flush` (the runner calls it with
    each trajectory part); a failed write is cut back to the last whole line, so the file
    always ends with one, and raises OSError once.
    """

    def __init__(self, path: Path, dt: float | None = None) -> None:
        self.path = path
        self._decimals = None if dt is None else time_decimals(dt)
        self._text = io.StringIO()
        self._csv = csv.writer(self._text, lineterminator="\n")
        # never through a symbolic link (O_NOFOLLOW: ELOOP), even in a fresh run folder
        flags = os.O_WRONLY | os.O_CREAT | os.O_TRUNC | getattr(os, "O_NOFOLLOW", 0)
        self._file: IO[bytes] | None = os.fdopen(os.open(path, flags, 0o666), "wb",
                                                 buffering=0)
        self._size = 0
        self.failed: OSError | None = None
        self._csv.writerow(EVENT_COLUMNS)
        self.flush()
        self.count = 0

    def add(self, t: float, kind: str, robot: str, other: str = "", impulse: float = 0.0) -> None:
        """Record one event at time ``t`` (s); ``impulse`` in N s."""
        if self._file is None:
            raise RuntimeError("EventRecorder is closed")
        when = repr(float(t)) if self._decimals is None else format_time(t, self._decimals)
        self._csv.writerow([when, kind, robot, other, repr(float(impulse))])
        self.count += 1

    def flush(self) -> None:
        """Append the buffered lines; OSError (once) if that fails, the file cut back."""
        data = self._text.getvalue().encode("utf-8")
        if self._file is None or self.failed is not None or not data:
            return
        self._text.seek(0)
        self._text.truncate()
        view = memoryview(data)
        try:
            while view:
                written = self._file.write(view)
                view = view[written or 0:]
                if not written:
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self.path))
        except OSError as exc:
            self.failed = exc
            with contextlib.suppress(OSError):
                os.ftruncate(self._file.fileno(), self._size)
            raise
        self._size += len(data)

    def close(self) -> None:
        """Append what is buffered and close the file (safe to call twice; after an
        earlier failure it only closes)."""
        if self._file is None:
            return
        try:
            self.flush()
        finally:
            self._file.close()
            self._file = None

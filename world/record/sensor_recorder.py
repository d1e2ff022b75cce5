"""Streaming recorder of the sensors: ``sensors.parquet``, one row per robot that carries a
lidar or odometry per record tick.

Columns (see :data:`robotarena.world.record.data_dictionary.SENSOR_FIELDS` and ``docs/DATA.md``):
``t``, ``robot``, the odometry pose ``odo_x``, ``odo_y``, ``odo_theta`` (NaN without
odometry), the pose the latest scan was taken from ``scan_x``, ``scan_y``, ``scan_theta``,
the ray directions ``angle_min``, ``angle_step``, the lidar's ``range_max`` and the latest
scan ``ranges`` (a list column, null without a lidar). Written in parts and merged at the
end exactly like ``trajectory.parquet`` (:class:`robotarena.world.record.recorder.PartedParquet`):
a killed run keeps what was flushed.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa

from robotarena.control._arrays import FloatArray
from robotarena.world.record.data_dictionary import SENSOR_FIELDS, field_metadata, schema_metadata
from robotarena.world.record.recorder import (
    FLUSH_BYTES,
    FLUSH_SECONDS,
    PartedParquet,
    string_column,
)

SENSOR_SCHEMA = pa.schema(
    [pa.field(name, kind, metadata=field_metadata(SENSOR_FIELDS[name]))
     for name, kind in (("t", pa.float64()), ("robot", pa.string()), ("odo_x", pa.float64()),
                        ("odo_y", pa.float64()), ("odo_theta", pa.float64()),
                        ("scan_x", pa.float64()), ("scan_y", pa.float64()),
                        ("scan_theta", pa.float64()), ("angle_min", pa.float64()),
                        ("angle_step", pa.float64()), ("range_max", pa.float64()),
                        ("ranges", pa.list_(pa.float64())))],
    metadata=schema_metadata("robotarena sensors: one row per sensing robot per record tick",
                             SENSOR_FIELDS),
)
GROUP_VALUES = 2_000_000
"""Range values per row group of the final file (about 16 MB)."""


class SensorRecorder(PartedParquet):
    """Rows for the robots ``names`` (scenario order); ``rays[i]`` is robot i's ray count
    (0: no lidar), ``angles[i]`` its (angle_min, angle_step, range_max), rad, rad, m (NaN
    without a lidar).

    :meth:`record` takes a tick: the odometry poses (M, 3), the poses the scans were taken
    from (M, 3) and each robot's scan (an array of its ray count, or None); parts are
    written every ``flush_seconds`` of simulated time or ``flush_bytes`` of values, and the
    first tick at once.
    """

    def __init__(self, path: Path, names: Sequence[str], rays: Sequence[int],
                 angles: Sequence[tuple[float, float, float]], flush_seconds: float = FLUSH_SECONDS,
                 flush_bytes: int = FLUSH_BYTES) -> None:
        self.n = len(names)
        per_tick = max(1, sum(rays) + 9 * self.n)
        ticks = max(1, GROUP_VALUES // per_tick)
        super().__init__(path, SENSOR_SCHEMA, ticks * max(1, self.n))
        self.names = list(names)
        self.rays = np.asarray(rays, dtype=np.int64)
        self._angles = np.array(angles, dtype=np.float64).reshape(-1, 3)
        self._has_lidar = self.rays > 0
        self.flush_seconds = flush_seconds
        self.ticks_per_part = max(1, flush_bytes // (8 * per_tick))
        self._times: list[float] = []
        self._poses: list[FloatArray] = []
        self._scans: list[FloatArray] = []

    def record(self, t: float, poses: FloatArray, origins: FloatArray,
               scans: Sequence[FloatArray | None]) -> None:
        """Buffer one tick at ``t`` (s); OSError if writing a part fails (the recorder then
        records nothing more)."""
        if self.closed or self.failed is not None or self.n == 0:
            return
        self._times.append(float(t))
        self._poses.append(np.column_stack((np.asarray(poses, dtype=np.float64).reshape(-1, 3),
                                            np.asarray(origins, dtype=np.float64)
                                            .reshape(-1, 3))))
        self._scans.append(np.concatenate([s for s in scans if s is not None])
                           if self._has_lidar.any() else np.zeros(0))
        span = t - self._times[0] + 1e-9
        if (len(self._times) >= self.ticks_per_part or span >= self.flush_seconds
                or self.parts == 0):
            self.flush()

    def _table(self) -> pa.Table:
        ticks = len(self._times)
        n = self.n
        poses = np.concatenate(self._poses)
        counts = np.tile(self.rays, ticks)
        offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
        values = pa.array(np.concatenate(self._scans) if self._scans else np.zeros(0))
        valid = np.tile(self._has_lidar, ticks)
        ranges = pa.ListArray.from_arrays(pa.array(offsets), values,
                                          mask=pa.array(~valid))
        arrays = [pa.array(np.repeat(self._times, n)),
                  string_column(self.names, ticks),
                  *(pa.array(poses[:, k]) for k in range(6)),
                  pa.array(np.tile(self._angles[:, 0], ticks)),
                  pa.array(np.tile(self._angles[:, 1], ticks)),
                  pa.array(np.tile(self._angles[:, 2], ticks)), ranges]
        return pa.Table.from_arrays(arrays, schema=SENSOR_SCHEMA)

    def flush(self) -> None:
        """Write the buffered ticks as the next part."""
        if not self.closed and self.failed is None and self._times:
            table = self._table()
            self._times, self._poses, self._scans = [], [], []
            self.write_part(table)

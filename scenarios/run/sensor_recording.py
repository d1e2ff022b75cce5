"""``sensors.parquet`` read back for frames: each robot's odometry pose and lidar hits per
recorded tick.

The rows share the ticks of ``trajectory.parquet`` (both are written at the record ticks),
so a frame that shows trajectory tick i shows the sensors of tick i: the odometry pose as a
ghost, and the latest scan's hits placed from the pose the scan was taken at (the sensor
sits at the robot's centre; a ray that read ``range_max`` hit nothing and is not drawn).
World frame, metres, radians.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.scenarios.errors import UserError

SENSOR_COLUMNS = ("t", "robot", "odo_x", "odo_y", "odo_theta", "scan_x", "scan_y",
                  "scan_theta", "angle_min", "angle_step", "range_max", "ranges")


class SensorTrack:
    """The sensors of a run at its recorded ``ticks`` (s), for the robots ``names`` (scene
    order); read from ``path``."""

    def __init__(self, path: Path, names: Sequence[str], ticks: FloatArray) -> None:
        try:
            table = pq.read_table(path)
        except (OSError, pa.ArrowException) as exc:
            raise UserError(f"cannot read {path}: {exc}") from None
        missing = [c for c in SENSOR_COLUMNS if c not in table.schema.names]
        if missing:
            raise UserError(f"{path} has no column {', '.join(missing)}")
        index = {name: j for j, name in enumerate(names)}
        robots = [index.get(str(r), -1) for r in
                  pc.dictionary_encode(table.column("robot")).combine_chunks()
                  .dictionary.to_pylist()]
        codes = (pc.dictionary_encode(table.column("robot")).combine_chunks()
                 .indices.to_numpy(zero_copy_only=False))
        robot = np.asarray(robots, dtype=np.int64)[codes] if robots else np.zeros(0, np.int64)
        t = table.column("t").to_numpy()
        tick = np.searchsorted(ticks, t - 1e-9)
        keep = (robot >= 0) & (tick < ticks.size)
        self.n, self.t = len(names), ticks.size
        self.pose = np.full((ticks.size, len(names), 3), np.nan)
        rows = keep.nonzero()[0]
        for k, name in enumerate(("odo_x", "odo_y", "odo_theta")):
            self.pose[tick[rows], robot[rows], k] = table.column(name).to_numpy()[rows]
        ranges = table.column("ranges")
        counts = np.asarray(pc.fill_null(pc.list_value_length(ranges), 0).to_numpy(),
                            dtype=np.int64)
        self._values = np.asarray(pc.list_flatten(ranges).to_numpy(), dtype=np.float64)
        self._offsets = np.concatenate([[0], np.cumsum(counts)])
        self._row_tick, self._row_robot = tick, robot
        self._ray = tuple(table.column(name).to_numpy() for name in (
            "scan_x", "scan_y", "scan_theta", "angle_min", "angle_step", "range_max"))
        order = np.argsort(tick[rows], kind="stable")
        self._rows_by_tick = rows[order]
        self._tick_start = np.searchsorted(tick[self._rows_by_tick], np.arange(ticks.size + 1))

    def odometry(self, i: int) -> FloatArray:
        """Every robot's odometry pose (N, 3) at tick ``i``; NaN where it has none."""
        return self.pose[i]

    def hits(self, i: int) -> tuple[FloatArray, FloatArray, IntArray]:
        """The lidar hits of tick ``i``: world points (m), each from the pose its scan was
        taken at, and the robot of each (a ray that read range_max is not a hit)."""
        rows = self._rows_by_tick[self._tick_start[i]:self._tick_start[i + 1]]
        starts, ends = self._offsets[rows], self._offsets[rows + 1]
        counts = ends - starts
        owner = rows.repeat(counts)
        k = np.arange(int(counts.sum())) - (np.cumsum(counts) - counts).repeat(counts)
        reading = self._values[starts.repeat(counts) + k]
        x, y, theta, angle_min, angle_step, range_max = (a[owner] for a in self._ray)
        hit = (reading < range_max) & np.isfinite(x)
        direction = theta[hit] + angle_min[hit] + k[hit] * angle_step[hit]
        return (x[hit] + reading[hit] * np.cos(direction),
                y[hit] + reading[hit] * np.sin(direction), self._row_robot[owner][hit])

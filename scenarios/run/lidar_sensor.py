"""The lidars of a run: robots whose lidars share ``rays`` and ``fov`` scan together.

One :class:`~robotarena.world.lidar.sensor.Lidar` per such model, one static scene for all; each
lidar scans at its own rate (:class:`~robotarena.scenarios.run.sensor.Schedule`), and the
first tick (t = 0) scans every lidar, so neither a controller nor the record ever sees a
missing scan. Noise from ``default_rng([seed, 12, 0])``. Ranges in m, angles in rad, robot
frame; scan origins in the world frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotarena.control.contract import LidarScan, Observation
from robotarena.scenarios.run.sensor import (
    SENSOR_SEED,
    BoolArray,
    FloatArray,
    IntArray,
    Period,
    Schedule,
    SensorRows,
    SensorSetup,
    SensorView,
)
from robotarena.world.lidar.scene import StaticScene
from robotarena.world.lidar.sensor import Lidar


@dataclass
class _LidarModel:
    """The robots carrying one lidar model, their latest readings (M, R), the poses (M, 3)
    they were taken from, and the schedule."""

    lidar: Lidar
    readings: FloatArray
    origin: FloatArray
    schedule: Schedule


class LidarSensor:
    """Every robot's lidar (``sensors.lidar``), the ``lidar`` field of the Observation."""

    field = "lidar"
    columns: tuple[str, ...] = ("scan_x", "scan_y", "scan_theta", "angle_min", "angle_step",
                                "range_max", "ranges")

    @classmethod
    def configure(cls, setup: SensorSetup) -> LidarSensor | None:
        """The lidars of ``setup``'s robots, or None when none carries one."""
        lidars = [r.sensors.lidar for r in setup.robots]
        if all(c is None for c in lidars):
            return None
        return cls(setup)

    def __init__(self, setup: SensorSetup) -> None:
        self.world, self.radius = setup.world, setup.radius
        n = len(setup.robots)
        lidars = [r.sensors.lidar for r in setup.robots]
        self.model_of = np.full(n, -1, dtype=np.int64)
        """Per robot, the index of its lidar model (-1: none)."""
        self.row_of = np.full(n, -1, dtype=np.int64)
        """Per robot, its row in its model's readings."""
        self.models: list[_LidarModel] = []
        carriers: dict[tuple[int, float], list[int]] = {}
        for i, config in enumerate(lidars):
            if config is not None:
                carriers.setdefault((int(config.rays), float(config.fov)), []).append(i)
        longest = max((c.range for c in lidars if c is not None), default=1.0)
        size, obstacles = setup.world.size, setup.obstacles
        scene = StaticScene(size, obstacles, longest)
        for m, ((rays, fov), rows) in enumerate(carriers.items()):
            configs = [c for i in rows if (c := lidars[i]) is not None]  # every row has one
            lidar = Lidar(size, obstacles, rows, rays, fov,
                          max_range=[c.range for c in configs],
                          min_range=[c.min_range for c in configs],
                          noise_std=[c.noise_std for c in configs], scene=scene)
            self.model_of[rows] = m
            self.row_of[rows] = np.arange(len(rows))
            self.models.append(_LidarModel(lidar, np.zeros((len(rows), rays)),
                                           np.zeros((len(rows), 3)),
                                           Schedule([c.rate for c in configs])))
        self._rng = np.random.default_rng([setup.seed, SENSOR_SEED, 0])

    def update(self, t: float) -> None:
        """Scan the lidars that are due at time ``t`` (s)."""
        world = self.world
        x, y, theta = world.x, world.y, world.theta
        for model in self.models:
            due = model.schedule.due(t)
            if due.size == model.readings.shape[0]:
                model.readings = model.lidar.scan(x, y, theta, self.radius, self._rng)
            elif due.size:
                model.readings[due] = model.lidar.scan(x, y, theta, self.radius, self._rng,
                                                       due)
            if due.size:
                robots = model.lidar.carriers[due]
                model.origin[due] = np.column_stack((x[robots], y[robots], theta[robots]))

    def observe(self, view: SensorView, obs: Observation, period: Period) -> LidarScan | None:
        """The latest scan of the group's robots (:meth:`scan`)."""
        return self.scan(view.rows)

    def scan(self, rows: IntArray) -> LidarScan | None:
        """The latest scan of the robots ``rows`` (global indices), or None when none of them
        carries a lidar; the rows of robots without one are NaN (the scenario check makes
        those that have one share one model)."""
        models = self.model_of[rows]
        with_lidar = (models >= 0).nonzero()[0]
        if with_lidar.size == 0:
            return None
        model = self.models[int(models[with_lidar[0]])]
        lidar = model.lidar
        pick = self.row_of[rows]
        if with_lidar.size == rows.size:
            whole = pick.size == lidar.carriers.size and bool((pick == np.arange(pick.size)).all())
            readings = model.readings.copy() if whole else model.readings[pick]
            return LidarScan(readings, lidar.angles.copy(), lidar.max_range[pick].copy())
        readings = np.full((rows.size, lidar.angles.size), np.nan)
        reach = np.full(rows.size, np.nan)
        readings[with_lidar] = model.readings[pick[with_lidar]]
        reach[with_lidar] = lidar.max_range[pick[with_lidar]]
        return LidarScan(readings, lidar.angles.copy(), reach)

    def carries(self) -> BoolArray:
        """(N,) which robots carry a lidar."""
        return self.model_of >= 0

    def record(self, rows: IntArray, out: SensorRows) -> None:
        """The latest scans of ``rows`` and the poses they were taken from."""
        for k, i in enumerate(rows.tolist()):
            m = int(self.model_of[i])
            if m < 0:
                continue
            model = self.models[m]
            out.scans[k] = model.readings[self.row_of[i]]
            out.origins[k] = model.origin[self.row_of[i]]

    def ray_layout(self, rows: IntArray) -> tuple[list[int], list[tuple[float, float, float]]]:
        """Per robot of ``rows``: its ray count (0 without a lidar) and (angle_min,
        angle_step, range_max) in rad, rad, m (NaN without a lidar)."""
        counts: list[int] = []
        layout: list[tuple[float, float, float]] = []
        for i in rows.tolist():
            m = int(self.model_of[i])
            if m < 0:
                counts.append(0)
                layout.append((math.nan, math.nan, math.nan))
                continue
            lidar = self.models[m].lidar
            a = lidar.angles
            counts.append(a.size)
            step = float(a[1] - a[0]) if a.size > 1 else 0.0
            layout.append((float(a[0]), step, float(lidar.max_range[self.row_of[i]])))
        return counts, layout

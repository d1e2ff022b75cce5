"""The robots' lidars and odometry during a run, each at its own rate.

:class:`Sensing` is built from the resolved robots' ``sensors`` sections. Robots whose lidars
share ``rays`` and ``fov`` scan together (one :class:`~robotarena.world.lidar.Lidar` per such
model, one static scene for all); odometry is one
:class:`~robotarena.control.odometry.DeadReckoning` over the robots that have it. At each
control tick :meth:`Sensing.update` scans the lidars that are due and integrates the odometry
that is due: a sensor with a ``rate`` is due at the first control tick at or after each
multiple of ``1 / rate`` (the mean rate is exact), one without it at every control tick; the
first tick (t = 0, read when the simulation is built, before anything is recorded) scans every
lidar, so neither a controller nor the record ever sees a missing scan. Between its ticks a
sensor's last reading stands.

Odometry integrates, over the interval since a robot's previous update, the mean of the
heading speeds and of the turn rates measured at its two ends (exact for speeds that are
constant or change linearly over the interval, as an encoder's count would be). Noise comes
from generators seeded from the scenario seed (``default_rng([seed, 12, 0])`` for the
lidars, ``[seed, 12, 1]`` for the odometry), so runs are deterministic. World frame, SI
units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from robotarena.control.contract import LidarScan, Odometry
from robotarena.control.odometry import DeadReckoning
from robotarena.world.lidar import Lidar
from robotarena.world.lidar_scene import StaticScene
from robotarena.world.obstacles import Obstacle

if TYPE_CHECKING:
    from robotarena.scenarios.resolve import ResolvedRobot
    from robotarena.world.models import World


FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

SENSOR_SEED = 12
"""Second word of the sensors' seed sequence (the first is the scenario seed)."""


class _Schedule:
    """When each of M sensors is due: every tick (rate None) or at the first tick at or after
    each multiple of 1 / rate (s)."""

    def __init__(self, rates: Sequence[float | None]) -> None:
        self.rate = np.array([math.inf if r is None else float(r) for r in rates])
        self.every_tick = bool(np.isinf(self.rate).all())
        self.last = np.full(self.rate.size, -1, dtype=np.int64)

    def due(self, t: float) -> IntArray:
        """The sensors due at time ``t`` (s), marked as served."""
        if self.every_tick:
            return np.arange(self.rate.size)
        with np.errstate(invalid="ignore"):
            tick = np.where(np.isinf(self.rate), self.last + 1,
                            np.floor(t * self.rate + 1e-9)).astype(np.int64)
        due = (tick > self.last).nonzero()[0]
        self.last[due] = tick[due]
        return due


@dataclass
class _LidarModel:
    """The robots carrying one lidar model, their latest readings (M, R), the poses (M, 3)
    they were taken from, and the schedule."""

    lidar: Lidar
    readings: FloatArray
    origin: FloatArray
    schedule: _Schedule


class Sensing:
    """Lidar scans and odometry poses of the robots that carry them (see the module
    docstring).

    Args:
        robots: the resolved robots (scenario order) with their ``sensors`` sections.
        world: the world whose state is sensed (``x``, ``y``, ``theta``, ``v``, ``w``).
        radius: every robot's radius, m (N,).
        obstacles: the arena's static obstacles.
        seed: the scenario seed.
    """

    def __init__(self, robots: Sequence[ResolvedRobot], world: World, radius: FloatArray,
                 obstacles: Sequence[Obstacle], seed: int) -> None:
        self.world = world
        self.radius = radius
        self.n = n = len(robots)
        lidars = [r.sensors.lidar for r in robots]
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
        scene = StaticScene(world.size, obstacles, longest) if carriers else None
        for m, ((rays, fov), rows) in enumerate(carriers.items()):
            configs = [c for i in rows if (c := lidars[i]) is not None]  # every row has one
            lidar = Lidar(world.size, obstacles, rows, rays, fov,
                          max_range=[c.range for c in configs],
                          min_range=[c.min_range for c in configs],
                          noise_std=[c.noise_std for c in configs], scene=scene)
            self.model_of[rows] = m
            self.row_of[rows] = np.arange(len(rows))
            self.models.append(_LidarModel(lidar, np.zeros((len(rows), rays)),
                                           np.zeros((len(rows), 3)),
                                           _Schedule([c.rate for c in configs])))
        self._lidar_rng = np.random.default_rng([seed, SENSOR_SEED, 0])
        odometry = [r.sensors.odometry for r in robots]
        self.odometry_rows = np.array([i for i, c in enumerate(odometry) if c is not None],
                                      dtype=np.int64)
        self.odometry_slot = np.full(n, -1, dtype=np.int64)
        self.odometry_slot[self.odometry_rows] = np.arange(self.odometry_rows.size)
        self.dead_reckoning: DeadReckoning | None = None
        if self.odometry_rows.size:
            configs_o = [odometry[i] for i in self.odometry_rows]
            starts = np.array([robots[i].start for i in self.odometry_rows], dtype=np.float64)
            self.dead_reckoning = DeadReckoning(
                starts, [c.linear_noise for c in configs_o], [c.angular_noise for c in configs_o],
                [c.noise_per for c in configs_o], np.random.default_rng([seed, SENSOR_SEED, 1]))
            self._odometry_schedule = _Schedule([c.rate for c in configs_o])
            m = self.odometry_rows.size
            self._speeds = (np.zeros(m), np.zeros(m))
            self._last_t = np.zeros(m)

    @property
    def any(self) -> bool:
        """Whether any robot carries a lidar or odometry."""
        return bool(self.models) or self.dead_reckoning is not None

    def update(self, t: float) -> None:
        """Scan the lidars and integrate the odometry that are due at time ``t`` (s)."""
        world = self.world
        if self.models:
            x, y, theta = world.x, world.y, world.theta
            for model in self.models:
                due = model.schedule.due(t)
                if due.size == model.readings.shape[0]:
                    model.readings = model.lidar.scan(x, y, theta, self.radius, self._lidar_rng)
                elif due.size:
                    model.readings[due] = model.lidar.scan(x, y, theta, self.radius,
                                                           self._lidar_rng, due)
                if due.size:
                    robots = model.lidar.carriers[due]
                    model.origin[due] = np.column_stack((x[robots], y[robots], theta[robots]))
        if self.dead_reckoning is not None:
            due = self._odometry_schedule.due(t)
            if due.size:
                rows = self.odometry_rows[due]
                span = t - self._last_t[due]
                moving = (span > 0).nonzero()[0]
                v_now, w_now = world.v[rows], world.w[rows]
                if moving.size:  # the mean of the speeds measured at both ends
                    v = 0.5 * (self._speeds[0][due] + v_now)
                    w = 0.5 * (self._speeds[1][due] + w_now)
                    self.dead_reckoning.update(v[moving], w[moving], span[moving],
                                               due[moving])
                self._speeds[0][due] = v_now
                self._speeds[1][due] = w_now
                self._last_t[due] = t

    def lidar(self, rows: IntArray) -> LidarScan | None:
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

    def odometry(self, rows: IntArray) -> Odometry | None:
        """The dead-reckoned poses (N, 3) of the robots ``rows``, NaN for those without
        odometry; None when none of them has it."""
        if self.dead_reckoning is None:
            return None
        slot = self.odometry_slot[rows]
        has = slot >= 0
        if not has.any():
            return None
        if has.all():
            return Odometry(self.dead_reckoning.pose[slot])
        pose = np.full((rows.size, 3), np.nan)
        pose[has] = self.dead_reckoning.pose[slot[has]]
        return Odometry(pose)

    def carriers(self) -> IntArray:
        """The robots that carry a lidar or odometry (global indices, scenario order)."""
        return ((self.model_of >= 0) | (self.odometry_slot >= 0)).nonzero()[0]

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

    def readings(self, rows: IntArray) -> tuple[FloatArray, FloatArray, list[FloatArray | None]]:
        """Of the robots ``rows``: the odometry poses (M, 3; NaN without odometry), the poses
        their latest scans were taken from (M, 3; NaN without a lidar) and those scans (None
        without a lidar)."""
        poses = np.full((rows.size, 3), np.nan)
        origins = np.full((rows.size, 3), np.nan)
        if self.dead_reckoning is not None:
            slot = self.odometry_slot[rows]
            has = slot >= 0
            poses[has] = self.dead_reckoning.pose[slot[has]]
        scans: list[FloatArray | None] = []
        for k, i in enumerate(rows.tolist()):
            m = int(self.model_of[i])
            if m < 0:
                scans.append(None)
                continue
            model = self.models[m]
            scans.append(model.readings[self.row_of[i]])
            origins[k] = model.origin[self.row_of[i]]
        return poses, origins, scans


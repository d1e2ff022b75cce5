"""The odometry of a run: one :class:`~robotarena.control.odometry.DeadReckoning` over the
robots that have it (``sensors.odometry``), each updated at its own rate.

An update integrates, over the interval since the robot's previous one, the mean of the
heading speeds and of the turn rates measured at its two ends (exact for speeds that are
constant or change linearly over the interval, as an encoder's count would be). Noise from
``default_rng([seed, 12, 1])``. Poses in the world frame: x, y (m), theta (rad).
"""

from __future__ import annotations

import numpy as np

from robotarena.control.contract import Observation, Odometry
from robotarena.control.odometry import DeadReckoning
from robotarena.scenarios.run.sensor import (
    SENSOR_SEED,
    BoolArray,
    IntArray,
    Period,
    Schedule,
    SensorRows,
    SensorSetup,
    SensorView,
)


class OdometrySensor:
    """Every robot's odometry, the ``odometry`` field of the Observation."""

    field = "odometry"
    columns: tuple[str, ...] = ("odo_x", "odo_y", "odo_theta")

    @classmethod
    def configure(cls, setup: SensorSetup) -> OdometrySensor | None:
        """The odometry of ``setup``'s robots, or None when none has it."""
        if all(r.sensors.odometry is None for r in setup.robots):
            return None
        return cls(setup)

    def __init__(self, setup: SensorSetup) -> None:
        robots = setup.robots
        self.world = setup.world
        odometry = [r.sensors.odometry for r in robots]
        self.rows = np.array([i for i, c in enumerate(odometry) if c is not None],
                             dtype=np.int64)
        """The robots that have odometry (global indices)."""
        self.slot = np.full(len(robots), -1, dtype=np.int64)
        """Per robot, its row in the dead reckoning (-1: none)."""
        self.slot[self.rows] = np.arange(self.rows.size)
        configs = [c for i in self.rows if (c := odometry[i]) is not None]  # every row has one
        starts = np.array([robots[i].start for i in self.rows], dtype=np.float64)
        self.dead_reckoning = DeadReckoning(
            starts, [c.linear_noise for c in configs], [c.angular_noise for c in configs],
            [c.noise_per for c in configs], np.random.default_rng([setup.seed, SENSOR_SEED, 1]))
        self._schedule = Schedule([c.rate for c in configs])
        m = self.rows.size
        self._speeds = (np.zeros(m), np.zeros(m))
        self._last_t = np.zeros(m)

    def update(self, t: float) -> None:
        """Integrate the odometry that is due at time ``t`` (s)."""
        due = self._schedule.due(t)
        if not due.size:
            return
        world = self.world
        rows = self.rows[due]
        span = t - self._last_t[due]
        moving = (span > 0).nonzero()[0]
        v_now, w_now = world.v[rows], world.w[rows]
        if moving.size:  # the mean of the speeds measured at both ends
            v = 0.5 * (self._speeds[0][due] + v_now)
            w = 0.5 * (self._speeds[1][due] + w_now)
            self.dead_reckoning.update(v[moving], w[moving], span[moving], due[moving])
        self._speeds[0][due] = v_now
        self._speeds[1][due] = w_now
        self._last_t[due] = t

    def observe(self, view: SensorView, obs: Observation, period: Period) -> Odometry | None:
        """The dead-reckoned poses (N, 3) of the group's robots, NaN for those without
        odometry; None when none of them has it."""
        slot = self.slot[view.rows]
        has = slot >= 0
        if not has.any():
            return None
        if has.all():
            return Odometry(self.dead_reckoning.pose[slot])
        pose = np.full((view.rows.size, 3), np.nan)
        pose[has] = self.dead_reckoning.pose[slot[has]]
        return Odometry(pose)

    def carries(self) -> BoolArray:
        """(N,) which robots have odometry."""
        return self.slot >= 0

    def record(self, rows: IntArray, out: SensorRows) -> None:
        """The odometry poses of ``rows``."""
        slot = self.slot[rows]
        has = slot >= 0
        out.poses[has] = self.dead_reckoning.pose[slot[has]]

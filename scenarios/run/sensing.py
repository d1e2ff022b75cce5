"""The robots' sensors during a run: every kind of :data:`SENSOR_KINDS`, each at its rate.

:class:`Sensing` configures each kind from the resolved robots' ``sensors`` sections (a kind
that no robot carries is left out; see :mod:`robotarena.scenarios.run.sensor` for what a
sensor is). At each control tick :meth:`Sensing.update` updates every sensor: a sensor with a
``rate`` takes a reading at the first control tick at or after each multiple of ``1 / rate``
(the mean rate is exact), one without it at every control tick; the first tick (t = 0, read
when the simulation is built, before anything is recorded) reads every sensor, so neither a
controller nor the record ever sees a missing reading. Between its ticks a sensor's last
reading stands. Noise comes from generators seeded from the scenario seed
(``default_rng([seed, 12, k])``, k one per kind), so runs are deterministic. World frame, SI
units.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from robotarena.control.contract import LidarScan
from robotarena.scenarios.run.lidar_sensor import LidarSensor
from robotarena.scenarios.run.neighbours_sensor import NeighboursSensor
from robotarena.scenarios.run.odometry_sensor import OdometrySensor
from robotarena.scenarios.run.sensor import (
    FloatArray,
    IntArray,
    Sensor,
    SensorKind,
    SensorRows,
    SensorSetup,
)
from robotarena.world.obstacles import Obstacle

if TYPE_CHECKING:
    from robotarena.scenarios.parts.resolve import ResolvedRobot
    from robotarena.world.models import World

SENSOR_KINDS: tuple[SensorKind, ...] = (LidarSensor.configure, OdometrySensor.configure,
                                        NeighboursSensor.configure)
"""Every kind of sensor, in update order (a new kind: its module, its config model, a line)."""


class Sensing:
    """The sensors of the robots that carry them (see the module docstring).

    Args:
        robots: the resolved robots (scenario order) with their ``sensors`` sections.
        world: the world whose state is sensed (``x``, ``y``, ``theta``, ``v``, ``w``).
        radius: every robot's radius, m (N,).
        obstacles: the arena's static obstacles.
        seed: the scenario seed.
    """

    def __init__(self, robots: Sequence[ResolvedRobot], world: World, radius: FloatArray,
                 obstacles: Sequence[Obstacle], seed: int) -> None:
        self.n = len(robots)
        setup = SensorSetup(robots, world, radius, obstacles, seed)
        self.sensors: list[Sensor] = [s for kind in SENSOR_KINDS if (s := kind(setup))]
        self.by_field: dict[str, Sensor] = {s.field: s for s in self.sensors}
        """Each sensor by the Observation field it fills."""
        self.recorded = [s for s in self.sensors if s.columns]
        """The sensors that take readings and record them (lidar, odometry)."""

    @property
    def any(self) -> bool:
        """Whether any robot carries a sensor that takes readings (a lidar or odometry)."""
        return bool(self.recorded)

    def update(self, t: float) -> None:
        """Take the readings that are due at time ``t`` (s)."""
        for sensor in self.recorded:
            sensor.update(t)

    def carriers(self) -> IntArray:
        """The robots that carry a recorded sensor (global indices, scenario order)."""
        carries = np.zeros(self.n, dtype=bool)
        for sensor in self.recorded:
            carries |= sensor.carries()
        return carries.nonzero()[0]

    def ray_layout(self, rows: IntArray) -> tuple[list[int], list[tuple[float, float, float]]]:
        """Per robot of ``rows``: its ray count (0 without a lidar) and (angle_min,
        angle_step, range_max) in rad, rad, m (NaN without a lidar)."""
        lidar = self.by_field.get("lidar")
        if isinstance(lidar, LidarSensor):
            return lidar.ray_layout(rows)
        return [0] * rows.size, [(np.nan, np.nan, np.nan)] * rows.size

    def lidar(self, rows: IntArray) -> LidarScan | None:
        """The latest scans of the robots ``rows``, or None when none carries a lidar (for
        readers outside a control period, such as the environments)."""
        lidar = self.by_field.get("lidar")
        return lidar.scan(rows) if isinstance(lidar, LidarSensor) else None

    def readings(self, rows: IntArray) -> tuple[FloatArray, FloatArray, list[FloatArray | None]]:
        """Of the robots ``rows``: the odometry poses (M, 3; NaN without odometry), the poses
        their latest scans were taken from (M, 3; NaN without a lidar) and those scans (None
        without a lidar)."""
        out = SensorRows.empty(rows.size)
        for sensor in self.recorded:
            sensor.record(rows, out)
        return out.poses, out.origins, out.scans

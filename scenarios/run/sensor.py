"""What a sensor is to a run: :class:`Sensor`, built from the scenario by its ``configure``.

A sensor kind is one module with a class that has ``configure(setup) -> instance | None``
(None when no robot carries it) and the :class:`Sensor` methods, plus its config model in
:class:`~robotarena.scenarios.parts.control_config.SensorsConfig`; it is listed once in
:data:`robotarena.scenarios.run.sensing.SENSOR_KINDS`. :class:`~robotarena.scenarios.run.
sensing.Sensing` updates every sensor at each control tick (each keeps its own rate),
hands each Observation field to the sensor of that name, and asks the recorded ones for
their columns of ``sensors.parquet``. World frame, SI units.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from robotarena.control._arrays import BoolArray, FloatArray, IntArray

if TYPE_CHECKING:
    from robotarena.control.contract import Observation
    from robotarena.scenarios.parts.resolve import ResolvedRobot
    from robotarena.world.models import World
    from robotarena.world.obstacles import Obstacle


SENSOR_SEED = 12
"""Second word of the sensors' seed sequence (the first is the scenario seed)."""


@dataclass(frozen=True)
class SensorSetup:
    """What a sensor is configured from: the resolved robots (scenario order, with their
    ``sensors`` sections), the world, every robot's radius (m, (N,)), the arena's obstacles
    and the scenario seed."""

    robots: Sequence[ResolvedRobot]
    world: World
    radius: FloatArray
    obstacles: Sequence[Obstacle]
    seed: int


@dataclass
class SensorRows:
    """One record tick of ``sensors.parquet`` for M robots: the odometry poses (M, 3), the
    poses the latest scans were taken from (M, 3) (NaN where a robot has none) and the
    scans (None without a lidar)."""

    poses: FloatArray
    origins: FloatArray
    scans: list[FloatArray | None]

    @staticmethod
    def empty(m: int) -> SensorRows:
        """Rows for M robots that carry nothing yet."""
        return SensorRows(np.full((m, 3), np.nan), np.full((m, 3), np.nan), [None] * m)


class SensorView(Protocol):
    """The robots of one controller group, as a sensor sees them (see ``GroupView``)."""

    rows: IntArray
    k: IntArray
    max_range: FloatArray
    senses_neighbours: bool


class Period(Protocol):
    """The state of the current control period (the observation builder's)."""

    def positions(self) -> tuple[FloatArray, FloatArray]:
        """Every robot's (x, y), m."""
        ...

    def velocity(self) -> tuple[FloatArray, FloatArray]:
        """Every robot's world-frame velocity (vx, vy), m/s."""
        ...


class Sensor(Protocol):
    """One kind of sensor over the robots that carry it."""

    field: str
    """The Observation field it fills (and its key under a robot's ``sensors``)."""
    columns: tuple[str, ...]
    """The ``sensors.parquet`` columns it fills (empty: not recorded)."""

    def update(self, t: float) -> None:
        """Take the readings that are due at the control tick at time ``t`` (s)."""
        ...

    def observe(self, view: SensorView, obs: Observation, period: Period) -> object | None:
        """Its value of ``obs``'s field for the group ``view`` (None: none of its robots
        carries it)."""
        ...

    def carries(self) -> BoolArray:
        """(N,) which robots carry it."""
        ...

    def record(self, rows: IntArray, out: SensorRows) -> None:
        """Fill its columns of ``out`` for the robots ``rows`` (global indices)."""
        ...


class Schedule:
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


SensorKind = Callable[[SensorSetup], Sensor | None]
"""A sensor class's ``configure``: the sensor, or None when no robot carries it."""

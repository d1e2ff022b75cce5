"""The neighbours sense of a run (``sensors.neighbours``): the k nearest other robots within
range, the ``neighbours`` field of the Observation.

Read from the state of the control period when a group's controller asks (no rate of its
own, nothing recorded), from the group's own
:class:`~robotarena.control.neighbours.NeighbourTracker` (it keeps candidates between
periods). Its ``k`` and ``range`` per robot are the group view's (from the robots'
``sensors.neighbours``). World frame, m and m/s.
"""

from __future__ import annotations

import numpy as np

from robotarena.control.contract import Neighbours, Observation
from robotarena.control.neighbours import NeighbourTracker
from robotarena.scenarios.run.sensor import (
    BoolArray,
    IntArray,
    Period,
    SensorRows,
    SensorSetup,
    SensorView,
)


class NeighboursSensor:
    """The k nearest neighbours of every robot that senses them."""

    field = "neighbours"
    columns: tuple[str, ...] = ()

    @classmethod
    def configure(cls, setup: SensorSetup) -> NeighboursSensor | None:
        """The neighbours sense of ``setup``'s robots, or None when none senses them."""
        carries = np.array([r.sensors.neighbours is not None for r in setup.robots], dtype=bool)
        return cls(carries) if carries.any() else None

    def __init__(self, carries: BoolArray) -> None:
        self._carries = carries
        self._trackers: dict[int, NeighbourTracker] = {}

    def update(self, t: float) -> None:
        """Nothing to take ahead: neighbours are found when observed."""

    def observe(self, view: SensorView, obs: Observation, period: Period) -> Neighbours | None:
        """The neighbours of the group's robots (headings ``obs.theta``) for this period;
        None when none of them senses neighbours."""
        if not view.senses_neighbours:
            return None
        tracker = self._trackers.get(id(view))
        if tracker is None:
            tracker = self._trackers[id(view)] = NeighbourTracker()
        x, y = period.positions()
        vx, vy = period.velocity()
        return tracker.query(x, y, view.rows, obs.theta, vx, vy, view.k, view.max_range)

    def carries(self) -> BoolArray:
        """(N,) which robots sense neighbours."""
        return self._carries

    def record(self, rows: IntArray, out: SensorRows) -> None:
        """Nothing recorded."""

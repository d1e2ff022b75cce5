"""The parts of an :class:`~robotarena.control.contract.Observation` that are data of their
own: the robots nearby (:class:`Neighbours`), the last step's contacts (:class:`ContactsSeen`,
with the partner codes of walls and obstacles) and the sensors (:class:`LidarScan`,
:class:`Odometry`). Every array is float64 (or int where said), SI units, world frame unless
said otherwise (robot frame: angles CCW from the robot's heading).

Re-exported by :mod:`robotarena.control.contract`, where the contract is described. Pure
numpy; imports nothing of robotarena's but ``control``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.control.angles import normalize_angle

WALL_CODE = -1
"""Partner code of the arena's border walls in :class:`ContactsSeen` (obstacle i: -2 - i)."""


def obstacle_code(index: int) -> int:
    """Partner code of the static obstacle ``index`` (in scenario order): ``-2 - index``."""
    return -2 - index


@dataclass(frozen=True)
class Neighbours:
    """The k nearest other robots within sensing range of each robot, nearest first.

    Arrays (N, k), rows padded past ``count``: ``index`` global robot index (-1 = none),
    ``dx``, ``dy`` their position relative to the robot (world frame, m), ``range`` their
    centre distance (m), ``vx``, ``vy`` their velocity (world frame, m/s), and ``bearing``
    their direction in the robot frame (rad, CCW from the heading, in [-pi, pi); computed
    on first access from ``dx``, ``dy`` and ``heading``, the observing robots' headings
    (N,), rad); NaN where padded. ``count`` (N,): how many are real.
    """

    index: IntArray
    count: IntArray
    dx: FloatArray
    dy: FloatArray
    range: FloatArray
    vx: FloatArray
    vy: FloatArray
    heading: FloatArray

    @property
    def k(self) -> int:
        """Columns per robot (the largest ``k`` asked for in the group)."""
        return int(self.index.shape[1])

    @cached_property
    def bearing(self) -> FloatArray:
        """Direction of each neighbour in the robot frame, rad in [-pi, pi) (NaN: padded)."""
        return normalize_angle(np.arctan2(self.dy, self.dx) - self.heading[:, None])


@dataclass(frozen=True)
class ContactsSeen:
    """The last physics step's touching pairs that involve the group's robots.

    One row per (robot, partner) pair: ``robot`` the local index (0..N-1 in the group),
    ``other`` the partner's global robot index (>= 0) or a negative code (the walls -1,
    obstacle i ``-2 - i``), ``impulse`` the magnitude of the step's contact impulse (N s).
    A pair of two robots of the group appears twice, once from each side. Empty on the
    analytic model (nothing collides there).
    """

    robot: IntArray
    other: IntArray
    impulse: FloatArray

    @property
    def count(self) -> int:
        """Number of rows."""
        return int(self.robot.shape[0])

    @staticmethod
    def empty() -> ContactsSeen:
        """No contacts."""
        return ContactsSeen(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))


@dataclass(frozen=True)
class LidarScan:
    """A planar range scan per robot (filled by the sensors of issue 12).

    ``ranges`` (N, R) m, ``max_range`` where nothing was hit; ``angles`` (R,) rad in the
    robot frame (CCW from the heading); ``max_range`` (N,) m.
    """

    ranges: FloatArray
    angles: FloatArray
    max_range: FloatArray


@dataclass(frozen=True)
class Odometry:
    """The pose each robot believes it has (filled by the sensors of issue 12).

    ``pose`` (N, 3): x (m), y (m), theta (rad), world frame.
    """

    pose: FloatArray

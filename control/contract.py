"""The controller contract: what a controller sees (an :class:`Observation`) and returns.

One controller object drives a group of N robots, vectorised over them::

    class Controller(Protocol):
        def reset(self, names, specs, dt, rng, arena) -> None: ...
        def compute(self, obs: Observation) -> SpeedTargets | Wrench: ...

``reset`` is called once before the first step (``dt``: the control period, s; ``rng``
seeded from the scenario seed and the group's index), ``compute`` once per control period.
Every array is float64 (or int / bool where said), shape (N,) for the group's N robots in
scenario order, SI units (m, s, rad, kg, N, N m), world frame: x right, y up, origin at the
arena's lower-left corner, theta counter-clockwise from +x.

``SpeedTargets(v, w)`` (m/s along the heading, rad/s) go through each robot's own PIDSat
speed loops and then its force/torque limits; ``Wrench(force, torque)`` (N along the
heading, N m) is clamped to the limits. Both may carry the point the controller tracks
(``target_x``, ``target_y``, m), which is recorded and drawn, and ``done`` (one bool per
robot: true completes that robot, whatever its task). Robots that are done (completed,
stalled or without a path) hold: the framework drives their speed targets to zero through
their speed loops, whatever the controller returned.

This module is pure numpy and imports nothing of robotarena's but ``control``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from robotarena.control._arrays import BoolArray
from robotarena.control.observed import (
    WALL_CODE,
    ContactsSeen,
    FloatArray,
    IntArray,
    LidarScan,
    Neighbours,
    Odometry,
    obstacle_code,
)

__all__ = [
    "WALL_CODE", "ArenaInfo", "BaseController", "ContactsSeen", "Controller", "LidarScan",
    "Neighbours", "Observation", "ObservationParts", "Odometry", "RobotSpecs", "SpeedTargets",
    "Wrench", "obstacle_code",
]


# ---------------------------------------------------------------- what reset() receives


@dataclass(frozen=True)
class RobotSpecs:
    """The physical parameters of a group's N robots, arrays of shape (N,).

    ``mass`` kg, ``radius`` m, ``linear_friction`` b N s/m, ``angular_friction`` beta
    N m s/rad, ``grip`` (lateral Coulomb mu), ``max_force`` N and ``max_torque`` N m
    (``inf`` = unlimited), ``moment`` Iz = M r^2 / 2 kg m^2.
    """

    mass: FloatArray
    radius: FloatArray
    linear_friction: FloatArray
    angular_friction: FloatArray
    grip: FloatArray
    max_force: FloatArray
    max_torque: FloatArray

    @property
    def n(self) -> int:
        """Number of robots."""
        return int(self.mass.shape[0])

    @property
    def moment(self) -> FloatArray:
        """Moment of inertia about the vertical axis, kg m^2 (M r^2 / 2)."""
        return 0.5 * self.mass * self.radius * self.radius

    def take(self, rows: IntArray) -> RobotSpecs:
        """The specs of the robots at ``rows`` (indices into this one)."""
        return RobotSpecs(*(np.asarray(getattr(self, f))[rows] for f in _SPEC_FIELDS))


_SPEC_FIELDS = ("mass", "radius", "linear_friction", "angular_friction", "grip", "max_force",
                "max_torque")


@dataclass(frozen=True)
class ArenaInfo:
    """The arena a controller avoids: its size and its static obstacles as plain arrays.

    ``size`` (width, height), m; the border walls are the lines x = 0, x = width, y = 0,
    y = height. Obstacles are described by their surfaces:

    - ``circles`` (C, 3): centre x, centre y, radius (m) of every circle obstacle;
    - ``edges`` (E, 5): ax, ay, bx, by, half-thickness (m) of every straight piece of
      surface: a segment obstacle (its own half-thickness) and each side of a box or
      polygon (half-thickness 0);
    - ``circle_code`` (C,) and ``edge_code`` (E,): the partner code of the obstacle each
      row belongs to (obstacle i: ``-2 - i``, as in :class:`ContactsSeen`).

    :meth:`nearest_surface` gives, for many points at once, the closest point on any
    obstacle or wall.
    """

    size: tuple[float, float]
    circles: FloatArray
    edges: FloatArray
    circle_code: IntArray
    edge_code: IntArray

    @staticmethod
    def empty(size: tuple[float, float]) -> ArenaInfo:
        """An arena of ``size`` (m) without obstacles."""
        return ArenaInfo((float(size[0]), float(size[1])), np.zeros((0, 3)), np.zeros((0, 5)),
                         np.zeros(0, np.int64), np.zeros(0, np.int64))

    @cached_property
    def _surfaces(self) -> tuple[FloatArray, IntArray, FloatArray, IntArray]:
        """Every surface as a thick segment (a circle is a zero-length one): the obstacles'
        rows and codes, then the same with the four walls appended."""
        circles = np.column_stack((self.circles[:, :2], self.circles[:, :2], self.circles[:, 2]))
        rows = np.concatenate((circles.reshape(-1, 5), self.edges.reshape(-1, 5)))
        codes = np.concatenate((self.circle_code, self.edge_code)).astype(np.int64)
        w, h = self.size
        border = np.array([[0, 0, w, 0, 0], [w, 0, w, h, 0], [w, h, 0, h, 0], [0, h, 0, 0, 0]],
                          dtype=np.float64)
        return (rows, codes, np.concatenate((rows, border)),
                np.concatenate((codes, np.full(4, WALL_CODE, np.int64))))

    def nearest_surface(self, x: ArrayLike, y: ArrayLike, walls: bool = True
                        ) -> tuple[FloatArray, FloatArray, FloatArray, IntArray]:
        """For N points (m), the nearest point on an obstacle (or wall) surface.

        Returns ``(px, py, distance, code)``, each (N,): the surface point (m), the
        distance from the point to it (m; negative inside a circle or a thick segment;
        a point inside a box or polygon gets the distance to its nearest side) and the
        partner code of that surface (wall -1, obstacle i -2 - i). Without obstacles and
        ``walls=False`` the distance is inf and the code 0.

        >>> info = ArenaInfo.empty((4.0, 2.0))
        >>> px, py, d, code = info.nearest_surface([1.0], [0.5])
        >>> float(px[0]), float(py[0]), float(d[0]), int(code[0])
        (1.0, 0.0, 0.5, -1)
        """
        px_ = np.asarray(x, dtype=np.float64).reshape(-1, 1)
        py_ = np.asarray(y, dtype=np.float64).reshape(-1, 1)
        n = px_.shape[0]
        rows, codes, with_walls, wall_codes = self._surfaces
        if walls:
            rows, codes = with_walls, wall_codes
        if rows.shape[0] == 0:
            inf = np.full(n, np.inf)
            return inf.copy(), inf.copy(), inf, np.zeros(n, np.int64)
        ax, ay, bx, by, r = rows.T
        ex, ey = bx - ax, by - ay
        length2 = ex * ex + ey * ey
        s = ((px_ - ax) * ex + (py_ - ay) * ey) / np.where(length2 > 0.0, length2, 1.0)
        np.clip(s, 0.0, 1.0, out=s)
        dx = px_ - (ax + s * ex)
        dy = py_ - (ay + s * ey)
        dist = np.hypot(dx, dy)
        pick = np.argmin(dist - r, axis=1)
        at = np.arange(n)
        d, ddx, ddy, rr = dist[at, pick], dx[at, pick], dy[at, pick], r[pick]
        scale = np.where(d > 0.0, (d - rr) / np.where(d > 0.0, d, 1.0), 0.0)
        # from the point toward the surface; a point on a circle's centre goes +x
        sx = px_[:, 0] - ddx * scale - np.where(d > 0.0, 0.0, -rr)
        sy = py_[:, 0] - ddy * scale
        return sx, sy, d - rr, codes[pick]


# ---------------------------------------------------------------- what compute() receives


class ObservationParts(Protocol):
    """Builds the costly parts of an observation on first access (the framework's side)."""

    def build(self, name: str, obs: Observation) -> object:
        """The value of the lazy field ``name`` of ``obs``, or None when not available."""
        ...


_LAZY = ("distance_to_waypoint", "distance_to_goal", "contacts", "neighbours", "lidar",
         "odometry")


class Observation:
    """What a controller sees of its N robots at one control period (read-only arrays).

    Attributes (shapes for the group's N robots, scenario order; SI, world frame):

    - ``t`` (s), ``dt`` the control period (s); ``index`` (N,) global robot indices;
      ``names``; ``spec`` (:class:`RobotSpecs`);
    - ``x``, ``y`` (m), ``theta`` (rad), ``v`` (m/s along the heading), ``w`` (rad/s);
    - ``waypoint`` (N, 2) the current waypoint, ``waypoint_index`` (N,), ``goal`` (N, 2)
      the final waypoint, ``path_target`` (N, 2) the slides' virtual-robot point on the
      current segment (what the trajectory mode tracks);
    - ``done`` (N,) bool: completed, stalled or without path (the framework holds these
      robots whatever the controller returns; a free robot is not done until its success
      rule or its controller's ``done`` says so); ``stalled`` (N,) bool. A free robot's
      ``waypoint`` and ``goal`` are its start.

    Built on first access in a control period (a controller that does not read them does
    not pay for them):

    - ``distance_to_waypoint`` (N,) m; ``distance_to_goal`` (N,) m, to the current
      waypoint plus the remaining segments;
    - ``contacts`` (:class:`ContactsSeen`);
    - ``neighbours`` (:class:`Neighbours`, or None unless the scenario's ``sensors``
      section asks for them);
    - ``lidar`` (:class:`LidarScan`) and ``odometry`` (:class:`Odometry`), or None.

    Built by the framework; to test a controller on its own, give the arrays and, for the
    lazy fields, their values as keywords (``Observation(..., neighbours=...)``).
    """

    __slots__ = ("t", "dt", "index", "names", "x", "y", "theta", "v", "w", "waypoint",
                 "waypoint_index", "goal", "path_target", "done", "stalled", "spec",
                 "_parts", "_cache")

    def __init__(self, *, t: float, dt: float, index: IntArray, names: Sequence[str],
                 x: FloatArray, y: FloatArray, theta: FloatArray, v: FloatArray,
                 w: FloatArray, waypoint: FloatArray, waypoint_index: IntArray,
                 goal: FloatArray, path_target: FloatArray, done: BoolArray,
                 stalled: BoolArray, spec: RobotSpecs, parts: ObservationParts | None = None,
                 **lazy: object) -> None:
        self.t, self.dt, self.index, self.names = t, dt, index, names
        self.x, self.y, self.theta, self.v, self.w = x, y, theta, v, w
        self.waypoint, self.waypoint_index, self.goal = waypoint, waypoint_index, goal
        self.path_target, self.done, self.stalled, self.spec = path_target, done, stalled, spec
        self._parts = parts
        unknown = set(lazy) - set(_LAZY)
        if unknown:
            raise TypeError(f"Observation got unknown fields {sorted(unknown)}; the lazy "
                            f"fields are {', '.join(_LAZY)}")
        self._cache: dict[str, object] = lazy

    @property
    def n(self) -> int:
        """Number of robots in the group."""
        return int(self.x.shape[0])

    def _lazy(self, name: str) -> object:
        cache = self._cache
        if name in cache:
            return cache[name]
        if self._parts is not None:
            value = self._parts.build(name, self)
        elif name.startswith("distance_to_"):
            value = self._straight_distance(name)
        else:
            value = None
        cache[name] = value
        return value

    def _straight_distance(self, name: str) -> FloatArray:
        """Without the framework's parts: straight lines via the waypoint to the goal."""
        to_waypoint = np.hypot(self.waypoint[:, 0] - self.x, self.waypoint[:, 1] - self.y)
        if name == "distance_to_waypoint":
            return to_waypoint
        rest = self.goal - self.waypoint
        return to_waypoint + np.hypot(rest[:, 0], rest[:, 1])

    @property
    def distance_to_waypoint(self) -> FloatArray:
        """Distance from each robot to its current waypoint, m (N,)."""
        return self._lazy("distance_to_waypoint")  # type: ignore[return-value]

    @property
    def distance_to_goal(self) -> FloatArray:
        """Distance to the current waypoint plus the remaining path segments, m (N,)."""
        return self._lazy("distance_to_goal")  # type: ignore[return-value]

    @property
    def contacts(self) -> ContactsSeen:
        """The last step's contacts of these robots (:class:`ContactsSeen`)."""
        value = self._lazy("contacts")
        return ContactsSeen.empty() if value is None else value  # type: ignore[return-value]

    @property
    def neighbours(self) -> Neighbours | None:
        """The k nearest robots in range (:class:`Neighbours`), or None when not sensed."""
        return self._lazy("neighbours")  # type: ignore[return-value]

    @property
    def lidar(self) -> LidarScan | None:
        """A range scan per robot (:class:`LidarScan`), or None when not sensed."""
        return self._lazy("lidar")  # type: ignore[return-value]

    @property
    def odometry(self) -> Odometry | None:
        """The believed poses (:class:`Odometry`), or None when not sensed."""
        return self._lazy("odometry")  # type: ignore[return-value]


# ---------------------------------------------------------------- what compute() returns


@dataclass(slots=True)
class SpeedTargets:
    """Speed targets for the group: ``v`` (N,) m/s along the heading, ``w`` (N,) rad/s.

    They go through each robot's PIDSat speed loops (``linear_speed``, ``angular_speed``)
    and then its force/torque limits. ``target_x``, ``target_y`` (N,) m: the point the
    controller tracks, recorded and drawn (default: the path target). ``done`` (N,) bool:
    true completes that robot now (it then holds; None: the task decides alone).
    """

    v: ArrayLike
    w: ArrayLike
    target_x: ArrayLike | None = None
    target_y: ArrayLike | None = None
    done: ArrayLike | None = None


@dataclass(slots=True)
class Wrench:
    """Force (N,) N along the heading and torque (N,) N m, clamped to each robot's
    ``max_force`` / ``max_torque`` (the engine's grip still applies). ``target_x``,
    ``target_y`` (N,) m: the point the controller tracks, recorded and drawn. ``done`` (N,)
    bool: true completes that robot now (it then holds; None: the task decides alone)."""

    force: ArrayLike
    torque: ArrayLike
    target_x: ArrayLike | None = None
    target_y: ArrayLike | None = None
    done: ArrayLike | None = None


# ---------------------------------------------------------------- the controller


@runtime_checkable
class Controller(Protocol):
    """A controller for a group of robots (see the module docstring)."""

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Prepare for the robots ``names`` (scenario order) with control period ``dt`` (s)."""
        ...

    def compute(self, obs: Observation) -> SpeedTargets | Wrench:
        """The group's speed targets or wrench for this control period."""
        ...


class BaseController:
    """A convenience base: ``reset`` stores ``names``, ``specs``, ``dt``, ``rng``, ``arena``
    and ``n``; subclasses write :meth:`compute` (and may extend ``reset``, calling
    ``super().reset(...)``)."""

    names: list[str]
    specs: RobotSpecs
    dt: float
    rng: np.random.Generator
    arena: ArenaInfo
    n: int

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Store what the framework gives (see :class:`Controller`)."""
        self.names = list(names)
        self.specs = specs
        self.dt = float(dt)
        self.rng = rng
        self.arena = arena
        self.n = len(self.names)

    def compute(self, obs: Observation) -> SpeedTargets | Wrench:
        """The group's outputs for this control period (subclasses implement it)."""
        raise NotImplementedError(f"{type(self).__name__} must implement compute(obs)")

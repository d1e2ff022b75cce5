"""Building each controller group's :class:`~robotarena.control.contract.Observation`.

Once per control period :meth:`ObservationBuilder.begin` takes the world's state and the
path follower's; :meth:`ObservationBuilder.observation` then gives a group its view: the
state arrays themselves when the group is every robot in order, slices when its robots
are contiguous, gathered copies otherwise. The costly parts (contacts, neighbours, the
path distances) are built on first access; each group's neighbours come from its own
:class:`~robotarena.control.neighbours.NeighbourTracker`, which keeps candidates from one
period to the next; the lidar scans and odometry poses are the sensors' latest readings
(:mod:`robotarena.scenarios.run.sensing`). World frame, SI units.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control import Path2D
from robotarena.control._arrays import BoolArray, FloatArray, IntArray
from robotarena.control.contract import (
    ArenaInfo,
    ContactsSeen,
    Observation,
    RobotSpecs,
    obstacle_code,
)
from robotarena.world import Obstacle

if TYPE_CHECKING:
    from robotarena.scenarios.run.sensor import Sensor
    from robotarena.world.models import World




class _Surfaces:
    """A :class:`~robotarena.world.obstacles.Pen` that keeps what :class:`ArenaInfo` holds:
    disks (x, y, r) and edges (ax, ay, bx, by, r: a capsule, or a polygon side with r 0),
    each with the partner ``code`` of the obstacle being traced."""

    def __init__(self) -> None:
        self.code = 0
        self.circles: list[tuple[float, float, float]] = []
        self.circle_code: list[int] = []
        self.edges: list[tuple[float, float, float, float, float]] = []
        self.edge_code: list[int] = []

    def disc(self, center: tuple[float, float], radius: float) -> None:
        """Keep a disk."""
        self.circles.append((*center, radius))
        self.circle_code.append(self.code)

    def capsule(self, a: tuple[float, float], b: tuple[float, float], radius: float) -> None:
        """Keep a capsule as one edge."""
        self.edges.append((*a, *b, radius))
        self.edge_code.append(self.code)

    def polygon(self, points: list[tuple[float, float]]) -> None:
        """Keep each side as an edge of no thickness."""
        for a, b in zip(points, points[1:] + points[:1], strict=True):
            self.edges.append((*a, *b, 0.0))
            self.edge_code.append(self.code)


def arena_info(size: tuple[float, float], obstacles: Sequence[Obstacle]) -> ArenaInfo:
    """The arena as a controller sees it (:class:`ArenaInfo`): size and obstacle surfaces."""
    surfaces = _Surfaces()
    for i, obstacle in enumerate(obstacles):
        surfaces.code = obstacle_code(i)
        obstacle.trace(surfaces)
    return ArenaInfo((float(size[0]), float(size[1])),
                     np.array(surfaces.circles, dtype=np.float64).reshape(-1, 3),
                     np.array(surfaces.edges, dtype=np.float64).reshape(-1, 5),
                     np.array(surfaces.circle_code, dtype=np.int64),
                     np.array(surfaces.edge_code, dtype=np.int64))


def all_specs(specs: Sequence[Any]) -> RobotSpecs:
    """:class:`RobotSpecs` of robots given as :class:`robotarena.robots.RobotSpec` objects."""
    def col(name: str) -> FloatArray:
        return np.array([float(getattr(s, name)) for s in specs], dtype=np.float64)

    return RobotSpecs(col("mass"), col("radius"), col("linear_friction"),
                      col("angular_friction"), col("grip"), col("max_force"), col("max_torque"))


def remaining_lengths(paths: Sequence[Sequence[tuple[float, ...]]]) -> FloatArray:
    """(N, L): the path length (m) from waypoint j to the last one, per robot (0 past it)."""
    longest = max((len(p) for p in paths), default=0)
    out = np.zeros((len(paths), max(1, longest)))
    for i, path in enumerate(paths):
        if len(path) > 1:
            pts = np.asarray(path, dtype=np.float64)
            seg = np.hypot(*np.diff(pts, axis=0).T)
            out[i, : len(path) - 1] = np.cumsum(seg[::-1])[::-1]
    return out


def _readonly(array: NDArray[Any]) -> NDArray[Any]:
    view = array.view()
    view.flags.writeable = False
    return view


@dataclass
class GroupView:
    """A controller group's robots: global indices, how to select them, what they sense."""

    rows: IntArray
    select: slice | IntArray
    whole: bool
    names: list[str]
    spec: RobotSpecs
    local: IntArray
    """(N,): each robot's index in the group, -1 for robots of other groups."""
    k: IntArray
    max_range: FloatArray
    senses_neighbours: bool


def group_view(rows: Sequence[int], n: int, names: Sequence[str], specs: RobotSpecs,
               neighbours: Sequence[tuple[int, float] | None]) -> GroupView:
    """The :class:`GroupView` of the robots ``rows`` (ascending global indices) of ``n``;
    ``neighbours[i]`` is robot i's ``(k, range)`` sensor, or None."""
    idx = np.asarray(rows, dtype=np.int64)
    whole = idx.size == n and bool((idx == np.arange(n)).all())
    contiguous = idx.size > 0 and int(idx[-1]) - int(idx[0]) + 1 == idx.size
    select: slice | IntArray = slice(int(idx[0]), int(idx[-1]) + 1) if contiguous else idx
    local = np.full(n, -1, dtype=np.int64)
    local[idx] = np.arange(idx.size)
    sensed = [neighbours[i] for i in idx]
    k = np.array([0 if s is None else s[0] for s in sensed], dtype=np.int64)
    max_range = np.array([0.0 if s is None else s[1] for s in sensed], dtype=np.float64)
    return GroupView(idx, select, whole, [names[i] for i in idx], specs.take(idx), local,
                     k, max_range, bool(k.any()))


class ObservationBuilder:
    """Observations of every controller group, from the world and the path follower."""

    def __init__(self, world: World, path: Path2D, paths: Sequence[Sequence[tuple[float, ...]]],
                 goals: FloatArray) -> None:
        self.world = world
        self.path = path
        self.n = path.n
        self._remaining = remaining_lengths(paths)
        self._goal = _readonly(goals)
        self._index = _readonly(np.arange(self.n, dtype=np.int64))
        # Path2D updates these in place: read-only views see every change
        self._waypoint = _readonly(path.goal)
        self._waypoint_index = _readonly(path.waypoint_index)
        self.t = 0.0
        self.dt = 0.0
        self._state: tuple[FloatArray, ...] = ()
        self._target: FloatArray = np.zeros((self.n, 2))
        self._done: BoolArray = np.zeros(self.n, dtype=bool)
        self._stalled: BoolArray = self._done
        self._velocity: tuple[FloatArray, FloatArray] | None = None
        self.sensors: dict[str, Sensor] = {}
        """The run's sensors by the Observation field each fills
        (:attr:`~robotarena.scenarios.run.sensing.Sensing.by_field`)."""
        self.refresh_status()

    def refresh_status(self) -> None:
        """Re-read the path statuses (after a robot completed or stalled)."""
        status = self.path.status
        self._done = _readonly(status != Path2D.ACTIVE)
        self._stalled = _readonly(status == Path2D.STALLED)

    def begin(self, t: float, dt: float, target: FloatArray) -> None:
        """A new control period at time ``t`` (s), period ``dt`` (s); ``target`` (N, 2) is
        the path follower's target point of every robot (m)."""
        world = self.world
        self.t, self.dt = t, dt
        self._state = (world.x, world.y, world.theta, world.v, world.w)
        self._target = target
        self._velocity = None

    def observation(self, group: GroupView) -> Observation:
        """The observation of ``group`` for the current period."""
        x, y, theta, v, w = self._state
        if group.whole:
            return Observation(t=self.t, dt=self.dt, index=self._index, names=group.names,
                               x=x, y=y, theta=theta, v=v, w=w, waypoint=self._waypoint,
                               waypoint_index=self._waypoint_index, goal=self._goal,
                               path_target=self._target, done=self._done,
                               stalled=self._stalled, spec=group.spec, parts=_Parts(self, group))
        s = group.select
        return Observation(t=self.t, dt=self.dt, index=group.rows, names=group.names,
                           x=x[s], y=y[s], theta=theta[s], v=v[s], w=w[s],
                           waypoint=self._waypoint[s], waypoint_index=self._waypoint_index[s],
                           goal=self._goal[s], path_target=self._target[s],
                           done=self._done[s], stalled=self._stalled[s], spec=group.spec,
                           parts=_Parts(self, group))

    # -- the lazy parts ------------------------------------------------------------------
    def velocity(self) -> tuple[FloatArray, FloatArray]:
        """Every robot's velocity (vx, vy), world frame, m/s (heading and lateral speed)."""
        if self._velocity is None:
            world = self.world
            c, s = np.cos(world.theta), np.sin(world.theta)
            v, lat = world.v, world.lateral_speed
            self._velocity = (v * c - lat * s, v * s + lat * c)
        return self._velocity

    def positions(self) -> tuple[FloatArray, FloatArray]:
        """Every robot's (x, y) at the start of this period, m."""
        return self._state[0], self._state[1]

    def contacts(self, group: GroupView) -> ContactsSeen:
        """The last step's contacts of ``group``'s robots, both sides of robot pairs."""
        c = self.world.contacts
        if c.a.size == 0:
            return ContactsSeen.empty()
        local = group.local
        la = local[c.a]
        robot_b = c.b >= 0
        lb = np.where(robot_b, local[np.where(robot_b, c.b, 0)], -1)
        from_a, from_b = la >= 0, lb >= 0
        robot = np.concatenate((la[from_a], lb[from_b]))
        other = np.concatenate((c.b[from_a], c.a[from_b]))
        impulse = np.concatenate((c.impulse[from_a], c.impulse[from_b]))
        order = np.argsort(robot, kind="stable")
        return ContactsSeen(robot[order], other[order], impulse[order])

    def distances(self, obs: Observation) -> tuple[FloatArray, FloatArray]:
        """``(distance_to_waypoint, distance_to_goal)`` (m) of the observed robots."""
        to_waypoint = np.hypot(obs.waypoint[:, 0] - obs.x, obs.waypoint[:, 1] - obs.y)
        rest = self._remaining[obs.index, obs.waypoint_index]
        return to_waypoint, to_waypoint + rest


class _Parts:
    """The lazy fields of one group's observation (see Observation)."""

    __slots__ = ("builder", "group")

    def __init__(self, builder: ObservationBuilder, group: GroupView) -> None:
        self.builder = builder
        self.group = group

    def build(self, name: str, obs: Observation) -> object:
        builder, group = self.builder, self.group
        if name in ("distance_to_waypoint", "distance_to_goal"):
            to_waypoint, to_goal = builder.distances(obs)
            obs._cache["distance_to_waypoint"] = to_waypoint
            obs._cache["distance_to_goal"] = to_goal
            return to_waypoint if name == "distance_to_waypoint" else to_goal
        if name == "contacts":
            return builder.contacts(group)
        sensor = builder.sensors.get(name)
        return None if sensor is None else sensor.observe(group, obs, builder)

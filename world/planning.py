"""Shortest paths for round robots among the arena's obstacles and walls.

A robot of radius r that keeps a clearance c is a point that keeps ``margin = r + c`` m away
from every obstacle and wall: its free space is the arena rectangle shrunk by the margin,
minus every obstacle grown by it. Each grown obstacle is replaced by a convex polygon that
contains it (:func:`~robotarena.world.planning_geometry.inflated_outline`: circles and
rounded corners circumscribed, at most 0.33 % longer along the arcs a path wraps), and the
shortest path is found on the *reduced visibility graph*: the polygons' corners that lie
in the free space, joined where the straight segment between them stays out of every
polygon and is tangent to both polygons at its ends. Segment tests are vectorised numpy
(Cyrus-Beck clipping against all polygons at once); all-pairs shortest paths between the
corners come from :func:`scipy.sparse.csgraph.shortest_path`, once for all robots that share
a margin; each robot then joins its start and its goal to the corners it sees.

A start may lie inside a grown obstacle (closer than the margin, as robots that start
beside a shelf do): its first leg then only moves away from that obstacle. A goal must keep
the margin to every obstacle and wall, else :class:`PlanningError`.

Units: m; world frame (origin at the arena's lower-left corner, x right, y up).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

from robotarena.control._arrays import BoolArray, FloatArray, IntArray
from robotarena.world.obstacles import Obstacle
from robotarena.world.planning_geometry import (
    TOLERANCE,
    half_planes,
    inflated_outline,
    nearest_on_core,
    obstacle_core,
    outline_boxes,
    point_core_distance,
    points_inside,
    segment_core_distance,
    segments_through,
)

__all__ = ["PlanningError", "blocked_segments", "inflated_outline", "plan_shortest"]

_CROSS_TOLERANCE = 1e-12
"""Tolerance on cross products (m^2) of the tangency test."""
_CHUNK = 1 << 22
"""Elements per temporary array in the vectorised steps (bounds the memory)."""


class PlanningError(ValueError):
    """No path for robot ``index``: its ``reason`` is ``"inside an obstacle"``, ``"outside
    the arena"`` or ``"unreachable"``; the message says which point and why."""

    def __init__(self, index: int, reason: str, message: str) -> None:
        super().__init__(message)
        self.index = index
        self.reason = reason


@dataclass(frozen=True)
class _Graph:
    """The corners of one margin's grown obstacles and the shortest paths between them."""

    nodes: FloatArray  # (V, 2) corner positions, m
    around: FloatArray  # (V, 2, 2) the previous and next corner of the same outline
    owner: IntArray  # (V,) the obstacle whose outline each corner is on
    normals: FloatArray  # (M, K, 2) the outlines' half-planes
    offsets: FloatArray  # (M, K)
    boxes: FloatArray  # (M, 4) their bounding boxes
    distance: FloatArray  # (V, V) shortest distances, m (inf: not connected)
    previous: IntArray  # (V, V) predecessor matrix of scipy's shortest_path


def _as_points(value: ArrayLike, name: str) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 2 or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (N, 2) points in m, got shape {array.shape}")
    return array


def plan_shortest(size: tuple[float, float], obstacles: Sequence[Obstacle], starts: ArrayLike,
                  goals: ArrayLike, margin: ArrayLike) -> list[FloatArray]:
    """The shortest collision-free path of each robot from its start to its goal.

    Args:
        size: the arena's (width, height), m.
        obstacles: its static obstacles.
        starts, goals: (N, 2) positions, m, world frame.
        margin: (N,) the distance each robot's centre keeps from obstacles and walls (its
            radius plus its clearance), m.

    Returns:
        For each robot, its waypoints (P, 2), m, without the start, ending at the goal.

    Raises:
        PlanningError: for the first robot (by index) whose start or goal is inside an
            obstacle (the goal: closer than the margin), outside the arena (the goal: closer
            than the margin to a wall), or whose goal cannot be reached.
    """
    start, goal = _as_points(starts, "starts"), _as_points(goals, "goals")
    margins = np.broadcast_to(np.asarray(margin, dtype=np.float64), (len(start),))
    if len(goal) != len(start) or not np.all(np.isfinite(margins)) or np.any(margins < 0):
        raise ValueError("starts, goals and margin must describe the same robots, margins >= 0")
    width, height = float(size[0]), float(size[1])
    cores = [obstacle_core(o) for o in obstacles]
    _check_endpoints((width, height), cores, start, goal, margins)
    paths: list[FloatArray | None] = [None] * len(start)
    for value in dict.fromkeys(margins.tolist()):
        rows = np.flatnonzero(margins == value)
        graph = _build_graph((width, height), obstacles, cores, float(value))
        for row, path in zip(rows.tolist(), _plan_group(graph, cores, start[rows], goal[rows]),
                             strict=True):
            paths[row] = path
    out: list[FloatArray] = []
    for row, path in enumerate(paths):  # the error names the lowest index
        if path is None:
            raise PlanningError(row, "unreachable", (
                f"robot {row}: the goal ({goal[row, 0]:g}, {goal[row, 1]:g}) cannot be reached "
                f"from its start keeping {margins[row]:g} m from obstacles and walls"))
        out.append(path)
    return out


def _check_endpoints(size: tuple[float, float], cores: list[tuple[FloatArray, float]],
                     start: FloatArray, goal: FloatArray, margin: FloatArray) -> None:
    """Raise :class:`PlanningError` for the first robot whose start or goal is not allowed."""
    width, height = size
    start_gap = np.full(len(start), np.inf)
    goal_gap = np.full(len(goal), np.inf)  # surface distance minus margin, m
    goal_obstacle = np.full(len(goal), -1)
    start_obstacle = np.full(len(start), -1)
    for m, (hull, radius) in enumerate(cores):
        s = point_core_distance(start, hull) - radius
        g = point_core_distance(goal, hull) - radius - margin
        start_obstacle = np.where(s < start_gap, m, start_obstacle)
        goal_obstacle = np.where(g < goal_gap, m, goal_obstacle)
        start_gap, goal_gap = np.minimum(start_gap, s), np.minimum(goal_gap, g)
    for i in range(len(start)):
        (sx, sy), (gx, gy), r = start[i], goal[i], margin[i]
        if not (0.0 <= sx <= width and 0.0 <= sy <= height):
            raise PlanningError(i, "outside the arena", (
                f"robot {i}: the start ({sx:g}, {sy:g}) is outside the {width:g} x {height:g} m "
                "arena"))
        if start_gap[i] <= TOLERANCE:
            raise PlanningError(i, "inside an obstacle", (
                f"robot {i}: the start ({sx:g}, {sy:g}) is inside obstacle[{start_obstacle[i]}]"))
        if not (r - TOLERANCE <= gx <= width - r + TOLERANCE
                and r - TOLERANCE <= gy <= height - r + TOLERANCE):
            raise PlanningError(i, "outside the arena", (
                f"robot {i}: the goal ({gx:g}, {gy:g}) is not inside the {width:g} x {height:g} "
                f"m arena by the margin of {r:g} m (radius plus clearance)"))
        if goal_gap[i] < -TOLERANCE:
            raise PlanningError(i, "inside an obstacle", (
                f"robot {i}: the goal ({gx:g}, {gy:g}) is inside obstacle[{goal_obstacle[i]}] "
                f"grown by the margin of {r:g} m (radius plus clearance)"))


def _build_graph(size: tuple[float, float], obstacles: Sequence[Obstacle],
                 cores: list[tuple[FloatArray, float]], margin: float) -> _Graph:
    """The reduced visibility graph of the corners of every grown obstacle."""
    outlines = [inflated_outline(o, margin) for o in obstacles]
    if not outlines:
        empty = np.zeros((0, 2))
        return _Graph(empty, np.zeros((0, 2, 2)), np.zeros(0, dtype=np.int64),
                      np.zeros((0, 1, 2)), np.zeros((0, 1)), np.zeros((0, 4)),
                      np.zeros((0, 0)), np.zeros((0, 0), dtype=np.int64))
    normals, offsets = half_planes(outlines)
    boxes = outline_boxes(outlines)
    corners = np.vstack(outlines)
    owner = np.repeat(np.arange(len(outlines)), [len(o) for o in outlines])
    around = np.stack([np.vstack([np.roll(o, 1, axis=0) for o in outlines]),
                       np.vstack([np.roll(o, -1, axis=0) for o in outlines])], axis=1)
    inside = points_inside(corners, normals, offsets)
    inside[np.arange(len(corners)), owner] = False
    width, height = size
    lo = margin - TOLERANCE
    in_arena = ((corners[:, 0] >= lo) & (corners[:, 0] <= width - lo)
                & (corners[:, 1] >= lo) & (corners[:, 1] <= height - lo))
    keep = in_arena & ~inside.any(axis=1)
    nodes, around, owner = corners[keep], around[keep], owner[keep]
    v = len(nodes)
    i, j = np.triu_indices(v, 1)
    tangent = _tangent(nodes[i], nodes[j], around[j]) & _tangent(nodes[j], nodes[i], around[i])
    i, j = i[tangent], j[tangent]
    clear = ~segments_through(nodes[i], nodes[j], normals, offsets, boxes).any(axis=1)
    i, j = i[clear], j[clear]
    length = np.maximum(np.hypot(*(nodes[j] - nodes[i]).T), 1e-12)
    matrix = csr_matrix((length, (i, j)), shape=(v, v))
    distance, previous = shortest_path(matrix, method="D", directed=False,
                                       return_predecessors=True)
    return _Graph(nodes, around, owner, normals, offsets, boxes, distance,
                  previous.astype(np.int64))


def _tangent(a: FloatArray, v: FloatArray, around: FloatArray) -> BoolArray:
    """Whether each segment a -> v ((P, 2)) is tangent at v to v's outline, whose corners
    before and after v are ``around`` (P, 2, 2): both lie on one side of the line."""
    dx, dy = (v - a).T
    side = (dx[:, None] * (around[..., 1] - v[:, None, 1])
            - dy[:, None] * (around[..., 0] - v[:, None, 0]))
    left, right = side > _CROSS_TOLERANCE, side < -_CROSS_TOLERANCE
    return np.asarray(~(left.any(axis=1) & right.any(axis=1)))


def _plan_group(graph: _Graph, cores: list[tuple[FloatArray, float]], start: FloatArray,
                goal: FloatArray) -> list[FloatArray | None]:
    """Paths for robots sharing the graph's margin (None where the goal is unreachable)."""
    s_escape = _escapes(graph, cores, start)
    g_escape = _escapes(graph, cores, goal)
    direct = _clear(graph, start, goal, s_escape, g_escape)
    v, n = len(graph.nodes), len(start)
    if v:
        s_cost = _costs_to_nodes(graph, start, s_escape)
        g_cost = _costs_to_nodes(graph, goal, g_escape)
    paths: list[FloatArray | None] = []
    step = max(1, _CHUNK // max(1, v * v))
    best_i = np.zeros(n, dtype=np.int64)
    best_j = np.zeros(n, dtype=np.int64)
    total = np.full(n, np.inf)
    for lo in range(0, n if v else 0, step):
        via = s_cost[lo:lo + step, :, None] + graph.distance[None]  # (b, V, V)
        arg_i = np.argmin(via, axis=1)  # the best first corner for each last corner
        first = np.take_along_axis(via, arg_i[:, None, :], axis=1)[:, 0, :]
        whole = first + g_cost[lo:lo + step]
        arg_j = np.argmin(whole, axis=1)
        rows = np.arange(len(arg_j))
        best_j[lo:lo + step], best_i[lo:lo + step] = arg_j, arg_i[rows, arg_j]
        total[lo:lo + step] = whole[rows, arg_j]
    for k in range(n):
        if direct[k]:
            paths.append(goal[k:k + 1].copy())
        elif np.isfinite(total[k]):
            paths.append(_waypoints(graph, start[k], goal[k], int(best_i[k]), int(best_j[k])))
        else:
            paths.append(None)
    return paths


def _waypoints(graph: _Graph, start: FloatArray, goal: FloatArray, first: int,
               last: int) -> FloatArray:
    """The corners from ``first`` to ``last`` then the goal, without repeated points."""
    chain = [last]
    while chain[-1] != first:
        chain.append(int(graph.previous[first, chain[-1]]))
    points = [graph.nodes[c] for c in reversed(chain)] + [goal]
    out: list[FloatArray] = []
    previous = start
    for p in points:
        if not np.array_equal(p, previous):
            out.append(p)
            previous = p
    if not out:
        out.append(goal)
    return np.array(out, dtype=np.float64)


@dataclass(frozen=True)
class _Escape:
    """Per endpoint (P,): the outlines it lies inside (P, M) and, for each, the direction
    (P, M, 2) from the obstacle's nearest point to it (a leg must not go against it)."""

    inside: BoolArray
    away: FloatArray


def _escapes(graph: _Graph, cores: list[tuple[FloatArray, float]], points: FloatArray
             ) -> _Escape:
    if not cores:
        return _Escape(np.zeros((len(points), 0), dtype=bool), np.zeros((len(points), 0, 2)))
    inside = points_inside(points, graph.normals, graph.offsets)
    away = np.zeros(inside.shape + (2,))
    for p, m in np.argwhere(inside).tolist():
        away[p, m] = points[p] - nearest_on_core(points[p], cores[m][0])
    return _Escape(inside, away)


def _clear(graph: _Graph, a: FloatArray, b: FloatArray, ea: _Escape, eb: _Escape) -> BoolArray:
    """Whether each segment a -> b ((P, 2)) keeps out of every outline; an end inside an
    outline (its :class:`_Escape`) may leave it, moving away from that obstacle."""
    if graph.normals.shape[0] == 0:
        return np.ones(len(a), dtype=bool)
    through = segments_through(a, b, graph.normals, graph.offsets, graph.boxes)
    d = b - a
    bad_a = np.einsum("pd,pmd->pm", d, ea.away) < -TOLERANCE * TOLERANCE
    bad_b = np.einsum("pd,pmd->pm", -d, eb.away) < -TOLERANCE * TOLERANCE
    escaping = ea.inside | eb.inside
    blocked = np.where(escaping, (ea.inside & bad_a) | (eb.inside & bad_b), through)
    return np.asarray(~blocked.any(axis=1))


def _costs_to_nodes(graph: _Graph, points: FloatArray, escape: _Escape) -> FloatArray:
    """(P, V) length of the clear segment from each point to each corner, tangent to the
    corner's outline unless the point lies inside that outline (inf: no such segment)."""
    p, v = len(points), len(graph.nodes)
    a = np.repeat(points, v, axis=0)
    b = np.tile(graph.nodes, (p, 1))
    around = np.tile(graph.around, (p, 1, 1))
    e = _Escape(np.repeat(escape.inside, v, axis=0), np.repeat(escape.away, v, axis=0))
    none = _Escape(np.zeros_like(e.inside), np.zeros_like(e.away))
    own = e.inside[np.arange(p * v), np.tile(graph.owner, p)]
    ok = (_tangent(a, b, around) | own) & _clear(graph, a, b, e, none)
    length = np.hypot(*(b - a).T)
    return np.where(ok, length, np.inf).reshape(p, v)


def blocked_segments(size: tuple[float, float], obstacles: Sequence[Obstacle],
                     points: ArrayLike, margin: float) -> list[tuple[int, int | None]]:
    """The segments of a polyline that come closer than ``margin`` m to an obstacle or wall.

    Args:
        size: the arena's (width, height), m.
        obstacles: its static obstacles.
        points: (P, 2) the start then the waypoints, m, world frame.
        margin: the distance the robot's centre keeps (its radius, plus any clearance), m.

    Returns:
        ``(segment, obstacle)`` for each segment ``points[segment] -> points[segment + 1]``
        and each obstacle it passes through grown by the margin (exact shapes, not the
        planner's polygons), ``None`` for the walls; by segment, then obstacle, walls last.
    """
    pts = _as_points(points, "points")
    a, b = pts[:-1], pts[1:]
    hits = np.zeros((len(a), len(obstacles) + 1), dtype=bool)
    for m, obstacle in enumerate(obstacles):
        hull, radius = obstacle_core(obstacle)
        hits[:, m] = segment_core_distance(a, b, hull) < radius + margin - TOLERANCE
    width, height = float(size[0]), float(size[1])
    lo = margin - TOLERANCE
    outside = ((pts[:, 0] < lo) | (pts[:, 0] > width - lo) | (pts[:, 1] < lo)
               | (pts[:, 1] > height - lo))
    hits[:, -1] = outside[:-1] | outside[1:]
    return [(int(s), None if int(m) == len(obstacles) else int(m)) for s, m in np.argwhere(hits)]

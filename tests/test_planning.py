"""The planner: collision-free against the engine's shapes, near the true shortest path
(an independent shapely + networkx visibility-graph oracle), clear errors, deterministic."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pymunk
import pytest
import shapely
from shapely.geometry import LineString, Point
from shapely.geometry import Polygon as ShapelyPolygon
from shapely.geometry import box as shapely_box
from shapely.ops import unary_union

from robotarena.world.arena import Arena
from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment
from robotarena.world.planning import (
    PlanningError,
    blocked_segments,
    inflated_outline,
    plan_shortest,
)
from robotarena.world.planning_geometry import ARC_PIECES

ORACLE_QUAD_SEGS = 8
"""shapely's buffer: 32 chords per full turn, vertices on the arc (inscribed)."""


def _shapely_obstacle(obstacle: Obstacle, grow: float) -> shapely.Geometry:
    if isinstance(obstacle, Circle):
        return Point(obstacle.center).buffer(obstacle.radius + grow, quad_segs=ORACLE_QUAD_SEGS)
    if isinstance(obstacle, Segment):
        return LineString([obstacle.a, obstacle.b]).buffer(obstacle.radius + grow,
                                                           quad_segs=ORACLE_QUAD_SEGS)
    hull = ShapelyPolygon(obstacle.vertices()).convex_hull
    return hull.buffer(grow, quad_segs=ORACLE_QUAD_SEGS) if grow > 0 else hull


def _free_space(size: tuple[float, float], obstacles: list[Obstacle],
                margin: float) -> shapely.Geometry:
    room = shapely_box(margin, margin, size[0] - margin, size[1] - margin)
    if not obstacles:
        return room
    return room.difference(unary_union([_shapely_obstacle(o, margin) for o in obstacles]))


def _oracle_length(size: tuple[float, float], obstacles: list[Obstacle], start: np.ndarray,
                   goal: np.ndarray, margin: float) -> float:
    """Shortest path length on the full visibility graph of shapely's free space (inf when
    the goal cannot be reached), Dijkstra by networkx."""
    free = _free_space(size, obstacles, margin)
    polygons = list(getattr(free, "geoms", [free]))
    corners = [start, goal]
    for polygon in polygons:
        for ring in [polygon.exterior, *polygon.interiors]:
            corners.extend(np.asarray(ring.coords)[:-1])
    nodes = np.array(corners)
    i, j = np.triu_indices(len(nodes), 1)
    lines = shapely.linestrings(np.stack([nodes[i], nodes[j]], axis=1))
    region = free.buffer(1e-7)
    shapely.prepare(region)
    ok = shapely.covers(region, lines)
    graph = nx.Graph()
    graph.add_nodes_from(range(len(nodes)))
    for a, b in zip(i[ok].tolist(), j[ok].tolist(), strict=True):
        graph.add_edge(a, b, weight=float(np.hypot(*(nodes[a] - nodes[b]))))
    try:
        return float(nx.dijkstra_path_length(graph, 0, 1))
    except nx.NetworkXNoPath:
        return math.inf


def _length(start: np.ndarray, path: np.ndarray) -> float:
    pts = np.vstack([start, path])
    return float(np.hypot(*np.diff(pts, axis=0).T).sum())


def _engine_hits(size: tuple[float, float], obstacles: list[Obstacle], start: np.ndarray,
                 path: np.ndarray, margin: float) -> list[tuple[int, str]]:
    """The segments the engine finds within ``margin`` of a wall or obstacle shape: pymunk
    sweeps a disc of that radius along each leg, in an Arena of the same obstacles."""
    arena = Arena(size, obstacles, [], np.zeros((0, 3)))
    pts = np.vstack([start, path])
    hits = []
    for k in range(len(pts) - 1):
        found = arena.space.segment_query(tuple(pts[k]), tuple(pts[k + 1]),
                                          margin * (1 - 1e-6), pymunk.ShapeFilter())
        hits.extend((k, type(q.shape).__name__) for q in found)
    return hits


def _random_obstacle(rng: np.random.Generator, size: tuple[float, float]) -> Obstacle:
    center = (float(rng.uniform(1.0, size[0] - 1.0)), float(rng.uniform(0.8, size[1] - 0.8)))
    kind = rng.integers(4)
    if kind == 0:
        return Box(center, (float(rng.uniform(0.2, 1.6)), float(rng.uniform(0.2, 1.6))),
                   float(rng.uniform(0, math.pi)))
    if kind == 1:
        return Circle(center, float(rng.uniform(0.15, 0.6)))
    if kind == 2:
        angles = np.sort(rng.uniform(0, 2 * math.pi, 6))
        r = rng.uniform(0.2, 0.7, 6)
        return Polygon(tuple((center[0] + float(q * math.cos(a)),
                              center[1] + float(q * math.sin(a)))
                             for a, q in zip(angles, r, strict=True)))
    half = rng.uniform(0.3, 1.2)
    angle = rng.uniform(0, math.pi)
    dx, dy = half * math.cos(angle), half * math.sin(angle)
    return Segment((center[0] - dx, center[1] - dy), (center[0] + dx, center[1] + dy),
                   float(rng.uniform(0.01, 0.1)))


def _free_point(rng: np.random.Generator, size: tuple[float, float],
                obstacles: list[Obstacle], margin: float,
                x: tuple[float, float] | None = None) -> np.ndarray:
    """A point at least ``margin`` + 1 cm from every obstacle and wall, x in ``x``."""
    free = _free_space(size, obstacles, margin + 0.01)
    lo, hi = x if x is not None else (0.0, size[0])
    while True:
        p = rng.uniform((lo, 0.0), (hi, size[1]))
        if free.contains(Point(p)):
            return p


@pytest.mark.parametrize("seed", range(12))
def test_random_fields_plan_clear_paths_within_two_percent_of_the_oracle(seed: int) -> None:
    rng = np.random.default_rng(seed)
    size = (8.0, 6.0)
    obstacles = [_random_obstacle(rng, size) for _ in range(int(rng.integers(3, 8)))]
    margin = float(rng.uniform(0.1, 0.3))
    # from the left third to the right third, across the field
    starts = np.array([_free_point(rng, size, obstacles, margin, (0.0, 2.5)) for _ in range(4)])
    goals = np.array([_free_point(rng, size, obstacles, margin, (5.5, 8.0)) for _ in range(4)])
    oracle = [_oracle_length(size, obstacles, s, g, margin) for s, g in zip(starts, goals,
                                                                             strict=True)]
    reachable = [k for k in range(4) if math.isfinite(oracle[k])]
    for k in range(4):
        if k not in reachable:
            with pytest.raises(PlanningError) as info:
                plan_shortest(size, obstacles, starts[k:k + 1], goals[k:k + 1], [margin])
            assert info.value.reason == "unreachable" and info.value.index == 0
    rows = np.array(reachable, dtype=int)
    paths = plan_shortest(size, obstacles, starts[rows], goals[rows], np.full(len(rows), margin))
    for k, path in zip(reachable, paths, strict=True):
        assert np.array_equal(path[-1], goals[k])
        assert _engine_hits(size, obstacles, starts[k], path, margin) == []
        assert blocked_segments(size, obstacles, np.vstack([starts[k], path]), margin) == []
        length = _length(starts[k], path)
        assert oracle[k] - 1e-6 <= length <= 1.02 * oracle[k], (k, length, oracle[k])


def test_the_goal_behind_a_box_goes_round_it_by_the_shortest_way() -> None:
    size, box = (6.0, 4.0), Box((3.0, 2.0), (0.4, 2.4))
    start, goal = np.array([[1.0, 2.0]]), np.array([[5.0, 2.0]])
    (path,) = plan_shortest(size, [box], start, goal, [0.2])
    assert blocked_segments(size, [box], np.vstack([start, [[5.0, 2.0]]]), 0.2) == [(0, 0)]
    assert _engine_hits(size, [box], start[0], path, 0.2) == []
    # round a corner of the box grown by 0.2 m: two tangents and a quarter-turn arc
    reach = math.hypot(1.8, 1.2)  # from the start to the centre of the corner's arc
    tangent = math.sqrt(reach**2 - 0.2**2)
    turn = math.atan2(1.2, 1.8) + math.asin(0.2 / reach)
    exact = 2 * tangent + 0.4 + 2 * 0.2 * turn
    assert exact <= _length(start[0], path) <= exact * 1.0034


def test_outlines_contain_the_grown_shape_and_keep_close_to_it() -> None:
    piece = 2 * math.pi / ARC_PIECES
    cores = {Circle((1.0, 1.0), 0.3): (Point(1.0, 1.0), 0.3),
             Segment((0.0, 0.0), (1.0, 1.0), 0.05): (LineString([(0, 0), (1, 1)]), 0.05),
             Box((2.0, 2.0), (1.0, 0.5), 0.3): (_shapely_obstacle(Box((2.0, 2.0), (1.0, 0.5),
                                                                      0.3), 0.0), 0.0)}
    for obstacle, (core, radius) in cores.items():
        grown = radius + 0.2
        outline = inflated_outline(obstacle, 0.2)
        polygon = ShapelyPolygon(outline)
        assert polygon.is_valid and polygon.exterior.is_ccw and polygon.covers(core)
        # no edge enters the exact grown shape, so the convex outline contains it
        edges = [LineString([outline[k], outline[(k + 1) % len(outline)]])
                 for k in range(len(outline))]
        assert min(e.distance(core) for e in edges) >= grown - 1e-9
        assert max(Point(p).distance(core) for p in outline) <= grown / math.cos(piece / 2) + 1e-9


def test_bad_goals_raise_with_the_robot_and_the_reason() -> None:
    size, box = (6.0, 4.0), Box((3.0, 2.0), (0.4, 2.4))
    starts = np.array([[1.0, 2.0], [1.0, 1.0], [1.0, 3.0]])
    cases = {
        (3.0, 2.0): "inside an obstacle",
        (3.3, 2.0): "inside an obstacle",  # 0.1 m from the box: within the margin
        (5.9, 2.0): "outside the arena",  # 0.1 m from the wall
        (7.0, 2.0): "outside the arena",
    }
    for bad, reason in cases.items():
        goals = np.array([[5.0, 2.0], bad, [2.0, 1.0]])
        with pytest.raises(PlanningError) as info:
            plan_shortest(size, [box], starts, goals, [0.2, 0.2, 0.2])
        assert (info.value.index, info.value.reason) == (1, reason)
        assert "robot 1" in str(info.value)
    wall = Box((3.0, 2.0), (0.4, 4.0))  # spans the arena from wall to wall
    with pytest.raises(PlanningError) as info:
        plan_shortest(size, [wall], starts, np.array([[2.0, 1.0], [2.0, 2.0], [5.0, 3.0]]),
                      [0.2, 0.2, 0.2])
    assert (info.value.index, info.value.reason) == (2, "unreachable")
    with pytest.raises(PlanningError) as info:
        plan_shortest(size, [box], np.array([[3.0, 2.0]]), np.array([[5.0, 2.0]]), [0.2])
    assert (info.value.index, info.value.reason) == (0, "inside an obstacle")
    assert "start" in str(info.value)


def test_a_start_within_the_margin_first_moves_away_from_the_obstacle() -> None:
    size, box = (6.0, 4.0), Box((3.0, 2.0), (0.4, 2.4))
    start = np.array([[2.75, 2.0]])  # 0.05 m from the box's face, margin 0.2 m
    (path,) = plan_shortest(size, [box], start, np.array([[5.0, 2.0]]), [0.2])
    assert path[0, 0] <= 2.75 + 1e-12  # the first leg does not approach the face
    assert _engine_hits(size, [box], path[0], path[1:], 0.2) == []
    assert [s for s, _ in blocked_segments(size, [box], np.vstack([start, path]), 0.2)] == [0]


def test_a_goal_in_sight_is_reached_straight() -> None:
    (path,) = plan_shortest((6.0, 4.0), [Circle((3.0, 3.0), 0.5)], np.array([[1.0, 1.0]]),
                            np.array([[5.0, 1.0]]), [0.2])
    assert np.array_equal(path, [[5.0, 1.0]])


def test_planning_is_deterministic_and_each_robot_plans_as_if_alone() -> None:
    rng = np.random.default_rng(7)
    size = (8.0, 6.0)
    obstacles = [_random_obstacle(rng, size) for _ in range(6)]
    starts = np.array([_free_point(rng, size, obstacles, 0.3) for _ in range(6)])
    goals = np.array([_free_point(rng, size, obstacles, 0.3) for _ in range(6)])
    margins = np.array([0.1, 0.2, 0.1, 0.3, 0.2, 0.1])
    try:
        first = plan_shortest(size, obstacles, starts, goals, margins)
    except PlanningError as exc:  # pragma: no cover - the seed is chosen to be reachable
        pytest.fail(str(exc))
    again = plan_shortest(size, obstacles, starts, goals, margins)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    for k in range(6):
        (alone,) = plan_shortest(size, obstacles, starts[k:k + 1], goals[k:k + 1], margins[k:k + 1])
        assert np.array_equal(alone, first[k])


def test_blocked_segments_names_segments_obstacles_and_walls() -> None:
    size = (6.0, 4.0)
    obstacles: list[Obstacle] = [Circle((2.0, 2.0), 0.3), Box((4.0, 2.0), (0.4, 0.4))]
    points = np.array([[1.0, 2.0], [5.0, 2.0], [5.0, 3.9], [1.0, 2.5]])
    assert blocked_segments(size, obstacles, points, 0.2) == [(0, 0), (0, 1), (1, None),
                                                              (2, None)]
    # a leg that passes exactly at the margin is clear
    assert blocked_segments(size, obstacles, np.array([[1.0, 2.5], [3.0, 2.5]]), 0.2) == []


def test_overlapping_obstacles_and_one_against_a_wall_are_gone_round() -> None:
    """An L of two overlapping boxes and a box against the lower wall: no way between the
    box and the wall, no corner inside the other box of the L; as long as the oracle."""
    size = (8.0, 6.0)
    obstacles: list[Obstacle] = [Box((3.0, 3.0), (0.3, 3.0)), Box((3.6, 4.35), (1.5, 0.3)),
                                 Box((5.5, 1.0), (0.3, 2.0))]
    starts = np.array([[1.0, 3.0], [4.5, 0.5], [2.0, 5.5]])
    goals = np.array([[4.0, 3.0], [7.0, 0.5], [4.0, 5.5]])
    paths = plan_shortest(size, obstacles, starts, goals, np.full(3, 0.2))
    for k, path in enumerate(paths):
        assert _engine_hits(size, obstacles, starts[k], path, 0.2) == []
        oracle = _oracle_length(size, obstacles, starts[k], goals[k], 0.2)
        assert oracle - 1e-6 <= _length(starts[k], path) <= 1.02 * oracle
    assert paths[1][:, 1].max() > 2.0  # over the box, not under it


def test_many_robots_in_the_warehouse_plan_clear_paths() -> None:
    from robotarena.scenarios.bench.tasks import warehouse_task

    size, obstacles, starts, goals, margin = warehouse_task(40, seed=3)
    paths = plan_shortest(size, obstacles, starts, goals, np.full(40, margin))
    for start, path in zip(starts, paths, strict=True):
        assert _engine_hits(size, obstacles, start, path, margin) == []

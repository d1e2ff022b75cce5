"""Path segments that pass through an obstacle or a wall: a warning of ``validate`` and ``run``.

A robot of radius r on the straight segment between two of its waypoints (its start first)
sweeps a band of half-width r; where that band overlaps an obstacle or leaves the arena the
robot will be blocked (and, after ``stall_timeout``, stalled). The test is vectorised over
every segment of every robot at once, one obstacle at a time, on the obstacles' exact
shapes (:mod:`robotarena.world.planning_geometry`). Planned paths (``task: {kind: goal}``,
``plan: shortest``) keep clear by construction and custom controllers with a lidar may
steer round what they see: neither is judged; each warning suggests a planned goal task.
Positions in m, world frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robotarena.scenarios.checking.checks import MAX_REPORTED, Problem
from robotarena.scenarios.checking.robot_errors import robots_text
from robotarena.scenarios.parts.components import ArenaConfig
from robotarena.scenarios.parts.resolve import Placed


def _judged(p: Placed) -> bool:
    """Robots on straight segments that they cannot see around: not planned paths, and
    not robots with a lidar (their controller may steer round what it sees)."""
    task = p.robot.task
    sees = p.robot.control.mode == "custom" and p.robot.sensors.lidar is not None
    return bool(p.robot.path) and not sees and (task.kind == "path" or task.plan == "none")


def blocked_paths(placed: Sequence[Placed], origins: Sequence[tuple[str, bool]],
                  arena: ArenaConfig) -> list[Problem]:
    """One warning per robot whose path has a segment through an obstacle or a wall grown
    by its radius, naming the robot, the segment and what it crosses (at most
    MAX_REPORTED, then a count)."""
    chosen = [k for k, p in enumerate(placed) if _judged(p)]
    if not chosen:
        return []
    from robotarena.world.planning_geometry import (
        TOLERANCE,
        obstacle_core,
        segment_core_distance,
    )

    owner, index, a_list, b_list, margin = [], [], [], [], []
    for k in chosen:
        robot = placed[k].robot
        pts = [robot.start[:2], *robot.path]
        for j in range(len(pts) - 1):
            owner.append(k)
            index.append(j)
            a_list.append(pts[j])
            b_list.append(pts[j + 1])
            margin.append(robot.radius)
    a, b = np.array(a_list, dtype=float), np.array(b_list, dtype=float)
    r = np.array(margin)
    width, height = arena.size
    lo = r - TOLERANCE
    outside = ((np.minimum(a[:, 0], b[:, 0]) < lo) | (np.maximum(a[:, 0], b[:, 0]) > width - lo)
               | (np.minimum(a[:, 1], b[:, 1]) < lo) | (np.maximum(a[:, 1], b[:, 1]) > height - lo))
    crossed: dict[int, tuple[int, str]] = {}  # robot -> (first blocked segment, what)
    for m, obstacle in enumerate(arena.shapes()):
        hull, radius = obstacle_core(obstacle)
        hits = segment_core_distance(a, b, hull) < radius + r - TOLERANCE
        for s in np.flatnonzero(hits).tolist():
            first = crossed.get(owner[s])
            if first is None or index[s] < first[0]:
                crossed[owner[s]] = (index[s], f"arena.obstacles[{m}] ({obstacle.kind})")
    for s in np.flatnonzero(outside).tolist():
        if owner[s] not in crossed or index[s] < crossed[owner[s]][0]:
            crossed[owner[s]] = (index[s], "a wall")
    return _warnings(placed, origins, crossed)


def _warnings(placed: Sequence[Placed], origins: Sequence[tuple[str, bool]],
              crossed: dict[int, tuple[int, str]]) -> list[Problem]:
    out = []
    for k in sorted(crossed)[:MAX_REPORTED]:
        segment, what = crossed[k]
        robot = placed[k].robot
        entry, group = origins[k]
        field = f"{entry}.goals" if group else f"{entry}.path[{segment}]"
        start = "its start" if segment == 0 else f"waypoint {segment - 1}"
        fix = ("plan: shortest" if robot.task.kind == "goal"
               else "task: {kind: goal, goal: [x, y]} to plan a path around it")
        out.append(Problem(field, f"robot {robot.name!r}: segment {segment} (from {start} to "
                           f"waypoint {segment}) passes through {what} for a robot of radius "
                           f"{robot.radius:g} m: it will be blocked there; use {fix}"))
    if len(crossed) > MAX_REPORTED:
        rest = [placed[k].robot.name for k in sorted(crossed)[MAX_REPORTED:]]
        out.append(Problem("...", f"and {robots_text(rest)} with path segments through "
                           "obstacles or walls"))
    return out

"""The bounds of a whole scenario that protect memory: a lidar's range beyond its robot's
body, and the run's memory estimate (robots, neighbour slots, lidar rays) against what the
machine gives a process (:mod:`robotarena.scenarios.limits` holds the
numbers). Checked with the other cross-checks, before anything is built."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from robotarena.scenarios.checking.checks import Problem
from robotarena.scenarios.limits import machine_memory_bytes, memory_problem
from robotarena.scenarios.parts.resolve import Placed


def check_budget(placed: Sequence[Placed], entries: Sequence[Any],
                 available: int | None = None) -> list[Problem]:
    """Problems with a lidar whose range ends inside its robot and with a run too large
    for ``available`` bytes (default: what
    :func:`~robotarena.scenarios.limits.machine_memory_bytes` finds). A neighbour sensor's
    ``k`` above the robot count is legal (the rows past the other robots are NaN, and
    ``--set defaults.sensors.neighbours={k: 8}`` fits every scenario); its (N, k) arrays
    count in the estimate at the k written."""
    problems = _short_lidars(placed, entries)
    slots = rays = 0
    for p in placed:
        sensors = p.robot.sensors
        if sensors.neighbours is not None:
            slots += int(sensors.neighbours.k)
        if sensors.lidar is not None:
            rays += int(sensors.lidar.rays)
    too_big = memory_problem(len(placed), slots, rays, available if available is not None
                             else machine_memory_bytes())
    if too_big is not None:
        problems.append(Problem("robots", too_big))
    return problems


def _short_lidars(placed: Sequence[Placed], entries: Sequence[Any]) -> list[Problem]:
    """A lidar whose range ends inside its own robot (it sits at the centre and never sees
    its own body) sees nothing; one problem where the range was written, naming its first
    such robot."""
    seen: dict[str, Problem] = {}
    for p in placed:
        lidar = p.robot.sensors.lidar
        if lidar is None or lidar.range > p.robot.radius:
            continue
        own = getattr(entries[int(p.source[len("robots["):-1])], "sensors", None)
        written = own is not None and own.lidar is not None and (
            "range" in own.lidar.model_fields_set)
        where = f"{p.source}.sensors.lidar.range" if written else "defaults.sensors.lidar.range"
        seen.setdefault(where, Problem(where, (
            f"{lidar.range:g} m does not reach past robot {p.robot.name!r}'s own radius "
            f"({p.robot.radius:g} m): the lidar sits at the centre and would see nothing; "
            "allowed: range > radius")))
    return list(seen.values())

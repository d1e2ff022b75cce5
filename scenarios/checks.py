"""Physical cross-checks of a scenario once its robots are resolved.

Each check returns :class:`Problem` records (field path + message); the schema turns a
non-empty list into one validation error with a line per problem.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robotarena.scenarios.components import ArenaConfig, GroupEntry, RobotEntry
from robotarena.scenarios.geometry import (
    disks_outside_arena,
    disks_overlap_obstacle,
    overlapping_pairs,
)
from robotarena.scenarios.resolve import Placed

MAX_REPORTED = 25
"""At most this many problems of one kind are listed; the rest are counted."""

RESERVED_NAMES = frozenset({"wall"})
"""Names that events.csv uses for things other than robots."""


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a scenario: where (``robots[2].start``) and what."""

    path: str
    message: str


class CrossCheckError(ValueError):
    """Raised by the schema when cross-checks fail; carries every problem."""

    def __init__(self, problems: Sequence[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(f"{p.path}: {p.message}" for p in self.problems))


def _fmt(values: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in values) + ")"


def _capped(problems: list[Problem], kind: str) -> list[Problem]:
    if len(problems) <= MAX_REPORTED:
        return problems
    rest = len(problems) - MAX_REPORTED
    return [*problems[:MAX_REPORTED], Problem("...", f"and {rest} more {kind}")]


def _where(placed: Placed, field: str, entries: Sequence[RobotEntry | GroupEntry]) -> str:
    """``robots[0].start`` for a plain entry; ``robots[2]`` for a group member."""
    index = int(placed.source[len("robots[") : -1])
    if isinstance(entries[index], GroupEntry):
        return placed.source
    return f"{placed.source}.{field}" if field else placed.source


def check_timing(
    dt: float, control_dt: float | None, duration: float, record_rate: float
) -> list[Problem]:
    """control_dt an integer multiple of dt, duration and record period not below dt."""
    problems = []
    if control_dt is not None:
        ratio = control_dt / dt
        k = round(ratio)
        if k < 1 or abs(ratio - k) > 1e-9 * max(1.0, ratio):
            lower, upper = max(1, math.floor(ratio)) * dt, max(1, math.ceil(ratio)) * dt
            problems.append(
                Problem(
                    "control_dt",
                    f"{control_dt:g} s is not a positive integer multiple of dt = {dt:g} s; "
                    f"allowed: k*dt with k = 1, 2, ... (e.g. {lower:g} or {upper:g})",
                )
            )
    if duration < dt:
        problems.append(Problem("duration", f"{duration:g} s is shorter than dt = {dt:g} s"))
    if record_rate * dt > 1.0 + 1e-9:
        problems.append(
            Problem(
                "record.rate",
                f"{record_rate:g} Hz is faster than the simulation step (1/dt = {1 / dt:g} Hz); "
                f"allowed: 0 < rate <= {1 / dt:g}",
            )
        )
    return problems


def check_robots(
    placed: list[Placed],
    entries: Sequence[RobotEntry | GroupEntry],
    arena: ArenaConfig,
    dt: float,
) -> list[Problem]:
    """Names, friction-update stability, starts and waypoints against walls and obstacles."""
    problems: list[Problem] = []
    problems += _check_names(placed, entries)
    problems += _check_stability(placed, dt)
    problems += _check_starts(placed, entries, arena)
    problems += _check_waypoints(placed, entries, arena)
    return problems


def _check_names(placed: list[Placed], entries: Sequence[RobotEntry | GroupEntry]) -> list[Problem]:
    problems = []
    seen: dict[str, str] = {}
    for p in placed:
        name = p.robot.name
        where = _where(p, "name", entries)
        if name in RESERVED_NAMES:
            problems.append(Problem(where, f"robot name {name!r} is reserved; choose another name"))
        if name in seen:
            problems.append(
                Problem(where, f"robot name {name!r} is already used by {seen[name]}; names must "
                               "be unique")
            )
        else:
            seen[name] = where
    return _capped(problems, "duplicate names")


def _check_stability(placed: list[Placed], dt: float) -> list[Problem]:
    problems = []
    checked: set[str] = set()
    for p in placed:
        if p.source in checked:  # a group's members share their parameters
            continue
        checked.add(p.source)
        problems += [Problem(p.source, text) for text in p.robot.spec().stability_problems(dt)]
    return problems


def _check_starts(
    placed: list[Placed], entries: Sequence[RobotEntry | GroupEntry], arena: ArenaConfig
) -> list[Problem]:
    if not placed:
        return []
    x = np.array([p.robot.start[0] for p in placed])
    y = np.array([p.robot.start[1] for p in placed])
    r = np.array([p.robot.radius for p in placed])
    w, h = arena.size
    outside = []
    for i in np.flatnonzero(disks_outside_arena(x, y, r, arena.size)).tolist():
        p = placed[i]
        outside.append(
            Problem(
                _where(p, "start", entries),
                f"robot {p.robot.name!r} at {_fmt(p.robot.start[:2])} with radius "
                f"{p.robot.radius:g} is not fully inside the {w:g} x {h:g} m arena; allowed: "
                f"{r[i]:g} <= x <= {w - r[i]:g} and {r[i]:g} <= y <= {h - r[i]:g}",
            )
        )
    blocked = []
    for k, obstacle in enumerate(arena.obstacles):
        for i in np.flatnonzero(disks_overlap_obstacle(x, y, r, obstacle)).tolist():
            p = placed[i]
            blocked.append(
                Problem(
                    _where(p, "start", entries),
                    f"robot {p.robot.name!r} at {_fmt(p.robot.start[:2])} with radius "
                    f"{p.robot.radius:g} overlaps arena.obstacles[{k}] ({obstacle.type})",
                )
            )
    crowded = []
    for i, j, d in overlapping_pairs(x, y, r):
        a, b = placed[i], placed[j]
        crowded.append(
            Problem(
                _where(b, "start", entries),
                f"robots {a.robot.name!r} at {_fmt(a.robot.start[:2])} and {b.robot.name!r} at "
                f"{_fmt(b.robot.start[:2])} overlap at the start: centre distance {d:.4g} m < "
                f"sum of radii {r[i] + r[j]:.4g} m",
            )
        )
    return (
        _capped(outside, "robots outside the arena")
        + _capped(blocked, "robots on obstacles")
        + _capped(crowded, "overlapping robots")
    )


def _check_waypoints(
    placed: list[Placed], entries: Sequence[RobotEntry | GroupEntry], arena: ArenaConfig
) -> list[Problem]:
    owners = [(p, k) for p in placed for k in range(len(p.robot.path))]
    if not owners:
        return []
    pts = np.array([p.robot.path[k] for p, k in owners], dtype=float)
    r = np.array([p.robot.radius for p, _ in owners])
    x, y = pts[:, 0], pts[:, 1]
    w, h = arena.size

    def where(i: int) -> tuple[str, str]:
        p, k = owners[i]
        index = int(p.source[len("robots[") : -1])
        if isinstance(entries[index], GroupEntry):
            return f"{p.source}.goals", f"waypoint {k} of robot {p.robot.name!r}"
        return f"{p.source}.path[{k}]", f"waypoint of robot {p.robot.name!r}"

    outside = []
    for i in np.flatnonzero(disks_outside_arena(x, y, r, arena.size)).tolist():
        path, what = where(i)
        outside.append(
            Problem(
                path,
                f"{what} {_fmt(pts[i])} is outside the {w:g} x {h:g} m arena for a robot of "
                f"radius {r[i]:g}; allowed: {r[i]:g} <= x <= {w - r[i]:g} and "
                f"{r[i]:g} <= y <= {h - r[i]:g}",
            )
        )
    blocked = []
    for k, obstacle in enumerate(arena.obstacles):
        for i in np.flatnonzero(disks_overlap_obstacle(x, y, r, obstacle)).tolist():
            path, what = where(i)
            blocked.append(
                Problem(
                    path,
                    f"{what} {_fmt(pts[i])} cannot be reached: a robot of radius {r[i]:g} there "
                    f"overlaps arena.obstacles[{k}] ({obstacle.type})",
                )
            )
    return _capped(outside, "waypoints outside the arena") + _capped(
        blocked, "waypoints on obstacles"
    )

"""Physical cross-checks of a scenario once its robots are resolved.

Each check returns :class:`Problem` records (field path + message); the schema turns a
non-empty list into one validation error with a line per problem.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robotarena.scenarios.checking.geometry import (
    disks_outside_arena,
    disks_overlap_obstacle,
    overlapping_pairs,
)
from robotarena.scenarios.checking.robot_errors import robots_text, stability_groups
from robotarena.scenarios.limits import MAX_ROBOTS, MAX_SCAN_RAYS, steps_problem
from robotarena.scenarios.parts.components import ArenaConfig, GroupEntry, RobotEntry
from robotarena.scenarios.parts.resolve import Placed

if TYPE_CHECKING:
    from robotarena.scenarios.parts.components import RenderConfig, RobotDefaults
    from robotarena.scenarios.parts.control_config import LidarConfig, SensorsConfig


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


def _allowed_centres(r: float, w: float, h: float) -> str:
    """Where the centre of a disk of radius ``r`` may be in a w x h arena, or why nowhere."""
    if 2.0 * r > min(w, h):
        side = "width" if 2.0 * r > w else "height"
        return (f"a robot of radius {r:g} m (diameter {2.0 * r:g} m) does not fit: the arena's "
                f"{side} is {w if side == 'width' else h:g} m; allowed: radius <= "
                f"{min(w, h) / 2.0:g} m in this arena")
    return f"allowed: {r:g} <= x <= {w - r:g} and {r:g} <= y <= {h - r:g}"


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


def robot_count_problem(entries: object) -> Problem | None:
    """A Problem when the raw ``robots`` list holds more than MAX_ROBOTS robots, else None.

    Works on the unvalidated data (a group counts as its ``count``), so a group of 10^7
    robots is refused before anything is expanded or validated one by one.
    """
    if not isinstance(entries, list):
        return None
    total = 0
    for entry in entries:
        count = entry.get("count", 1) if isinstance(entry, dict) and "group" in entry else 1
        total += count if isinstance(count, int) and count > 1 else 1
    if total <= MAX_ROBOTS:
        return None
    return Problem("robots", f"{total:,} robots (group members counted) is too many; allowed: "
                             f"at most {MAX_ROBOTS:,} robots in one scenario")


def check_timing(
    dt: float, control_dt: float | None, duration: float, record_rate: float
) -> list[Problem]:
    """control_dt an integer multiple of dt and at most the duration, duration and record
    period not below dt."""
    problems = []
    if control_dt is not None and control_dt > duration:
        problems.append(Problem("control_dt", f"{control_dt:g} s is longer than the duration "
                                f"({duration:g} s): no robot would ever be controlled; "
                                f"allowed: dt <= control_dt <= duration"))
    elif control_dt is not None:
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
    too_long = steps_problem(duration, dt)
    if too_long is not None:
        problems.append(Problem("duration", too_long))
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
    """One problem per distinct reason, naming every entry and robot it holds for."""
    firsts: dict[str, int] = {}  # one robot per entry: a group's members share parameters
    for i, p in enumerate(placed):
        firsts.setdefault(p.source, i)
    sources = list(firsts)
    specs = [placed[firsts[source]].robot.spec() for source in sources]
    problems = []
    for members, reason in stability_groups(specs, dt):
        chosen = {sources[k] for k in members}
        names = [p.robot.name for p in placed if p.source in chosen]
        problems.append(Problem(_entry_list([sources[k] for k in members]),
                                f"{robots_text(names)}: {reason}"))
    return problems


def _entry_list(sources: Sequence[str]) -> str:
    """``robots[0..11]`` for a run of entries, ``robots[0..3], robots[7]`` otherwise."""
    indices = [int(s[len("robots[") : -1]) for s in sources]
    runs: list[list[int]] = []
    for i in indices:
        if runs and i == runs[-1][-1] + 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    return ", ".join(f"robots[{r[0]}]" if len(r) == 1 else f"robots[{r[0]}..{r[-1]}]"
                     for r in runs)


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
                f"{p.robot.radius:g} is not fully inside the {w:g} x {h:g} m arena; "
                f"{_allowed_centres(float(r[i]), w, h)}",
            )
        )
    blocked = []
    for k, obstacle in enumerate(arena.shapes()):
        for i in np.flatnonzero(disks_overlap_obstacle(x, y, r, obstacle)).tolist():
            p = placed[i]
            blocked.append(
                Problem(
                    _where(p, "start", entries),
                    f"robot {p.robot.name!r} at {_fmt(p.robot.start[:2])} with radius "
                    f"{p.robot.radius:g} overlaps arena.obstacles[{k}] ({obstacle.kind})",
                )
            )
    crowded = []
    pairs, found, complete = overlapping_pairs(x, y, r, MAX_REPORTED)
    for i, j, d in pairs:
        a, b = placed[i], placed[j]
        crowded.append(
            Problem(
                _where(b, "start", entries),
                f"robots {a.robot.name!r} at {_fmt(a.robot.start[:2])} and {b.robot.name!r} at "
                f"{_fmt(b.robot.start[:2])} overlap at the start: centre distance {d:.4g} m < "
                f"sum of radii {r[i] + r[j]:.4g} m",
            )
        )
    if not complete:
        more = f"at least {found - len(pairs)}" if found > len(pairs) else "possibly"
        crowded.append(Problem("...", f"and {more} more overlapping robots (the check stops "
                                      f"once {MAX_REPORTED} overlapping pairs are found)"))
    elif found > len(pairs):
        crowded.append(Problem("...", f"and {found - len(pairs)} more overlapping robots"))
    return (
        _capped(outside, "robots outside the arena")
        + _capped(blocked, "robots on obstacles")
        + crowded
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
        if p.robot.task.kind == "goal" and k == len(p.robot.path) - 1:
            entry = entries[index]
            goals = isinstance(entry, GroupEntry) and entry.goals is not None
            own = entry.task is not None and "goal" in entry.task.model_fields_set
            field = "goals" if goals else "task.goal" if own else ""
            return (f"{p.source}.{field}" if field else "defaults.task.goal",
                    f"goal of robot {p.robot.name!r}")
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
                f"radius {r[i]:g}; {_allowed_centres(float(r[i]), w, h)}",
            )
        )
    blocked = []
    for k, obstacle in enumerate(arena.shapes()):
        for i in np.flatnonzero(disks_overlap_obstacle(x, y, r, obstacle)).tolist():
            path, what = where(i)
            blocked.append(
                Problem(
                    path,
                    f"{what} {_fmt(pts[i])} cannot be reached: a robot of radius {r[i]:g} there "
                    f"overlaps arena.obstacles[{k}] ({obstacle.kind})",
                )
            )
    return _capped(outside, "waypoints outside the arena") + _capped(
        blocked, "waypoints on obstacles"
    )


def check_sensors(placed: list[Placed], defaults: RobotDefaults,
                  entries: Sequence[RobotEntry | GroupEntry], control_period: float,
                  record_sensors: bool, render: RenderConfig) -> list[Problem]:
    """Sensor rates not above the control rate (a sensor is read at control ticks);
    min_range below range once merged; at most MAX_SCAN_RAYS lidar rays over all robots;
    the lidars of one custom controller's robots of one model (its scan is one (N, R)
    array); frames that draw sensors drawing recorded ones."""
    problems: list[Problem] = []
    control_rate = 1.0 / control_period
    sections: list[tuple[str, SensorsConfig | None]] = [("defaults", defaults.sensors)]
    sections += [(f"robots[{i}]", e.sensors) for i, e in enumerate(entries)]
    for where, sensors in sections:
        for kind in ("lidar", "odometry"):
            config = None if sensors is None else getattr(sensors, kind)
            rate = None if config is None else config.rate
            if rate is not None and rate > control_rate * (1.0 + 1e-9):
                problems.append(Problem(
                    f"{where}.sensors.{kind}.rate",
                    f"{rate:g} Hz is above the control rate ({control_rate:g} Hz, one tick "
                    f"every {control_period:g} s): sensors are read at control ticks; "
                    f"allowed: up to {control_rate:g} Hz, or leave rate out for every tick"))
    lidars = [p.robot.sensors.lidar for p in placed]
    inverted: dict[str, tuple[float, float]] = {}  # min_range from one section, range another
    for p, c in zip(placed, lidars, strict=True):
        if c is not None and c.min_range >= c.range:
            inverted.setdefault(p.source, (c.min_range, c.range))
    problems += [Problem(f"{where}.sensors.lidar.min_range", (
        f"{low:g} m (inherited or set) is not below range ({reach:g} m) once the robot's "
        f"sensors.lidar is merged with defaults.sensors.lidar; allowed: min_range < range"))
        for where, (low, reach) in inverted.items()]
    total = sum(int(c.rays) for c in lidars if c is not None)
    if total > MAX_SCAN_RAYS:
        problems.append(Problem("robots", (
            f"the robots' lidars have {total} rays together, more than the limit of "
            f"{MAX_SCAN_RAYS} (a scan of all of them must fit in memory); allowed: at most "
            f"{MAX_SCAN_RAYS} rays over all robots (fewer rays or fewer robots with a lidar)")))
    groups: dict[tuple[str, str], list[Placed]] = {}
    for p in placed:
        ctl = p.robot.control
        if ctl.mode == "custom":
            key = (str(ctl.controller), json.dumps(ctl.params, sort_keys=True, default=repr))
            groups.setdefault(key, []).append(p)
    for (controller, _), members in groups.items():
        carriers = [p for p in members if p.robot.sensors.lidar is not None]
        models = Counter(_lidar_model(p.robot.sensors.lidar) for p in carriers)
        if len(models) > 1:
            # the lidar most of them share is the rule; name the first robot off it
            common = models.most_common(1)[0][0]
            like = next(p for p in carriers if _lidar_model(p.robot.sensors.lidar) == common)
            odd = next(p for p in carriers if _lidar_model(p.robot.sensors.lidar) != common)
            others = models[common] - 1
            problems.append(Problem(
                f"{odd.source}.sensors.lidar",
                f"robots driven by one controller ({controller}) see one scan array, so their "
                f"lidars need the same rays and fov (robots without one get NaN rows); robot "
                f"{odd.robot.name!r} has {_describe(_lidar_model(odd.robot.sensors.lidar))} "
                f"but {like.robot.name!r}"
                + (f" (and {others} more)" if others else "")
                + f" has {_describe(common)}"))
    if (render.lidar or render.odometry) and not record_sensors:
        drawn = "render.lidar" if render.lidar else "render.odometry"
        problems.append(Problem(drawn, "frames draw the recorded sensors: set record: "
                                       "{sensors: true} too"))
    return problems


def _lidar_model(config: LidarConfig | None) -> tuple[int, float] | None:
    return None if config is None else (int(config.rays), float(config.fov))


def _describe(model: tuple[int, float] | None) -> str:
    return "no lidar" if model is None else f"{model[0]} rays over {model[1]:g} rad"


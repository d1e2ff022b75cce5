"""Legal but suspicious setups: what ``robotarena validate`` and ``run`` warn about.

A scenario can pass every check and still not do what its author meant. Each warning here
is certain from the numbers alone (no simulation) and cheap for 50,000 robots (arrays, a
k-d tree, no loop over pairs):

- two robots whose final goals (or a goal and a robot that holds its start) are closer
  than the sum of their radii: both cannot stand there, so one stalls or is pushed (free
  robots have no final goal);
- a path segment that passes through an obstacle or a wall grown by the robot's radius
  (:mod:`~robotarena.scenarios.checking.crossings`): the robot will be blocked there;
- a path longer than the robot can drive in ``duration`` at its mode's ``v_max``: it times
  out (custom controllers set their own speeds and are not judged);
- ``record.rate`` above the control rate: the recorded commands repeat between updates.

Each warning is a :class:`~robotarena.scenarios.checking.checks.Problem` (field path + message);
a warning that holds for many robots is said once with their list.
"""

from __future__ import annotations

import numpy as np

from robotarena.scenarios.checking.checks import MAX_REPORTED, Problem
from robotarena.scenarios.checking.crossings import blocked_paths
from robotarena.scenarios.checking.geometry import overlapping_pairs
from robotarena.scenarios.checking.robot_errors import robots_text
from robotarena.scenarios.parts.resolve import Placed
from robotarena.scenarios.schema import Scenario

RATE_TOLERANCE = 1e-9
"""Relative slack when comparing the record rate with the control rate (typed-in digits)."""


def scenario_warnings(scenario: Scenario) -> list[Problem]:
    """Every warning about ``scenario``, in a fixed order (goals, blocked segments,
    durations, record rate)."""
    placed = scenario._placed()
    return [*_shared_goals(placed, scenario.robot_origins()),
            *blocked_paths(placed, scenario.robot_origins(), scenario.arena),
            *_too_short(placed, scenario.duration), *_record_rate(scenario)]


def warning_lines(scenario: Scenario) -> list[str]:
    """``warning: <where>: <what>``, one line per warning, for the command line."""
    label = scenario.source[1] if scenario.source is not None else scenario.name
    return [f"warning: {label} {w.path}: {w.message}" for w in scenario_warnings(scenario)]


def _goal_path(origin: tuple[str, bool]) -> str:
    """Where a robot's final goal is written: its last waypoint or its group's ``goals``."""
    entry, group = origin
    return f"{entry}.goals" if group else f"{entry}.path[-1]"


def _shared_goals(placed: list[Placed], origins: list[tuple[str, bool]]) -> list[Problem]:
    """Robots whose resting places overlap: the final waypoint, or the start of a robot
    with no path (it holds there). Two such disks closer than r1 + r2 cannot both fit."""
    kept = [k for k, p in enumerate(placed) if p.robot.task.kind != "free"]
    if len(kept) < len(placed):  # free robots have no resting place
        placed, origins = [placed[k] for k in kept], [origins[k] for k in kept]
    if len(placed) < 2:
        return []
    rest = np.array([p.robot.path[-1] if p.robot.path else p.robot.start[:2] for p in placed],
                    dtype=float)
    r = np.array([p.robot.radius for p in placed])
    pairs, found, complete = overlapping_pairs(rest[:, 0], rest[:, 1], r, MAX_REPORTED)
    out = []
    for i, j, d in pairs:
        a, b = placed[i], placed[j]
        if not (a.robot.path or b.robot.path):
            continue  # two robots holding overlapping starts: an error of its own
        if a.robot.path and b.robot.path:
            what = "share a final goal"
        else:
            mover, holder = (a, b) if a.robot.path else (b, a)
            what = f"share a resting place ({holder.robot.name!r} has no path and holds its start"
            what += f", where {mover.robot.name!r} ends)"
        out.append(Problem(
            _goal_path(origins[j] if b.robot.path else origins[i]),
            f"robots {a.robot.name!r} and {b.robot.name!r} {what}: their final positions "
            f"({rest[i, 0]:.6g}, {rest[i, 1]:.6g}) and ({rest[j, 0]:.6g}, {rest[j, 1]:.6g}) "
            f"are {d:.4g} m apart, less than the sum of radii {r[i] + r[j]:.4g} m, so both "
            "cannot stand there: one will stall (or push the other)"))
    if found > len(pairs) or not complete:
        more = f"{found - len(pairs)}" if complete else "possibly more"
        out.append(Problem("...", f"and {more} more pairs of robots with shared final goals"))
    return out


def _too_short(placed: list[Placed], duration: float) -> list[Problem]:
    """Robots whose path, driven at their mode's ``v_max`` all the way, outlasts ``duration``."""
    chosen = [(k, p) for k, p in enumerate(placed)
              if p.robot.path and p.robot.control.mode != "custom"]
    if not chosen:
        return []
    counts = np.array([len(p.robot.path) + 1 for _, p in chosen])
    points = np.array([pt for _, p in chosen for pt in (p.robot.start[:2], *p.robot.path)],
                      dtype=float)
    steps = np.hypot(*np.diff(points, axis=0).T)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    # sum each robot's segments: the steps from its start to its last waypoint
    cumulative = np.concatenate([[0.0], np.cumsum(steps)])
    length = cumulative[first + counts - 1] - cumulative[first]
    speed = np.array([_cruise(p) for _, p in chosen])
    reach = np.array([p.robot.control.motion.threshold for _, p in chosen])
    need = np.maximum(length - reach, 0.0) / speed
    late = np.flatnonzero(need > duration)
    if late.size == 0:
        return []
    worst = int(late[np.argmax(need[late])])
    names = [chosen[int(i)][1].robot.name for i in late]
    w = chosen[worst][1]
    key = "speed_profile.v_max" if w.robot.control.mode == "speed_profile" else "motion.v_max"
    drive = (f"{length[worst]:.4g} m to drive at control.{key} = {speed[worst]:g} m/s, at "
             f"least {need[worst]:.4g} s")
    if len(names) == 1:
        text = (f"is too short for robot {names[0]!r} to reach its last waypoint even at full "
                f"speed: it has {drive}, so it will time out")
    else:
        text = (f"is too short for {robots_text(names)} to reach their last waypoints even at "
                f"full speed, so they will time out: the farthest, {w.robot.name!r}, has {drive}")
    return [Problem("duration", f"{duration:g} s {text}")]


def _cruise(p: Placed) -> float:
    """The fastest a built-in mode drives the robot toward its waypoints, m/s."""
    control = p.robot.control
    return control.speed_profile.v_max if control.mode == "speed_profile" else control.motion.v_max


def _record_rate(scenario: Scenario) -> list[Problem]:
    control_rate = 1.0 / scenario.control_period
    rate = scenario.record.rate
    if rate <= control_rate * (1.0 + RATE_TOLERANCE):
        return []
    return [Problem(
        "record.rate",
        f"{rate:g} Hz is above the control rate (1 / control_dt = {control_rate:g} Hz): "
        f"the recorded commands repeat between control updates; a rate up to "
        f"{control_rate:g} Hz records each update once")]

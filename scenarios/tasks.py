"""Each robot's task made concrete at load time: goals given, paths planned, misuse named.

After the groups are expanded and the defaults merged (:mod:`~robotarena.scenarios.parts.resolve`),
:func:`apply_tasks` checks every robot's ``task`` against its path and, for ``kind: goal``,
makes the path: the shortest path among the obstacles and walls inflated by the robot's
radius plus ``clearance`` (``plan: shortest``, :func:`robotarena.world.planning.plan_shortest`,
all robots in one call) or straight to the goal (``plan: none``). The path made becomes the
robot's ``path``, so the resolved scenario carries it (a goal task whose path ends at its
goal is such a resolved one: it is kept, not planned again). Positions in m, world frame.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robotarena.scenarios.checking.robot_errors import robots_text
from robotarena.scenarios.parts.components import ArenaConfig, GroupEntry, RobotEntry
from robotarena.scenarios.parts.resolve import Placed

if TYPE_CHECKING:
    from robotarena.scenarios.parts.resolve import ResolvedRobot


Entries = Sequence[RobotEntry | GroupEntry]


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a robot's task: where (``robots[2].task.goal``) and what."""

    path: str
    message: str


def task_field(entries: Entries, source: str, key: str) -> str:
    """Where ``task.<key>`` of a robot from entry ``source`` (``robots[3]``) was written (or
    belongs): the entry itself when it set the key or the task's kind, else ``defaults``."""
    entry = entries[int(source[len("robots["):-1])]
    task = entry.task
    if task is not None and (key in task.model_fields_set or "kind" in task.model_fields_set):
        return f"{source}.task.{key}"
    return f"defaults.task.{key}"


def _fmt(point: Sequence[float]) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in point) + "]"


def _goal_of(p: Placed, entries: Entries) -> tuple[tuple[float, float] | None, Problem | None]:
    """A goal task's goal and whether its given path is kept; or the problem."""
    robot, task = p.robot, p.robot.task
    entry = entries[int(p.source[len("robots["):-1])]
    name = robot.name
    if isinstance(entry, RobotEntry):
        if task.goal is None:
            given = " (a path is waypoints to follow: kind path)" if robot.path else ""
            return None, Problem(task_field(entries, p.source, "goal"),
                                 f"task kind: goal needs a goal, and none is given for robot "
                                 f"{name!r}{given}; give task: {{kind: goal, goal: [x, y]}}")
        if robot.path and tuple(robot.path[-1]) != tuple(task.goal):
            return None, Problem(f"{p.source}.path",
                                 f"robot {name!r} has task kind: goal and a path that does "
                                 f"not end at its goal {_fmt(task.goal)}; leave path out "
                                 "(the planner makes it), or use kind: path to follow the "
                                 "waypoints given")
        return (float(task.goal[0]), float(task.goal[1])), None
    # a group's member: its own goal from the group's goals, or the task's goal
    if task.goal is not None and entry.goals is not None:
        return None, Problem(f"{p.source}.goals",
                             f"group {entry.group!r} has task kind: goal with both goals and "
                             "task.goal; give one (goals: one goal per member)")
    if task.goal is not None:
        return (float(task.goal[0]), float(task.goal[1])), None
    if not robot.path:
        return None, Problem(task_field(entries, p.source, "goal"),
                             f"group {entry.group!r} has task kind: goal but neither goals nor "
                             "task.goal; give goals (one per member) or task.goal")
    end = robot.path[-1]
    return (float(end[0]), float(end[1])), None


def _kind_problem(p: Placed, entries: Entries) -> Problem | None:
    """A path or free task that carries what only another kind uses."""
    robot, task = p.robot, p.robot.task
    if task.goal is not None:
        return Problem(task_field(entries, p.source, "goal"),
                       f"is only for task kind: goal, not {task.kind!r} (robot "
                       f"{robot.name!r}); set kind: goal to plan a path to it")
    if task.kind == "free" and robot.path:
        entry = entries[int(p.source[len("robots["):-1])]
        field = f"{p.source}.goals" if isinstance(entry, GroupEntry) else f"{p.source}.path"
        return Problem(field, f"task kind: free has no path (robot {robot.name!r}); leave "
                       "the waypoints out, or use kind: path or goal")
    return None


def apply_tasks(placed: list[Placed], entries: Entries, arena: ArenaConfig
                ) -> tuple[list[Placed], list[Problem]]:
    """``placed`` with every goal task's path made and its goal set; and the problems
    (a goal inside an obstacle, outside the arena or unreachable; a kind given keys it does
    not use)."""
    problems: list[Problem] = []
    out = list(placed)
    to_plan: list[tuple[int, tuple[float, float]]] = []
    for i, p in enumerate(placed):
        task = p.robot.task
        if task.kind != "goal":
            problem = _kind_problem(p, entries)
            if problem is not None:
                problems.append(problem)
            continue
        goal, problem = _goal_of(p, entries)
        if problem is not None or goal is None:
            problems.append(problem or Problem(p.source, "no goal"))
            continue
        robot = p.robot
        kept = isinstance(entries[int(p.source[len("robots["):-1])], RobotEntry) and robot.path
        new_task = task if task.goal == goal else task.model_copy(update={"goal": goal})
        path = list(robot.path) if kept else [goal]
        out[i] = Placed(dataclasses.replace(robot, task=new_task, path=path), p.source)
        if not kept and task.plan == "shortest":
            to_plan.append((i, goal))
    if to_plan and not problems:
        problems += _plan(out, to_plan, entries, arena)
    return out, said_once(problems, [p.robot.name for p in placed])


def said_once(problems: list[Problem], names: Sequence[str]) -> list[Problem]:
    """Problems that differ only in the robot they name (one field, ``defaults.task.goal``,
    given to many robots) said once, with the list of those robots."""
    groups: dict[tuple[str, str], list[str]] = {}
    for problem in problems:
        for name in names:
            mark = f"robot {name!r}"
            if mark in problem.message:
                key = (problem.path, problem.message.replace(mark, "{robots}", 1))
                groups.setdefault(key, []).append(name)
                break
        else:
            groups.setdefault((problem.path, problem.message), [])
    return [Problem(path, text.replace("{robots}", robots_text(who)) if who else text)
            for (path, text), who in groups.items()]


def idle_problem(placed: Sequence[Placed]) -> Problem | None:
    """The problem of a scenario whose robots all have nothing to do (path tasks without
    waypoints: each would hold its start, parked), or None."""
    if placed and all(p.robot.task.kind == "path" and not p.robot.path for p in placed):
        return Problem("robots", "no robot has anything to do: every one is a path task "
                       "without waypoints (it would hold its start, parked); give paths, a "
                       "goal (task: {kind: goal, goal: [x, y]}) or task: {kind: free} with a "
                       "controller")
    return None


def _plan(out: list[Placed], to_plan: list[tuple[int, tuple[float, float]]],
          entries: Entries, arena: ArenaConfig) -> list[Problem]:
    """Plan the shortest paths of the robots ``to_plan`` (index, goal) in one call, in
    place in ``out``; the problem of a goal that cannot be reached."""
    from robotarena.world.planning import PlanningError, plan_shortest

    rows = [i for i, _ in to_plan]
    starts = np.array([out[i].robot.start[:2] for i in rows], dtype=np.float64).reshape(-1, 2)
    goals = np.array([g for _, g in to_plan], dtype=np.float64).reshape(-1, 2)
    margin = np.array([out[i].robot.radius + out[i].robot.task.clearance for i in rows])
    obstacles = arena.shapes()
    size = (float(arena.size[0]), float(arena.size[1]))
    try:
        paths = plan_shortest(size, obstacles, starts, goals, margin)
    except PlanningError as exc:
        i = rows[exc.index]
        p = out[i]
        return [Problem(_goal_where(p, entries),
                        f"goal {_fmt(to_plan[exc.index][1])} of robot {p.robot.name!r} is "
                        f"{exc.reason} for a robot of radius {p.robot.radius:g} m with "
                        f"clearance {p.robot.task.clearance:g} m (the planner keeps "
                        f"{margin[exc.index]:g} m from obstacles and walls)")]
    for i, path in zip(rows, paths, strict=True):
        robot = out[i].robot
        points = [(float(x), float(y)) for x, y in np.asarray(path).reshape(-1, 2).tolist()]
        goal = robot.task.goal
        if goal is not None:  # exactly the goal, so the resolved path keeps ending there
            points[-1:] = [(float(goal[0]), float(goal[1]))]
        out[i] = Placed(dataclasses.replace(robot, path=points), out[i].source)
    return []


def _goal_where(p: Placed, entries: Entries) -> str:
    """The field that gave a goal task its goal."""
    entry = entries[int(p.source[len("robots["):-1])]
    if isinstance(entry, GroupEntry) and entry.goals is not None:
        return f"{p.source}.goals"
    return task_field(entries, p.source, "goal")


def is_goal_task(robot: ResolvedRobot) -> bool:
    """True for a robot whose path was made from its task's goal."""
    task = getattr(robot, "task", None)
    return task is not None and task.kind == "goal"

"""What completes a robot besides its last waypoint: its goal, a success rule, its controller.

Once per control period, after the controllers computed, :meth:`Completion.settle` gathers
the robots that are done now, among those still ACTIVE:

- a goal task (``task: {kind: goal}``) on its last segment within ``tolerance`` (m) of
  its goal;
- a controller's ``done`` (one bool per robot, returned with its speed targets or wrench);
- a ``task.success`` function: called with the Observation of the robots that share it
  (world frame, SI units), it returns one bool per robot.

They are completed at once (:meth:`robotarena.control.Path2D.finish`): they hold where their
target is, like a robot at its last waypoint. A scenario whose robots all follow plain path
tasks without success functions has no Completion (None), so its control periods are the
path follower's alone.
"""

from __future__ import annotations

import math
import traceback
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from robotarena.control import Path2D
from robotarena.control._arrays import BoolArray, FloatArray, Numeric
from robotarena.control.contract import RobotSpecs
from robotarena.scenarios.controllers import ControllerSetupError, load_function
from robotarena.scenarios.run.observe import GroupView, ObservationBuilder, group_view

if TYPE_CHECKING:
    from robotarena.scenarios.parts.resolve import ResolvedRobot



MAX_NAMED = 5
"""Robots named in a message before the rest are counted."""


class TaskError(RuntimeError):
    """A success function or a controller's ``done`` failed during a run: it raised, or
    returned something that is not one bool per robot."""


def robots_named(names: Sequence[str]) -> str:
    """``robot 'a'`` / ``robots 'a', 'b' and 3 more``."""
    shown = ", ".join(repr(n) for n in names[:MAX_NAMED])
    more = len(names) - MAX_NAMED
    return f"robot{'s' if len(names) > 1 else ''} {shown}" + (f" and {more} more"
                                                               if more > 0 else "")


def bools(value: object, m: int, what: str) -> BoolArray:
    """``value`` as an (m,) bool array; TaskError (naming ``what``) unless it is one bool
    per robot (numpy bools or Python bools; numbers are not bools)."""
    try:
        arr = np.asarray(value)
    except Exception:  # noqa: BLE001 - any object may come back
        raise TaskError(f"{what} returned {type(value).__name__}, not one bool per "
                          "robot") from None
    if arr.dtype != np.bool_ or arr.shape != (m,):
        shown = f"{arr.dtype} of shape {arr.shape}"
        raise TaskError(f"{what} returned {shown}; expected bool of shape ({m},), one "
                          "bool per robot")
    return arr


def task_kind(robot: ResolvedRobot) -> str:
    """A resolved robot's task kind (``path`` for one without a task)."""
    task = getattr(robot, "task", None)
    return "path" if task is None else str(task.kind)


def stall_rule(robot: ResolvedRobot) -> tuple[float, float]:
    """A robot's stall rule: (timeout s, progress distance m); an infinite timeout is none
    (free robots and ``task: {stall: null}``); keys the task leaves out come from
    ``control.stall_timeout`` and ``control.progress_distance``."""
    ctl, task = robot.control, getattr(robot, "task", None)
    stall = None if task is None else task.stall
    if task is not None and (stall is None or task.kind == "free"):
        return math.inf, float(ctl.progress_distance)
    timeout = ctl.stall_timeout if stall is None or stall.timeout is None else stall.timeout
    progress = (ctl.progress_distance if stall is None or stall.progress_distance is None
                else stall.progress_distance)
    return float(timeout), float(progress)


def _neighbour_sensor(robot: ResolvedRobot) -> tuple[int, float] | None:
    sensors = getattr(robot, "sensors", None)
    seen = None if sensors is None else sensors.neighbours
    return None if seen is None else (int(seen.k), float(seen.range))


def _where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    return f" at {frames[-1].filename}:{frames[-1].lineno}" if frames else ""


class _Success:
    """One success function and the robots that share it."""

    def __init__(self, spec: str, fn: Callable[[Any], object], view: GroupView) -> None:
        self.spec, self.fn, self.view = spec, fn, view
        self.label = f"success function {spec} ({robots_named(view.names)})"

    def __call__(self, builder: ObservationBuilder) -> BoolArray:
        obs = builder.observation(self.view)
        try:
            out = self.fn(obs)
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # SystemExit too: a success rule cannot end the run
            raise TaskError(f"{self.label} raised {type(exc).__name__}{_where(exc)}: "
                              f"{exc}") from exc
        return bools(out, self.view.rows.shape[0], self.label)


class Completion:
    """Goals within tolerance, success functions and controllers' ``done`` of N robots."""

    def __init__(self, robots: Sequence[Any], specs: RobotSpecs, path: Path2D,
                 sources: Mapping[str, str] | None = None, trust: bool | None = None) -> None:
        self.n = n = len(robots)
        self.path = path
        tasks = [r.task for r in robots]
        goal = np.array([t.kind == "goal" for t in tasks], dtype=bool)
        self.goal_rows = np.flatnonzero(goal)
        self.goal_xy = np.array([tasks[i].goal for i in self.goal_rows.tolist()],
                                dtype=np.float64).reshape(-1, 2)
        self.tolerance = np.array([tasks[i].tolerance for i in self.goal_rows.tolist()])
        self.last = np.array([len(robots[i].path) - 1 for i in self.goal_rows.tolist()],
                             dtype=np.int64)
        names = [r.name for r in robots]
        sensed = [_neighbour_sensor(r) for r in robots]  # a success rule sees what they do
        shared: dict[str, list[int]] = {}
        for i, t in enumerate(tasks):
            if t.success is not None:
                shared.setdefault(t.success, []).append(i)
        self.success: list[_Success] = []
        for spec, rows in shared.items():
            try:
                fn = load_function(spec, sources, trust=trust)
            except ControllerSetupError as exc:
                raise ValueError(f"robot {names[rows[0]]!r}: task.success: {exc.message}"
                                 ) from None
            view = group_view(rows, n, names, specs, sensed)
            self.success.append(_Success(spec, fn, view))

    @staticmethod
    def needed(robots: Sequence[Any]) -> bool:
        """True when some robot's task is not a plain path task without a success rule
        (only then does a run need a Completion)."""
        tasks = [getattr(r, "task", None) for r in robots]
        return any(t is not None and (t.kind != "path" or t.success is not None)
                   for t in tasks)

    def settle(self, builder: ObservationBuilder, done: BoolArray | None, xt: Numeric,
               yt: Numeric, x: FloatArray, y: FloatArray) -> bool:
        """Complete the ACTIVE robots that are done now (see the module docstring), which
        hold their targets ``xt``, ``yt`` (m); robots at ``x``, ``y`` (m). True when any
        was completed (the observations' statuses are refreshed then)."""
        path = self.path
        mask = np.zeros(self.n, dtype=bool) if done is None else done.copy()
        rows = self.goal_rows
        if rows.size:
            on_last = path.waypoint_index[rows] >= self.last
            gap = np.hypot(x[rows] - self.goal_xy[:, 0], y[rows] - self.goal_xy[:, 1])
            mask[rows] |= on_last & (gap < self.tolerance)
        for rule in self.success:
            mask[rule.view.rows] |= rule(builder)
        newly = path.finish(mask, np.asarray(xt, dtype=np.float64),
                            np.asarray(yt, dtype=np.float64))
        if newly.any():
            builder.refresh_status()
            return True
        return False

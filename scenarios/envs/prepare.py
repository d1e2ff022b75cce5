"""A scenario made ready for learning: which robots are agents, their goals, their actions.

:class:`Prepared` takes any scenario (built-in name, YAML path, mapping or loaded
:class:`~robotarena.scenarios.schema.Scenario`) and rewrites its agents' entries once:

- ``control: {mode: custom, controller: robotarena-agent}``: one controller group drives
  every agent and returns the actions set from outside (:mod:`.slot`);
- ``task: {kind: goal, goal: G, tolerance: T, plan: none}``, ``path: [G]``: the agent's goal
  G is its goal task's goal, else the final waypoint of its path (with ``randomize``, a
  point drawn per episode); T is the task's tolerance unless ``tolerance`` is given. The
  run's completion rule then marks the agent ``completed`` exactly when the environment
  counts a success (the robot's centre within T m of G at a control period); a task's
  ``success`` function, if any, still completes it too;
- ``task.stall: null`` unless stalls terminate (``terminate_on_stall``), so a slow policy
  is never frozen by the stall detector.

Every episode is then a scenario of its own (:meth:`Prepared.episode`: new starts and
goals when randomized, the seed drawn from the environment's RNG), validated like a file
and recorded as such with ``record_to``. Units SI (m, s, rad, N, N m), world frame.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from robotarena.control._arrays import FloatArray
from robotarena.scenarios.envs.sampling import sample_starts_goals
from robotarena.scenarios.loader import load_scenario, scenario_from_dict
from robotarena.scenarios.schema import ResolvedRobot, Scenario

AGENT_CONTROLLER = "robotarena-agent"
"""The controller name the agents' entries carry while an environment drives them."""
ACTIONS = ("speed", "wrench")
DEFAULT_TOLERANCE = 0.05
"""Goal tolerance, m: the robot's centre this close to its goal is a success."""
MIN_GOAL_DISTANCE = 0.5
"""With ``randomize``: a goal is drawn at least this far from its start, m."""
CLEARANCE = 0.05
"""With ``randomize``: free space kept around each start and goal beyond the radius, m."""
SEED_RANGE = 2**31 - 1


def load_any(scenario: str | Path | Mapping[str, Any] | Scenario,
             overrides: Mapping[str, Any] | None = None) -> Scenario:
    """A loaded scenario from a built-in name, a path, a mapping or a Scenario, with
    ``overrides`` (``{"dt": 0.01}``, as for ``--set``) applied."""
    if isinstance(scenario, Scenario):
        if overrides:
            from robotarena.scenarios.loader import with_overrides

            return with_overrides(scenario, dict(overrides))
        return scenario
    return load_scenario(scenario, dict(overrides or {}))


def pick_agents(names: Sequence[str], agents: Sequence[str | int] | None) -> list[int]:
    """Indices (scenario order) of the robots named or numbered in ``agents`` (None: all).
    ValueError naming the unknown robot and the robots there are."""
    if agents is None:
        return list(range(len(names)))
    if isinstance(agents, str | int):
        agents = [agents]
    picked: list[int] = []
    for item in agents:
        if isinstance(item, bool) or not isinstance(item, str | int):
            raise ValueError(f"agent {item!r} is not a robot name or index")
        if isinstance(item, int):
            if not 0 <= item < len(names):
                raise ValueError(f"agent index {item} is out of range: the scenario has "
                                 f"{len(names)} robots (0 to {len(names) - 1})")
            index = item
        elif item in names:
            index = names.index(item)
        else:
            shown = ", ".join(repr(n) for n in names[:10])
            more = " ..." if len(names) > 10 else ""
            raise ValueError(f"unknown agent {item!r}; the scenario's robots are "
                             f"{shown}{more}")
        if index in picked:
            raise ValueError(f"agent {names[index]!r} is named twice")
        picked.append(index)
    if not picked:
        raise ValueError("agents is empty; name at least one robot")
    return sorted(picked)


def task_goal(robot: ResolvedRobot) -> tuple[tuple[float, float] | None, float]:
    """A resolved robot's goal (m; None when it has none) and goal tolerance (m): its goal
    task's, else its path's last waypoint with the default tolerance."""
    task = getattr(robot, "task", None)
    if task is not None and task.kind == "goal" and task.goal is not None:
        return (float(task.goal[0]), float(task.goal[1])), float(task.tolerance)
    if task is not None and task.kind == "free":
        return None, DEFAULT_TOLERANCE
    if robot.path:
        last = robot.path[-1]
        return (float(last[0]), float(last[1])), DEFAULT_TOLERANCE
    return None, DEFAULT_TOLERANCE


def set_goal(entry: dict[str, Any], task: dict[str, Any], goal: Sequence[float] | FloatArray
             ) -> None:
    """Make a robot entry's task the goal ``goal`` (x, y) m, reached straight (its path
    that one point)."""
    point = [float(goal[0]), float(goal[1])]
    task["goal"] = point
    entry["task"] = task
    entry["path"] = [point]


class Prepared:
    """A scenario with its agents rewritten (see the module docstring).

    Attributes: ``base`` (the loaded scenario), ``names`` (every robot), ``agents``
    (their indices, scenario order), ``agent_names``, ``goals`` (A, 2) m of the fixed
    scenario, ``radius`` (N,) m, ``low``/``high`` (A, 2): the action bounds (``speed``:
    v in m/s and w in rad/s within ``control.polar`` v_max and w_max; ``wrench``: force
    N and torque N m within max_force / max_torque, or the speed loops' saturation where
    those are unlimited), ``steps_per_action`` physics steps of dt held per action.
    """

    def __init__(self, scenario: str | Path | Mapping[str, Any] | Scenario,
                 agents: Sequence[str | int] | str | int | None, *, action_dt: float,
                 action: str, randomize: bool, tolerance: float | None,
                 terminate_on_stall: bool, overrides: Mapping[str, Any] | None = None
                 ) -> None:
        if action not in ACTIONS:
            raise ValueError(f"action {action!r} is not one of {', '.join(ACTIONS)}")
        if tolerance is not None and not (isinstance(tolerance, int | float)
                                          and math.isfinite(tolerance) and tolerance > 0):
            raise ValueError(f"tolerance must be a positive number of m, got {tolerance!r}")
        self.base = load_any(scenario, overrides)
        self.action = action
        self.randomize = bool(randomize)
        self.tolerance = DEFAULT_TOLERANCE if tolerance is None else float(tolerance)
        self.terminate_on_stall = bool(terminate_on_stall)
        robots = self.base.robots_resolved()
        self.names = [r.name for r in robots]
        self.agents = pick_agents(self.names, agents)  # type: ignore[arg-type]
        self.agent_names = [self.names[i] for i in self.agents]
        self.radius = np.array([float(r.radius) for r in robots])
        self.starts = np.array([r.start for r in robots], dtype=np.float64).reshape(-1, 3)
        self.steps_per_action = self._steps(action_dt)
        self.action_dt = self.steps_per_action * float(self.base.dt)
        self.goals = np.zeros((len(self.agents), 2))
        self.tolerances = np.zeros(len(self.agents))
        for k, i in enumerate(self.agents):
            goal, task_tolerance = task_goal(robots[i])
            self.tolerances[k] = task_tolerance if tolerance is None else self.tolerance
            if goal is not None:
                self.goals[k] = goal
            elif not self.randomize:
                raise ValueError(f"agent {self.names[i]!r} has no goal (a free task or no "
                                 "path); give it a goal task or a path, or use "
                                 "randomize=True")
        self.low, self.high = self._bounds(robots)
        self.obstacles = list(self.base.arena.shapes())
        self.size = (float(self.base.arena.size[0]), float(self.base.arena.size[1]))
        self._data = self._rewritten(self.base.resolved_dict())
        self.fixed = None if self.randomize else self._validated(self._data)

    def _steps(self, action_dt: float) -> int:
        dt = float(self.base.dt)
        if not (isinstance(action_dt, int | float) and math.isfinite(action_dt)
                and action_dt > 0):
            raise ValueError(f"action_dt must be a positive number of s, got {action_dt!r}")
        steps = round(action_dt / dt)
        every = self.base.control_every
        if steps < 1 or abs(steps * dt - action_dt) > 1e-9 * max(1.0, action_dt) or (
                steps % every):
            raise ValueError(f"action_dt {action_dt!r} s must be a whole number of control "
                             f"periods ({self.base.control_period!r} s; dt {dt!r} s)")
        return steps

    def _bounds(self, robots: Sequence[Any]) -> tuple[FloatArray, FloatArray]:
        high = np.zeros((len(self.agents), 2))
        for k, i in enumerate(self.agents):
            robot = robots[i]
            ctl = robot.control
            if self.action == "speed":
                high[k] = (ctl.polar.v_max, ctl.polar.w_max)
            else:
                force = float(robot.max_force)
                torque = float(robot.max_torque)
                high[k] = (force if math.isfinite(force) else ctl.linear_speed.saturation,
                           torque if math.isfinite(torque) else ctl.angular_speed.saturation)
        return -high, high

    def _rewritten(self, data: dict[str, Any]) -> dict[str, Any]:
        for k, i in enumerate(self.agents):
            entry = data["robots"][i]
            control = entry["control"]
            control["mode"] = "custom"
            control["controller"] = AGENT_CONTROLLER
            control["params"] = {}
            task = dict(entry.get("task") or {})
            task.update(kind="goal", tolerance=float(self.tolerances[k]), plan="none")
            if not self.terminate_on_stall:
                task["stall"] = None
            set_goal(entry, task, self.goals[k])
        return data

    def _validated(self, data: dict[str, Any]) -> Scenario:
        return scenario_from_dict(data, f"<{self.base.name} for learning>")

    def draw(self, rng: np.random.Generator) -> tuple[int, FloatArray | None, FloatArray]:
        """What an episode takes from ``rng``, in this order: its scenario seed, then with
        ``randomize`` the agents' starts (A, 3: x, y m, heading rad) and goals (A, 2) m
        drawn in the free space; ``(seed, starts or None, goals)``."""
        return self.draws([rng])[0]

    def draws(self, rngs: Sequence[np.random.Generator]
              ) -> list[tuple[int, FloatArray | None, FloatArray]]:
        """:meth:`draw` for several episodes at once, one generator each (the same draws as
        one by one; the free space is searched for all of them together)."""
        seeds = [int(rng.integers(0, SEED_RANGE)) for rng in rngs]
        if not self.randomize or not seeds:
            return [(seed, None, self.goals) for seed in seeds]
        starts, goals = sample_starts_goals(
            rngs, self.agents, self.radius, self.starts[:, :2], self.size, self.obstacles,
            CLEARANCE, MIN_GOAL_DISTANCE)
        return [(seed, starts[w], goals[w]) for w, seed in enumerate(seeds)]

    def episode(self, rng: np.random.Generator) -> tuple[Scenario, FloatArray]:
        """The next episode's scenario and its agents' goals (A, 2) m, from :meth:`draw`."""
        seed, starts, goals = self.draw(rng)
        if starts is None and self.fixed is not None:
            return self.fixed.model_copy(update={"seed": seed}), goals
        data = copy.deepcopy(self._data)
        data["seed"] = seed
        if starts is not None:
            for k, i in enumerate(self.agents):
                entry = data["robots"][i]
                entry["start"] = [float(v) for v in starts[k]]
                set_goal(entry, entry["task"], goals[k])
        return self._validated(data), goals

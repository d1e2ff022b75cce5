"""The rows of ``robotarena bench --planner`` and ``--orca``: what goals and ORCA cost.

- ``planner``: :func:`~robotarena.world.planning.plan_shortest` for N robots in the
  ``warehouse`` built-in (three 6 m shelves), each from a random start to a random goal in
  the free space (seeded; the built-in's robot radius plus a clearance of 5 cm), one call
  for all N, median wall time of ``repeats`` calls (each plans from scratch);
- ``orca``: one control period of :class:`~robotarena.control.examples.ORCA` (its
  defaults: discs of the body radius 0.15 m + 0.15 m, horizon 2 s) for N robots on a
  square grid 0.8 m apart with 0.1 m of random jitter, each driving at 0.5 m/s in a random
  direction toward a goal 1-3 m away, with their 10 nearest neighbours within 2 m:
  ``compute()`` on one observation, the median of ``repeats`` measurements of about
  ``seconds`` each; and the share of robots whose linear program is infeasible (the slower
  fallback; their half-planes taken at the centres).
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from robotarena.control.contract import ArenaInfo, Observation, RobotSpecs
from robotarena.control.examples import ORCA
from robotarena.control.neighbours import nearest_neighbours, position_tree
from robotarena.control.orca import feasible, orca_lines
from robotarena.scenarios.bench.suite import RADIUS
from robotarena.scenarios.loader import load_scenario
from robotarena.world.planning import plan_shortest
from robotarena.world.planning_geometry import obstacle_core, point_core_distance

DEFAULT_ROBOTS = (100, 1000)
"""Robot counts of the two rows when ``--robots`` is not given."""
CLEARANCE = 0.05
"""The planner's clearance beyond the robot radius, m."""
ORCA_K, ORCA_RANGE, ORCA_SPEED, ORCA_SPACING = 10, 2.0, 0.5, 0.8
"""ORCA's neighbours (count, range m), the crowd's speed (m/s) and grid spacing (m)."""


@dataclass(frozen=True)
class PlannerRow:
    """One robot count: the median ms of one plan_shortest call for all of them, and the
    mean number of waypoints per path."""

    n: int
    ms: float
    waypoints: float

    def as_json(self) -> dict[str, Any]:
        """The row as plain data."""
        return {"planner": asdict(self)}


def warehouse_task(n: int, seed: int = 0) -> tuple[tuple[float, float], list[Any],
                                                   np.ndarray, np.ndarray, float]:
    """The warehouse built-in's arena and obstacles, and ``n`` random (start, goal) pairs in
    its free space for its robots' radius plus :data:`CLEARANCE` (m)."""
    scenario = load_scenario("warehouse")
    size = (float(scenario.arena.size[0]), float(scenario.arena.size[1]))
    obstacles = list(scenario.arena.shapes())
    margin = float(scenario.robots_resolved()[0].radius) + CLEARANCE
    cores = [obstacle_core(o) for o in obstacles]
    rng = np.random.default_rng(seed)
    points = np.zeros((0, 2))
    while len(points) < 2 * n:
        trial = rng.uniform((margin, margin), (size[0] - margin, size[1] - margin),
                            (4 * n, 2))
        free = np.ones(len(trial), dtype=bool)
        for hull, radius in cores:
            free &= point_core_distance(trial, hull) - radius >= margin + 0.01
        points = np.vstack((points, trial[free]))
    return size, obstacles, points[:n], points[n:2 * n], margin


def plan_time(n: int, repeats: int) -> PlannerRow:
    """:class:`PlannerRow` for ``n`` robots in the warehouse."""
    size, obstacles, starts, goals, margin = warehouse_task(n)
    margins = np.full(n, margin)
    times, paths = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        paths = plan_shortest(size, obstacles, starts, goals, margins)
        times.append(time.perf_counter() - start)
    return PlannerRow(n, float(statistics.median(times)) * 1e3,
                      float(np.mean([len(p) for p in paths])))


@dataclass(frozen=True)
class OrcaRow:
    """One robot count: the median ms of one ORCA control period (wall time, and the
    thread's processor time, which does not count other processes' turns on the core),
    and the share of robots whose linear program was infeasible."""

    n: int
    ms: float
    cpu_ms: float
    infeasible: float

    def as_json(self) -> dict[str, Any]:
        """The row as plain data."""
        return {"orca": asdict(self)}


def crowd_observation(n: int, seed: int = 0) -> Observation:
    """One control period's observation of the ORCA crowd (see the module), with the
    :data:`ORCA_K` nearest neighbours in range."""
    cols = int(np.ceil(np.sqrt(n)))
    rng = np.random.default_rng(seed)
    index = np.arange(n)
    x = (index % cols + 0.5) * ORCA_SPACING + rng.uniform(-0.05, 0.05, n)
    y = (index // cols + 0.5) * ORCA_SPACING + rng.uniform(-0.05, 0.05, n)
    theta = rng.uniform(-np.pi, np.pi, n)
    reach = rng.uniform(1.0, 3.0, n)
    goal = np.column_stack((x + reach * np.cos(theta), y + reach * np.sin(theta)))
    v = np.full(n, ORCA_SPEED)
    nb = nearest_neighbours(position_tree(x, y), index, theta, v * np.cos(theta),
                            v * np.sin(theta), np.full(n, ORCA_K), np.full(n, ORCA_RANGE))
    one = np.ones(n)
    spec = RobotSpecs(one, RADIUS * one, one, one, one, np.inf * one, np.inf * one)
    return Observation(t=0.0, dt=0.01, index=index, names=[f"r{i:05d}" for i in index],
                       x=x, y=y, theta=theta, v=v, w=np.zeros(n), waypoint=goal,
                       waypoint_index=np.zeros(n, np.int64), goal=goal, path_target=goal,
                       done=np.zeros(n, bool), stalled=np.zeros(n, bool), spec=spec,
                       neighbours=nb, distance_to_goal=reach)


def _infeasible_share(obs: Observation, ctrl: ORCA) -> float:
    """The share of robots whose ORCA half-planes (at their centres) leave no velocity."""
    nb = obs.neighbours
    assert nb is not None
    valid = nb.index >= 0
    heading = np.column_stack((np.cos(obs.theta), np.sin(obs.theta)))
    rel = np.where(valid[..., None], np.stack((nb.dx, nb.dy), axis=-1), 0.0)
    other = np.where(valid[..., None], np.stack((nb.vx, nb.vy), axis=-1), 0.0)
    disc = 2.0 * (RADIUS + ctrl.lookahead + ctrl.clearance)
    point, direction = orca_lines(obs.v[:, None] * heading, rel, other,
                                  np.full(valid.shape, disc), ctrl.time_horizon, obs.dt)
    ok = feasible(point, direction, valid, np.full(obs.n, ctrl.max_speed),
                  obs.v[:, None] * heading)
    return float(np.mean(~ok))


def orca_time(n: int, seconds: float, repeats: int) -> OrcaRow:
    """:class:`OrcaRow` for ``n`` robots of the bench crowd."""
    obs = crowd_observation(n)
    ctrl = ORCA(neighbours=ORCA_K)
    ctrl.reset(obs.names, obs.spec, obs.dt, np.random.default_rng(0),
               ArenaInfo.empty((1.0, 1.0)))
    ctrl.compute(obs)  # warm up
    wall, cpu = [], []
    for _ in range(repeats):
        calls, start, start_cpu = 0, time.perf_counter(), time.thread_time()
        while True:
            ctrl.compute(obs)
            calls += 1
            elapsed = time.perf_counter() - start
            if elapsed >= seconds:
                break
        wall.append(elapsed / calls)
        cpu.append((time.thread_time() - start_cpu) / calls)
    return OrcaRow(n, float(statistics.median(wall)) * 1e3, float(statistics.median(cpu)) * 1e3,
                   _infeasible_share(obs, ctrl))


def run_task_bench(robots: Sequence[int], seconds: float, repeats: int, planner: bool,
                   orca: bool, log: Callable[[str], None] | None = None
                   ) -> tuple[list[PlannerRow], list[OrcaRow]]:
    """The planner and ORCA rows for every robot count (each when asked for)."""
    say = log or (lambda _text: None)
    plans, laws = [], []
    for n in robots:
        if planner:
            plans.append(plan_time(int(n), repeats))
            say(f"N={n}: planner {plans[-1].ms:.1f} ms")
        if orca:
            laws.append(orca_time(int(n), seconds, repeats))
            say(f"N={n}: orca {laws[-1].ms:.2f} ms")
    return plans, laws


def format_tasks(plans: Sequence[PlannerRow], laws: Sequence[OrcaRow], repeats: int) -> str:
    """The planner and ORCA tables."""
    lines = []
    if plans:
        lines += [f"planner: plan_shortest for N robots in warehouse, random start and goal, "
                  f"radius + {CLEARANCE:g} m, ms (median of {repeats})",
                  f"{'N':>6} {'ms':>9} {'us/robot':>9} {'waypoints':>9}"]
        lines += [f"{r.n:>6} {r.ms:>9.1f} {r.ms * 1e3 / r.n:>9.0f} {r.waypoints:>9.1f}"
                  for r in plans]
    if laws:
        lines += [f"orca: one control period of ORCA, a crowd {ORCA_SPACING:g} m apart at "
                  f"{ORCA_SPEED:g} m/s, {ORCA_K} neighbours within {ORCA_RANGE:g} m, ms "
                  f"(median of {repeats}; wall, and the thread's processor time)",
                  f"{'N':>6} {'ms':>9} {'cpu ms':>9} {'us/robot':>9} {'infeasible':>10}"]
        lines += [f"{r.n:>6} {r.ms:>9.2f} {r.cpu_ms:>9.2f} {r.cpu_ms * 1e3 / r.n:>9.1f} "
                  f"{r.infeasible:>10.1%}" for r in laws]
    return "\n".join(lines)

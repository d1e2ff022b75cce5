"""The controller rows of ``robotarena bench --controllers``: what the contract costs.

For each robot count N, in one process, on the bench crowd (:func:`bench_scenario`: a
dense grid, robots driving to random goals 1-3 m away, so they touch):

- ``builtin``: :meth:`Simulation.step` with the built-in trajectory mode (the same figure
  as the table's ``arena`` column, measured again here so the pair is taken side by side);
- ``custom``: the same crowd with every robot on ``mode: custom`` and the trivial
  :class:`~robotarena.control.examples.ConstantSpeed` controller (constant speed
  targets): the framework's cost of a user controller (observation, output checks)
  without any control law of its own. ``builtin/custom`` is the ratio of the two rates;
  the robots' motion differs (constant speeds crowd them differently: the contacts per
  robot are shown), so the control phase alone is timed too (``control_us``, built-in /
  custom, per step, :mod:`robotarena.scenarios.bench.stages`);
- ``neighbours_us``: the neighbour query for all N robots (k = 8 within 2 m), as a
  control period pays it: one :class:`~robotarena.control.neighbours.NeighbourTracker`
  query per physics step of the moving crowd (its k-d tree re-queried when robots have
  moved far enough), mean microseconds.

The two arena figures are measured alternately (built-in, custom, built-in, ...) after a
warm-up of both, each the median of ``repeats`` measurements of about ``seconds``.
"""

from __future__ import annotations

import gc
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from robotarena.control.neighbours import NeighbourTracker
from robotarena.scenarios.bench.stages import stage_times
from robotarena.scenarios.bench.suite import WARMUP_STEPS, bench_scenario, timed_rate
from robotarena.scenarios.loader import with_overrides
from robotarena.scenarios.run.simulation import Simulation

CUSTOM = {"defaults.control": {"mode": "custom",
                               "controller": "robotarena.control.examples:ConstantSpeed",
                               "params": {"v": 0.5}}}
"""The overrides that put every robot of the bench crowd on the trivial controller."""
NEIGHBOURS_K = 8
NEIGHBOURS_RANGE = 2.0
"""The neighbour query timed: the 8 nearest within 2 m (m)."""


@dataclass(frozen=True)
class ControllerRow:
    """One robot count: robot-steps per second with the built-in and the trivial custom
    controller, the microseconds per step of their control phase alone (path follower,
    controller, checks, speed loops; :data:`~robotarena.scenarios.bench.stages.STAGES`),
    their contacts per robot (the physics differs: constant speeds crowd differently), and
    the neighbour query's time (us per control period)."""

    n: int
    builtin: float
    custom: float
    builtin_control_us: float
    custom_control_us: float
    builtin_contacts: float
    custom_contacts: float
    neighbours_us: float

    @property
    def ratio(self) -> float:
        """How much slower the custom run is (builtin / custom; 1.0 = as fast)."""
        return self.builtin / self.custom

    def as_json(self) -> dict[str, Any]:
        """The row as plain data."""
        return {**asdict(self), "ratio": self.ratio}


def neighbour_time(sim: Simulation, seconds: float) -> float:
    """Mean microseconds of the neighbour query for every robot of ``sim``, one query per
    physics step while ``sim`` runs (the steps are not timed), as a control period pays it:
    a :class:`NeighbourTracker` that re-queries its k-d tree when robots have moved enough.
    At least one query; about ``seconds`` of query time."""
    n = sim.n
    rows, k, reach = np.arange(n), np.full(n, NEIGHBOURS_K), np.full(n, NEIGHBOURS_RANGE)
    tracker = NeighbourTracker()
    spent, calls = 0.0, 0
    while True:
        world = sim.world
        c, s = np.cos(world.theta), np.sin(world.theta)
        vx, vy = world.v * c, world.v * s
        start = time.perf_counter()
        tracker.query(world.x, world.y, rows, world.theta, vx, vy, k, reach)
        spent += time.perf_counter() - start
        calls += 1
        if spent >= seconds:
            break
        sim.step()
    return 1e6 * spent / calls


def bench_controllers_one(n: int, seconds: float, repeats: int,
                          log: Callable[[str], None] | None = None) -> ControllerRow:
    """Measure one robot count (see the module docstring)."""
    say = log or (lambda _text: None)
    gc.collect()
    scenario = bench_scenario(n)
    sims = {"builtin": Simulation(scenario), "custom": Simulation(with_overrides(scenario,
                                                                               CUSTOM))}
    for sim in sims.values():
        for _ in range(WARMUP_STEPS):
            sim.step()
    rates: dict[str, list[float]] = {name: [] for name in sims}
    control: dict[str, list[float]] = {name: [] for name in sims}
    contacts: dict[str, list[float]] = {name: [] for name in sims}
    for _ in range(repeats):
        for name, sim in sims.items():
            gc.collect()
            rate, steps = timed_rate(sim.step, n, seconds)
            rates[name].append(rate)
            contacts[name].append(sim.world.contacts.a.size / n)
            control[name].append(stage_times(sim, max(1, steps // 4))["control"])
    queries = [neighbour_time(sims["custom"], seconds) for _ in range(repeats)]
    med = statistics.median
    row = ControllerRow(n, med(rates["builtin"]), med(rates["custom"]), med(control["builtin"]),
                        med(control["custom"]), med(contacts["builtin"]),
                        med(contacts["custom"]), med(queries))
    say(f"N={n}: builtin {row.builtin:,.0f}, custom {row.custom:,.0f} robot-steps/s "
        f"(x{row.ratio:.2f}); neighbour query {row.neighbours_us:,.0f} us")
    return row


def run_controller_bench(robots: Sequence[int], seconds: float, repeats: int,
                         log: Callable[[str], None] | None = None) -> list[ControllerRow]:
    """:func:`bench_controllers_one` for every robot count (largest first, as the arena
    table does), rows in the order given."""
    counts = [int(n) for n in robots]
    measured = {n: bench_controllers_one(n, seconds, repeats, log)
                for n in sorted(set(counts), reverse=True)}
    return [measured[n] for n in counts]


def format_controllers(rows: Sequence[ControllerRow], repeats: int) -> str:
    """The controller table: both rates, their ratio, the neighbour query, one line per N."""
    head = (f"controllers: robot-steps/s of the bench crowd with the built-in and a trivial "
            f"custom controller (ConstantSpeed), taken alternately, median of {repeats}; "
            f"neighbour query: k = {NEIGHBOURS_K} within {NEIGHBOURS_RANGE:g} m for every "
            "robot, us")
    cols = (f"{'N':>6} {'builtin':>12} {'custom':>12} {'builtin/custom':>14} "
            f"{'control_us':>15} {'contacts/robot':>14} {'neighbours_us':>13}")
    lines = [head, cols]
    for r in rows:
        control = f"{r.builtin_control_us:,.0f} / {r.custom_control_us:,.0f}"
        touching = f"{r.builtin_contacts:.2f} / {r.custom_contacts:.2f}"
        lines.append(f"{r.n:>6} {r.builtin:>12,.0f} {r.custom:>12,.0f} {r.ratio:>14.2f} "
                     f"{control:>15} {touching:>14} {r.neighbours_us:>13,.0f}")
    return "\n".join(lines)

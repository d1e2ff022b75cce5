"""Where an arena step's time goes: the phases of :meth:`Simulation.step`, timed one by one.

``robotarena bench --stages`` runs the bench scenario's steps through
:func:`staged_step`, which calls the very phases that ``Simulation.step`` and
``Arena.step`` call, in their order, with a clock read between them:

============== ===============================================================
stage          what runs
============== ===============================================================
control        ``Simulation.control_phase``: path follower, polar controller,
               both PI speed loops (every robot, vectorised)
forces         ``EngineCylinders.apply``: exact-target force and torque, rail
               headings, the two ``pymunk.batch`` writes
engine         ``space.step(dt)``: integration, collision detection, contact
               and grip-joint impulses (pymunk's C solver)
read_state     ``EngineCylinders.refresh``: one ``pymunk.batch`` read of poses
               and velocities
read_contacts  ``Arena.read_arbiters``: one ``pymunk.batch`` read of arbiters
metrics        ``Simulation.update_metrics`` (and the clock)
contact_events ``Simulation.contact_phase``: which pairs began and ended
============== ===============================================================

A staged step leaves the simulation in exactly the state ``Simulation.step`` would
(tested bitwise), so the breakdown is of the real step. Times are means over the
measured steps, in microseconds per step; the clock reads add well under 1 us a stage.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from robotarena.scenarios.run.simulation import Simulation
from robotarena.world import Arena

STAGES = ("control", "forces", "engine", "read_state", "read_contacts", "metrics",
          "contact_events")
"""The stage names, in step order."""


def staged_step(sim: Simulation, clock: Callable[[], float] = time.perf_counter
                ) -> list[float]:
    """One engine step of ``sim``, phase by phase; the seconds each of :data:`STAGES` took."""
    world = sim.world
    if not isinstance(world, Arena):
        raise TypeError("staged_step needs a simulation on the engine model")
    robots, dt = world.robots, sim.dt
    t0 = clock()
    sim.control_phase()
    t1 = clock()
    robots.apply(dt, sim.force, sim.torque)
    t2 = clock()
    world.space.step(dt)
    t3 = clock()
    robots.refresh()
    t4 = clock()
    world.read_arbiters()
    t5 = clock()
    sim.advance_clock()
    sim.update_metrics()
    t6 = clock()
    sim.contact_phase()
    t7 = clock()
    return [t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5, t7 - t6]


def stage_times(sim: Simulation, steps: int) -> dict[str, float]:
    """Mean microseconds per step of each stage over ``steps`` staged steps of ``sim``."""
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps}")
    total = [0.0] * len(STAGES)
    for _ in range(steps):
        for i, seconds in enumerate(staged_step(sim)):
            total[i] += seconds
    return {name: 1e6 * t / steps for name, t in zip(STAGES, total, strict=True)}


def format_stages(rows: Sequence[tuple[int, dict[str, float]]]) -> str:
    """The stage table: one line per robot count, us per step and each stage's share."""
    head = "where an arena step's time goes (us per step; share of the step):"
    cols = f"{'N':>6} " + " ".join(f"{name:>14}" for name in STAGES) + f" {'total':>9}"
    lines = [head, cols]
    for n, stages in rows:
        total = sum(stages.values())
        cells = " ".join(f"{stages[name]:>8.1f} ({100 * stages[name] / total:>2.0f}%)"
                         if total > 0 else f"{stages[name]:>14.1f}" for name in STAGES)
        lines.append(f"{n:>6} {cells} {total:>9.1f}")
    return "\n".join(lines)

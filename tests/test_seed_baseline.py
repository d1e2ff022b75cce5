"""The bench baseline really is the slides' robot: it follows the library's analytic run."""

from __future__ import annotations

import numpy as np

from robotarena.scenarios.bench.suite import seed_robot
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.simulation import Simulation


def test_plain_python_baseline_tracks_the_analytic_model() -> None:
    scenario = load_scenario("seed_path")
    sim = Simulation(scenario, "analytic")
    baseline = seed_robot(sim.robots[0], sim.dt)
    worst = 0.0
    for _ in range(8000):
        sim.step()
        baseline.step()
        worst = max(worst, float(np.hypot(sim.world.x[0] - baseline.x,
                                          sim.world.y[0] - baseline.y)))
    assert worst < 1e-6
    assert np.hypot(sim.world.x[0] - 0.5, sim.world.y[0] - 0.5) > 0.3  # it moved

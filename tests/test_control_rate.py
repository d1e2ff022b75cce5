"""control_dt: controllers below the physics rate, force and torque held in between."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from robotarena.control import Path2D
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.bank import ControlBank
from robotarena.scenarios.run.runner import run_scenario
from robotarena.scenarios.run.simulation import Simulation


def _states(sim: Simulation, steps: int) -> list[np.ndarray]:
    out = []
    for _ in range(steps):
        sim.step()
        w = sim.world
        out.append(np.concatenate([w.x, w.y, w.theta, w.v, w.w, sim.force, sim.torque]))
    return out


@pytest.mark.parametrize("model", ["engine", "analytic"])
def test_control_dt_equal_to_dt_is_bitwise_the_default(model: str) -> None:
    plain = Simulation(load_scenario("crossing"), model)
    explicit = Simulation(load_scenario("crossing", ["control_dt=0.001"]), model)
    assert plain.control_every == explicit.control_every == 1
    for a, b in zip(_states(plain, 1500), _states(explicit, 1500), strict=True):
        assert np.array_equal(a, b)


def test_control_dt_equal_to_dt_writes_the_same_trajectory_file(tmp_path: Path) -> None:
    plain = run_scenario(load_scenario("crossing", ["duration=1.5"]), tmp_path / "plain")
    explicit = run_scenario(load_scenario("crossing", ["duration=1.5", "control_dt=0.001"]),
                            tmp_path / "explicit")
    data = [(r.run_dir / "trajectory.parquet").read_bytes() for r in (plain, explicit)]
    assert data[0] == data[1]


def test_controllers_run_every_fifth_step_and_hold_force_between(
        monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple[int, float]] = []
    original = ControlBank.control
    sim = Simulation(load_scenario("seed_trajectory", ["control_dt=0.005"]))

    def counting(self: ControlBank, dt: float, t: float) -> tuple[np.ndarray, np.ndarray]:
        calls.append((sim.steps, dt))
        return original(self, dt, t)

    monkeypatch.setattr(ControlBank, "control", counting)
    assert sim.control_every == 5 and sim.control_dt == pytest.approx(0.005)
    held = []
    for _ in range(100):
        sim.step()
        held.append((float(sim.force[0]), float(sim.torque[0])))
    assert [step for step, _ in calls] == list(range(0, 100, 5))
    assert all(dt == pytest.approx(0.005) for _, dt in calls)
    for start in range(0, 100, 5):
        block = held[start:start + 5]
        assert all(pair == block[0] for pair in block)  # constant within a control period
    assert len({pair for pair in held}) > 10  # and it does change between periods
    # between control steps the world still moves (physics at dt)
    assert sim.t == pytest.approx(0.1)


def test_seed_trajectory_reaches_its_goal_at_a_slower_control_rate() -> None:
    scenario = load_scenario("seed_trajectory", ["control_dt=0.005", "duration=15"])
    sim = Simulation(scenario)
    goal = scenario.robots_resolved()[0].path[-1]
    while sim.steps < round(scenario.duration / sim.dt) and not sim.all_done:
        sim.step()
        assert sim.divergence() is None
    assert int(sim.status[0]) == Path2D.COMPLETED
    x, y = float(sim.world.x[0]), float(sim.world.y[0])
    threshold = scenario.robots_resolved()[0].control.motion.threshold
    assert math.hypot(x - goal[0], y - goal[1]) <= threshold
    assert sim.t < 15.0


def test_a_slower_control_rate_changes_the_motion_but_not_much() -> None:
    """The held force is a zero-order hold of the same controllers: close to the per-step run,
    not equal to it."""
    fast = Simulation(load_scenario("seed_trajectory"))
    slow = Simulation(load_scenario("seed_trajectory", ["control_dt=0.005"]))
    for _ in range(2000):
        fast.step()
        slow.step()
    gap = math.hypot(float(fast.world.x[0] - slow.world.x[0]),
                     float(fast.world.y[0] - slow.world.y[0]))
    assert 0.0 < gap < 0.02

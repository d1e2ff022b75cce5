"""The steady-period float lane (scenarios/run/lane.py) against the general control path.

Every step of the same scenario is run twice, once with the lane and once with the bank's
general path only; the worlds' states, forces, targets, statuses and the controllers'
state must be bitwise equal throughout (waypoints, completion, a stall, an empty path,
limits, a derivative gain, a control period longer than the physics step)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from robotarena.scenarios.loader import scenario_from_dict
from robotarena.scenarios.run.lane import SteadyLane
from robotarena.scenarios.run.simulation import Simulation


def _scenario(**changes: Any) -> Any:
    raw: dict[str, Any] = {
        "name": "lane", "dt": 0.002, "duration": 8.0, "seed": 0,
        "arena": {"size": [4.0, 4.0], "obstacles": [
            {"type": "segment", "a": [2.5, 3.4], "b": [3.4, 2.5], "radius": 0.05}]},
        "defaults": {"mass": 1.0, "radius": 0.15, "linear_friction": 0.8,
                     "angular_friction": 0.8, "grip": 0.8, "max_force": 3.0,
                     "control": {"mode": "trajectory", "stall_timeout": 1.0,
                                 "linear_speed": {"kp": 10.0, "ki": 3.5, "kd": 0.05,
                                                  "saturation": 5.0},
                                 "motion": {"v_max": 1.0, "accel": 2.0, "decel": 2.0,
                                            "threshold": 0.05}}},
        "robots": [
            {"name": "tour", "start": [0.5, 0.5, 0.0],
             "path": [[1.5, 0.6], [1.5, 1.4], [0.6, 1.0]]},
            {"name": "blocked", "start": [2.4, 2.4, 0.8], "path": [[3.5, 3.5]]},
            {"name": "parked", "start": [0.5, 3.5, 0.0], "path": []},
            {"name": "short", "start": [3.5, 0.5, 3.0], "path": [[3.0, 0.5]]},
        ],
    }
    raw.update(changes)
    return scenario_from_dict(raw, "<lane test>")


def _snapshot(sim: Simulation) -> list[Any]:
    bank = sim.bank
    pids = (bank.linear, bank.angular)
    inner: list[Any] = []
    if sim.steps % 7 == 0:  # now and then hand the lane's state back and compare it too
        if bank._lane is not None:
            bank._lane.unload()
        vr = bank.path.trajectory.virtual_robot
        inner = [*[np.asarray(p.integral).copy() for p in pids],
                 *[np.asarray(p.prev_error).copy() for p in pids],
                 bank.path._best.copy(), bank.path._timer.copy(), vr._p.copy(), vr._v.copy(),
                 np.asarray(vr.phase).copy()]
    return [*inner, sim.world.x.copy(), sim.world.y.copy(), sim.world.theta.copy(),
            sim.world.v.copy(), sim.world.w.copy(), np.asarray(sim.force).copy(),
            np.asarray(sim.torque).copy(), np.asarray(bank.target_x).copy(),
            np.asarray(bank.target_y).copy(), bank.v_target.copy(), bank.w_target.copy(),
            sim.status.copy(), sim.reached.copy(), sim.newly_completed.copy(),
            sim.newly_stalled.copy()]


def _run(scenario: Any, model: str, lane: bool) -> tuple[list[list[Any]], Simulation]:
    sim = Simulation(scenario, model)
    if not lane:
        sim.bank._lane = None
    else:
        assert isinstance(sim.bank._lane, SteadyLane)
    states = []
    while sim.steps * sim.dt < scenario.duration and not sim.all_done:
        sim.step()
        states.append(_snapshot(sim))
    return states, sim


@pytest.mark.parametrize("model", ["engine", "analytic"])
@pytest.mark.parametrize("changes", [{}, {"control_dt": 0.006}], ids=["every-step", "slower"])
def test_the_lane_is_bitwise_the_general_path(model: str, changes: dict[str, Any]) -> None:
    scenario = _scenario(**changes)
    fast, sim_fast = _run(scenario, model, lane=True)
    slow, sim_slow = _run(scenario, model, lane=False)
    assert len(fast) == len(slow)
    for k, (a, b) in enumerate(zip(fast, slow, strict=True)):
        for i, (u, v) in enumerate(zip(a, b, strict=True)):
            assert np.array_equal(u, v, equal_nan=True), (k, i)
    statuses = set(sim_fast.status.tolist())
    assert {1, 3} <= statuses  # completed and empty robots were held
    if model == "engine":
        assert 2 in statuses  # the blocked robot stalled against the obstacle
    m_fast, m_slow = sim_fast.metrics, sim_slow.metrics
    for name in ("path_length", "tracking_sq", "max_speed", "completion_time"):
        assert np.array_equal(getattr(m_fast, name), getattr(m_slow, name), equal_nan=True)


def test_the_lane_stands_aside_for_speed_profiles_and_many_robots() -> None:
    profiled = _scenario(defaults={"control": {"mode": "speed_profile"}})
    assert Simulation(profiled).bank._lane is None
    many = _scenario(robots=[{"name": f"r{i}", "start": [0.3 + 0.35 * i, 0.5, 0.0],
                              "path": [[0.3 + 0.35 * i, 2.0]]} for i in range(9)])
    assert Simulation(many).bank._lane is None

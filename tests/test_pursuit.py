"""The shipped pure pursuit: waypoints reached, the lookahead's trade-off, bad parameters."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robotarena.control.examples import ConstantSpeed, PurePursuit
from robotarena.scenarios import Simulation, load_scenario, read_run, run_scenario


def distance_to_path(x: np.ndarray, y: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance (m) from each position to the polyline through ``points`` (P, 2)."""
    a, b = points[:-1], points[1:]
    ab = b - a
    s = ((x[:, None] - a[:, 0]) * ab[:, 0] + (y[:, None] - a[:, 1]) * ab[:, 1]) / (ab**2).sum(1)
    s = np.clip(s, 0.0, 1.0)
    return np.hypot(x[:, None] - a[:, 0] - s * ab[:, 0],
                    y[:, None] - a[:, 1] - s * ab[:, 1]).min(1)


def _deviation(tmp_path: Path, lookahead: float) -> tuple[float, np.ndarray]:
    scenario = load_scenario("seed_path_pursuit",
                             [f"defaults.control.params.lookahead={lookahead}"])
    result = run_scenario(scenario, tmp_path / f"L{lookahead}", model="analytic")
    assert result.status == "completed"
    run = read_run(result.run_dir)
    robot = run.scenario["robots"][0]
    traj = run.trajectory()
    points = np.array([robot["start"][:2], *robot["path"]])
    d = distance_to_path(traj["x"][:, 0], traj["y"][:, 0], points)
    return result.summary["robots"]["robot"]["completion_time"], d


def test_a_longer_lookahead_cuts_corners_more_and_arrives_sooner(tmp_path: Path) -> None:
    short_time, short = _deviation(tmp_path, 0.05)
    long_time, far = _deviation(tmp_path, 0.2)
    assert short.max() < far.max() < 0.1
    assert np.sqrt(np.mean(short**2)) < np.sqrt(np.mean(far**2))
    assert long_time < short_time < 5.0  # the slides' follower takes 21 s here


def test_after_a_corner_the_robot_settles_on_the_next_segment() -> None:
    pursuit = {"mode": "custom", "controller": "robotarena.control.examples:PurePursuit",
               "params": {"lookahead": 0.1}}
    s = load_scenario({"name": "corner", "duration": 10.0, "arena": {"size": [3.0, 3.0]},
                       "defaults": {"control": pursuit},
                       "robots": [{"name": "r", "start": [0.5, 0.5, 0.0],
                                   "path": [[1.0, 0.5], [1.0, 2.5]]}]})
    sim = Simulation(s, "analytic")
    off_line = []
    while sim.steps < 10000 and not sim.all_done:
        sim.step()
        if sim.bank.path.waypoint_index[0] == 1 and sim.world.y[0] > 1.5:
            off_line.append(abs(float(sim.world.x[0]) - 1.0))
    assert sim.all_done and int(sim.status[0]) == 1
    assert max(off_line) < 1e-3  # 1 m after the corner it is on the line to 1 mm


@pytest.mark.parametrize(("params", "message"), [
    ({"lookahead": 0.0}, "lookahead must be a finite number > 0"),
    ({"corner_speed": -0.1}, "corner_speed must be a finite number >= 0"),
])
def test_bad_parameters_are_rejected_by_name(params: dict[str, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        PurePursuit(**params)


def test_constant_speed_returns_its_speeds() -> None:
    from robotarena.control.contract import ArenaInfo, RobotSpecs

    one = np.ones(3)
    ctrl = ConstantSpeed(0.4, -0.1)
    ctrl.reset(["a", "b", "c"], RobotSpecs(one, one, one, one, one, one, one), 1e-3,
               np.random.default_rng(0), ArenaInfo.empty((1.0, 1.0)))
    out = ctrl.compute(None)  # type: ignore[arg-type]  # it reads nothing
    assert np.asarray(out.v).tolist() == [0.4] * 3 and np.asarray(out.w).tolist() == [-0.1] * 3

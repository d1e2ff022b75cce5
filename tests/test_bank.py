"""The control bank: custom controllers next to the built-in ones, outputs, holds, failures."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from robotarena.control import Polar2DController
from robotarena.control.contract import BaseController, Observation, SpeedTargets, Wrench
from robotarena.scenarios import Simulation, load_scenario, run_scenario


def scenario(**control: Any) -> Any:
    """Three robots on parallel lanes (one with two segments), robot 1 custom by default."""
    robots = [
        {"name": "a", "start": [0.5, 0.5, 0.0], "path": [[2.5, 0.5], [2.5, 1.0]]},
        {"name": "b", "start": [0.5, 1.5, 0.0], "path": [[2.5, 1.5]],
         "control": control or {"mode": "custom", "controller": "team"}},
        {"name": "c", "start": [0.5, 2.5, 0.0], "path": [[2.5, 2.5]]},
    ]
    return load_scenario({"name": "bank", "duration": 4.0, "arena": {"size": [3.0, 3.0]},
                          "robots": robots})


class Constant(BaseController):
    """Constant speed targets (m/s, rad/s)."""

    def __init__(self, v: float = 0.2, w: float = 0.0) -> None:
        self.v, self.w = float(v), float(w)

    def compute(self, obs: Observation) -> SpeedTargets:
        return SpeedTargets(np.full(obs.n, self.v), np.full(obs.n, self.w))


class PolarAgain(BaseController):
    """The trajectory mode written as a user would: the polar controller on the path target."""

    def reset(self, *args: Any) -> None:
        super().reset(*args)
        self.polar = Polar2DController(2.0, 2.0, 5.0, 2.0)

    def compute(self, obs: Observation) -> SpeedTargets:
        xt, yt = obs.path_target[:, 0], obs.path_target[:, 1]
        v, w = self.polar.evaluate(obs.dt, xt, yt, (obs.x, obs.y, obs.theta))
        return SpeedTargets(np.asarray(v), np.asarray(w), xt, yt)


def _states(sim: Simulation, steps: int) -> np.ndarray:
    rows = []
    for _ in range(steps):
        sim.step()
        w = sim.world
        rows.append(np.stack([w.x, w.y, w.theta, w.v, w.w, sim.force, sim.torque,
                              sim.bank.target_x, sim.bank.target_y]))
    return np.array(rows)


@pytest.mark.parametrize("custom", [[1], [2]])  # robots 0, 2 (gathered) or 0, 1 (a slice)
def test_built_in_robots_move_exactly_as_without_custom_neighbours(custom: list[int]) -> None:
    """On the analytic model robots never interact, so the built-in robots of a mixed arena
    must follow the all-built-in run bit for bit (the bank's gather/scatter path)."""
    base = load_scenario({"name": "plain", "duration": 4.0, "arena": {"size": [3.0, 3.0]},
                          "defaults": {"control": {"polar": {"kp_linear": 2.0, "kp_heading": 5.0}}},
                          "robots": [{"name": n, "start": [0.5, 0.5 + i, 0.0],
                                      "path": [[2.5, 0.5 + i]]} for i, n in enumerate("abc")]})
    overrides = {f"robots[{i}].control": {"mode": "custom", "controller": "team"}
                 for i in custom}
    from robotarena.scenarios import with_overrides

    mixed = with_overrides(base, overrides)
    plain = _states(Simulation(base, "analytic"), 1500)
    both = _states(Simulation(mixed, "analytic", controllers={"team": Constant(0.3)}), 1500)
    keep = [i for i in range(3) if i not in custom]
    assert np.array_equal(plain[:, :, keep], both[:, :, keep])
    assert not np.array_equal(plain[:, :, custom], both[:, :, custom])


def test_a_user_written_polar_controller_reproduces_the_trajectory_mode() -> None:
    builtin = scenario(polar={"kp_linear": 2.0, "v_max": 2.0, "kp_heading": 5.0, "w_max": 2.0})
    custom = scenario()
    ref = _states(Simulation(builtin, "engine"), 1200)
    got = _states(Simulation(custom, "engine", controllers={"team": PolarAgain()}), 1200)
    assert np.array_equal(ref[:, :, 1], got[:, :, 1])


def test_a_class_given_from_python_is_built_with_the_params() -> None:
    sim = Simulation(scenario(mode="custom", controller="team", params={"v": 0.5}), "analytic",
                     controllers={"team": Constant})
    for _ in range(3000):
        sim.step()
    assert sim.bank.v_target[1] == 0.5
    assert abs(float(sim.world.v[1]) - 0.5) < 0.02  # the speed loop is reaching the target


class Push(BaseController):
    def __init__(self, force: float, torque: float) -> None:
        self.force, self.torque = force, torque

    def compute(self, obs: Observation) -> Wrench:
        return Wrench(np.full(obs.n, self.force), np.full(obs.n, self.torque))


def test_a_wrench_is_clamped_to_the_robot_limits() -> None:
    from robotarena.scenarios import with_overrides

    s = with_overrides(scenario(), {"robots[1].max_force": 0.5})
    sim = Simulation(s, "analytic", controllers={"team": Push(3.0, -0.01)})
    sim.step()
    assert sim.force[1] == 0.5 and sim.torque[1] == -0.01


def test_done_robots_hold_whatever_their_controller_returns() -> None:
    """A robot without a path is done from the start: zero speed targets, so it stays put
    although its controller pushes (speed targets) or shoves (wrench)."""
    from robotarena.scenarios import with_overrides

    for ctrl in (Constant(1.0, 1.0), Push(2.0, 0.5)):
        s = with_overrides(scenario(), {"robots[1].path": []})
        sim = Simulation(s, "analytic", controllers={"team": ctrl})
        for _ in range(500):
            sim.step()
        assert (float(sim.world.x[1]), float(sim.world.y[1])) == (0.5, 1.5)
        assert sim.force[1] == 0.0 and sim.torque[1] == 0.0


class Recorder(BaseController):
    """Keeps every observation it is given."""

    def __init__(self) -> None:
        self.seen: list[dict[str, Any]] = []

    def compute(self, obs: Observation) -> SpeedTargets:
        self.seen.append({"t": obs.t, "done": obs.done.copy(), "index": obs.index.tolist(),
                          "to_goal": obs.distance_to_goal.copy(),
                          "to_waypoint": obs.distance_to_waypoint.copy(),
                          "waypoint": obs.waypoint.copy(), "goal": obs.goal.copy(),
                          "names": list(obs.names), "mass": obs.spec.mass.copy()})
        return SpeedTargets(np.zeros(obs.n), np.zeros(obs.n))


def test_the_observation_carries_the_path_progress() -> None:
    rec = Recorder()
    s = load_scenario({"name": "obs", "duration": 4.0, "arena": {"size": [3.0, 3.0]},
                       "defaults": {"control": {"mode": "custom", "controller": "rec"}},
                       "robots": [{"name": "a", "start": [0.5, 0.5, 0.0],
                                   "path": [[2.5, 0.5], [2.5, 1.5]], "mass": 2.0},
                                  {"name": "b", "start": [1.0, 2.0, 0.0]}]})
    sim = Simulation(s, "analytic", controllers={"rec": rec})
    sim.step()
    sim.step()
    first = rec.seen[0]
    assert first["index"] == [0, 1] and first["names"] == ["a", "b"]
    assert first["mass"].tolist() == [2.0, 1.0]
    assert first["to_waypoint"].tolist() == [2.0, 0.0]
    assert first["to_goal"].tolist() == [3.0, 0.0]  # 2 m to the waypoint, then 1 m more
    assert first["waypoint"].tolist() == [[2.5, 0.5], [1.0, 2.0]]
    assert first["goal"].tolist() == [[2.5, 1.5], [1.0, 2.0]]
    assert first["done"].tolist() == [False, True]  # b has no path
    assert rec.seen[1]["t"] == pytest.approx(1e-3)


class Noisy(BaseController):
    def compute(self, obs: Observation) -> SpeedTargets:
        return SpeedTargets(0.3 + 0.1 * self.rng.standard_normal(obs.n),
                            self.rng.uniform(-1, 1, obs.n))


def test_a_custom_controller_run_is_byte_identical_twice(tmp_path: Path) -> None:
    s = scenario()
    runs = [run_scenario(s, tmp_path / f"r{i}", controllers={"team": Noisy()}) for i in (0, 1)]
    data = [(r.run_dir / "trajectory.parquet").read_bytes() for r in runs]
    assert data[0] == data[1]
    other = load_scenario(s.resolved_dict() | {"seed": 1})
    moved = run_scenario(other, tmp_path / "r2", controllers={"team": Noisy()})
    assert (moved.run_dir / "trajectory.parquet").read_bytes() != data[0]


class Faulty(BaseController):
    """Returns something wrong from t = 0.05 s on."""

    def __init__(self, fault: str) -> None:
        self.fault = fault

    def compute(self, obs: Observation) -> Any:
        n = obs.n
        if obs.t < 0.05:
            return SpeedTargets(np.full(n, 0.2), np.zeros(n))
        if self.fault == "raise":
            raise ZeroDivisionError("gain blew up")
        if self.fault == "type":
            return (np.zeros(n), np.zeros(n))
        if self.fault == "shape":
            return SpeedTargets(np.zeros(n + 1), np.zeros(n))
        if self.fault == "nan":
            return SpeedTargets(np.array([np.nan] * n), np.zeros(n))
        return Wrench(np.zeros(n), np.full(n, np.inf), np.zeros(n), None)


@pytest.mark.parametrize(("fault", "what"), [
    ("raise", "raised ZeroDivisionError in compute() at"),
    ("type", "returned tuple; compute(obs) must return SpeedTargets"),
    ("shape", "returned v of shape (2,); expected (1,)"),
    ("nan", "returned v = NaN for robot 'b'"),
    ("inf", "returned torque = inf for robot 'b'"),
])
def test_a_failing_controller_fails_the_run_naming_it_and_keeps_the_data(
        fault: str, what: str, tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    result = run_scenario(scenario(), tmp_path / "run", controllers={"team": Faulty(fault)})
    assert result.status == "failed"
    assert "controller 'team' (robot 'b')" in result.message and what in result.message
    table = pq.read_table(result.run_dir / "trajectory.parquet")
    assert table.num_rows >= 3 * 5  # every 10 ms before the fault, for 3 robots
    assert (result.run_dir / "summary.json").is_file()


def test_controllers_given_from_python_are_checked() -> None:
    with pytest.raises(ValueError, match="no robot has control.controller 'tam'"):
        Simulation(scenario(), controllers={"team": Constant(), "tam": Constant()})
    with pytest.raises(ValueError, match="built already; drop params"):
        Simulation(scenario(mode="custom", controller="team", params={"v": 1.0}),
                   controllers={"team": Constant()})
    with pytest.raises(ValueError, match="robot 'b': control.controller: 'team' is a name"):
        Simulation(scenario())
    with pytest.raises(ValueError, match="has no reset"):
        Simulation(scenario(), controllers={"team": object()})


def _fleet(extra: int) -> Any:
    """Five varied robots (force and torque limits, two segments, a repeated waypoint, no
    path, a wall in the way that stalls one) and ``extra`` idle robots far away."""
    robots: list[dict[str, Any]] = [
        {"name": "a", "start": [0.7, 0.5, 0.3], "path": [[0.705, 0.5], [0.705, 0.5]]},
        {"name": "b", "start": [0.5, 1.5, -2.0], "path": [[2.0, 1.5], [2.0, 1.5], [0.7, 2.2]],
         "max_torque": 0.5},
        {"name": "c", "start": [1.0, 2.5, 3.0], "path": []},
        {"name": "d", "start": [2.8, 2.8, 0.0], "path": [[6.0, 2.8]], "max_force": 1e-3,
         "control": {"stall_timeout": 0.5}},
        {"name": "e", "start": [1.5, 1.0, 1.0], "path": [[0.3, 0.3]],
         "max_force": 2.0, "control": {"mode": "speed_profile"}},
    ]
    robots += [{"name": f"far{i}", "start": [10.0 + i, 10.0, 0.0], "path": [[10.0 + i, 12.0]]}
               for i in range(extra)]
    return load_scenario({"name": "floats", "duration": 3.0, "arena": {"size": [20.0, 20.0]},
                          "robots": robots})


def test_a_few_robots_on_floats_move_bitwise_as_among_many_on_arrays() -> None:
    """Up to SCALAR_MAX robots the bank, the polar controller and the speed loops run on
    Python floats; the same five robots among twelve (numpy arrays) move bitwise alike."""
    from robotarena.control import SCALAR_MAX

    few = Simulation(_fleet(0), model="analytic")
    many = Simulation(_fleet(SCALAR_MAX + 2), model="analytic")
    ours = _states(few, 3000)
    theirs = _states(many, 3000)[:, :, :5]
    assert few.status.tolist() == many.status[:5].tolist()
    assert set(few.status.tolist()) >= {1, 2, 3}  # completed, stalled, empty all happen
    assert ours.tobytes() == theirs.tobytes()

"""The ORCA controller: its parameters, its unicycle conversion, and the circle swap."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robotarena.control.contract import ArenaInfo, Neighbours, Observation, RobotSpecs
from robotarena.control.examples import ORCA
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario


def _observation(x: list[float], y: list[float], theta: list[float], targets: np.ndarray,
                 neighbours: Neighbours | None = None, v: float = 0.0) -> Observation:
    n = len(x)
    one = np.ones(n)
    return Observation(t=0.0, dt=0.01, index=np.arange(n), names=[f"r{i}" for i in range(n)],
                       x=np.array(x), y=np.array(y), theta=np.array(theta), v=np.full(n, v),
                       w=np.zeros(n), waypoint=targets, waypoint_index=np.zeros(n, np.int64),
                       goal=targets, path_target=targets, done=np.zeros(n, bool),
                       stalled=np.zeros(n, bool),
                       spec=RobotSpecs(one, 0.15 * one, one, one, one, np.inf * one,
                                       np.inf * one),
                       neighbours=neighbours)


def _ready(ctrl: ORCA, obs: Observation) -> ORCA:
    ctrl.reset(obs.names, obs.spec, obs.dt, np.random.default_rng(0), ArenaInfo.empty((9, 9)))
    return ctrl


@pytest.mark.parametrize(("field", "value"), [("time_horizon", 0.0), ("max_speed", -1.0),
                                              ("lookahead", -0.1), ("neighbours", -1),
                                              ("neighbours", 2.5), ("keep_right", 2.0),
                                              ("radius", 0.0), ("clearance", -0.01)])
def test_bad_parameters_name_themselves(field: str, value: float) -> None:
    with pytest.raises(ValueError, match=field):
        ORCA(**{field: value})  # type: ignore[arg-type]


def test_alone_it_drives_the_point_ahead_toward_the_target() -> None:
    """Without neighbours the velocity is the preferred one: the point 0.1 m ahead of a
    robot facing +x, its target 2 m to the left, moves at max_speed along +y: v = 0 and
    w = 0.8 / 0.1 clipped to w_max."""
    obs = _observation([1.0], [1.0], [0.0], np.array([[1.0, 3.0]]))
    out = _ready(ORCA(max_speed=0.8, lookahead=0.1, w_max=3.0), obs).compute(obs)
    assert np.asarray(out.v)[0] == pytest.approx(0.0, abs=1e-12)
    assert np.asarray(out.w)[0] == pytest.approx(3.0)
    ahead = _ready(ORCA(max_speed=0.8, lookahead=0.1), obs).compute(
        _observation([1.0], [1.0], [np.pi / 2], np.array([[1.0, 3.0]])))
    assert np.asarray(ahead.v)[0] == pytest.approx(0.8)
    assert np.asarray(ahead.w)[0] == pytest.approx(0.0, abs=1e-12)


def test_head_on_robots_turn_the_same_way_round() -> None:
    """Two robots driving head-on at 0.5 m/s: each takes half the avoidance, so both turn
    the same way round (mirror images); at rest they would not (no collision ahead)."""
    d = 1.0
    nb = Neighbours(index=np.array([[1], [0]]), count=np.array([1, 1]),
                    dx=np.array([[d], [-d]]), dy=np.zeros((2, 1)), range=np.full((2, 1), d),
                    vx=np.array([[-0.5], [0.5]]), vy=np.zeros((2, 1)),
                    heading=np.array([0.0, np.pi]))
    targets = np.array([[4.0, 1.0], [-1.0, 1.0]])
    obs = _observation([1.0, 2.0], [1.0, 1.0], [0.0, np.pi], targets, nb, v=0.5)
    out = _ready(ORCA(time_horizon=4.0), obs).compute(obs)
    w = np.asarray(out.w)
    assert abs(w[0]) > 0.1 and w[0] == pytest.approx(w[1])


def test_orca_circle_every_robot_completes_without_touching(tmp_path: Path) -> None:
    result = run_scenario(load_scenario("orca_circle"), tmp_path / "run")
    robots = result.summary["robots"]
    assert len(robots) >= 16
    assert {r["status"] for r in robots.values()} == {"completed"}, result.message
    assert all(r["collisions"] == 0 for r in robots.values())
    events = (result.run_dir / "events.csv").read_text().splitlines()
    assert not [e for e in events if ",contact_begin," in e]


def test_without_its_neighbours_orca_cannot_avoid_them(tmp_path: Path) -> None:
    """The same swap with ORCA blind (no neighbours considered) is a pile-up."""
    blind = load_scenario("orca_circle", ["defaults.control.params.neighbours=0",
                                          "duration=8.0"])
    result = run_scenario(blind, tmp_path / "run")
    assert sum(r["collisions"] for r in result.summary["robots"].values()) > 0


def test_straight_at_their_goals_the_robots_lock_into_a_ring(tmp_path: Path) -> None:
    """Without the clockwise turn the same swap locks up: by the time every robot of
    orca_circle has arrived (17 s), none of these has."""
    straight = load_scenario("orca_circle", ["defaults.control.params.keep_right=0.0",
                                             "duration=18.0"])
    result = run_scenario(straight, tmp_path / "run")
    robots = result.summary["robots"].values()
    assert not [r for r in robots if r["status"] == "completed"]
    assert all(r["collisions"] == 0 for r in robots)

"""The shipped reactive avoidance: the swap it was made for, and traffic it must not stall."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robotarena.control.contract import (
    ArenaInfo,
    Neighbours,
    Observation,
    RobotSpecs,
    SpeedTargets,
)
from robotarena.control.examples import ReactiveAvoidance
from robotarena.scenarios import load_scenario, run_scenario

AVOID = ["defaults.control.mode=custom",
         "defaults.control.controller=robotarena.control.examples:ReactiveAvoidance",
         "defaults.sensors.neighbours={range: 2.0, k: 8}"]
"""The --set lines that put a built-in scenario's robots on the avoidance (docs/CONTROLLERS.md)."""


def test_swap_avoid_every_robot_completes_without_touching(tmp_path: Path) -> None:
    result = run_scenario(load_scenario("swap_avoid"), tmp_path / "run")
    robots = result.summary["robots"]
    assert len(robots) >= 8
    assert {r["status"] for r in robots.values()} == {"completed"}
    assert all(r["collisions"] == 0 for r in robots.values())
    events = (result.run_dir / "events.csv").read_text().splitlines()
    assert not [e for e in events if ",contact_begin," in e]  # nor the walls


def test_the_slides_controllers_do_collide_in_that_swap(tmp_path: Path) -> None:
    """Without the avoidance the same swap is a pile-up (what swap_avoid is about)."""
    plain = load_scenario("swap_avoid", ["defaults.control.mode=trajectory",
                                         "duration=6.0"])
    result = run_scenario(plain, tmp_path / "run")
    assert sum(r["collisions"] for r in result.summary["robots"].values()) > 0


@pytest.mark.parametrize("name", ["crossing", "warehouse"])
def test_no_robot_stalls_in_traffic(name: str, tmp_path: Path) -> None:
    result = run_scenario(load_scenario(name, AVOID), tmp_path / "run")
    robots = result.summary["robots"].values()
    assert {r["status"] for r in robots} == {"completed"}, result.message
    assert all(r["collisions"] == 0 for r in robots)


def _two_robots(gap: float, v: float) -> Observation:
    """Robots 0 and 1 head-on on the x axis, ``gap`` m apart surface to surface, both
    driving at ``v`` m/s toward each other, their targets straight through each other."""
    r = 0.15
    x = np.array([2.0, 2.0 + 2 * r + gap])
    y = np.array([2.0, 2.0])
    theta = np.array([0.0, np.pi])
    one = np.ones(2)
    d = x[1] - x[0]
    nb = Neighbours(index=np.array([[1], [0]]), count=np.array([1, 1]),
                    dx=np.array([[d], [-d]]), dy=np.zeros((2, 1)), range=np.array([[d], [d]]),
                    vx=np.array([[-v], [v]]), vy=np.zeros((2, 1)), heading=theta)
    targets = np.array([[x[1] + 1.0, 2.0], [x[0] - 1.0, 2.0]])
    return Observation(t=0.0, dt=1e-3, index=np.arange(2), names=["a", "b"], x=x, y=y,
                       theta=theta, v=np.full(2, v), w=np.zeros(2), waypoint=targets,
                       waypoint_index=np.zeros(2, np.int64), goal=targets,
                       path_target=targets, done=np.zeros(2, bool), stalled=np.zeros(2, bool),
                       spec=RobotSpecs(one, r * one, one, one, one, np.inf * one, np.inf * one),
                       neighbours=nb)


def _controller() -> ReactiveAvoidance:
    ctrl = ReactiveAvoidance()
    spec = _two_robots(1.0, 0.0).spec
    ctrl.reset(["a", "b"], spec, 1e-3, np.random.default_rng(0), ArenaInfo.empty((10.0, 4.0)))
    return ctrl


def test_head_on_robots_both_keep_right_and_slow_down_near() -> None:
    ctrl = _controller()
    far = ctrl.compute(_two_robots(0.7, 0.8))
    assert isinstance(far, SpeedTargets)
    # a faces +x, b faces -x: keeping right is turning clockwise (w < 0) for both
    assert (np.asarray(far.w) < 0).all()
    near = ctrl.compute(_two_robots(0.1, 0.8))
    barrier = 0.5 * ctrl.barrier * (0.1 - ctrl.clearance)  # half the closing budget, m/s
    assert (np.asarray(near.v) <= barrier + 1e-12).all()
    touching = ctrl.compute(_two_robots(0.04, 0.0))  # within the clearance: no closing in
    assert (np.asarray(touching.v) == 0.0).all()


def test_robots_passing_on_parallel_lanes_feel_no_field() -> None:
    """Opposite lanes 0.5 m apart (the warehouse's): not a collision course, so the field
    is off (the same output as without any field); head-on and as close it is on."""
    obs = _two_robots(1.0, 0.8)
    lanes = Neighbours(index=np.array([[1], [0]]), count=np.array([1, 1]),
                       dx=np.array([[1.0], [-1.0]]), dy=np.array([[0.5], [-0.5]]),
                       range=np.full((2, 1), np.hypot(1.0, 0.5)), heading=obs.theta,
                       vx=np.array([[-0.8], [0.8]]), vy=np.zeros((2, 1)))
    passing = Observation(**{**_fields(obs), "neighbours": lanes})
    no_field = ReactiveAvoidance(repulsion=0.0, vortex=0.0)
    ctrl = _controller()
    no_field.reset(["a", "b"], obs.spec, 1e-3, np.random.default_rng(0), ctrl.arena)
    for a, b in zip(_outputs(ctrl, passing), _outputs(no_field, passing), strict=True):
        assert np.array_equal(a, b)
    head_on = _two_robots(0.5, 0.8)
    assert not np.array_equal(_outputs(ctrl, head_on)[1], _outputs(no_field, head_on)[1])


def _outputs(ctrl: ReactiveAvoidance, obs: Observation) -> tuple[np.ndarray, np.ndarray]:
    out = ctrl.compute(obs)
    return np.asarray(out.v), np.asarray(out.w)


def _fields(obs: Observation) -> dict[str, object]:
    names = ("t", "dt", "index", "names", "x", "y", "theta", "v", "w", "waypoint",
             "waypoint_index", "goal", "path_target", "done", "stalled", "spec")
    return {name: getattr(obs, name) for name in names}


@pytest.mark.parametrize(("params", "message"), [
    ({"v_max": 0.0}, "v_max must be a finite number > 0"),
    ({"clearance": 0.9}, "clearance (0.9 m) must be below influence"),
    ({"vortex": -1.0}, "vortex must be a finite number >= 0"),
])
def test_bad_parameters_are_rejected_by_name(params: dict[str, float], message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        ReactiveAvoidance(**params)

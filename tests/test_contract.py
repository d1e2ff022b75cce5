"""The controller contract's data types: ArenaInfo surfaces, Observation's lazy fields."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.control.contract import (
    ArenaInfo,
    BaseController,
    ContactsSeen,
    Controller,
    Observation,
    RobotSpecs,
    SpeedTargets,
)


def _specs(n: int) -> RobotSpecs:
    one = np.ones(n)
    return RobotSpecs(one, 0.15 * one, 0.8 * one, 0.8 * one, 0.8 * one, np.inf * one,
                      np.inf * one)


def _obs(**lazy: object) -> Observation:
    n = 2
    z = np.zeros(n)
    return Observation(t=0.0, dt=1e-3, index=np.arange(n), names=["a", "b"], x=np.array([0.0, 1.0]),
                       y=z, theta=z, v=z, w=z, waypoint=np.array([[3.0, 4.0], [1.0, 0.0]]),
                       waypoint_index=np.zeros(n, np.int64),
                       goal=np.array([[3.0, 8.0], [1.0, 0.0]]), path_target=np.zeros((n, 2)),
                       done=np.zeros(n, bool), stalled=np.zeros(n, bool), spec=_specs(n),
                       **lazy)


def test_nearest_surface_without_walls_or_obstacles_is_infinitely_far() -> None:
    _, _, dist, code = ArenaInfo.empty((2.0, 2.0)).nearest_surface([1.0], [1.0], walls=False)
    assert np.isinf(dist).all() and code.tolist() == [0]


def test_observation_computes_straight_distances_without_the_framework() -> None:
    obs = _obs()
    assert obs.distance_to_waypoint.tolist() == [5.0, 0.0]
    assert obs.distance_to_goal.tolist() == [9.0, 0.0]  # 5 to the waypoint, 4 more
    assert obs.neighbours is None and obs.lidar is None and obs.odometry is None
    assert obs.contacts.count == 0 and obs.n == 2


def test_observation_takes_lazy_fields_as_keywords_and_rejects_unknown_ones() -> None:
    seen = ContactsSeen(np.array([1]), np.array([-1]), np.array([0.5]))
    assert _obs(contacts=seen).contacts is seen
    with pytest.raises(TypeError, match="lidr"):
        _obs(lidr=None)


class _Parts:
    def __init__(self) -> None:
        self.calls: list[str] = []

    def build(self, name: str, obs: Observation) -> object:
        self.calls.append(name)
        return f"built {name}"


def test_lazy_fields_are_built_once_on_first_access() -> None:
    parts = _Parts()
    z = np.zeros(1)
    obs = Observation(t=0.0, dt=1e-3, index=np.arange(1), names=["a"], x=z, y=z, theta=z, v=z,
                      w=z, waypoint=np.zeros((1, 2)), waypoint_index=np.zeros(1, np.int64),
                      goal=np.zeros((1, 2)), path_target=np.zeros((1, 2)),
                      done=np.zeros(1, bool), stalled=np.zeros(1, bool), spec=_specs(1),
                      parts=parts)
    assert parts.calls == []
    assert obs.neighbours == "built neighbours"
    assert obs.neighbours == "built neighbours"
    assert parts.calls == ["neighbours"]


def test_base_controller_stores_what_reset_gives_and_is_a_controller() -> None:
    class Hold(BaseController):
        def compute(self, obs: Observation) -> SpeedTargets:
            return SpeedTargets(np.zeros(obs.n), np.zeros(obs.n))

    ctrl = Hold()
    rng = np.random.default_rng(0)
    ctrl.reset(["a", "b"], _specs(2), 0.01, rng, ArenaInfo.empty((1.0, 1.0)))
    assert ctrl.n == 2 and ctrl.dt == 0.01 and ctrl.rng is rng and ctrl.names == ["a", "b"]
    assert isinstance(ctrl, Controller)
    assert _specs(2).moment.tolist() == [0.01125, 0.01125]
    with pytest.raises(NotImplementedError, match="compute"):
        BaseController().compute(_obs())

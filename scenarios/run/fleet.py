"""The slides' controllers as one built-in implementation of the controller contract.

:class:`Fleet` drives every robot whose ``control.mode`` is ``trajectory`` or
``speed_profile``, each robot with its own parameters (arrays of shape (N,)):

- ``trajectory``: the polar controller (Polar2DController) chases the path target, the
  slides' virtual robot on the current segment (``obs.path_target``);
- ``speed_profile``: SpeedProfileGenerator2D toward the current waypoint gives v, an
  angular SpeedProfileGenerator retargeted each period to its heading gives w.

It returns :class:`~robotarena.control.contract.SpeedTargets` with the point it tracks;
the framework (:mod:`robotarena.scenarios.run.bank`) runs the path follower, holds done
robots and closes the PIDSat speed loops, as for any controller.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from robotarena.control import (
    SCALAR_MAX,
    Polar2DController,
    SpeedProfileGenerator,
    SpeedProfileGenerator2D,
    normalize_angle,
)
from robotarena.control._arrays import FloatArray
from robotarena.control.contract import ArenaInfo, Observation, RobotSpecs, SpeedTargets

BUILTIN_MODES = ("trajectory", "speed_profile")
"""The ``control.mode`` values that :class:`Fleet` implements."""


class RobotControl(Protocol):
    """The parts of a resolved robot that the built-in controller reads (scenarios.schema)."""

    name: str
    start: tuple[float, float, float]

    @property
    def control(self) -> object: ...


def _arr(values: Sequence[float]) -> FloatArray:
    return np.asarray(values, dtype=np.float64)


class Fleet:
    """The slides' polar and speed-profile controllers for N robots (the built-in modes).

    ``robots`` are the resolved robots it drives, in scenario order; their ``control``
    sections give the parameters (``polar``, ``speed_profile``) and the mode per robot.
    """

    label = "built-in (trajectory, speed_profile)"
    """How messages name this controller."""

    def __init__(self, robots: Sequence[RobotControl]) -> None:
        self.n = len(robots)
        ctl = [r.control for r in robots]
        polar = [c.polar for c in ctl]  # type: ignore[attr-defined]
        prof = [c.speed_profile for c in ctl]  # type: ignore[attr-defined]
        starts = np.array([r.start for r in robots], dtype=np.float64).reshape(-1, 3)
        self.polar = Polar2DController(_arr([p.kp_linear for p in polar]),
                                       _arr([p.v_max for p in polar]),
                                       _arr([p.kp_heading for p in polar]),
                                       _arr([p.w_max for p in polar]))
        self.profiled = np.array([c.mode == "speed_profile" for c in ctl])  # type: ignore[attr-defined]
        self.any_profiled = bool(self.profiled.any())
        self.any_trajectory = not bool(self.profiled.all())
        self.profile = SpeedProfileGenerator2D(starts[:, :2], _arr([p.v_max for p in prof]),
                                               _arr([p.accel for p in prof]),
                                               _arr([p.decel for p in prof]))
        self.turn = SpeedProfileGenerator(starts[:, 2], _arr([p.w_max for p in prof]),
                                          _arr([p.w_accel for p in prof]),
                                          _arr([p.w_decel for p in prof]))
        self._zeros = np.zeros(self.n)

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Check that the framework gives the robots this controller was built for."""
        if len(names) != self.n:
            raise ValueError(f"the built-in controller was built for {self.n} robots, "
                             f"reset with {len(names)}")

    def compute(self, obs: Observation) -> SpeedTargets:
        """Speed targets (m/s, rad/s) and the tracked point (m) for every robot."""
        dt = obs.dt
        xt, yt = obs.path_target[:, 0], obs.path_target[:, 1]
        if self.n <= SCALAR_MAX and not self.any_profiled:
            # a few robots: Python floats (bitwise numpy's numbers, far fewer calls); the
            # bank takes the lists as they are
            v, w = self.polar.evaluate_floats(dt, xt.tolist(), yt.tolist(), obs.x.tolist(),
                                              obs.y.tolist(), obs.theta.tolist())
            return SpeedTargets(v, w, xt, yt)
        pose = (obs.x, obs.y, obs.theta)
        if self.any_trajectory:
            v_pol, w_pol = self.polar.evaluate(dt, xt, yt, pose)
            v_t, w_t = np.asarray(v_pol), np.asarray(w_pol)
        else:
            v_t, w_t = self._zeros, self._zeros
        if self.any_profiled:
            waypoint = obs.waypoint
            self.profile.set_target(waypoint)
            v_p = np.asarray(self.profile.evaluate(dt, pose))
            theta = obs.theta
            self.turn.set_target(theta + normalize_angle(self.profile.target_heading - theta))
            w_p = np.asarray(self.turn.evaluate(dt, theta))
            v_t = np.where(self.profiled, v_p, v_t)
            w_t = np.where(self.profiled, w_p, w_t)
            xt = np.where(self.profiled, waypoint[:, 0], xt)
            yt = np.where(self.profiled, waypoint[:, 1], yt)
        return SpeedTargets(v_t, w_t, xt, yt)

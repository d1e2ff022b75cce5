"""All robots' controllers as one vectorised bank.

One :class:`Fleet` holds the slides' controllers for N robots, each robot with
its own parameters (arrays of shape (N,)): the path follower (Path2D), the
polar controller, the speed-profile generators, and the two PI speed loops.
``control()`` maps the state arrays to force and torque arrays in a fixed
number of numpy calls, whatever N is.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from robotarena.control import (
    Path2D,
    PIDSat,
    Polar2DController,
    SpeedProfileGenerator,
    SpeedProfileGenerator2D,
    normalize_angle,
)

FloatArray = NDArray[np.float64]


class _Pid(Protocol):
    kp: float
    ki: float
    kd: float
    saturation: float
    antiwindup: bool


class RobotControl(Protocol):
    """The parts of a resolved robot that the fleet reads (see scenarios.schema)."""

    name: str
    start: tuple[float, float, float]
    path: list[tuple[float, float]]
    max_force: float | None
    max_torque: float | None

    @property
    def control(self) -> object: ...


def _arr(values: Sequence[float]) -> FloatArray:
    return np.asarray(values, dtype=np.float64)


def _limit(values: Sequence[float | None]) -> FloatArray:
    return np.array([np.inf if v is None else float(v) for v in values])


def _antiwindup(flags: list[bool]) -> bool:
    if len(set(flags)) > 1:
        raise ValueError("antiwindup must be the same for every robot of a scenario "
                         f"(got {sorted(set(flags))})")
    return flags[0] if flags else True


def _pid(configs: Sequence[_Pid]) -> PIDSat:
    return PIDSat(_arr([c.kp for c in configs]), _arr([c.ki for c in configs]),
                  _arr([c.kd for c in configs]), _arr([c.saturation for c in configs]),
                  antiwindup=_antiwindup([bool(c.antiwindup) for c in configs]))


class Fleet:
    """Controllers for N robots; call :meth:`control` once per control period.

    Mode ``trajectory``: Path2D gives the moving target, the polar controller the
    speed targets. Mode ``speed_profile``: the current waypoint drives
    SpeedProfileGenerator2D (v target) and an angular SpeedProfileGenerator
    retargeted to its heading (w target). Robots whose path is finished,
    stalled or empty get zero speed targets (they hold their pose).
    """

    def __init__(self, robots: Sequence[RobotControl]) -> None:
        self.n = len(robots)
        ctl = [r.control for r in robots]
        self.names = [r.name for r in robots]
        motion = [c.motion for c in ctl]  # type: ignore[attr-defined]
        polar = [c.polar for c in ctl]  # type: ignore[attr-defined]
        prof = [c.speed_profile for c in ctl]  # type: ignore[attr-defined]
        self.path = Path2D(_arr([m.v_max for m in motion]), _arr([m.accel for m in motion]),
                           _arr([m.decel for m in motion]), _arr([m.threshold for m in motion]),
                           stall_timeout=_arr([c.stall_timeout for c in ctl]),  # type: ignore[attr-defined]
                           progress_distance=_arr([c.progress_distance for c in ctl]))  # type: ignore[attr-defined]
        self.path.set_paths([[tuple(p) for p in r.path] for r in robots])
        starts = np.array([r.start for r in robots], dtype=np.float64).reshape(-1, 3)
        self.path.start(starts[:, :2])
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
        self.linear = _pid([c.linear_speed for c in ctl])  # type: ignore[attr-defined]
        self.angular = _pid([c.angular_speed for c in ctl])  # type: ignore[attr-defined]
        self.max_force = _limit([r.max_force for r in robots])
        self.max_torque = _limit([r.max_torque for r in robots])
        # clamping to +-inf changes nothing (NaN stays NaN), so skip it when unlimited
        self._limit_force = bool(np.isfinite(self.max_force).any())
        self._limit_torque = bool(np.isfinite(self.max_torque).any())
        self.target_x = starts[:, 0].copy()
        self.target_y = starts[:, 1].copy()
        self.v_target = np.zeros(self.n)
        self.w_target = np.zeros(self.n)

    @property
    def status(self) -> NDArray[np.int8]:
        """Per-robot path status (Path2D.ACTIVE, COMPLETED, STALLED, EMPTY)."""
        return self.path.status

    def control(self, dt: float, x: FloatArray, y: FloatArray, theta: FloatArray,
                v: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Force (N) and torque (N m) for every robot from its state; ``dt`` in s."""
        pose = (x, y, theta)
        xt, yt = self.path.evaluate_arrays(dt, pose)
        if self.any_trajectory:
            v_pol, w_pol = self.polar.evaluate(dt, xt, yt, pose)
            v_t, w_t = np.asarray(v_pol), np.asarray(w_pol)
        else:
            v_t, w_t = np.zeros(self.n), np.zeros(self.n)
        if self.any_profiled:
            goal = self.path.goal
            self.profile.set_target(goal)
            v_p = np.asarray(self.profile.evaluate(dt, pose))
            self.turn.set_target(theta + normalize_angle(self.profile.target_heading - theta))
            w_p = np.asarray(self.turn.evaluate(dt, theta))
            v_t = np.where(self.profiled, v_p, v_t)
            w_t = np.where(self.profiled, w_p, w_t)
            xt = np.where(self.profiled, goal[:, 0], xt)
            yt = np.where(self.profiled, goal[:, 1], yt)
        if not self.path.all_active:  # cached by the path until a status changes
            holding = ~self.path.active
            v_t = np.where(holding, 0.0, v_t)
            w_t = np.where(holding, 0.0, w_t)
        force = np.asarray(self.linear.evaluate(dt, v_t, v))
        torque = np.asarray(self.angular.evaluate(dt, w_t, w))
        self.target_x, self.target_y = xt, yt
        self.v_target, self.w_target = v_t, w_t
        if self._limit_force:
            force = np.minimum(np.maximum(force, -self.max_force), self.max_force)
        if self._limit_torque:
            torque = np.minimum(np.maximum(torque, -self.max_torque), self.max_torque)
        return force, torque

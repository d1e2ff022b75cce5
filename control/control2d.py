"""2-D controllers of the slides: Polar2DController, StraightLine2DMotion, SpeedProfileGenerator2D.

World frame: x right, y up (m); theta counter-clockwise from +x (rad).
Poses are ``(x, y, theta)`` tuples of floats or of arrays of shape (N,).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from robotarena.control._arrays import (
    SCALAR_MAX,
    ArrayLikeFloat,
    BoolArray,
    FloatArray,
    FloatOrArray,
    Numeric,
    check_dt,
    common_size,
    const,
    ffloor,
    frint,
    is_scalar_params,
    param,
    points,
)
from robotarena.control.pid import PIDSat
from robotarena.control.virtual_robot import SpeedProfileGenerator, VirtualRobot

#: Below this distance (m) a target counts as reached and its bearing as undefined.
REACHED_DISTANCE = 1e-9
INV_PI = 1.0 / np.pi
# the same numbers as read-only 0-d arrays: cheaper ufunc operands than Python floats
# the constants of polar_law: read-only 0-d arrays for the array path (cheaper ufunc
# operands than Python floats), floats for the float path (the same numbers)
_FLOAT_CONSTANTS = (REACHED_DISTANCE, INV_PI, math.pi, 0.5, 1.0, 4.0)
_ARRAY_CONSTANTS = tuple(const(c) for c in _FLOAT_CONSTANTS)

Pose = Sequence[ArrayLikeFloat]
Op = Callable[[Any], Any]


def _signed_polar(dx: FloatArray, dy: FloatArray, theta: ArrayLikeFloat
                  ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Signed distance and heading error to (dx, dy) (m) seen from heading ``theta`` (rad).

    As in the slides' polar controller: with ``e = normalize_angle(atan2(dy, dx) - theta)``,
    a target behind (|e| > pi/2) gives a negative distance and ``e`` turned by pi, so the
    error is always within [-pi/2, pi/2]. Computed in one step as ``e - pi*k`` with
    ``k = round((atan2 - theta)/pi)`` (k odd: behind). At a reached target
    (distance < REACHED_DISTANCE) the heading error is 0: ``atan2(0, 0)`` would make it jump.
    Returns ``(bearing, distance, heading_error, sign)`` with sign -1.0 where behind.
    """
    bearing = np.arctan2(dy, dx)
    return (bearing, *polar_law(bearing, dx, dy, theta))


def polar_law(bearing: Numeric, dx: Numeric, dy: Numeric, theta: Numeric, sqrt: Op = np.sqrt,
              rint: Op = np.rint, floor: Op = np.floor,
              constants: tuple[Any, ...] = _ARRAY_CONSTANTS) -> tuple[Any, Any, Any]:
    """``(distance, heading_error, sign)`` of :func:`_signed_polar` from the bearing
    ``atan2(dy, dx)`` (rad): on arrays with numpy's functions, or on one robot's floats
    with :func:`math.sqrt`, :func:`frint`, :func:`ffloor` (bitwise the same; the bearing
    always comes from ``np.arctan2``, which on CPUs where numpy runs Intel's SVML differs
    from ``math.atan2`` in the last bit)."""
    reached, inv_pi, pi, half_, one, four = constants
    # operators and new arrays rather than in-place updates: cheaper at small N
    distance = sqrt(dx * dx + dy * dy)
    raw_error = bearing - theta
    turns = rint(raw_error * inv_pi)
    half = half_ * turns
    sign = one - four * (half - floor(half))  # (-1)**turns, NaN-safe
    heading_error = (raw_error - pi * turns) * (distance >= reached)
    return distance * sign, heading_error, sign


def _deltas(xt: ArrayLikeFloat, yt: ArrayLikeFloat, pose: Pose
            ) -> tuple[FloatArray, FloatArray, ArrayLikeFloat, bool]:
    x, y, theta = pose
    if type(x) is type(y) is type(xt) is type(yt) is np.ndarray:  # the hot loop
        dx, dy = xt - x, yt - y
        if dx.dtype == dy.dtype == np.float64 and dx.ndim == dy.ndim == 1:
            return dx, dy, theta, False
    dx = np.asarray(np.subtract(xt, x), dtype=np.float64)
    dy = np.asarray(np.subtract(yt, y), dtype=np.float64)
    scalar = dx.ndim == 0 and dy.ndim == 0 and np.ndim(theta) == 0
    if scalar:
        dx, dy = dx.reshape(1), dy.reshape(1)
    return dx, dy, theta, scalar


class Polar2DController:
    """Polar position control: two P controllers (PIDSat) on distance and heading error.

    ``evaluate(dt, xt, yt, pose)`` returns ``(v, w)``: target linear speed (m/s, within
    ``+-v_max``) and angular speed (rad/s, within ``+-w_max``) that drive the robot at
    ``pose = (x, y, theta)`` to the point ``(xt, yt)`` (m). A target behind the robot gives
    a negative distance (drive backwards) and the heading error turned by pi; a reached
    target (distance < 1e-9 m) gives heading error 0.

    >>> ctrl = Polar2DController(0.5, 2.0, 2.0, 2.0)
    >>> ctrl.evaluate(1e-3, 1.0, 0.0, (0.0, 0.0, 0.0))
    (0.5, 0.0)
    >>> ctrl.evaluate(1e-3, -1.0, 0.0, (0.0, 0.0, 0.0))   # behind: reverse, no turn
    (-0.5, 0.0)
    """

    def __init__(self, kp_linear: ArrayLikeFloat, v_max: ArrayLikeFloat,
                 kp_heading: ArrayLikeFloat, w_max: ArrayLikeFloat) -> None:
        kpl = param("kp_linear", kp_linear)
        vm = param("v_max", v_max, positive=True, allow_inf=True)
        kph = param("kp_heading", kp_heading)
        wm = param("w_max", w_max, positive=True, allow_inf=True)
        common_size({"kp_linear": kpl, "v_max": vm, "kp_heading": kph, "w_max": wm})
        self._scalar_params = is_scalar_params(kpl, vm, kph, wm)
        self.linear = PIDSat(kpl, 0.0, 0.0, vm)
        self.angular = PIDSat(kph, 0.0, 0.0, wm)

    def evaluate(self, dt: float, xt: ArrayLikeFloat, yt: ArrayLikeFloat, pose: Pose
                 ) -> tuple[FloatOrArray, FloatOrArray]:
        """Target speeds ``(v, w)`` (m/s, rad/s) toward ``(xt, yt)`` from ``pose``."""
        dx, dy, theta, scalar = _deltas(xt, yt, pose)
        _, distance, heading_error, _ = _signed_polar(dx, dy, theta)
        v = self.linear.evaluate_error(dt, distance)
        w = self.angular.evaluate_error(dt, heading_error)
        if scalar and self._scalar_params:
            return float(v[0]), float(w[0])  # type: ignore[index]
        return v, w

    def evaluate_floats(self, dt: float, xt: list[float], yt: list[float], x: list[float],
                        y: list[float], theta: list[float]) -> tuple[list[float], list[float]]:
        """:meth:`evaluate` on lists of floats, one per robot (the small-N path of the
        control bank): the same :func:`polar_law` robot by robot, bitwise equal results."""
        dx = [a - b for a, b in zip(xt, x, strict=True)]
        dy = [a - b for a, b in zip(yt, y, strict=True)]
        bearing = np.arctan2(dy, dx).tolist()
        distance, error = dx[:], dy[:]
        for i, th in enumerate(theta):
            distance[i], error[i], _ = polar_law(bearing[i], dx[i], dy[i], th, math.sqrt,
                                                 frint, ffloor, _FLOAT_CONSTANTS)
        return self.linear.evaluate_floats(dt, distance), self.angular.evaluate_floats(dt, error)


def line_target(distance: Numeric, p: Numeric, inv: Numeric, end: Numeric,
                delta: Numeric) -> Numeric:
    """The target on the segment ending at ``end`` with vector ``delta`` after ``p`` of
    ``distance`` (m; ``inv`` = 1/distance): arrays ((2, N) rows), or one robot's floats
    (pairs) alike, rounding alike."""
    remaining_fraction = (distance - p) * inv
    if isinstance(end, tuple):
        return end[0] - remaining_fraction * delta[0], end[1] - remaining_fraction * delta[1]
    return end - remaining_fraction * delta


class StraightLine2DMotion:
    """A virtual robot moving on the straight segment ``start -> end`` (m), per robot.

    ``start_motion(start, end, mask=None)`` takes ``(x, y)`` pairs or (N, 2) arrays; with a
    boolean ``mask`` of shape (N,) only those robots restart (the others keep moving).
    ``evaluate(dt)`` advances the trapezoidal profile (VirtualRobot) and returns the
    target point ``(xt, yt)``; it ends exactly on ``end``, and a zero-length segment keeps
    the target on ``end``. Attributes (as arrays): ``heading`` (rad), ``distance`` (m),
    ``virtual_robot``, and after ``evaluate`` ``target_rows``, the (2, N) array whose rows
    are the ``xt`` and ``yt`` returned.

    >>> line = StraightLine2DMotion(1.0, 2.0, 2.0)
    >>> line.start_motion((0.0, 0.0), (3.0, 4.0))
    >>> for _ in range(10_000):
    ...     target = line.evaluate(1e-3)
    >>> target
    (3.0, 4.0)
    """

    def __init__(self, v_max: ArrayLikeFloat, accel: ArrayLikeFloat, decel: ArrayLikeFloat
                 ) -> None:
        self.v_max = param("v_max", v_max, positive=True, allow_inf=True)
        self.accel = param("accel", accel, positive=True)
        self.decel = param("decel", decel, positive=True)
        self._n_params = common_size({"v_max": self.v_max, "accel": self.accel,
                                      "decel": self.decel})
        self._scalar_params = is_scalar_params(self.v_max, self.accel, self.decel)
        self._scalar = self._scalar_params
        self._vr: VirtualRobot | None = None
        self._n = 0
        self._segments: list[tuple[float, ...]] | None = None
        """Per robot ``(1/distance, end x, end y, dx, dy)`` as floats for evaluate_floats,
        taken from the arrays on first use after each start_motion."""

    @property
    def virtual_robot(self) -> VirtualRobot:
        """The 1-D profile along the segments (raises RuntimeError before start_motion)."""
        if self._vr is None:
            raise RuntimeError("call start_motion(start, end) before evaluate()")
        return self._vr

    @property
    def n(self) -> int:
        """Number of robots (0 before the first start_motion)."""
        return self._n

    def start_motion(self, start: object, end: object, mask: object = None) -> None:
        """Start segments from ``start`` to ``end`` ((x, y) or (N, 2), m), for ``mask`` rows."""
        s = points("start", start)
        e = points("end", end)
        if mask is None or self._vr is None:
            if mask is not None:
                raise ValueError("mask needs a previous start_motion() that fixed the robot count")
            n = common_size({"start": s[..., 0], "end": e[..., 0]}, self._n_params)
            self._n = n
            self._scalar = self._scalar_params and s.ndim == 1 and e.ndim == 1
            self._xs = np.zeros(n)
            self._ys = np.zeros(n)
            # end points and segment vectors as rows of (2, N) arrays: the hot loop
            # updates x and y in one call each
            self._end = np.zeros((2, n))
            self._delta = np.zeros((2, n))
            self._xe, self._ye = self._end
            self._dx, self._dy = self._delta
            self._inv = np.zeros(n)
            self.heading = np.zeros(n)
            self.distance = np.zeros(n)
            self._vr = VirtualRobot(np.zeros(n), self.v_max, self.accel, self.decel)
            sel: slice | BoolArray = slice(None)
        else:
            sel = np.asarray(mask)
            if sel.dtype != np.bool_ or sel.shape != (self._n,):
                raise ValueError(f"mask must be a bool array of shape ({self._n},), "
                                 f"got {sel.dtype} of shape {sel.shape}")
        s2 = np.broadcast_to(s, (self._n, 2))[sel]
        e2 = np.broadcast_to(e, (self._n, 2))[sel]
        dx = e2[:, 0] - s2[:, 0]
        dy = e2[:, 1] - s2[:, 1]
        dist = np.hypot(dx, dy)
        self._xs[sel], self._ys[sel] = s2[:, 0], s2[:, 1]
        self._xe[sel], self._ye[sel] = e2[:, 0], e2[:, 1]
        self._dx[sel], self._dy[sel] = dx, dy
        self.heading[sel] = np.arctan2(dy, dx)
        self.distance[sel] = dist
        self._inv[sel] = 1.0 / np.where(dist > 0.0, dist, 1.0)
        self._segments = None  # the segments changed: evaluate_floats re-reads them
        self._vr.restart(dist, None if isinstance(sel, slice) else sel)

    def evaluate_arrays(self, dt: float) -> tuple[FloatArray, FloatArray]:
        """Like ``evaluate`` but always returns arrays of shape (N,) (m)."""
        vr = self._vr
        if vr is None:
            raise RuntimeError("call start_motion(start, end) before evaluate()")
        if self._n <= SCALAR_MAX:
            target = np.array(self.evaluate_floats(dt))
        else:
            vr.evaluate(dt)
            target = line_target(vr.distance, vr._p, self._inv, self._end, self._delta)
        self.target_rows = target
        return target[0], target[1]

    def segments(self) -> list[tuple[float, ...]]:
        """Per robot ``(1/distance, end x, end y, dx, dy)`` (1/m, m, m, m, m) as floats: the
        operands of :func:`line_target` on one robot's floats (kept until start_motion)."""
        segments = self._segments
        if segments is None:  # once per start_motion
            self._segments = segments = list(zip(self._inv.tolist(), *self._end.tolist(),
                                                 *self._delta.tolist(), strict=True))
        return segments

    def evaluate_floats(self, dt: float) -> tuple[list[float], list[float]]:
        """The targets ``(xt, yt)`` (m) as lists of floats, robot by robot (N <=
        SCALAR_MAX): the same :func:`line_target`, bitwise; ``target_rows`` is left to the
        caller."""
        vr = self.virtual_robot
        p, distance = vr.evaluate_floats(dt)
        segments = self.segments()
        xt, yt = p[:], p[:]
        for i, (d, (inv, xe, ye, dx, dy)) in enumerate(zip(distance, segments, strict=True)):
            xt[i], yt[i] = line_target(d, p[i], inv, (xe, ye), (dx, dy))
        return xt, yt

    def evaluate(self, dt: float) -> tuple[FloatOrArray, FloatOrArray]:
        """Advance by ``dt`` (s); the target point ``(xt, yt)`` (m)."""
        xt, yt = self.evaluate_arrays(dt)
        if self._scalar:
            return float(xt[0]), float(yt[0])
        return xt, yt


class SpeedProfileGenerator2D:
    """Linear speed toward a 2-D target (m/s) from the distance, with the target heading.

    ``evaluate(dt, pose)`` computes the distance and bearing to ``target``; when the target
    is behind (|heading error| > pi/2) the distance is negated and the heading turned by pi
    (normalised). The speed follows SpeedProfileGenerator on the signed distance. After a
    call, ``distance`` (m, signed), ``target_heading`` (rad, world frame) and
    ``heading_error`` (rad, target_heading - theta wrapped to [-pi, pi)) are set; at a reached
    target (distance < 1e-9 m) target_heading is the robot's theta (hold heading), speed 0.

    >>> gen = SpeedProfileGenerator2D((0.0, 1.0), 0.2, 0.5, 0.5)
    >>> gen.evaluate(0.1, (0.0, 0.0, 0.0)), round(gen.target_heading, 6), gen.distance
    (0.05, 1.570796, 1.0)
    """

    def __init__(self, target: object, v_max: ArrayLikeFloat, accel: ArrayLikeFloat,
                 decel: ArrayLikeFloat) -> None:
        self._profile = SpeedProfileGenerator(0.0, v_max, accel, decel)
        self.target_heading: FloatOrArray = 0.0
        self.distance: FloatOrArray = 0.0
        self.heading_error: FloatOrArray = 0.0
        self.set_target(target)

    def set_target(self, target: object) -> None:
        """Set the target point ((x, y) or (N, 2), m); keeps the current speed."""
        pts = points("target", target)
        self._scalar_target = pts.ndim == 1
        self._tx = pts[..., 0]
        self._ty = pts[..., 1]

    def evaluate(self, dt: float, pose: Pose) -> FloatOrArray:
        """Speed command (m/s, signed) for ``pose`` over the step ``dt`` (s)."""
        check_dt(dt)
        dx, dy, theta, scalar = _deltas(self._tx, self._ty, pose)
        heading, distance, error, sign = _signed_polar(dx, dy, theta)
        np.copyto(heading, np.where(heading >= 0.0, heading - np.pi, heading + np.pi),
                  where=sign < 0.0)
        np.copyto(heading, theta, where=np.abs(distance) < REACHED_DISTANCE)
        v = self._profile.evaluate(dt, -distance)
        if scalar and self._profile._scalar_params:
            self.target_heading = float(heading[0])
            self.distance = float(distance[0])
            self.heading_error = float(error[0])
            return float(v[0])  # type: ignore[index]
        self.target_heading, self.distance, self.heading_error = heading, distance, error
        return v

"""1-D motion profiles: VirtualRobot (trapezoidal trajectory) and SpeedProfileGenerator."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from robotarena.control._arrays import (
    SCALAR_MAX,
    ArrayLikeFloat,
    BoolArray,
    FloatArray,
    FloatOrArray,
    Numeric,
    as_floats,
    check_dt,
    common_size,
    const,
    fmin,
    is_scalar_params,
    operand,
    param,
)

Op = Callable[[Any], Any]
Op2 = Callable[[Any, Any], Any]


def profile_law(p: Numeric, v: Numeric, distance: Numeric, accel_dt: Numeric, v_max: Numeric,
                two_decel: Numeric, dt: Numeric, sqrt: Op = np.sqrt,
                minimum: Op2 = np.minimum) -> tuple[Any, Any, Any, Any, Any]:
    """One trapezoidal step of :class:`VirtualRobot` on arrays (numpy's functions) or on
    one robot's floats (:func:`math.sqrt`, :func:`fmin`: bitwise the same):
    ``(p, v, v_capped, v_brake, v_new)`` after it (m, m/s; the last three feed ``phase``)."""
    remaining = distance - p
    v_capped = minimum(v + accel_dt, v_max)
    v_brake = sqrt(two_decel * remaining)
    v_new = minimum(v_capped, v_brake)
    # the arriving step covers just the remaining distance (0 once at the target);
    # new arrays rather than in-place updates: cheaper at small N, equal results
    return (minimum(p + v_new * dt, distance), minimum(v_new, remaining / dt), v_capped,
            v_brake, v_new)



class VirtualRobot:
    """A point moving from 0 to ``distance`` (m) with a trapezoidal speed profile.

    Each ``evaluate(dt)`` applies
    ``v = min(v + accel*dt, v_max, sqrt(2*decel*remaining))`` and ``p += v*dt``; the step
    that would pass the target lands on it exactly (``v`` of that step is
    ``remaining/dt``, 0 afterwards) and sets ``phase`` to TARGET. ``phase`` names the
    binding term: ACCEL while speeding up, CRUISE at ``v_max``, DECEL on the braking
    curve. The profile is triangular (never CRUISE) when
    ``distance < v_max**2/(2*accel) + v_max**2/(2*decel)``; a zero distance is TARGET at once.

    Parameters: distance (m, >= 0), v_max (m/s), accel and decel (m/s^2), all > 0;
    floats or arrays of shape (N,). ``p`` (m), ``v`` (m/s) and ``phase`` are floats/ints
    for all-scalar parameters, arrays otherwise.

    >>> vr = VirtualRobot(1.0, 0.5, 1.0, 1.0)
    >>> steps = 0
    >>> while vr.phase != VirtualRobot.TARGET:
    ...     vr.evaluate(0.01)
    ...     steps += 1
    >>> vr.p, steps
    (1.0, 247)
    >>> vr.evaluate(0.01); vr.p, vr.v, vr.phase
    (1.0, 0.0, 3)
    """

    ACCEL = 0
    CRUISE = 1
    DECEL = 2
    TARGET = 3

    def __init__(self, distance: ArrayLikeFloat, v_max: ArrayLikeFloat,
                 accel: ArrayLikeFloat, decel: ArrayLikeFloat) -> None:
        dist = param("distance", distance, nonnegative=True)
        self.v_max: FloatOrArray = param("v_max", v_max, positive=True, allow_inf=True)
        self.accel: FloatOrArray = param("accel", accel, positive=True)
        self.decel: FloatOrArray = param("decel", decel, positive=True)
        self._scalar = is_scalar_params(dist, self.v_max, self.accel, self.decel)
        n = common_size({"distance": dist, "v_max": self.v_max, "accel": self.accel,
                         "decel": self.decel})
        # hot-loop operands (0-d arrays for scalar parameters: same results, cheaper)
        self._two_decel = operand(2.0 * self.decel)
        self._v_max = operand(self.v_max)
        self.distance: FloatArray = np.broadcast_to(np.asarray(dist, dtype=np.float64), (n,)).copy()
        self._p: FloatArray = np.zeros(n)
        self._v: FloatArray = np.zeros(n)
        self._phase: npt.NDArray[np.int64] = np.where(self.distance == 0.0, self.TARGET,
                                                      self.ACCEL)
        # phase inputs of the last step (old speed, capped speed, braking speed, new speed):
        # the phase is derived from them only when read
        self._pending: tuple[Any, ...] | None = None  # arrays, or lists on floats
        self._accel_dt: FloatArray = const(0.0)
        self._dt: FloatArray = const(math.nan)
        self._dt_for = math.nan  # the dt that _accel_dt and _dt hold
        self._float_params_for = (math.nan, 0)
        self._float_params: tuple[list[float], ...] = ()

    @property
    def p(self) -> FloatOrArray:
        """Position along the motion (m), from 0 to ``distance``."""
        return float(self._p[0]) if self._scalar else self._p

    @property
    def v(self) -> FloatOrArray:
        """Speed used on the last step (m/s)."""
        return float(self._v[0]) if self._scalar else self._v

    @property
    def phase(self) -> int | npt.NDArray[np.int64]:
        """ACCEL, CRUISE, DECEL or TARGET (int, or array of them)."""
        phase = self._phase_array()
        return int(phase[0]) if self._scalar else phase

    def _phase_array(self) -> npt.NDArray[np.int64]:
        if self._pending is not None:
            v_old, v_capped, v_brake, v_new = (np.asarray(a) for a in self._pending)
            # the step arrived iff it was clamped onto the target (p_new >= distance)
            arrived = self._p == self.distance
            braking = v_brake < v_capped
            # by priority TARGET > DECEL > ACCEL (speed grew) > CRUISE, without where chains
            self._phase = np.maximum(np.maximum(3 * arrived, 2 * braking),
                                     self.CRUISE - (v_new > v_old))
            self._pending = None
        return self._phase

    def restart(self, distance: ArrayLikeFloat, mask: BoolArray | None = None) -> None:
        """Start a new motion of ``distance`` (m) from p = 0, v = 0; only ``mask`` rows if given."""
        dist = np.asarray(param("distance", distance, nonnegative=True), dtype=np.float64)
        sel = slice(None) if mask is None else mask
        phase = self._phase_array()  # before p and distance change
        self.distance[sel] = dist
        self._p[sel] = 0.0
        self._v[sel] = 0.0
        phase[sel] = np.where(dist == 0.0, self.TARGET, self.ACCEL)

    def evaluate(self, dt: float) -> None:
        """Advance the profile by ``dt`` (s)."""
        if not 0.0 < dt < math.inf:
            check_dt(dt)
        if dt != self._dt_for:  # accel*dt once per time step size, not per call
            self._accel_dt, self._dt, self._dt_for = operand(self.accel * dt), const(dt), dt
        if self._p.shape[0] <= SCALAR_MAX:
            self.evaluate_floats(dt)
            return
        p, v = self._p, self._v
        self._p, self._v, *pending = profile_law(p, v, self.distance, self._accel_dt,
                                                 self._v_max, self._two_decel, self._dt)
        self._pending = (v, *pending)

    def float_params(self, dt: float) -> tuple[list[float], ...]:
        """``(accel * dt, v_max, 2 * decel)`` per robot as floats for the step ``dt`` (s):
        the operands of :func:`profile_law` on one robot's floats (cached per dt)."""
        if dt != self._dt_for:
            check_dt(dt)
            self._accel_dt, self._dt, self._dt_for = operand(self.accel * dt), const(dt), dt
        n = self._p.shape[0]
        if self._float_params_for != (dt, n):
            self._float_params = (as_floats(self._accel_dt, n), as_floats(self._v_max, n),
                                  as_floats(self._two_decel, n))
            self._float_params_for = (dt, n)
        return self._float_params

    def evaluate_floats(self, dt: float) -> tuple[list[float], list[float]]:
        """:meth:`evaluate` on Python floats, robot by robot (N <= SCALAR_MAX; the same
        :func:`profile_law`, bitwise); returns the new positions and the distances (m)."""
        n = self._p.shape[0]
        accel_dt, v_max, two_decel = self.float_params(dt)
        p, v, distance = self._p.tolist(), self._v.tolist(), self.distance.tolist()
        p_new, v_out, capped, brake, v_new = p[:], v[:], v[:], v[:], v[:]
        for i in range(n):
            p_new[i], v_out[i], capped[i], brake[i], v_new[i] = profile_law(
                p[i], v[i], distance[i], accel_dt[i], v_max[i], two_decel[i], dt, math.sqrt,
                fmin)
        self._p, self._v = np.array(p_new), np.array(v_out)
        self._pending = (v, capped, brake, v_new)
        return p_new, distance


class SpeedProfileGenerator:
    """Signed speed (units/s) toward ``target`` from the remaining distance.

    With ``d = target - current``: ``desired = sign(d) * min(v_max, sqrt(2*decel*|d|))``.
    The output moves toward ``desired`` by at most ``accel*dt`` per step, except when
    braking in the same direction (``desired`` between 0 and the last output), where it
    drops to ``desired`` at once: the sqrt curve is itself the deceleration limit, so a
    target closer than the braking distance is still well defined. Works for positions
    (m) and, with angles as inputs, for headings (rad); pass wrapped angle errors then.

    >>> gen = SpeedProfileGenerator(1.0, 0.5, 1.0, 1.0)
    >>> gen.evaluate(0.1, 0.0), gen.evaluate(0.1, 0.0)
    (0.1, 0.2)
    >>> round(gen.evaluate(0.1, 0.995), 6)   # braking: sqrt(2*1*0.005)
    0.1
    """

    def __init__(self, target: ArrayLikeFloat, v_max: ArrayLikeFloat,
                 accel: ArrayLikeFloat, decel: ArrayLikeFloat) -> None:
        self.v_max: FloatOrArray = param("v_max", v_max, positive=True, allow_inf=True)
        self.accel: FloatOrArray = param("accel", accel, positive=True)
        self.decel: FloatOrArray = param("decel", decel, positive=True)
        self._scalar_params = is_scalar_params(self.v_max, self.accel, self.decel)
        self._two_decel = 2.0 * self.decel
        self._n = common_size({"v_max": self.v_max, "accel": self.accel, "decel": self.decel})
        self._v: FloatArray = np.zeros(self._n)
        self._scalar_target = True
        self.target: FloatOrArray = 0.0
        self.set_target(target)

    def set_target(self, target: ArrayLikeFloat) -> None:
        """Set the target (float or (N,)); keeps the current output speed."""
        self.target = param("target", target)
        self._scalar_target = isinstance(self.target, float)
        if isinstance(self.target, np.ndarray) and self.target.shape[0] != self._n:
            self._resize(self.target.shape[0])

    @property
    def v(self) -> FloatOrArray:
        """The last output speed."""
        return float(self._v[0]) if self._scalar_params and self._scalar_target else self._v

    def reset(self) -> None:
        """Set the output speed back to 0."""
        self._v.fill(0.0)

    def _resize(self, n: int) -> None:
        if self._n != 1 and n != self._n:
            raise ValueError(f"target/current has {n} entries but the generator has {self._n}")
        self._v = np.broadcast_to(self._v, (n,)).copy()
        self._n = n

    def evaluate(self, dt: float, current: ArrayLikeFloat) -> FloatOrArray:
        """Speed command for the position ``current`` over the step ``dt`` (s)."""
        check_dt(dt)
        cur = np.asarray(current, dtype=np.float64)
        if cur.ndim and cur.shape[0] != self._n:
            self._resize(cur.shape[0])
        d = self.target - cur
        v = self._v
        desired = np.copysign(np.minimum(np.sqrt(self._two_decel * np.abs(d)), self.v_max), d)
        step = self.accel * dt
        ramped = np.minimum(np.maximum(desired, v - step), v + step)
        # braking in the same direction: desired lies between 0 and the last output
        out = np.where(desired * (v - desired) >= 0.0, desired, ramped)
        self._v = out
        if cur.ndim == 0 and self._scalar_params and self._scalar_target:
            return float(out[0])
        return out

"""PIDSat: the course library's saturated PID controller, vectorised over N robots."""

from __future__ import annotations

import math

import numpy as np

from robotarena.control._arrays import (
    ArrayLikeFloat,
    BoolArray,
    FloatArray,
    FloatOrArray,
    check_dt,
    common_size,
    const,
    is_scalar_params,
    operand,
    param,
)


class PIDSat:
    """PID with output saturation and optional anti-windup (units follow the loop).

    ``e = target - current``; derivative ``(e - e_prev) / dt`` with ``e_prev`` starting at 0
    (a derivative kick on the first step, as in the course library); the integral accumulates
    ``ki * e * dt`` and, with ``antiwindup`` (default), is not updated while the PREVIOUS
    output was saturated; the output ``kp*e + integral + kd*derivative`` is clamped to
    ``+-saturation``. ``saturated`` is True where the unclamped output exceeded the limit.

    Parameters are floats or arrays of shape (N,). With scalar parameters and scalar inputs
    the output is a Python float; otherwise an array of shape (N,).

    >>> pid = PIDSat(2.0, 1.0, 0.0, 10.0)
    >>> pid.evaluate(0.1, 1.0, 0.25)   # 2*0.75 + 1*0.75*0.1
    1.575
    >>> PIDSat(100.0, 0.0, 0.0, 5.0).evaluate_error(0.1, -1.0)
    -5.0
    """

    def __init__(
        self,
        kp: ArrayLikeFloat,
        ki: ArrayLikeFloat,
        kd: ArrayLikeFloat,
        saturation: ArrayLikeFloat,
        antiwindup: bool = True,
    ) -> None:
        self.kp: FloatOrArray = param("kp", kp)
        self.ki: FloatOrArray = param("ki", ki)
        self.kd: FloatOrArray = param("kd", kd)
        self.saturation: FloatOrArray = param("saturation", saturation, positive=True,
                                              allow_inf=True)
        if not isinstance(antiwindup, bool | np.bool_):
            raise TypeError(f"antiwindup must be a bool, got {antiwindup!r}")
        self.antiwindup = bool(antiwindup)
        self._scalar_params = is_scalar_params(self.kp, self.ki, self.kd, self.saturation)
        self._n = common_size({"kp": self.kp, "ki": self.ki, "kd": self.kd,
                               "saturation": self.saturation})
        # hot-loop operands (0-d arrays for scalar parameters: same results, cheaper)
        self._kp, self._kd = operand(self.kp), operand(self.kd)
        self._saturation = operand(self.saturation)
        self._neg_saturation = operand(-self.saturation)
        # skip the work of gains that are zero for every robot (same result: 0 * finite = 0)
        self._derivative = bool(np.any(np.asarray(self.kd) != 0.0))
        self._integrating = bool(np.any(np.asarray(self.ki) != 0.0))
        self._scalar_out = self._scalar_params
        self._ki_dt: FloatArray = const(0.0)
        self._dt: FloatArray = const(math.nan)
        self._dt_for = math.nan  # the dt that _ki_dt and _dt hold
        self._allocate(self._n)

    def _allocate(self, n: int) -> None:
        self._n = n
        self._integral: FloatArray = np.zeros(n)
        self._prev_error: FloatArray = np.zeros(n)
        # the flags of the last output, or None: derive them from the unclamped output
        # ``_raw`` when needed (the anti-windup loop needs them every step, others rarely)
        self._unsat: BoolArray | None = np.ones(n, dtype=bool)
        self._raw: FloatArray = np.zeros(n)

    def reset(self) -> None:
        """Zero the integral and the previous error; clear the saturation flags."""
        self._integral.fill(0.0)
        self._prev_error.fill(0.0)
        self._unsat = np.ones(self._n, dtype=bool)

    @property
    def _unsaturated(self) -> BoolArray:
        """True where the last unclamped output was within the saturation limit."""
        if self._unsat is None:
            self._unsat = np.abs(self._raw) <= self._saturation
        return self._unsat

    @property
    def integral(self) -> FloatOrArray:
        """Accumulated ``sum(ki * e * dt)`` (output units)."""
        return float(self._integral[0]) if self._scalar_out else self._integral

    @property
    def prev_error(self) -> FloatOrArray:
        """Error of the previous evaluation (0 after construction or reset)."""
        return float(self._prev_error[0]) if self._scalar_out else self._prev_error

    @property
    def saturated(self) -> bool | BoolArray:
        """Whether the previous output hit the saturation limit."""
        if self._scalar_out:
            return not bool(self._unsaturated[0])
        return ~self._unsaturated

    def evaluate(self, dt: float, target: ArrayLikeFloat, current: ArrayLikeFloat
                 ) -> FloatOrArray:
        """Control output for ``target - current`` over the step ``dt`` (s)."""
        return self.evaluate_error(dt, np.subtract(target, current))

    def evaluate_error(self, dt: float, error: ArrayLikeFloat) -> FloatOrArray:
        """Control output for the error ``error`` over the step ``dt`` (s)."""
        if dt != self._dt_for:  # ki*dt once per time step size, not per call
            check_dt(dt)
            self._ki_dt, self._dt, self._dt_for = operand(self.ki * dt), const(dt), dt
        # the hot loop passes float64 arrays of shape (N,): skip the conversion then
        e = error if type(error) is np.ndarray and error.dtype == np.float64 else np.asarray(
            error, dtype=np.float64)
        if e.ndim:
            if e.shape[0] != self._n:
                self._resize(e)
            self._scalar_out = False
        else:
            self._scalar_out = self._scalar_params
        # new arrays rather than in-place updates: cheaper at small N, equal results
        u = self._kp * e
        if self._integrating:
            increment = e * self._ki_dt
            if self.antiwindup:
                # no update where the previous output was saturated: adding exactly 0 there
                # (a 0/1 multiply is cheaper than a masked add)
                increment = increment * self._unsaturated
            self._integral = self._integral + increment
            u = u + self._integral
        elif u.ndim == 0 or u.shape[0] != self._n:
            u = u + self._integral  # shape (N,) like the state
        if self._derivative:
            u = u + self._kd * ((e - self._prev_error) / self._dt)
        self._prev_error[...] = e
        out = np.maximum(np.minimum(u, self._saturation), self._neg_saturation)
        if self._integrating and self.antiwindup:
            # unclamped == clamped exactly where |u| <= saturation (NaN counts as saturated)
            self._unsat = out == u
        else:
            self._unsat, self._raw = None, u
        return float(out[0]) if self._scalar_out else out

    def _resize(self, e: FloatArray) -> None:
        if e.ndim != 1:
            raise ValueError(f"error must be a float or an array of shape (N,), "
                             f"got shape {e.shape}")
        if not self._scalar_params or self._n != 1:
            raise ValueError(f"error has {e.shape[0]} entries but the controller has {self._n}")
        n = e.shape[0]
        integral, prev, unsat = self._integral, self._prev_error, self._unsaturated
        self._allocate(n)
        self._integral[:] = integral
        self._prev_error[:] = prev
        self._unsat = np.broadcast_to(unsat, (n,)).copy()

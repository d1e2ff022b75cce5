"""PIDSat: the course library's saturated PID controller, vectorised over N robots."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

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
    fmax,
    fmin,
    is_scalar_params,
    operand,
    param,
)


def pid_law(e: Numeric, prev: Numeric, integral: Numeric, unsat: Numeric, kp: Numeric,
            ki_dt: Numeric, kd: Numeric, dt: Numeric, integrating: bool, derivative: bool,
            u_plus_integral: bool) -> tuple[Numeric, Numeric]:
    """The PID's unclamped output and new integral, on floats or on arrays alike.

    ``e`` the error, ``prev`` the previous one, ``unsat`` the previous output's
    not-saturated flag (None: no anti-windup), ``ki_dt`` = ki * dt. Gains that are zero for
    every robot are skipped (``integrating``, ``derivative`` False: the same result, as
    0 * finite = 0); ``u_plus_integral`` adds the (zero) integral anyway, which broadcasts a
    scalar error to the state's shape. Operators only, so both paths round alike.
    """
    u = kp * e
    if integrating:
        increment = e * ki_dt
        if unsat is not None:
            # no update where the previous output was saturated: adding exactly 0 there
            # (a 0/1 multiply is cheaper than a masked add)
            increment = increment * unsat
        integral = integral + increment
        u = u + integral
    elif u_plus_integral:
        u = u + integral
    if derivative:
        u = u + kd * ((e - prev) / dt)
    return u, integral


def pid_float(e: float, prev: float, integral: float, unsat: bool | None, kp: float,
              ki_dt: float, kd: float, saturation: float, dt: float, integrating: bool,
              derivative: bool, u_plus_integral: bool = False) -> tuple[float, float, float]:
    """One robot's PIDSat step on floats: ``(output, unclamped output, new integral)``,
    :func:`pid_law` then the clamp to ``+-saturation`` (``np.minimum``/``np.maximum``'s
    rounding and NaN, as the array path); output == unclamped where not saturated."""
    u, integral = pid_law(e, prev, integral, unsat, kp, ki_dt, kd, dt, integrating,
                          derivative, u_plus_integral)
    return fmax(fmin(u, saturation), -saturation), u, integral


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
        self._float_params_for = (math.nan, 0)
        self._float_params: tuple[Any, ...] = ()
        self._allocate(self._n)

    def _allocate(self, n: int) -> None:
        self._n = n
        # up to SCALAR_MAX robots the state is kept as lists of floats (see _floats)
        self._on_floats = n <= SCALAR_MAX
        zeros: Numeric = [0.0] * n if self._on_floats else np.zeros(n)
        self._integral: Numeric = zeros
        self._prev_error: Numeric = zeros.copy()
        # the flags of the last output, or None: derive them from the unclamped output
        # ``_raw`` when needed (the anti-windup loop needs them every step, others rarely)
        self._unsat: Numeric = [True] * n if self._on_floats else np.ones(n, dtype=bool)
        self._raw: Numeric = zeros.copy()

    def reset(self, rows: Sequence[int] | None = None) -> None:
        """Zero the integral and the previous error and clear the saturation flags: of every
        robot, or of the robots ``rows`` only (as if just built; the others keep theirs)."""
        if rows is None:
            self._allocate(self._n)
            return
        picked = [int(i) for i in rows]
        if self._on_floats:  # lists of floats, owned here
            state: list[Any] = [self._integral, self._prev_error, self._raw, self._unsat]
            for i in picked:
                for values, fresh in zip(state, (0.0, 0.0, 0.0, True), strict=True):
                    if values is not None:
                        values[i] = fresh
            return
        self._integral = np.array(self._integral, dtype=np.float64)
        self._prev_error = np.array(self._prev_error, dtype=np.float64)
        self._raw = np.array(self._raw, dtype=np.float64)
        self._integral[picked] = self._prev_error[picked] = self._raw[picked] = 0.0
        if self._unsat is not None:
            self._unsat = np.array(self._unsat, dtype=bool)
            self._unsat[picked] = True

    @property
    def _unsaturated(self) -> BoolArray:
        """True where the last unclamped output was within the saturation limit."""
        if self._unsat is None:
            self._unsat = np.abs(np.asarray(self._raw)) <= self._saturation
            if self._on_floats:
                self._unsat = self._unsat.tolist()
        return np.asarray(self._unsat)

    @property
    def integral(self) -> FloatOrArray:
        """Accumulated ``sum(ki * e * dt)`` (output units)."""
        integral = np.array(self._integral, dtype=np.float64)
        return float(integral[0]) if self._scalar_out else integral

    @property
    def prev_error(self) -> FloatOrArray:
        """Error of the previous evaluation (0 after construction or reset)."""
        prev = np.array(self._prev_error, dtype=np.float64)
        return float(prev[0]) if self._scalar_out else prev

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

    def _set_dt(self, dt: float) -> None:
        if dt != self._dt_for:  # ki*dt once per time step size, not per call
            check_dt(dt)
            self._ki_dt, self._dt, self._dt_for = operand(self.ki * dt), const(dt), dt

    def evaluate_error(self, dt: float, error: ArrayLikeFloat) -> FloatOrArray:
        """Control output for the error ``error`` over the step ``dt`` (s)."""
        self._set_dt(dt)
        # the hot loop passes float64 arrays of shape (N,): skip the conversion then
        e = error if type(error) is np.ndarray and error.dtype == np.float64 else np.asarray(
            error, dtype=np.float64)
        if e.ndim:
            if e.shape[0] != self._n:
                self._resize(e)
            self._scalar_out = False
        else:
            self._scalar_out = self._scalar_params
        if self._on_floats:
            errors = e.tolist() if e.ndim else [float(e)] * self._n
            floats = self._floats(errors, e.ndim == 0)
            return floats[0] if self._scalar_out else np.array(floats)
        aw = self._integrating and self.antiwindup
        u, self._integral = pid_law(
            e, self._prev_error, self._integral, self._unsaturated if aw else None,
            self._kp, self._ki_dt, self._kd, self._dt, self._integrating, self._derivative,
            u_plus_integral=e.ndim == 0 or e.shape[0] != self._n)
        self._prev_error[...] = e
        out: Numeric = np.maximum(np.minimum(u, self._saturation), self._neg_saturation)
        if aw:
            # unclamped == clamped exactly where |u| <= saturation (NaN counts as saturated)
            self._unsat = out == u
        else:
            self._unsat, self._raw = None, u
        return float(out[0]) if self._scalar_out else out

    def evaluate_floats(self, dt: float, errors: list[float]) -> list[float]:
        """:meth:`evaluate_error` for N <= SCALAR_MAX robots on lists of floats (one error
        per robot in, one output per robot out): the control bank's small-N path."""
        self._set_dt(dt)
        if len(errors) != self._n or not self._on_floats:
            return np.asarray(self.evaluate_error(dt, np.array(errors, dtype=np.float64))
                              ).reshape(-1).tolist()
        self._scalar_out = False
        return self._floats(errors, False)

    def float_operands(self, dt: float) -> tuple[Any, ...]:
        """The step ``dt`` (s) on one robot's floats: ``(kp, kd, saturation, ki * dt)`` as
        lists (one float per robot), then ``dt``, ``integrating`` and ``derivative`` (the
        flags of :func:`pid_law`); cached per dt."""
        self._set_dt(dt)
        n = self._n
        if self._float_params_for != (self._dt_for, n):  # once per dt and robot count
            self._float_params = (as_floats(self._kp, n), as_floats(self._kd, n),
                                  as_floats(self._saturation, n), as_floats(self._ki_dt, n),
                                  self._dt_for, self._integrating, self._derivative)
            self._float_params_for = (self._dt_for, n)
        return self._float_params

    def float_state(self) -> tuple[list[float], list[float], list[bool] | None]:
        """``(integral, previous error, not-saturated flags or None)`` as lists (N <=
        SCALAR_MAX): the state that :func:`pid_float` steps, robot by robot."""
        aw = self._integrating and self.antiwindup
        unsat = self._unsat if aw and self._unsat is not None else None
        if aw and unsat is None:
            unsat = self._unsaturated.tolist()
        return self._integral, self._prev_error, unsat

    def set_float_state(self, integral: list[float], errors: list[float], raw: list[float],
                        flags: list[bool]) -> None:
        """Keep one float step's state: new integrals, the errors, unclamped outputs and
        their not-saturated flags (lists, one per robot)."""
        self._integral, self._prev_error = integral, errors
        if self._integrating and self.antiwindup:
            self._unsat = flags
        else:
            self._unsat, self._raw = None, raw

    def _floats(self, errors: list[float], u_plus_integral: bool) -> list[float]:
        """The step on Python floats, robot by robot (N <= SCALAR_MAX): the same
        :func:`pid_law` as the array path, so bitwise the same outputs and state."""
        kp, kd, sat, ki_dt, dt, integrating, derivative = self.float_operands(self._dt_for)
        integral, prev, unsat = self.float_state()
        n = self._n
        new_integral, out, raw, flags = [0.0] * n, [0.0] * n, [0.0] * n, [True] * n
        for i in range(n):
            out[i], raw[i], new_integral[i] = pid_float(
                errors[i], prev[i], integral[i], unsat[i] if unsat is not None else None,
                kp[i], ki_dt[i], kd[i], sat[i], dt, integrating, derivative, u_plus_integral)
            flags[i] = out[i] == raw[i]
        self.set_float_state(new_integral, list(errors), raw, flags)
        return out

    def _resize(self, e: FloatArray) -> None:
        if e.ndim != 1:
            raise ValueError(f"error must be a float or an array of shape (N,), "
                             f"got shape {e.shape}")
        if not self._scalar_params or self._n != 1:
            raise ValueError(f"error has {e.shape[0]} entries but the controller has {self._n}")
        n = e.shape[0]
        integral = float(np.asarray(self._integral)[0])
        prev = float(np.asarray(self._prev_error)[0])
        unsat = bool(self._unsaturated[0])
        self._allocate(n)
        if self._on_floats:
            self._integral, self._prev_error = [integral] * n, [prev] * n
            self._unsat = [unsat] * n
        else:
            self._integral[:], self._prev_error[:] = integral, prev
            self._unsat = np.full(n, unsat)

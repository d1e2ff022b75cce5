"""The continuous-time Cart2D under zero-order-hold inputs (the reference of ``compare``).

Model (SI units, world frame: x right, y up, theta counter-clockwise from +x)::

    v' = (F - b v) / M        w' = (T - beta w) / Iz
    x' = v cos(theta)         y' = v sin(theta)        theta' = w

with F (N) and T (N m) held constant over each input interval ``[k dt, (k+1) dt)``.

How it is integrated (:func:`integrate_zoh`):

- ``v``, ``w`` and ``theta`` are linear ODEs with constant input on each interval,
  so they are solved in closed form: with ``a = b / M``,
  ``v(k dt + s) = v_k e^{-a s} + (F_k / M) phi1(a, s)`` and
  ``theta(k dt + s) = theta_k + w_k phi1(c, s) + (T_k / Iz) phi2(c, s)`` (``c = beta / Iz``),
  where ``phi1(a, s) = (1 - e^{-a s}) / a`` and ``phi2(a, s) = (s - phi1(a, s)) / a``
  (their limits ``s`` and ``s^2 / 2`` when ``a = 0``). The interval start values
  follow by recurrence.
- Only ``x`` and ``y`` need a numerical integrator. Their increments over the
  intervals are independent of one another given the closed-form ``v`` and
  ``theta``, so many intervals (:data:`CHUNK` intervals x robots at a time) are
  integrated together in one :func:`scipy.integrate.solve_ivp` call (DOP853,
  default ``rtol = 1e-10``, ``atol = 1e-12``) over the local time ``s in [0, dt]``,
  with a state vector of their ``x`` and ``y`` increments whose right-hand side
  is smooth (no input jumps inside); the increments are then summed. solve_ivp's
  error norm is an RMS over the components; the components are alike (one per
  interval), and the result is checked in the tests against
  :func:`integrate_zoh_stepwise`, which integrates the full five-state ODE with
  one solve_ivp per interval.

Cost (measured, one robot): 20 000 intervals (5 s at ``dt = 2.5e-4``) take about
50 ms; one solve_ivp per interval takes about 0.25 ms per interval, 5 s for the same.
"""

from __future__ import annotations

import math
from functools import partial
from itertools import accumulate

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp

from robotarena.control._arrays import FloatArray
from robotarena.robots.cart2d import CartState

RTOL = 1e-10
ATOL = 1e-12
CHUNK = 4096
"""Intervals (x robots) integrated together in one solve_ivp call."""

_SERIES_LIMIT = 0.1  # |a s| below which phi1/phi2 use their power series
_SERIES_TERMS = 14


def phi1(a: ArrayLike, s: ArrayLike) -> FloatArray:
    """``(1 - exp(-a s)) / a`` (``s`` when ``a = 0``): the response of ``y' = -a y + 1``."""
    a_arr, s_arr = np.broadcast_arrays(np.asarray(a, dtype=np.float64),
                                       np.asarray(s, dtype=np.float64))
    out = np.array(s_arr, dtype=np.float64, copy=True)
    nz = a_arr != 0
    out[nz] = -np.expm1(-a_arr[nz] * s_arr[nz]) / a_arr[nz]
    return out


def phi2(a: ArrayLike, s: ArrayLike) -> FloatArray:
    """``(s - phi1(a, s)) / a`` (``s^2 / 2`` when ``a = 0``): the integral of :func:`phi1`.

    Uses the series ``s^2 sum_n (-a s)^n / (n + 2)!`` where ``|a s|`` is small, to
    avoid the cancellation of the closed form.
    """
    a_arr, s_arr = np.broadcast_arrays(np.asarray(a, dtype=np.float64),
                                       np.asarray(s, dtype=np.float64))
    z = -a_arr * s_arr
    small = np.abs(z) < _SERIES_LIMIT
    series = np.zeros(z.shape)
    term = np.ones(z.shape)
    for n in range(_SERIES_TERMS):
        series += term / math.factorial(n + 2)
        term = term * z
    out = np.asarray(s_arr * s_arr * series, dtype=np.float64)
    big = ~small
    out[big] = (s_arr[big] - phi1(a_arr[big], s_arr[big])) / a_arr[big]
    return out


def _as_inputs(force: ArrayLike, torque: ArrayLike) -> tuple[FloatArray, FloatArray]:
    f = np.asarray(force, dtype=np.float64)
    t = np.asarray(torque, dtype=np.float64)
    if f.ndim == 1:
        f = f[:, None]
    if t.ndim == 1:
        t = t[:, None]
    if f.ndim != 2 or f.shape != t.shape:
        raise ValueError(f"force and torque must both have shape (K, N) (or (K,)), got "
                         f"{np.shape(force)} and {np.shape(torque)}")
    if not (np.isfinite(f).all() and np.isfinite(t).all()):
        raise ValueError("force and torque must be finite")
    return f, t


def _params(n: int, *values: ArrayLike) -> list[FloatArray]:
    return [np.broadcast_to(np.asarray(v, dtype=np.float64), (n,)).copy() for v in values]


def _check(dt: float, mass: FloatArray, b: FloatArray, beta: FloatArray, Iz: FloatArray) -> None:
    if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a finite number > 0 s, got {dt!r}")
    for name, arr, positive in (("mass", mass, True), ("Iz", Iz, True), ("b", b, False),
                                ("beta", beta, False)):
        bad = ~np.isfinite(arr) | ((arr <= 0) if positive else (arr < 0))
        if bad.any():
            need = "> 0" if positive else ">= 0"
            raise ValueError(f"{name} must be finite and {need}, got {arr[bad][0]!r}")


def _decayed(a: float, y: float, d: float) -> float:
    """One step of :func:`_recurrence`: ``d + a y``."""
    return d + a * y


def _recurrence(decay: FloatArray, drive: FloatArray, start: FloatArray) -> FloatArray:
    """``y_{k+1} = decay y_k + drive_k`` for each column; returns y_0..y_K, shape (K+1, N)."""
    k, n = drive.shape
    out = np.empty((k + 1, n))
    for j, (a, y0) in enumerate(zip(decay.tolist(), start.tolist(), strict=True)):
        # the rounding of scipy.signal.lfilter([1], [1, -a], ...) (tested), without the
        # 0.4 s that importing scipy.signal costs every compare
        out[:, j] = list(accumulate(drive[:, j].tolist(), partial(_decayed, a), initial=y0))
    return out


def _position_increments(v0: FloatArray, w0: FloatArray, th0: FloatArray, fm: FloatArray,
                         ti: FloatArray, a: FloatArray, c: FloatArray, dt: float, rtol: float,
                         atol: float) -> tuple[FloatArray, FloatArray]:
    """``x`` and ``y`` increments over independent intervals (flat arrays, one per interval).

    Each interval starts at speed ``v0``, turn rate ``w0``, heading ``th0`` with
    ``F / M = fm`` and ``T / Iz = ti`` held; the intervals are integrated together,
    :data:`CHUNK` at a time (bounded memory; solve_ivp's RMS error norm then
    averages over at most that many alike components).
    """
    dx = np.empty(v0.size)
    dy = np.empty(v0.size)
    for lo in range(0, v0.size, CHUNK):
        sl = slice(lo, min(lo + CHUNK, v0.size))
        v_, w_, th_, f_, t_, a_, c_ = (arr[sl] for arr in (v0, w0, th0, fm, ti, a, c))

        def rhs(s: float, _state: FloatArray, v_: FloatArray = v_, w_: FloatArray = w_,
                th_: FloatArray = th_, f_: FloatArray = f_, t_: FloatArray = t_,
                a_: FloatArray = a_, c_: FloatArray = c_) -> FloatArray:
            speed = v_ * np.exp(-a_ * s) + f_ * phi1(a_, s)
            heading = th_ + w_ * phi1(c_, s) + t_ * phi2(c_, s)
            return np.concatenate((speed * np.cos(heading), speed * np.sin(heading)))

        size = v_.size
        sol = solve_ivp(rhs, (0.0, dt), np.zeros(2 * size), method="DOP853", rtol=rtol,
                        atol=atol, t_eval=[dt])
        if not sol.success:  # pragma: no cover - smooth bounded right-hand side
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        dx[sl] = sol.y[:size, -1]
        dy[sl] = sol.y[size:, -1]
    return dx, dy


def integrate_zoh(
    start: ArrayLike,
    force: ArrayLike,
    torque: ArrayLike,
    dt: float,
    mass: ArrayLike,
    b: ArrayLike,
    beta: ArrayLike,
    Iz: ArrayLike,
    speed: ArrayLike | None = None,
    rtol: float = RTOL,
    atol: float = ATOL,
) -> CartState:
    """The continuous model at every interval boundary under zero-order-hold inputs.

    Args:
        start: start poses ``(x, y, theta)``, shape (N, 3) or (3,).
        force: F_k in N along the heading, shape (K, N) (or (K,) for one robot).
        torque: T_k in N m, same shape.
        dt: input interval, s.
        mass, b, beta, Iz: M (kg), b (N s/m), beta (N m s/rad), Iz (kg m^2), scalars or (N,).
        speed: start speeds ``(v, w)``, shape (N, 2) (default at rest).
        rtol, atol: solve_ivp tolerances for the position integral.

    Returns:
        A :class:`CartState` whose fields have shape (K+1, N): row k is the state at
        ``t = k dt`` (row 0 the start).

    >>> s = integrate_zoh((0.0, 0.0, 0.0), [1.0] * 1000, [0.0] * 1000, 1e-3, 1.0, 0.8, 0.8, 0.01)
    >>> round(float(s.v[-1, 0]), 12) == round((1 - math.exp(-0.8)) / 0.8, 12)
    True
    """
    f, t = _as_inputs(force, torque)
    k_steps, n = f.shape
    pose = np.asarray(start, dtype=np.float64).reshape(-1, 3)
    if pose.shape[0] != n:
        raise ValueError(f"start has {pose.shape[0]} poses for {n} robots in force/torque")
    M, B, BETA, IZ = _params(n, mass, b, beta, Iz)
    _check(dt, M, B, BETA, IZ)
    vw = np.zeros((n, 2)) if speed is None else np.asarray(speed, dtype=np.float64).reshape(n, 2)
    a, c = B / M, BETA / IZ
    g_a, g_c, h_c = phi1(a, dt), phi1(c, dt), phi2(c, dt)
    fm, ti = f / M, t / IZ
    v = _recurrence(np.exp(-a * dt), fm * g_a, vw[:, 0])
    w = _recurrence(np.exp(-c * dt), ti * g_c, vw[:, 1])
    theta = np.empty((k_steps + 1, n))
    theta[0] = pose[:, 2]
    theta[1:] = pose[:, 2] + np.cumsum(w[:-1] * g_c + ti * h_c, axis=0)
    x = np.empty((k_steps + 1, n))
    y = np.empty((k_steps + 1, n))
    x[0], y[0] = pose[:, 0], pose[:, 1]
    if k_steps == 0:
        return CartState(x, y, theta, v, w)
    dx, dy = _position_increments(v[:-1].ravel(), w[:-1].ravel(), theta[:-1].ravel(),
                                  fm.ravel(), ti.ravel(), np.tile(a, k_steps),
                                  np.tile(c, k_steps), dt, rtol, atol)
    x[1:] = pose[:, 0] + np.cumsum(dx.reshape(k_steps, n), axis=0)
    y[1:] = pose[:, 1] + np.cumsum(dy.reshape(k_steps, n), axis=0)
    return CartState(x, y, theta, v, w)


def integrate_zoh_stepwise(
    start: ArrayLike,
    force: ArrayLike,
    torque: ArrayLike,
    dt: float,
    mass: float,
    b: float,
    beta: float,
    Iz: float,
    rtol: float = RTOL,
    atol: float = ATOL,
) -> CartState:
    """Reference for one robot: the full five-state ODE, one solve_ivp per input interval.

    Slow (milliseconds per interval); for cross-checking :func:`integrate_zoh` on
    short input sequences. Same arguments and result layout, N = 1.
    """
    f, t = _as_inputs(force, torque)
    if f.shape[1] != 1:
        raise ValueError(f"integrate_zoh_stepwise takes one robot, got {f.shape[1]}")
    pose = np.asarray(start, dtype=np.float64).reshape(3)
    state = np.array([pose[0], pose[1], pose[2], 0.0, 0.0])
    rows = [state.copy()]
    for fk, tk in zip(f[:, 0], t[:, 0], strict=True):
        def rhs(_s: float, q: FloatArray, fk: float = float(fk), tk: float = float(tk)
                ) -> FloatArray:
            return np.array([q[3] * math.cos(q[2]), q[3] * math.sin(q[2]), q[4],
                             (fk - b * q[3]) / mass, (tk - beta * q[4]) / Iz])

        sol = solve_ivp(rhs, (0.0, dt), state, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=[dt])
        state = sol.y[:, -1]
        rows.append(state.copy())
    arr = np.array(rows)
    return CartState(*(arr[:, i:i + 1] for i in range(5)))

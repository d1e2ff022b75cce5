"""The slides' analytic Cart2D model, vectorised over N robots.

Discrete model (slides, "Model Discretization"), step ``dt`` in s:

    v(k+1)     = v(k) (1 - b dt / M) + dt F(k) / M
    w(k+1)     = w(k) (1 - beta dt / Iz) + dt T(k) / Iz
    x(k+1)     = x(k) + v(k) dt cos(theta(k))
    y(k+1)     = y(k) + v(k) dt sin(theta(k))
    theta(k+1) = theta(k) + w(k) dt

with ``Iz = M r^2 / 2`` (uniform cylinder). Positions in m in the world frame,
theta in rad counter-clockwise from +x, v in m/s along the heading, w in rad/s.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray, Numeric

Trig = Callable[[Any], Any]

SCALAR_MAX = 8
"""Up to this many robots the robot models' per-step arithmetic (:func:`cart2d_step`, the
engine cylinders' forces) runs on Python floats, robot by robot; above it on numpy arrays.
numpy costs about 0.4-0.8 us a call whatever the array's length, so on a few robots floats
are faster (measured crossover 8-10 robots). Both ways run the same functions, operation
for operation, so the results are bitwise equal (tested)."""


class CartState(NamedTuple):
    """State of N carts, each field an array of shape (N,)."""

    x: FloatArray
    y: FloatArray
    theta: FloatArray
    v: FloatArray
    w: FloatArray


def linear_speed_update(v: Numeric, force: Numeric, dt: float, mass: Numeric,
                        b: Numeric) -> Numeric:
    """``v (1 - b dt / M) + dt F / M``: the slides' speed update, m/s.

    The engine cylinder (:func:`robotarena.robots.engine.drive`) repeats this arithmetic
    in the same order, so both models get bitwise-equal speeds from equal inputs. Floats
    or arrays alike.
    """
    return v * (1 - b * dt / mass) + dt * force / mass


def cart2d_update(x: Numeric, y: Numeric, theta: Numeric, v: Numeric, w: Numeric, force: Numeric,
                  torque: Numeric, dt: float, mass: Numeric, b: Numeric, beta: Numeric, Iz: Numeric,
                  cos: Trig = np.cos, sin: Trig = np.sin) -> tuple[Any, Any, Any, Any, Any]:
    """The model's step ``dt`` (s) on floats (one robot, with ``math.cos``/``math.sin``) or
    on arrays (N robots, with numpy's): ``(x, y, theta, v, w)`` after it, units as above."""
    return (x + v * dt * cos(theta), y + v * dt * sin(theta), theta + dt * w,
            linear_speed_update(v, force, dt, mass, b),
            linear_speed_update(w, torque, dt, Iz, beta))


def cart2d_step(
    state: CartState,
    force: ArrayLike,
    torque: ArrayLike,
    dt: float,
    mass: FloatArray,
    b: FloatArray,
    beta: FloatArray,
    Iz: FloatArray,
) -> CartState:
    """One step of the slides' model: state in, state out (shapes (N,)).

    ``force`` in N along the heading, ``torque`` in N m, ``dt`` in s. Up to
    :data:`SCALAR_MAX` robots the arithmetic runs on floats, robot by robot, through the
    same :func:`cart2d_update` (bitwise the same numbers, faster than numpy on a few).

    >>> one = np.ones(1)
    >>> s = CartState(0 * one, 0 * one, 0 * one, one, 0 * one)
    >>> s2 = cart2d_step(s, 0.0, 0.0, 0.1, one, one, one, one)
    >>> float(s2.x[0]), float(s2.v[0])
    (0.1, 0.9)
    """
    n = state.x.size
    if n > SCALAR_MAX:
        f = np.asarray(force, dtype=np.float64)
        t = np.asarray(torque, dtype=np.float64)
        return CartState(*cart2d_update(*state, f, t, dt, mass, b, beta, Iz))
    params = list(zip(*(per_robot_floats(a, n) for a in (mass, b, beta, Iz)), strict=True))
    return CartState(*np.array(cart2d_step_floats([per_robot_floats(a, n) for a in state],
                                                  per_robot_floats(force, n),
                                                  per_robot_floats(torque, n), dt, params)))


def cart2d_step_floats(state: Sequence[list[float]], force: list[float], torque: list[float],
                       dt: float, params: Sequence[tuple[float, float, float, float]]
                       ) -> list[list[float]]:
    """:func:`cart2d_step` on Python floats, robot by robot (N <= :data:`SCALAR_MAX`).

    ``state`` holds the lists x, y, theta, v, w (m, m, rad, m/s, rad/s), ``force`` (N) and
    ``torque`` (N m) one float per robot, ``params`` each robot's ``(M, b, beta, Iz)``.
    Returns the new state as the same five lists (the next call's input).
    """
    out: list[float] = []
    cos, sin = math.cos, math.sin
    for x, y, theta, v, w, fi, ti, (m, bi, be, iz) in zip(*state, force, torque, params,
                                                           strict=True):
        out += cart2d_update(x, y, theta, v, w, fi, ti, dt, m, bi, be, iz, cos, sin)
    return [out[k::5] for k in range(5)]


def per_robot_floats(values: ArrayLike, n: int) -> list[float]:
    """``values`` as n floats (a scalar is repeated)."""
    array = np.asarray(values, dtype=np.float64)
    return (array if array.shape == (n,) else np.broadcast_to(array, (n,))).tolist()


class Cart2D:
    """The slides' Cart2D, for one robot (floats) or N robots (arrays of shape (N,)).

    Args:
        _mass: M, kg.
        _radius: r, m (only used for ``Iz = M r^2 / 2``).
        _lin_friction: b, N s/m.
        _ang_friction: beta, N m s/rad.
        n: number of robots when all parameters are scalars and N > 1 is wanted.

    With scalar parameters (and n = 1) the state attributes are Python floats,
    exactly as on the slides; otherwise arrays of shape (N,).

    >>> cart = Cart2D(1, 0.15, 0.8, 0.8)
    >>> cart.evaluate(1e-3, 1.0, 0.0)
    >>> cart.v
    0.001
    """

    def __init__(
        self,
        _mass: ArrayLike,
        _radius: ArrayLike,
        _lin_friction: ArrayLike,
        _ang_friction: ArrayLike,
        n: int | None = None,
    ) -> None:
        params = [np.asarray(p, dtype=np.float64) for p in (_mass, _radius, _lin_friction,
                                                              _ang_friction)]
        self._scalar = all(p.ndim == 0 for p in params) and (n is None or n == 1)
        size = n if n is not None else max((p.size for p in params if p.ndim > 0), default=1)
        mass, radius, b, beta = (np.broadcast_to(p, (size,)).astype(np.float64) for p in params)
        for name, arr, strict in (("mass", mass, True), ("radius", radius, True),
                                  ("lin_friction", b, False), ("ang_friction", beta, False)):
            bad = ~np.isfinite(arr) | ((arr <= 0) if strict else (arr < 0))
            if bad.any():
                need = "> 0" if strict else ">= 0"
                raise ValueError(f"Cart2D {name} must be finite and {need}, got {arr[bad][0]!r}")
        self._M = mass
        self._b = b
        self._beta = beta
        self._Iz = 0.5 * mass * radius * radius
        zeros = np.zeros(size)
        self.state = CartState(zeros.copy(), zeros.copy(), zeros.copy(), zeros.copy(),
                               zeros.copy())

    def _out(self, arr: FloatArray) -> float | FloatArray:
        return float(arr[0]) if self._scalar else arr

    @property
    def n(self) -> int:
        """Number of robots."""
        return int(self._M.shape[0])

    @property
    def M(self) -> float | FloatArray:
        """Mass, kg."""
        return self._out(self._M)

    @property
    def b(self) -> float | FloatArray:
        """Linear friction, N s/m."""
        return self._out(self._b)

    @property
    def beta(self) -> float | FloatArray:
        """Angular friction, N m s/rad."""
        return self._out(self._beta)

    @property
    def Iz(self) -> float | FloatArray:
        """Moment of inertia ``M r^2 / 2``, kg m^2."""
        return self._out(self._Iz)

    def _field(self, index: int) -> float | FloatArray:
        return self._out(self.state[index])

    def _set_field(self, index: int, value: ArrayLike) -> None:
        arr = np.broadcast_to(np.asarray(value, dtype=np.float64), (self.n,)).copy()
        fields = list(self.state)
        fields[index] = arr
        self.state = CartState(*fields)

    x = property(lambda self: self._field(0), lambda self, v: self._set_field(0, v),
                 doc="Position x, m (world frame).")
    y = property(lambda self: self._field(1), lambda self, v: self._set_field(1, v),
                 doc="Position y, m (world frame).")
    theta = property(lambda self: self._field(2), lambda self, v: self._set_field(2, v),
                     doc="Heading, rad, counter-clockwise from +x.")
    v = property(lambda self: self._field(3), lambda self, v: self._set_field(3, v),
                 doc="Linear speed along the heading, m/s.")
    w = property(lambda self: self._field(4), lambda self, v: self._set_field(4, v),
                 doc="Angular speed, rad/s.")

    def set_pose(self, x: ArrayLike, y: ArrayLike, theta: ArrayLike) -> None:
        """Place the robot(s) at ``(x, y)`` m with heading ``theta`` rad, at rest."""
        size = (self.n,)
        self.state = CartState(
            np.broadcast_to(np.asarray(x, dtype=np.float64), size).copy(),
            np.broadcast_to(np.asarray(y, dtype=np.float64), size).copy(),
            np.broadcast_to(np.asarray(theta, dtype=np.float64), size).copy(),
            np.zeros(size),
            np.zeros(size),
        )

    def evaluate(self, delta_t: float, _force: ArrayLike, _torque: ArrayLike) -> None:
        """Advance one step of ``delta_t`` s under force (N) and torque (N m)."""
        self.state = cart2d_step(self.state, _force, _torque, delta_t, self._M, self._b,
                                 self._beta, self._Iz)

    def get_pose(self) -> tuple[float | FloatArray, float | FloatArray, float | FloatArray]:
        """``(x, y, theta)`` in m, m, rad."""
        return (self._field(0), self._field(1), self._field(2))

    def get_speed(self) -> tuple[float | FloatArray, float | FloatArray]:
        """``(v, w)`` in m/s, rad/s."""
        return (self._field(3), self._field(4))

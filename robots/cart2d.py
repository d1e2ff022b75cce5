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

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


class CartState(NamedTuple):
    """State of N carts, each field an array of shape (N,)."""

    x: FloatArray
    y: FloatArray
    theta: FloatArray
    v: FloatArray
    w: FloatArray


def linear_speed_update(
    v: FloatArray, force: FloatArray, dt: float, mass: FloatArray, b: FloatArray
) -> FloatArray:
    """``v (1 - b dt / M) + dt F / M``: the slides' speed update, m/s.

    The engine cylinder (robots/engine.py) repeats this arithmetic inline, in the
    same order, so both models get bitwise-equal speeds from equal inputs.
    """
    return v * (1 - b * dt / mass) + dt * force / mass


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

    ``force`` in N along the heading, ``torque`` in N m, ``dt`` in s.

    >>> one = np.ones(1)
    >>> s = CartState(0 * one, 0 * one, 0 * one, one, 0 * one)
    >>> s2 = cart2d_step(s, 0.0, 0.0, 0.1, one, one, one, one)
    >>> float(s2.x[0]), float(s2.v[0])
    (0.1, 0.9)
    """
    f = np.asarray(force, dtype=np.float64)
    t = np.asarray(torque, dtype=np.float64)
    v_new = linear_speed_update(state.v, f, dt, mass, b)
    w_new = linear_speed_update(state.w, t, dt, Iz, beta)
    x = state.x + state.v * dt * np.cos(state.theta)
    y = state.y + state.v * dt * np.sin(state.theta)
    theta = state.theta + dt * state.w
    return CartState(x, y, theta, v_new, w_new)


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

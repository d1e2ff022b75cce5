"""Array helpers shared by the controllers: parameter validation and the scalar/array switch.

Every controller keeps its state as float64 arrays of shape (N,), N = 1 for scalar use.
A parameter stays a Python float when it was given as a scalar (cheaper arithmetic in the
hot loop); otherwise it is a 1-D array whose length fixes N.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.int64]
#: A float or a numpy array of shape (N,).
FloatOrArray = float | FloatArray
Numeric: TypeAlias = Any
"""A Python float (or bool) or a numpy array of shape (N,): the control and motion laws run
unchanged on either (the float path is several times faster for a few robots). Typed as Any
on purpose, once: numpy's stubs cannot say "the kind that came in goes out" for code made of
operators only (a constrained TypeVar fails on numpy's scalar and bool promotions)."""
#: What the public API accepts for a per-robot quantity.
ArrayLikeFloat = float | int | Sequence[float] | FloatArray


def param(
    name: str,
    value: ArrayLikeFloat,
    *,
    positive: bool = False,
    nonnegative: bool = False,
    allow_inf: bool = False,
) -> FloatOrArray:
    """Validate a parameter: a float or 1-D array; returns a float or a float64 copy.

    Raises TypeError for non-numeric values and ValueError naming ``name`` for NaN,
    infinities (unless ``allow_inf``), values out of range and bad shapes.
    """
    if isinstance(value, str | bytes):
        raise TypeError(f"{name} must be a float or an array of floats, got {value!r}")
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a float or an array of floats, got {value!r}") from exc
    if arr.ndim > 1 or (arr.ndim == 1 and arr.size == 0):
        raise ValueError(f"{name} must be a float or a non-empty array of shape (N,), "
                         f"got shape {arr.shape}")
    allowed = "a finite number" if not allow_inf else "a number (inf allowed)"
    bad = np.isnan(arr)
    if not allow_inf:
        bad |= np.isinf(arr)
    if positive:
        bad |= ~(arr > 0)
        allowed = f"{allowed} > 0"
    elif nonnegative:
        bad |= ~(arr >= 0)
        allowed = f"{allowed} >= 0"
    if bad.any():
        shown = float(arr) if arr.ndim == 0 else float(arr[np.argmax(bad)])
        raise ValueError(f"{name} must be {allowed}, got {shown!r}")
    return float(arr) if arr.ndim == 0 else arr


def check_dt(dt: float) -> None:
    """Raise ValueError unless the time step ``dt`` (s) is finite and > 0."""
    if not 0.0 < dt < np.inf:
        raise ValueError(f"dt must be a finite time step > 0 s, got {dt!r}")


def common_size(named: dict[str, FloatOrArray | FloatArray], n: int | None = None) -> int:
    """The robot count N shared by the array-valued entries (1 if all are scalars).

    Raises ValueError naming the entry whose length disagrees.
    """
    for name, value in named.items():
        if isinstance(value, np.ndarray) and value.ndim == 1:
            if n is None or n == 1:
                n = value.shape[0]
            elif value.shape[0] not in (n, 1):
                raise ValueError(f"{name} has {value.shape[0]} entries but other parameters "
                                 f"or inputs have {n}; all arrays must have shape (N,)")
    return 1 if n is None else n


def is_scalar_params(*values: FloatOrArray) -> bool:
    """True when every parameter is a Python float."""
    return all(isinstance(v, float) for v in values)


def points(name: str, value: object) -> FloatArray:
    """Validate (x, y) or an (N, 2) array of points (m); returns float64 of shape (2,) or (N, 2)."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an (x, y) pair or an (N, 2) array, got {value!r}") from exc
    if arr.shape[-1:] != (2,) or arr.ndim > 2:
        raise ValueError(f"{name} must be an (x, y) pair or an (N, 2) array, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must hold finite coordinates, got {value!r}")
    return arr


def rows(value: object) -> FloatArray:
    """An input as a float64 array of shape (N,) (a scalar becomes shape (1,))."""
    arr = np.asarray(value, dtype=np.float64)
    return arr.reshape(1) if arr.ndim == 0 else arr


def const(value: float) -> FloatArray:
    """A read-only 0-d float64 array holding ``value``.

    As an operand of a ufunc on float64 arrays it gives the same result as the Python
    float, but is cheaper (no conversion on every call): the hot loops use these.
    """
    arr = np.array(value, dtype=np.float64)
    arr.flags.writeable = False
    return arr


def operand(value: FloatOrArray) -> FloatArray:
    """A parameter as a hot-loop operand: arrays unchanged, floats as :func:`const`."""
    return const(value) if isinstance(value, float) else value


SCALAR_MAX = 8
"""Up to this many robots the controllers' hot loops run on Python floats, robot by robot,
through the same arithmetic as their numpy path (bitwise the same numbers, tested):
numpy costs about 0.4-0.8 us a call whatever the length of its arrays, a float operation
some 30 ns. The robot models switch at the same count
(:data:`robotarena.robots.cart2d.SCALAR_MAX`)."""


def fmin(a: float, b: float) -> float:
    """``np.minimum`` on two floats, bitwise: NaN if either is NaN, ``b`` on a tie (so
    ``fmin(0.0, -0.0)`` is -0.0, as numpy gives)."""
    return a if a < b or a != a else b


def fmax(a: float, b: float) -> float:
    """``np.maximum`` on two floats, bitwise (NaN if either is NaN, ``b`` on a tie)."""
    return a if a > b or a != a else b


def fclamp(values: list[float], limits: list[float]) -> list[float]:
    """Each value clamped to +-its limit, as ``np.minimum(np.maximum(v, -m), m)`` rounds
    (lists of floats, one per robot)."""
    return [fmin(fmax(v, -m), m) for v, m in zip(values, limits, strict=True)]


def frint(x: float) -> float:
    """``np.rint`` on a float, bitwise (half to even; a zero keeps the sign of ``x``;
    NaN and infinities unchanged)."""
    return math.copysign(float(round(x)), x) if x - x == 0.0 else x


def ffloor(x: float) -> float:
    """``np.floor`` on a float, bitwise (a zero keeps the sign of ``x``; NaN and
    infinities unchanged)."""
    return math.copysign(float(math.floor(x)), x) if x - x == 0.0 else x


def as_floats(value: FloatOrArray, n: int) -> list[float]:
    """A parameter or hot-loop operand (float, 0-d or (N,) array) as n Python floats."""
    return [float(value)] * n if np.ndim(value) == 0 else np.asarray(value).tolist()

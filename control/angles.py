"""Angle helpers (rad)."""

from __future__ import annotations

from typing import overload

import numpy as np

from robotarena.control._arrays import FloatArray, const

TWO_PI = 2.0 * np.pi
INV_TWO_PI = 1.0 / TWO_PI
# the same numbers as read-only 0-d arrays: cheaper ufunc operands than Python floats
_TWO_PI, _INV_TWO_PI, _PI, _NEG_PI = const(TWO_PI), const(INV_TWO_PI), const(np.pi), const(-np.pi)


@overload
def normalize_angle(a: float) -> float: ...
@overload
def normalize_angle(a: FloatArray) -> FloatArray: ...
def normalize_angle(a: float | FloatArray) -> float | FloatArray:
    """Wrap an angle (rad) into [-pi, pi); floats give floats, arrays give arrays.

    Angles already in range come back unchanged (so the function is idempotent);
    others are ``a + 2*pi*k`` to rounding. NaN and infinities give NaN.

    >>> normalize_angle(3 * np.pi / 2)
    -1.5707963267948966
    >>> normalize_angle(np.pi)
    -3.141592653589793
    >>> normalize_angle(np.array([0.5, -7.0])).round(6).tolist()
    [0.5, -0.716815]
    """
    arr = np.asarray(a, dtype=np.float64)
    # fast path: one floor; exact (r == a) for in-range angles whenever r lands in range
    r = arr - _TWO_PI * np.floor((arr + _PI) * _INV_TWO_PI)
    ok = (r >= _NEG_PI) & (r < _PI)
    if np.count_nonzero(ok) != ok.size:  # rounding at the edges, huge angles, NaN
        r = np.where(ok, r, _wrap_exact(arr))
    if r.ndim == 0 and not isinstance(a, np.ndarray):
        return float(r)
    return r


def _wrap_exact(arr: FloatArray) -> FloatArray:
    """Slow but always in range: in-range angles unchanged, others through fmod."""
    wrapped = np.mod(arr + np.pi, TWO_PI) - np.pi
    # mod can round up to exactly 2*pi for tiny negative arguments, which would give +pi
    wrapped = np.where(wrapped >= np.pi, -np.pi, wrapped)
    return np.where((arr >= -np.pi) & (arr < np.pi), arr, wrapped)

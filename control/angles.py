"""Angle helpers (rad)."""

from __future__ import annotations

from typing import overload

import numpy as np

from robotarena.control._arrays import FloatArray

TWO_PI = 2.0 * np.pi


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
    wrapped = np.mod(arr + np.pi, TWO_PI) - np.pi
    # mod can round up to exactly 2*pi for tiny negative arguments, which would give +pi
    wrapped = np.where(wrapped >= np.pi, -np.pi, wrapped)
    out = np.where((arr >= -np.pi) & (arr < np.pi), arr, wrapped)
    if out.ndim == 0 and not isinstance(a, np.ndarray):
        return float(out)
    return out

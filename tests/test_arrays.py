"""The controllers' float helpers: numpy's minimum, maximum, rint and floor, bitwise."""

from __future__ import annotations

import itertools

import numpy as np

from robotarena.control._arrays import ffloor, fmax, fmin, frint

EDGES = [0.0, -0.0, 0.3, -0.3, 0.5, -0.5, 1.5, 2.5, -2.5, 1.0, -1.0, 1e300, -1e300,
         4503599627370497.0, np.inf, -np.inf, np.nan]


def _bits(values: list[float]) -> bytes:
    return np.array(values, dtype=np.float64).tobytes()


def test_min_and_max_agree_with_numpy_on_ties_zeros_and_nan() -> None:
    pairs = list(itertools.product(EDGES, EDGES))
    a, b = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
    assert _bits([fmin(x, y) for x, y in pairs]) == np.minimum(a, b).tobytes()
    assert _bits([fmax(x, y) for x, y in pairs]) == np.maximum(a, b).tobytes()


def test_rint_and_floor_agree_with_numpy_including_signed_zeros() -> None:
    values = EDGES + np.random.default_rng(0).normal(0, 4, 2000).tolist()
    array = np.array(values)
    assert _bits([frint(x) for x in values]) == np.rint(array).tobytes()
    assert _bits([ffloor(x) for x in values]) == np.floor(array).tobytes()

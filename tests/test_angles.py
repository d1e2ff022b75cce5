"""normalize_angle: range, idempotence, equivalence modulo 2*pi, scalar/array agreement."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robotarena.control import normalize_angle

angles = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


@given(angles)
def test_range_is_half_open(a: float) -> None:
    r = normalize_angle(a)
    assert isinstance(r, float)
    assert -math.pi <= r < math.pi


@given(angles)
def test_idempotent(a: float) -> None:
    r = normalize_angle(a)
    assert normalize_angle(r) == r


@given(angles)
def test_equals_a_plus_whole_turns(a: float) -> None:
    r = normalize_angle(a)
    k = round((r - a) / (2 * math.pi))
    assert math.isclose(r, a + 2 * math.pi * k, abs_tol=1e-9 * max(1.0, abs(a)))


@given(st.floats(min_value=-math.pi, max_value=math.pi, exclude_max=True))
def test_in_range_values_unchanged(a: float) -> None:
    assert normalize_angle(a) == a


def test_boundaries() -> None:
    assert normalize_angle(math.pi) == -math.pi
    assert normalize_angle(-math.pi) == -math.pi
    assert normalize_angle(-1e-300) == -1e-300
    assert normalize_angle(3 * math.pi / 2) == -math.pi / 2
    assert math.isclose(normalize_angle(-7.0), -7.0 + 2 * math.pi)


@given(st.lists(st.floats(min_value=-1e300, max_value=1e300), min_size=1, max_size=20))
def test_array_matches_scalar_exactly(values: list[float]) -> None:
    arr = normalize_angle(np.array(values))
    assert isinstance(arr, np.ndarray)
    assert arr.tolist() == [normalize_angle(v) for v in values]
    assert ((arr >= -math.pi) & (arr < math.pi)).all()


def test_nan_propagates() -> None:
    assert math.isnan(normalize_angle(float("nan")))

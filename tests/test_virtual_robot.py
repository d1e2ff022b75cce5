"""VirtualRobot and SpeedProfileGenerator: profile invariants, edge cases, vectorisation."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotarena.control import SCALAR_MAX, SpeedProfileGenerator, VirtualRobot

VR = VirtualRobot


def run_profile(vr: VirtualRobot, dt: float, max_steps: int = 200_000
                ) -> tuple[list[float], list[int]]:
    speeds, phases = [], []
    for _ in range(max_steps):
        if vr.phase == VR.TARGET:
            break
        vr.evaluate(dt)
        speeds.append(vr.v)
        phases.append(vr.phase)
    return speeds, phases  # type: ignore[return-value]


@pytest.mark.parametrize(("distance", "v_max", "accel", "decel"), [
    (1.0, 0.5, 1.0, 1.0),      # trapezoid
    (2.0, 1.5, 2.0, 0.5),      # asymmetric trapezoid
    (0.1, 1.5, 2.0, 2.0),      # triangle
    (1e-4, 1.0, 1.0, 1.0),     # a few steps
])
def test_profile_invariants(distance: float, v_max: float, accel: float, decel: float) -> None:
    dt = 1e-3
    vr = VR(distance, v_max, accel, decel)
    speeds, phases = run_profile(vr, dt)
    assert vr.p == distance  # exactly at the target
    assert sum(v * dt for v in speeds) == pytest.approx(distance, rel=1e-9, abs=1e-12)
    assert max(speeds) <= v_max
    assert phases == sorted(phases)  # ACCEL -> CRUISE -> DECEL -> TARGET, never back
    triangular = distance < v_max**2 / (2 * accel) + v_max**2 / (2 * decel)
    assert (VR.CRUISE in phases) is (not triangular)
    vr.evaluate(dt)
    assert (vr.p, vr.v, vr.phase) == (distance, 0.0, VR.TARGET)


def test_trapezoid_duration_matches_closed_form() -> None:
    # d=1, v=0.5, a=d=1: 0.5 s ramp up, 1.5 s cruise, 0.5 s ramp down
    speeds, _ = run_profile(VR(1.0, 0.5, 1.0, 1.0), 1e-3)
    assert len(speeds) * 1e-3 == pytest.approx(2.5, abs=0.01)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.2, 2.0), st.floats(0.5, 4.0), st.floats(0.5, 4.0), st.floats(0.01, 0.99))
def test_short_distance_never_cruises(v_max: float, accel: float, decel: float,
                                      fraction: float) -> None:
    distance = fraction * (v_max**2 / (2 * accel) + v_max**2 / (2 * decel))
    speeds, phases = run_profile(VR(distance, v_max, accel, decel), 1e-3)
    assert VR.CRUISE not in phases
    assert sum(speeds) * 1e-3 == pytest.approx(distance, rel=1e-9)


def test_zero_distance_is_target_at_once() -> None:
    vr = VR(0.0, 1.0, 1.0, 1.0)
    assert vr.phase == VR.TARGET
    vr.evaluate(1e-3)
    assert (vr.p, vr.v, vr.phase) == (0.0, 0.0, VR.TARGET)


def test_scalar_attributes_are_python_numbers() -> None:
    vr = VR(1.0, 1.0, 1.0, 1.0)
    vr.evaluate(0.01)
    assert type(vr.p) is float and type(vr.v) is float and type(vr.phase) is int


@pytest.mark.parametrize("n", [6, SCALAR_MAX + 6])  # floats inside, then arrays
def test_vectorised_equals_scalar_instances_exactly(n: int) -> None:
    rng = np.random.default_rng(2)
    d, vm = rng.uniform(0, 1, n), rng.uniform(0.1, 2, n)
    a, de = rng.uniform(0.5, 3, n), rng.uniform(0.5, 3, n)
    d[0] = 0.0
    vec = VR(d, vm, a, de)
    singles = [VR(float(d[i]), float(vm[i]), float(a[i]), float(de[i])) for i in range(n)]
    for _ in range(3000):
        vec.evaluate(1e-3)
        for s in singles:
            s.evaluate(1e-3)
        assert vec.p.tolist() == [s.p for s in singles]  # type: ignore[union-attr]
        assert vec.v.tolist() == [s.v for s in singles]  # type: ignore[union-attr]
        assert vec.phase.tolist() == [s.phase for s in singles]  # type: ignore[union-attr]


@pytest.mark.parametrize(("args", "name"), [
    ((-1.0, 1.0, 1.0, 1.0), "distance"),
    ((float("nan"), 1.0, 1.0, 1.0), "distance"),
    ((1.0, 0.0, 1.0, 1.0), "v_max"),
    ((1.0, 1.0, -2.0, 1.0), "accel"),
    ((1.0, 1.0, 1.0, 0.0), "decel"),
    ((1.0, 1.0, 1.0, float("nan")), "decel"),
])
def test_bad_values_name_the_parameter(args: tuple[float, ...], name: str) -> None:
    with pytest.raises(ValueError, match=name):
        VR(*args)


# -- SpeedProfileGenerator ----------------------------------------------------------------

def test_speed_profile_ramps_cruises_and_brakes_on_sqrt_curve() -> None:
    gen = SpeedProfileGenerator(1.0, 0.5, 1.0, 2.0)
    dt = 0.01
    assert gen.evaluate(dt, 0.0) == pytest.approx(0.01)
    assert gen.evaluate(dt, 0.0) == pytest.approx(0.02)
    for _ in range(100):
        v = gen.evaluate(dt, 0.0)
    assert v == 0.5
    assert gen.evaluate(dt, 0.99) == pytest.approx(math.sqrt(2 * 2.0 * 0.01))
    assert gen.evaluate(dt, 1.0) == 0.0


def test_speed_profile_target_closer_than_braking_distance() -> None:
    gen = SpeedProfileGenerator(0.0, 2.0, 4.0, 4.0)
    for _ in range(1000):
        gen.evaluate(1e-3, -10.0)
    assert gen.v == 2.0
    v = gen.evaluate(1e-3, -1e-4)  # braking distance at 2 m/s is 0.5 m
    assert v == pytest.approx(math.sqrt(2 * 4.0 * 1e-4))
    v = gen.evaluate(1e-3, 1e-4)  # overshoot: speed reverses within the accel limit
    assert v == pytest.approx(math.sqrt(2 * 4.0 * 1e-4) - 4.0 * 1e-3)
    assert math.isfinite(v)


def test_speed_profile_closed_loop_reaches_target_both_directions() -> None:
    for target in (0.7, -0.7):
        gen = SpeedProfileGenerator(target, 0.3, 0.5, 0.5)
        pos = 0.0
        for _ in range(20_000):
            pos += gen.evaluate(1e-3, pos) * 1e-3
        assert pos == pytest.approx(target, abs=1e-6)


def test_speed_profile_vectorised_equals_scalar_and_set_target() -> None:
    rng = np.random.default_rng(3)
    n = 5
    targets = rng.uniform(-1, 1, n)
    vm, a, d = rng.uniform(0.1, 1, n), rng.uniform(0.5, 2, n), rng.uniform(0.5, 2, n)
    vec = SpeedProfileGenerator(targets, vm, a, d)
    singles = [SpeedProfileGenerator(float(targets[i]), float(vm[i]), float(a[i]), float(d[i]))
               for i in range(n)]
    pos = np.zeros(n)
    for k in range(2000):
        if k == 1000:
            targets = rng.uniform(-1, 1, n)
            vec.set_target(targets)
            for i, s in enumerate(singles):
                s.set_target(float(targets[i]))
        v = vec.evaluate(1e-3, pos)
        assert v.tolist() == [s.evaluate(1e-3, float(pos[i]))  # type: ignore[union-attr]
                              for i, s in enumerate(singles)]
        pos = pos + v * 1e-3


def test_speed_profile_bad_values() -> None:
    with pytest.raises(ValueError, match="accel"):
        SpeedProfileGenerator(0.0, 1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="target"):
        SpeedProfileGenerator(float("nan"), 1.0, 1.0, 1.0)


def test_phase_read_late_equals_phase_read_every_step() -> None:
    """The phase is derived lazily; a masked restart in between must not change it."""
    args = (np.array([0.3, 1.0, 0.0]), 0.8, np.array([2.0, 1.0, 1.0]), 1.5)
    eager, lazy = VirtualRobot(*args), VirtualRobot(*args)
    mask = np.array([True, False, False])
    for step in range(3000):
        if step == 200:
            eager.restart(np.array([0.05]), mask)
            lazy.restart(np.array([0.05]), mask)
        eager.evaluate(1e-3)
        lazy.evaluate(1e-3)
        phase = eager.phase.copy()  # type: ignore[union-attr]
        if step % 97 == 0 or step == 199:
            assert lazy.phase.tolist() == phase.tolist()  # type: ignore[union-attr]
    assert lazy.phase.tolist() == [VR.TARGET] * 3  # type: ignore[union-attr]
    assert lazy.p.tolist() == eager.p.tolist() == [0.05, 1.0, 0.0]  # type: ignore[union-attr]

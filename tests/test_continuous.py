"""The continuous-time reference: closed forms, the stepwise ODE, first-order convergence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.robots import EngineCart
from robotarena.robots.cart2d import CartState, cart2d_step
from robotarena.scenarios.compare import continuous
from robotarena.scenarios.compare.continuous import (
    integrate_zoh,
    integrate_zoh_stepwise,
    phi1,
    phi2,
)
from robotarena.scenarios.compare.crosscheck import convergence_order

M, R, B, BETA = 1.0, 0.15, 0.8, 0.8
IZ = 0.5 * M * R * R


def test_constant_force_straight_line_matches_closed_form() -> None:
    dt, steps, force = 1e-3, 5000, 1.0
    s = integrate_zoh((0.0, 0.0, 0.0), np.full(steps, force), np.zeros(steps), dt, M, B, BETA,
                      IZ)
    t = np.arange(steps + 1) * dt
    x = force / B * (t - M / B * (1 - np.exp(-B * t / M)))
    v = force / B * (1 - np.exp(-B * t / M))
    assert s.x.shape == (steps + 1, 1)
    assert np.max(np.abs(s.x[:, 0] - x)) < 1e-11
    assert np.max(np.abs(s.v[:, 0] - v)) < 1e-12
    assert np.max(np.abs(s.y)) == 0.0 and np.max(np.abs(s.theta)) == 0.0
    assert s.x[-1, 0] > 4.0  # it really moved (5 s, terminal speed 1.25 m/s)


def test_heading_follows_closed_form_and_start_pose_is_used() -> None:
    dt, steps, torque = 2e-3, 1500, 0.05
    s = integrate_zoh((1.0, 2.0, 0.5), np.zeros(steps), np.full(steps, torque), dt, M, B, BETA,
                      IZ)
    t = np.arange(steps + 1) * dt
    c = BETA / IZ
    theta = 0.5 + torque / BETA * (t - (1 - np.exp(-c * t)) / c)
    assert np.max(np.abs(s.theta[:, 0] - theta)) < 1e-12
    assert np.all(s.x == 1.0) and np.all(s.y == 2.0)  # no force: it turns on the spot


def test_frictionless_limit() -> None:
    dt, steps, force, torque = 1e-3, 1000, 2.0, 0.0
    s = integrate_zoh((0.0, 0.0, 0.0), np.full(steps, force), np.full(steps, torque), dt, 1.0,
                      0.0, 0.0, IZ)
    t = np.arange(steps + 1) * dt
    assert np.max(np.abs(s.x[:, 0] - force * t * t / 2)) < 1e-12
    assert np.max(np.abs(s.v[:, 0] - force * t)) < 1e-12


@pytest.mark.parametrize("chunk", [continuous.CHUNK, 50])
def test_matches_the_full_ode_integrated_interval_by_interval(
        chunk: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(continuous, "CHUNK", chunk)  # 50: many solve_ivp calls, ragged last
    rng = np.random.default_rng(7)
    steps, dt = 300, 2e-3
    force = rng.normal(1.0, 3.0, (steps, 2))
    torque = rng.normal(0.1, 0.5, (steps, 2))
    starts = np.array([[0.3, 0.2, 1.0], [1.0, -1.0, -2.5]])
    fast = integrate_zoh(starts, force, torque, dt, M, B, BETA, IZ)
    for j in range(2):
        ref = integrate_zoh_stepwise(starts[j], force[:, j], torque[:, j], dt, M, B, BETA, IZ)
        for field in CartState._fields:
            a = getattr(fast, field)[:, j]
            b = getattr(ref, field)[:, 0]
            assert np.max(np.abs(a - b)) < 1e-12, field
    assert np.ptp(fast.theta[:, 0]) > 0.01 and np.ptp(fast.x[:, 0]) > 0.01


def _analytic_and_engine(dt: float, seconds: float = 5.0) -> tuple[float, float]:
    """Max position error vs continuous time, open loop F = 1 N, T = 0.05 N m."""
    steps = round(seconds / dt)
    force, torque = np.ones(steps), np.full(steps, 0.05)
    ref = integrate_zoh((0.0, 0.0, 0.0), force, torque, dt, M, B, BETA, IZ)
    one = np.ones(1)
    state = CartState(0 * one, 0 * one, 0 * one, 0 * one, 0 * one)
    engine = EngineCart(M, R, B, BETA)
    worst_a = worst_e = 0.0
    for k in range(steps):
        state = cart2d_step(state, force[k], torque[k], dt, M * one, B * one, BETA * one,
                            IZ * one)
        engine.evaluate(dt, force[k], torque[k])
        rx, ry = ref.x[k + 1, 0], ref.y[k + 1, 0]
        worst_a = max(worst_a, math.hypot(state.x[0] - rx, state.y[0] - ry))
        worst_e = max(worst_e, math.hypot(engine.x - rx, engine.y - ry))
    return worst_a, worst_e


def test_slides_model_and_engine_are_first_order_against_continuous_time() -> None:
    dts = [2e-3, 1e-3, 5e-4]
    errs = [_analytic_and_engine(dt) for dt in dts]
    analytic = [e[0] for e in errs]
    engine = [e[1] for e in errs]
    assert analytic[1] == pytest.approx(2.3e-4, rel=0.1)
    assert engine[1] == pytest.approx(2.3e-4, rel=0.1)
    for errors in (analytic, engine):
        assert 1.9 < errors[0] / errors[1] < 2.1
        assert 1.9 < errors[1] / errors[2] < 2.1
        order = convergence_order(dts, errors)
        assert order is not None and abs(order - 1.0) < 0.05


def test_phi_functions_limits_and_series_switch() -> None:
    s = 1e-3
    assert phi1(0.0, s)[()] == s
    assert phi2(0.0, s)[()] == s * s / 2
    for a in (0.0999 / s, 0.1001 / s, 5.0 / s):  # either side of the series switch
        exact1 = (1 - math.exp(-a * s)) / a
        assert phi1(a, s)[()] == pytest.approx(exact1, rel=1e-14)
        # phi2 = s^2 (1/2 - z/6 + z^2/24 - ...) with z = a s; compare to a long series
        z = a * s
        series = sum((-z) ** n / math.factorial(n + 2) for n in range(40))
        assert phi2(a, s)[()] == pytest.approx(s * s * series, rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    ({"force": np.ones((3, 2)), "torque": np.ones((3, 1))}, "shape"),
    ({"dt": 0.0}, "dt"),
    ({"dt": -1e-3}, "dt"),
    ({"mass": 0.0}, "mass"),
    ({"b": -0.1}, "b must"),
    ({"force": np.array([1.0, np.nan, 1.0])}, "finite"),
])
def test_bad_input_is_refused(kwargs: dict[str, object], match: str) -> None:
    args: dict[str, object] = {"start": (0.0, 0.0, 0.0), "force": np.ones(3),
                               "torque": np.zeros(3), "dt": 1e-3, "mass": M, "b": B,
                               "beta": BETA, "Iz": IZ}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        integrate_zoh(**args)  # type: ignore[arg-type]


def test_speed_recurrence_rounds_as_a_first_order_lfilter() -> None:
    # the recurrence replaced scipy.signal.lfilter (an import of 0.4 s): same numbers, bitwise
    from scipy.signal import lfilter

    rng = np.random.default_rng(7)
    decay = rng.uniform(0.5, 1.0, size=3)
    start = rng.normal(size=3)
    drive = rng.normal(size=(2000, 3)) * np.array([1e-6, 1.0, 30.0])
    out = continuous._recurrence(decay, drive, start)
    assert out.shape == (2001, 3)
    assert np.array_equal(out[0], start)
    for j in range(3):
        ref, _ = lfilter([1.0], [1.0, -decay[j]], drive[:, j], zi=[decay[j] * start[j]])
        assert np.array_equal(out[1:, j], ref)

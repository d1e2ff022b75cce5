"""PIDSat: closed-form responses, saturation, anti-windup, vectorisation, validation."""

import numpy as np
import pytest

from robotarena.control import SCALAR_MAX, PIDSat


def test_p_step_is_kp_times_error() -> None:
    pid = PIDSat(2.5, 0.0, 0.0, 100.0)
    outputs = [pid.evaluate(0.01, 1.0, 0.2) for _ in range(5)]
    assert outputs == [2.5 * (1.0 - 0.2)] * 5
    assert all(isinstance(u, float) for u in outputs)


def test_i_ramp_grows_by_ki_e_dt_per_step() -> None:
    pid = PIDSat(0.0, 3.0, 0.0, 100.0)
    outputs = [pid.evaluate_error(0.01, 2.0) for _ in range(50)]
    expected = [3.0 * 2.0 * 0.01 * k for k in range(1, 51)]
    assert outputs == pytest.approx(expected, rel=1e-12)
    assert pid.integral == pytest.approx(3.0, rel=1e-12)


def test_pi_step_first_output_includes_first_integral_term() -> None:
    pid = PIDSat(2.0, 1.0, 0.0, 10.0)
    assert pid.evaluate(0.1, 1.0, 0.25) == pytest.approx(2 * 0.75 + 0.75 * 0.1)


def test_derivative_kick_then_zero_for_constant_error() -> None:
    pid = PIDSat(0.0, 0.0, 0.5, 100.0)
    assert pid.evaluate_error(0.1, 1.0) == pytest.approx(0.5 * 1.0 / 0.1)
    assert pid.evaluate_error(0.1, 1.0) == 0.0
    assert pid.evaluate_error(0.1, 0.5) == pytest.approx(0.5 * -0.5 / 0.1)
    assert pid.prev_error == 0.5


def test_output_clamped_and_flagged() -> None:
    pid = PIDSat(10.0, 0.0, 0.0, 4.0)
    assert pid.evaluate_error(0.01, 1.0) == 4.0
    assert pid.saturated is True
    assert pid.evaluate_error(0.01, -1.0) == -4.0
    assert pid.evaluate_error(0.01, 0.1) == pytest.approx(1.0)
    assert pid.saturated is False


def test_antiwindup_freezes_integral_while_saturated() -> None:
    with_aw = PIDSat(1.0, 10.0, 0.0, 2.0)
    without = PIDSat(1.0, 10.0, 0.0, 2.0, antiwindup=False)
    dt = 0.01
    for _ in range(200):
        with_aw.evaluate_error(dt, 5.0)
        without.evaluate_error(dt, 5.0)
    # first step integrates (previous output not saturated), then frozen
    assert with_aw.integral == pytest.approx(10.0 * 5.0 * dt)
    assert without.integral == pytest.approx(10.0 * 5.0 * dt * 200)
    # after the error reverses, the anti-windup controller leaves saturation at once
    assert with_aw.evaluate_error(dt, -1.0) == pytest.approx(-1.0 + 0.5)
    assert without.evaluate_error(dt, -1.0) == 2.0


def test_antiwindup_default_is_true() -> None:
    assert PIDSat(1.0, 1.0, 0.0, 1.0).antiwindup is True


def test_reset_clears_state() -> None:
    pid = PIDSat(1.0, 100.0, 1.0, 1.0)
    for _ in range(3):
        pid.evaluate_error(0.01, 3.0)
    pid.reset()
    assert (pid.integral, pid.prev_error, pid.saturated) == (0.0, 0.0, False)
    fresh = PIDSat(1.0, 100.0, 1.0, 1.0)
    assert pid.evaluate_error(0.01, 0.2) == fresh.evaluate_error(0.01, 0.2)


@pytest.mark.parametrize("n", [7, SCALAR_MAX + 12])  # floats inside, then arrays
def test_vectorised_equals_scalar_instances_exactly(n: int) -> None:
    rng = np.random.default_rng(1)
    kp, ki, kd = rng.uniform(0, 5, n), rng.uniform(0, 20, n), rng.uniform(0, 0.1, n)
    sat = rng.uniform(0.5, 3, n)
    vec = PIDSat(kp, ki, kd, sat)
    scalars = [PIDSat(float(kp[i]), float(ki[i]), float(kd[i]), float(sat[i])) for i in range(n)]
    for _ in range(300):
        target, current = rng.normal(0, 2, n), rng.normal(0, 2, n)
        u = vec.evaluate(1e-3, target, current)
        assert isinstance(u, np.ndarray)
        expected = [s.evaluate(1e-3, float(target[i]), float(current[i]))
                    for i, s in enumerate(scalars)]
        assert u.tolist() == expected
    assert vec.saturated.tolist() == [s.saturated for s in scalars]


def test_scalar_params_with_array_inputs() -> None:
    pid = PIDSat(2.0, 0.0, 0.0, 1.0)
    u = pid.evaluate(0.01, np.array([0.1, 0.2, 5.0]), 0.0)
    assert isinstance(u, np.ndarray)
    assert u.tolist() == [0.2, 0.4, 1.0]
    assert pid.saturated.tolist() == [False, False, True]


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"kp": float("nan")}, "kp"),
    ({"ki": float("inf")}, "ki"),
    ({"kd": "1"}, "kd"),
    ({"saturation": 0.0}, "saturation"),
    ({"saturation": -1.0}, "saturation"),
])
def test_bad_parameters_name_the_field(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {"kp": 1.0, "ki": 0.0, "kd": 0.0, "saturation": 1.0}
    args.update(kwargs)
    with pytest.raises((ValueError, TypeError), match=name):
        PIDSat(**args)  # type: ignore[arg-type]


def test_bad_dt_and_mismatched_lengths() -> None:
    with pytest.raises(ValueError, match="dt"):
        PIDSat(1.0, 0.0, 0.0, 1.0).evaluate_error(0.0, 1.0)
    with pytest.raises(ValueError, match="ki has 2 entries"):
        PIDSat(np.ones(3), np.ones(2), 0.0, 1.0)
    with pytest.raises(ValueError, match="entries"):
        PIDSat(np.ones(3), 0.0, 0.0, 1.0).evaluate_error(0.1, np.ones(4))


@pytest.mark.parametrize(("ki", "antiwindup"), [(0.0, True), (1.0, True), (1.0, False)])
def test_saturation_flag_at_the_limit_and_for_nan(ki: float, antiwindup: bool) -> None:
    """|u| == saturation is not saturated, NaN is; same for every gain combination."""
    pid = PIDSat(np.full(3, 2.0 - ki), ki, 0.0, 2.0, antiwindup=antiwindup)
    assert pid.evaluate_error(1.0, np.array([1.0, -3.0, np.nan]))[0] == 2.0  # type: ignore[index]
    assert pid.saturated.tolist() == [False, True, True]  # type: ignore[union-attr]
    pid.reset()
    assert pid.saturated.tolist() == [False, False, False]  # type: ignore[union-attr]


def test_zero_gain_arrays_behave_like_zero_scalars() -> None:
    vec = PIDSat(np.array([2.0, 3.0]), np.zeros(2), np.zeros(2), 10.0)
    scalars = [PIDSat(kp, 0.0, 0.0, 10.0) for kp in (2.0, 3.0)]
    for e in (0.5, -1.0, 4.0):
        out = vec.evaluate_error(0.01, np.array([e, e]))
        assert out.tolist() == [s.evaluate_error(0.01, e) for s in scalars]  # type: ignore[union-attr]
    assert vec.integral.tolist() == [0.0, 0.0]  # type: ignore[union-attr]
    assert vec.prev_error.tolist() == [4.0, 4.0]  # type: ignore[union-attr]

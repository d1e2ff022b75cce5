"""Polar2DController, StraightLine2DMotion, SpeedProfileGenerator2D."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotarena.control import (
    SCALAR_MAX,
    PIDSat,
    Polar2DController,
    SpeedProfileGenerator2D,
    StraightLine2DMotion,
    VirtualRobot,
)


def cart_step(state: list[float], dt: float, force: float, torque: float) -> None:
    """The slides' discrete Cart2D (M=1, r=0.15, b=beta=0.8), state [x, y, theta, v, w]."""
    x, y, th, v, w = state
    iz = 0.5 * 1.0 * 0.15**2
    state[:] = [x + v * dt * math.cos(th), y + v * dt * math.sin(th), th + dt * w,
                v * (1 - 0.8 * dt) + dt * force, w * (1 - 0.8 * dt / iz) + dt * torque / iz]


# -- Polar2DController ---------------------------------------------------------------------

def test_polar_ahead_left_and_saturation() -> None:
    ctrl = Polar2DController(0.5, 2.0, 2.0, 2.0)
    assert ctrl.evaluate(1e-3, 1.0, 0.0, (0.0, 0.0, 0.0)) == (0.5, 0.0)
    v, w = ctrl.evaluate(1e-3, 0.0, 10.0, (0.0, 0.0, 0.0))
    assert (v, w) == (2.0, 2.0)  # both saturated
    v, w = ctrl.evaluate(1e-3, 1.0, 0.1, (0.0, 0.0, 0.0))
    assert w == pytest.approx(2.0 * math.atan2(0.1, 1.0))
    assert isinstance(v, float) and isinstance(w, float)


def test_polar_sign_flip_when_target_behind() -> None:
    ctrl = Polar2DController(1.0, 5.0, 1.0, 5.0)
    # target behind and slightly to the left: reverse and turn the tail toward it
    v, w = ctrl.evaluate(1e-3, -1.0, 0.1, (0.0, 0.0, 0.0))
    assert v == pytest.approx(-math.hypot(1.0, 0.1))
    expected_error = math.atan2(0.1, -1.0) - math.pi
    assert w == pytest.approx(expected_error)
    assert w < 0
    # heading pointing away (theta = pi) from a target ahead in world x
    v, w = ctrl.evaluate(1e-3, 1.0, 0.0, (0.0, 0.0, math.pi))
    assert v == pytest.approx(-1.0)
    assert w == pytest.approx(0.0, abs=1e-12)


def test_polar_reached_target_no_heading_jump() -> None:
    ctrl = Polar2DController(0.5, 2.0, 2.0, 2.0)
    for theta in (0.0, 1.0, -2.5, 7.0):
        assert ctrl.evaluate(1e-3, 0.3, 0.4, (0.3, 0.4, theta)) == (0.0, 0.0)
    xt = np.array([0.3, 1.0])
    v, w = ctrl.evaluate(1e-3, xt, 0.4, (np.array([0.3, 0.0]), 0.4, np.array([2.0, 0.0])))
    assert v.tolist() == [0.0, 0.5] and w.tolist() == [0.0, 0.0]  # type: ignore[union-attr]


def test_polar_vectorised_equals_scalar_exactly() -> None:
    rng = np.random.default_rng(4)
    n = 50
    params = [rng.uniform(0.1, 2, n) for _ in range(4)]
    vec = Polar2DController(*params)
    singles = [Polar2DController(*(float(p[i]) for p in params)) for i in range(n)]
    for _ in range(20):
        xt, yt = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n)
        x, y, th = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-20, 20, n)
        x[:5], y[:5] = xt[:5], yt[:5]  # some at the target
        v, w = vec.evaluate(1e-3, xt, yt, (x, y, th))
        pairs = [s.evaluate(1e-3, float(xt[i]), float(yt[i]), (float(x[i]), float(y[i]),
                                                                  float(th[i])))
                 for i, s in enumerate(singles)]
        assert v.tolist() == [p[0] for p in pairs]  # type: ignore[union-attr]
        assert w.tolist() == [p[1] for p in pairs]  # type: ignore[union-attr]


def test_polar_bad_values() -> None:
    with pytest.raises(ValueError, match="w_max"):
        Polar2DController(0.5, 2.0, 2.0, 0.0)
    with pytest.raises(ValueError, match="kp_linear"):
        Polar2DController(float("nan"), 2.0, 2.0, 1.0)


# -- StraightLine2DMotion ------------------------------------------------------------------

def test_line_moves_on_segment_and_ends_exactly() -> None:
    line = StraightLine2DMotion(1.5, 2.0, 2.0)
    line.start_motion((0.1, 0.2), (0.5, -0.3))
    for _ in range(3000):
        xt, yt = line.evaluate(1e-3)
        # on the line through start and end
        cross = (xt - 0.1) * (-0.3 - 0.2) - (yt - 0.2) * (0.5 - 0.1)  # type: ignore[operator]
        assert abs(cross) < 1e-12
    assert (xt, yt) == (0.5, -0.3)
    assert line.virtual_robot.phase == VirtualRobot.TARGET
    assert line.distance[0] == pytest.approx(math.hypot(0.4, 0.5))


def test_line_zero_length_segment_stays_at_end() -> None:
    line = StraightLine2DMotion(1.5, 2.0, 2.0)
    line.start_motion((0.5, 0.2), (0.5, 0.2))
    for _ in range(5):
        assert line.evaluate(1e-3) == (0.5, 0.2)


def test_line_mask_restarts_only_masked_robots() -> None:
    line = StraightLine2DMotion(1.0, 2.0, 2.0)
    line.start_motion(np.zeros((3, 2)), np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]))
    for _ in range(100):
        line.evaluate(1e-3)
    before = line.virtual_robot.p.copy()  # type: ignore[union-attr]
    mask = np.array([False, True, False])
    line.start_motion((0.0, 1.0), (1.0, 1.0), mask=mask)
    xt, yt = line.evaluate(1e-3)
    p = line.virtual_robot.p
    assert p[0] > before[0] and p[1] < before[1]  # type: ignore[index]
    assert yt[1] == 1.0 and 0.0 < xt[1] < 1e-5  # type: ignore[index]
    assert (xt[2], yt[2]) == (0.0, 0.0)  # type: ignore[index]
    with pytest.raises(ValueError, match="mask"):
        line.start_motion((0.0, 0.0), (1.0, 1.0), mask=np.array([True, False]))


@pytest.mark.parametrize("n", [8, SCALAR_MAX + 5])  # floats inside, then arrays
def test_line_vectorised_equals_scalar_exactly(n: int) -> None:
    rng = np.random.default_rng(5)
    s, e = rng.uniform(-1, 1, (n, 2)), rng.uniform(-1, 1, (n, 2))
    e[0] = s[0]
    vm, a, d = rng.uniform(0.2, 2, n), rng.uniform(0.5, 3, n), rng.uniform(0.5, 3, n)
    vec = StraightLine2DMotion(vm, a, d)
    vec.start_motion(s, e)
    singles = [StraightLine2DMotion(float(vm[i]), float(a[i]), float(d[i])) for i in range(n)]
    for i, line in enumerate(singles):
        line.start_motion(tuple(s[i]), tuple(e[i]))
    for _ in range(2500):
        xt, yt = vec.evaluate(1e-3)
        pts = [line.evaluate(1e-3) for line in singles]
        assert xt.tolist() == [p[0] for p in pts]  # type: ignore[union-attr]
        assert yt.tolist() == [p[1] for p in pts]  # type: ignore[union-attr]


def test_slides_trajectory_example_reaches_target() -> None:
    dt = 1e-3
    state = [0.0, 0.0, 0.0, 0.0, 0.0]
    lin, ang = PIDSat(10, 3.5, 0, 5), PIDSat(6, 10, 0, 4)
    polar = Polar2DController(0.5, 2, 2.0, 2)
    traj = StraightLine2DMotion(1.5, 2, 2)
    traj.start_motion((0.0, 0.0), (0.5, 0.2))
    for _ in range(8000):
        xt, yt = traj.evaluate(dt)
        v_t, w_t = polar.evaluate(dt, xt, yt, tuple(state[:3]))
        force = lin.evaluate(dt, v_t, state[3])
        torque = ang.evaluate(dt, w_t, state[4])
        cart_step(state, dt, force, torque)  # type: ignore[arg-type]
    assert math.hypot(state[0] - 0.5, state[1] - 0.2) < 0.01


# -- SpeedProfileGenerator2D ---------------------------------------------------------------

def test_profile2d_heading_distance_and_behind_flip() -> None:
    gen = SpeedProfileGenerator2D((0.0, 1.0), 0.2, 0.5, 0.5)
    assert gen.evaluate(0.1, (0.0, 0.0, 0.0)) == pytest.approx(0.05)
    assert (gen.distance, gen.target_heading) == (1.0, pytest.approx(math.pi / 2))
    back = SpeedProfileGenerator2D((-1.0, 0.0), 0.2, 0.5, 0.5)
    v = back.evaluate(0.1, (0.0, 0.0, 0.0))
    assert v == pytest.approx(-0.05)
    assert back.distance == -1.0
    assert back.target_heading == pytest.approx(0.0) and back.heading_error == 0.0
    assert -math.pi <= back.target_heading < math.pi  # type: ignore[operator]


def test_profile2d_reached_target_holds_heading() -> None:
    gen = SpeedProfileGenerator2D((0.8, 0.5), 0.2, 0.5, 0.5)
    assert gen.evaluate(1e-3, (0.8, 0.5, 1.3)) == 0.0
    assert (gen.target_heading, gen.heading_error, gen.distance) == (1.3, 0.0, 0.0)


def test_profile2d_slides_example_reaches_target() -> None:
    from robotarena.control import SpeedProfileGenerator, normalize_angle

    dt = 1e-3
    state = [0.0, 0.0, 0.0, 0.0, 0.0]
    lin, ang = PIDSat(10, 3.5, 0, 5), PIDSat(6, 10, 0, 4)
    gen = SpeedProfileGenerator2D((0.8, 0.5), 0.2, 0.5, 0.5)
    turn = SpeedProfileGenerator(0.0, 2, 4, 4)
    for _ in range(10_000):
        v_t = gen.evaluate(dt, tuple(state[:3]))
        turn.set_target(gen.target_heading)
        w_t = turn.evaluate(dt, normalize_angle(state[2]))
        cart_step(state, dt, lin.evaluate(dt, v_t, state[3]),  # type: ignore[arg-type]
                  ang.evaluate(dt, w_t, state[4]))  # type: ignore[arg-type]
        assert all(math.isfinite(s) for s in state)
    assert math.hypot(state[0] - 0.8, state[1] - 0.5) < 0.02


def test_profile2d_vectorised_equals_scalar_exactly() -> None:
    rng = np.random.default_rng(6)
    n = 10
    targets = rng.uniform(-1, 1, (n, 2))
    vm = rng.uniform(0.1, 1, n)
    vec = SpeedProfileGenerator2D(targets, vm, 0.5, 0.5)
    singles = [SpeedProfileGenerator2D(tuple(targets[i]), float(vm[i]), 0.5, 0.5)
               for i in range(n)]
    for _ in range(50):
        x, y, th = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-4, 4, n)
        x[0], y[0] = targets[0]
        v = vec.evaluate(1e-2, (x, y, th))
        out = [s.evaluate(1e-2, (float(x[i]), float(y[i]), float(th[i])))
               for i, s in enumerate(singles)]
        assert v.tolist() == out  # type: ignore[union-attr]
        assert vec.target_heading.tolist() == [s.target_heading  # type: ignore[union-attr]
                                               for s in singles]


def slides_polar_errors(xt: float, yt: float, pose: tuple[float, float, float]
                        ) -> tuple[float, float]:
    """The slides' Polar2DController error computation, literally, with math."""
    from robotarena.control import normalize_angle

    x, y, theta = pose
    dx, dy = xt - x, yt - y
    distance = math.sqrt(dx * dx + dy * dy)
    heading_error = normalize_angle(math.atan2(dy, dx) - theta)
    if heading_error > math.pi / 2 or heading_error < -math.pi / 2:
        distance = -distance
        heading_error = normalize_angle(heading_error + math.pi)
    return distance, heading_error


coord = st.floats(-5.0, 5.0)


@settings(max_examples=200, deadline=None)
@given(coord, coord, coord, coord, st.floats(-30.0, 30.0))
def test_polar_matches_the_slides_formula(xt: float, yt: float, x: float, y: float,
                                          theta: float) -> None:
    ctrl = Polar2DController(1.0, math.inf, 1.0, math.inf)  # P gain 1, no saturation
    v, w = ctrl.evaluate(1e-3, xt, yt, (x, y, theta))
    distance, heading_error = slides_polar_errors(xt, yt, (x, y, theta))
    assert abs(v) == pytest.approx(abs(distance), abs=1e-12)  # type: ignore[arg-type]
    assert -math.pi / 2 <= w <= math.pi / 2  # type: ignore[operator]
    if abs(abs(heading_error) - math.pi / 2) > 1e-9:  # off the behind/ahead boundary
        assert v == pytest.approx(distance, abs=1e-12)
        if abs(distance) > 1e-9:
            assert w == pytest.approx(heading_error, abs=1e-9)


def test_polar_on_floats_is_bitwise_the_array_path() -> None:
    """evaluate_floats (the bank's small-N path) against evaluate on arrays of 40 robots,
    for random targets all around (math.atan2 would differ in the last bit where numpy
    runs Intel's SVML)."""
    rng = np.random.default_rng(5)
    n = 40
    gains = (rng.uniform(0.5, 3, n), rng.uniform(0.5, 2, n), rng.uniform(1, 6, n),
             rng.uniform(1, 3, n))
    vec = Polar2DController(*gains)
    one = [Polar2DController(*(float(g[i]) for g in gains)) for i in range(n)]
    for _ in range(20):
        x, y, theta, xt, yt = (rng.normal(0, 2, n) for _ in range(5))
        v, w = vec.evaluate(1e-3, xt, yt, (x, y, theta))
        got = [c.evaluate_floats(1e-3, [xt[i]], [yt[i]], [x[i]], [y[i]], [theta[i]])
               for i, c in enumerate(one)]
        assert np.array([g[0][0] for g in got]).tobytes() == np.asarray(v).tobytes()
        assert np.array([g[1][0] for g in got]).tobytes() == np.asarray(w).tobytes()

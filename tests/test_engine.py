"""The engine cylinder: agreement with Cart2D, Coulomb grip, walls."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.robots import GRAVITY, Cart2D, EngineCart, RobotSpec
from robotarena.world import Arena

DT = 1e-3


def _inputs(steps: int) -> np.ndarray:
    t = np.arange(steps) * DT
    return np.stack([1.0 + 0.5 * np.sin(2 * t), 0.05 * np.cos(3 * t)], axis=1)


def test_open_loop_engine_reproduces_cart2d_to_rounding() -> None:
    analytic = Cart2D(1, 0.15, 0.8, 0.8)
    engine = EngineCart(1, 0.15, 0.8, 0.8)
    worst = 0.0
    for force, torque in _inputs(5000):
        analytic.evaluate(DT, force, torque)
        engine.evaluate(DT, force, torque)
        worst = max(worst, float(np.hypot(analytic.x - engine.x, analytic.y - engine.y)))
    assert worst <= 1e-9
    assert abs(analytic.theta - engine.theta) <= 1e-9
    assert abs(engine.lateral_speed) < 1e-12
    assert np.hypot(analytic.x, analytic.y) > 3.0  # it really moved


def test_engine_agrees_for_several_robots_and_start_poses() -> None:
    specs = [RobotSpec(m, r, b, beta, name=f"r{i}") for i, (m, r, b, beta) in
             enumerate([(1.0, 0.15, 0.8, 0.8), (2.5, 0.3, 0.2, 0.1), (0.5, 0.1, 1.5, 0.02)])]
    starts = np.array([[2.0, 2.0, 0.3], [6.0, 6.0, -2.0], [2.0, 7.0, 3.0]])
    arena = Arena((10.0, 10.0), [], specs, starts)
    cart = Cart2D(np.array([s.mass for s in specs]), np.array([s.radius for s in specs]),
                  np.array([s.linear_friction for s in specs]),
                  np.array([s.angular_friction for s in specs]))
    cart.set_pose(starts[:, 0], starts[:, 1], starts[:, 2])
    for force, torque in _inputs(3000) * 0.5:
        f = np.full(3, force)
        t = np.full(3, torque * 0.1)
        arena.step(DT, f, t)
        cart.evaluate(DT, f, t)
    assert np.max(np.hypot(arena.x - cart.x, arena.y - cart.y)) <= 1e-9
    assert arena.contacts.a.size == 0


def _push(force: float, grip: float, seconds: float = 3.0, mass: float = 1.0) -> EngineCart:
    cart = EngineCart(mass, 0.15, 0.8, 0.8, grip=grip)
    for _ in range(round(seconds / DT)):
        cart.evaluate(DT, 0.0, 0.0, external_force=(0.0, force))  # sideways: heading is +x
    return cart


GRIPS = [(0.3, 1.0), (0.8, 1.0), (0.8, 2.5)]
"""(grip, mass kg): the limit is grip M g, so one case has M != 1."""


@pytest.mark.parametrize(("grip", "mass"), GRIPS)
def test_sideways_push_below_grip_holds(grip: float, mass: float) -> None:
    cart = _push(0.95 * grip * mass * GRAVITY, grip, mass=mass)
    assert np.hypot(cart.x, cart.y) < 1e-3


@pytest.mark.parametrize(("grip", "mass"), GRIPS)
def test_sideways_push_above_grip_slides_at_the_coulomb_rate(grip: float, mass: float) -> None:
    force = 1.5 * grip * mass * GRAVITY + 1.0
    seconds = 3.0
    cart = _push(force, grip, seconds, mass=mass)
    expected_accel = (force - grip * mass * GRAVITY) / mass
    measured_accel = cart.lateral_speed / seconds
    assert measured_accel == pytest.approx(expected_accel, rel=0.02)
    assert cart.y == pytest.approx(0.5 * expected_accel * seconds**2, rel=0.02)
    assert abs(cart.x) < 1e-9


def test_no_grip_means_free_sliding() -> None:
    cart = _push(1.0, 0.0, 1.0)
    assert cart.lateral_speed == pytest.approx(1.0, rel=1e-6)


def test_robot_driven_into_a_wall_stops_at_it() -> None:
    spec = RobotSpec(1.0, 0.15, 0.8, 0.8, name="r")
    arena = Arena((4.0, 4.0), [], [spec], [[3.0, 2.0, 0.0]])
    peak = 0.0
    for _ in range(3000):
        arena.step(DT, np.array([5.0]), np.array([0.0]))
        peak = max(peak, float(arena.x[0]) + 0.15 - 4.0)
        assert arena.x[0] + 0.15 - 4.0 < 3e-3  # never more than about one step of travel
    resting = float(arena.x[0]) + 0.15 - 4.0
    assert resting < 1e-3
    assert peak > 0.0  # it did hit the wall
    assert list(arena.contacts.b) == [-1]
    assert abs(float(arena.v[0])) < 1e-6


def _crowd(scalar: bool) -> Arena:
    """Three robots driven into each other and into a wall, on one arithmetic path."""
    specs = [RobotSpec(m, r, b, beta, grip=g, name=f"r{i}") for i, (m, r, b, beta, g) in
             enumerate([(1.0, 0.15, 0.8, 0.8, 0.8), (2.5, 0.3, 0.2, 0.1, 0.3),
                        (0.5, 0.1, 1.5, 0.02, 1.0)])]
    starts = np.array([[1.0, 1.0, 0.0], [1.8, 1.05, np.pi], [1.4, 0.3, 1.6]])
    arena = Arena((3.0, 2.0), [], specs, starts)
    arena.robots.scalar = scalar
    arena.robots.refresh()
    return arena


def test_scalar_and_array_paths_agree_bitwise_through_contacts_and_pushes() -> None:
    floats, arrays = _crowd(scalar=True), _crowd(scalar=False)
    rng = np.random.default_rng(3)
    touching = 0
    for k, (force, torque) in enumerate(_inputs(2500)):
        f = force * np.array([2.0, 3.0, 1.5]) + rng.normal(0.0, 0.5, 3)
        t = torque * np.array([1.0, -2.0, 0.3])
        push = rng.normal(0.0, 2.0, (3, 2)) if k % 7 == 0 else None
        dt = DT if k < 2000 else 2 * DT  # a new step recomputes the speed factors
        for arena in (floats, arrays):
            arena.step(dt, f, t, push)
        for name in ("theta", "x", "y", "vx", "vy", "w", "cos_theta", "sin_theta",
                     "heading_speed"):
            assert np.array_equal(getattr(floats.robots, name), getattr(arrays.robots, name)), \
                (k, name)
        assert floats.contacts.key.tolist() == arrays.contacts.key.tolist()
        touching += floats.contacts.a.size
    assert floats.robots.scalar and not arrays.robots.scalar
    assert touching > 100  # robots and the wall touched for a good part of the run
    assert np.hypot(floats.x - 1.0, floats.y - 1.0).max() > 0.3  # they moved


def test_robot_counts_up_to_scalar_max_take_the_float_path() -> None:
    from robotarena.robots.engine import SCALAR_MAX

    def arena(n: int) -> Arena:
        specs = [RobotSpec(1.0, 0.1, 0.8, 0.8, name=f"r{i}") for i in range(n)]
        return Arena((20.0, 2.0), [], specs, [[0.5 + i, 1.0, 0.0] for i in range(n)])

    assert arena(1).robots.scalar and arena(SCALAR_MAX).robots.scalar
    assert not arena(SCALAR_MAX + 1).robots.scalar

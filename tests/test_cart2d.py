"""Cart2D: the slides' discrete model, closed-form responses, vectorisation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.robots import Cart2D, RoboticSystem, RobotSpec
from robotarena.robots.cart2d import SCALAR_MAX


class SlidesCart2D:
    """The slides' listing, line for line, as the reference."""

    def __init__(self, _mass: float, _radius: float, _lin: float, _ang: float) -> None:
        self.M = _mass
        self.b = _lin
        self.beta = _ang
        self.Iz = 0.5 * _mass * _radius * _radius
        self.v = 0.0
        self.w = 0.0
        self.x = 0.0
        self.y = 0.0
        self.theta = 0.0

    def evaluate(self, delta_t: float, _force: float, _torque: float) -> None:
        new_v = self.v * (1 - self.b * delta_t / self.M) + delta_t * _force / self.M
        new_w = self.w * (1 - self.beta * delta_t / self.Iz) + delta_t * _torque / self.Iz
        self.x = self.x + self.v * delta_t * math.cos(self.theta)
        self.y = self.y + self.v * delta_t * math.sin(self.theta)
        self.theta = self.theta + delta_t * self.w
        self.v = new_v
        self.w = new_w


def test_matches_the_slides_listing_exactly() -> None:
    ours, ref = Cart2D(1.3, 0.2, 0.7, 0.4), SlidesCart2D(1.3, 0.2, 0.7, 0.4)
    rng = np.random.default_rng(1)
    for force, torque in rng.uniform(-2, 2, size=(2000, 2)):
        ours.evaluate(1e-3, force, torque)
        ref.evaluate(1e-3, force, torque)
    assert (ours.x, ours.y, ours.theta, ours.v, ours.w) == (ref.x, ref.y, ref.theta, ref.v, ref.w)
    assert isinstance(ours.x, float)


def test_moment_of_a_cylinder() -> None:
    assert Cart2D(2.0, 0.3, 0.1, 0.1).Iz == pytest.approx(0.5 * 2.0 * 0.09)


def test_step_response_is_a_first_order_lag() -> None:
    """Constant F: v(k) = F/b (1 - (1 - b dt/M)^k) exactly, ~ F/b (1 - exp(-b t / M))."""
    mass, b, force, dt = 1.0, 0.8, 1.0, 1e-3
    cart = Cart2D(mass, 0.15, b, 0.8)
    for k in range(1, 5001):
        cart.evaluate(dt, force, 0.0)
        if k % 1000 == 0:
            discrete = force / b * (1 - (1 - b * dt / mass) ** k)
            continuous = force / b * (1 - math.exp(-b * k * dt / mass))
            assert cart.v == pytest.approx(discrete, rel=1e-12)
            assert cart.v == pytest.approx(continuous, rel=1e-3)
    tau = mass / b
    assert force / b * (1 - math.exp(-5.0 / tau)) == pytest.approx(cart.v, rel=1e-3)


def test_angular_step_response() -> None:
    mass, r, beta, torque, dt = 1.0, 0.15, 0.8, 0.05, 1e-3
    cart = Cart2D(mass, r, 0.8, beta)
    iz = 0.5 * mass * r * r
    for _ in range(100):
        cart.evaluate(dt, 0.0, torque)
    assert cart.w == pytest.approx(torque / beta * (1 - (1 - beta * dt / iz) ** 100), rel=1e-12)


@pytest.mark.parametrize("n", [5, SCALAR_MAX + 3])  # a group on floats, then on arrays
def test_vectorised_equals_scalar(n: int) -> None:
    rng = np.random.default_rng(7)
    mass = rng.uniform(0.5, 2, n)
    radius = rng.uniform(0.1, 0.3, n)
    b = rng.uniform(0.1, 1, n)
    beta = rng.uniform(0.01, 0.05, n)
    group = Cart2D(mass, radius, b, beta)
    singles = [Cart2D(float(mass[i]), float(radius[i]), float(b[i]), float(beta[i]))
               for i in range(n)]
    for _ in range(300):
        f = rng.uniform(-3, 3, n)
        t = rng.uniform(-0.1, 0.1, n)
        group.evaluate(1e-3, f, t)
        for i, single in enumerate(singles):
            single.evaluate(1e-3, float(f[i]), float(t[i]))
    for name in ("x", "y", "theta", "v", "w"):
        assert np.array_equal(getattr(group, name), [getattr(s, name) for s in singles]), name


def test_rejects_non_physical_parameters() -> None:
    with pytest.raises(ValueError, match="mass"):
        Cart2D(0.0, 0.15, 0.8, 0.8)
    with pytest.raises(ValueError, match="lin_friction"):
        Cart2D(1.0, 0.15, -1.0, 0.8)


@pytest.mark.parametrize(
    ("field", "value"),
    [("mass", 0.0), ("mass", -1.0), ("radius", 0.0), ("linear_friction", -0.1),
     ("angular_friction", float("nan")), ("grip", -1.0), ("max_force", 0.0)],
)
def test_robot_spec_names_the_bad_field(field: str, value: float) -> None:
    kwargs = {"mass": 1.0, "radius": 0.15, "linear_friction": 0.8, "angular_friction": 0.8,
              "grip": 0.8}
    kwargs[field] = value
    with pytest.raises(ValueError, match=field):
        RobotSpec(**kwargs)  # type: ignore[arg-type]


def test_robot_spec_stability_check() -> None:
    spec = RobotSpec(1.0, 0.15, 0.8, 0.8, name="r1")
    spec.check_stable(1e-3)
    with pytest.raises(ValueError, match=r"beta\*dt/Iz"):
        spec.check_stable(0.02)  # 0.8 * 0.02 / 0.01125 = 1.42


def test_robotic_system_runs_until_it_asks_to_stop() -> None:
    class Stopper(RoboticSystem):
        def __init__(self) -> None:
            super().__init__(1e-3)
            self.cart = Cart2D(1, 0.15, 0.8, 0.8)

        def run(self) -> bool:
            self.cart.evaluate(self.delta_t, 1.0, 0.0)
            return self.cart.x < 0.01

    system = Stopper()
    while system.step():
        pass
    assert system.cart.x >= 0.01
    assert system.t == pytest.approx(system.delta_t * round(system.t / system.delta_t))
    with pytest.raises(ValueError, match="delta_t"):
        Stopper.__bases__[0].__init__(system, 0.0)  # type: ignore[misc]

"""EngineCart: one engine cylinder (:class:`~robotarena.robots.engine.EngineCylinders`)
alone in an empty space, behind the slides' Cart2D interface. Units SI, world frame."""

from __future__ import annotations

import numpy as np
import pymunk

from robotarena.robots.engine import EngineCylinders
from robotarena.robots.spec import RobotSpec


class EngineCart:
    """One engine cylinder alone in an empty space, with the Cart2D interface.

    A drop-in replacement for :class:`~robotarena.robots.cart2d.Cart2D` in the
    slides' examples: ``evaluate(dt, force, torque)``, ``x``, ``y``, ``theta``,
    ``v`` (heading speed), ``w``, ``get_pose()``, ``get_speed()``.
    """

    def __init__(self, _mass: float, _radius: float, _lin_friction: float,
                 _ang_friction: float, grip: float = 0.8,
                 pose: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        spec = RobotSpec(float(_mass), float(_radius), float(_lin_friction),
                         float(_ang_friction), grip=float(grip))
        self.robots = EngineCylinders(self.space, [spec], [pose])
        self.M = spec.mass
        self.b = spec.linear_friction
        self.beta = spec.angular_friction
        self.Iz = spec.moment

    def evaluate(self, delta_t: float, _force: float, _torque: float,
                 external_force: tuple[float, float] | None = None) -> None:
        """Advance one step of ``delta_t`` s under force (N) and torque (N m)."""
        ext = None if external_force is None else np.asarray([external_force], dtype=float)
        self.robots.apply(delta_t, np.array([_force], dtype=float),
                          np.array([_torque], dtype=float), ext)
        self.space.step(delta_t)
        self.robots.refresh()

    @property
    def x(self) -> float:
        """Position x, m."""
        return float(self.robots.x[0])

    @property
    def y(self) -> float:
        """Position y, m."""
        return float(self.robots.y[0])

    @property
    def theta(self) -> float:
        """Heading, rad."""
        return float(self.robots.theta[0])

    @property
    def v(self) -> float:
        """Speed along the heading, m/s."""
        return float(self.robots.heading_speed[0])

    @property
    def w(self) -> float:
        """Turn rate, rad/s."""
        return float(self.robots.w[0])

    @property
    def lateral_speed(self) -> float:
        """Sideways speed, m/s."""
        return float(self.robots.lateral_speed[0])

    def get_pose(self) -> tuple[float, float, float]:
        """``(x, y, theta)`` in m, m, rad."""
        return (self.x, self.y, self.theta)

    def get_speed(self) -> tuple[float, float]:
        """``(v, w)`` in m/s, rad/s."""
        return (self.v, self.w)


__all__ = ["EngineCart"]

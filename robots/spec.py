"""Physical description of one robot: a uniform cylinder with friction and grip."""

from __future__ import annotations

import math
from dataclasses import dataclass

GRAVITY = 9.81
"""Gravitational acceleration used for the lateral Coulomb grip, m/s^2."""


def _check(name: str, value: float, *, positive: bool, allow_inf: bool = False) -> None:
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise TypeError(f"RobotSpec.{name} must be a number, got {value!r}")
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        raise ValueError(f"RobotSpec.{name} must be finite, got {value!r}")
    if positive and not value > 0:
        raise ValueError(f"RobotSpec.{name} must be > 0, got {value!r}")
    if not positive and value < 0:
        raise ValueError(f"RobotSpec.{name} must be >= 0, got {value!r}")


@dataclass(frozen=True)
class RobotSpec:
    """A cylindrical robot.

    Attributes:
        mass: M, kg (> 0).
        radius: r, m (> 0); the moment of inertia is ``M r^2 / 2`` (uniform cylinder).
        linear_friction: b, viscous friction on the heading speed, N s/m (>= 0).
        angular_friction: beta, viscous friction on the turn rate, N m s/rad (>= 0).
        grip: mu, lateral Coulomb coefficient (>= 0); sideways force up to ``mu M g``
            is resisted, beyond it the robot slides.
        max_force: limit on the commanded force, N (> 0, may be inf).
        max_torque: limit on the commanded torque, N m (> 0, may be inf).
        name: label used in outputs.
        color: ``#rrggbb`` colour for drawing.

    >>> RobotSpec(1.0, 0.15, 0.8, 0.8, 0.8).moment
    0.01125
    """

    mass: float
    radius: float
    linear_friction: float
    angular_friction: float
    grip: float = 0.8
    max_force: float = math.inf
    max_torque: float = math.inf
    name: str = "robot"
    color: str = "#1f77b4"

    def __post_init__(self) -> None:
        _check("mass", self.mass, positive=True)
        _check("radius", self.radius, positive=True)
        _check("linear_friction", self.linear_friction, positive=False)
        _check("angular_friction", self.angular_friction, positive=False)
        _check("grip", self.grip, positive=False)
        _check("max_force", self.max_force, positive=True, allow_inf=True)
        _check("max_torque", self.max_torque, positive=True, allow_inf=True)

    @property
    def moment(self) -> float:
        """Moment of inertia about the vertical axis, kg m^2 (``M r^2 / 2``)."""
        return 0.5 * self.mass * self.radius * self.radius

    def stability_problems(self, dt: float) -> list[str]:
        """Why the explicit friction update is unstable at step ``dt`` (s); empty if it is not.

        The slides' update ``v(k+1) = v(k) (1 - b dt / M) + ...`` needs ``b dt / M < 1``
        and ``beta dt / Iz < 1``.
        """
        problems = []
        moment = self.moment
        if not 0.0 < moment < math.inf:
            return [f"robot {self.name!r}: the moment of inertia Iz = M r^2/2 = "
                    f"{self.mass:g}*{self.radius:g}^2/2 is {moment:g} in floating point; "
                    "allowed: mass and radius whose Iz is a positive finite number"]
        lin = self.linear_friction * dt / self.mass
        ang = self.angular_friction * dt / moment
        if lin >= 1.0:
            problems.append(
                f"robot {self.name!r}: b*dt/M = {self.linear_friction:g}*{dt:g}/{self.mass:g} = "
                f"{lin:.4g} >= 1 makes the friction update unstable; allowed: b*dt/M < 1 "
                f"(dt < {self.mass / self.linear_friction:.4g} s or a smaller linear_friction)")
        if ang >= 1.0:
            problems.append(
                f"robot {self.name!r}: beta*dt/Iz = {self.angular_friction:g}*{dt:g}/"
                f"{self.moment:.4g} = {ang:.4g} >= 1 makes the friction update unstable "
                f"(Iz = M r^2/2); allowed: beta*dt/Iz < 1 (dt < "
                f"{self.moment / self.angular_friction:.4g} s, a smaller angular_friction or a "
                "larger mass or radius)")
        return problems

    def check_stable(self, dt: float) -> None:
        """Raise ValueError naming the ratio when the friction update is unstable at ``dt``."""
        problems = self.stability_problems(dt)
        if problems:
            raise ValueError("; ".join(problems))

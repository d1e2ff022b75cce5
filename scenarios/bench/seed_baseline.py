"""The benchmark's baseline: the slides' robot as a student writes it today.

Plain Python floats and the ``math`` module, one object per robot, no numpy and no
physics: the slides' Cart2D, the PI speed loops with saturation, the polar controller
and the straight-line virtual robot driving a path follower. It exists only so that
``robotarena bench`` measures the arena against what users would otherwise run
(``seed_style``); the library's controllers live in :mod:`robotarena.control`.
Units SI; world frame x right, y up, theta counter-clockwise from +x.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def _wrap(angle: float) -> float:
    """Angle in rad wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class _Pid:
    """kp/ki/kd loop clamped to +-saturation; the integral pauses while saturated."""

    def __init__(self, kp: float, ki: float, kd: float, saturation: float) -> None:
        self.kp, self.ki, self.kd, self.saturation = kp, ki, kd, saturation
        self.integral = 0.0
        self.previous = 0.0
        self.saturated = False

    def error(self, dt: float, e: float) -> float:
        if not self.saturated:
            self.integral += self.ki * e * dt
        out = self.kp * e + self.integral + self.kd * (e - self.previous) / dt
        self.previous = e
        self.saturated = abs(out) > self.saturation
        return max(-self.saturation, min(self.saturation, out))


class _Segment:
    """A trapezoidal virtual robot on the straight line from ``start`` to ``end`` (m)."""

    def __init__(self, start: tuple[float, float], end: tuple[float, float], v_max: float,
                 accel: float, decel: float) -> None:
        self.x0, self.y0 = start
        dx, dy = end[0] - start[0], end[1] - start[1]
        self.length = math.hypot(dx, dy)
        self.cos, self.sin = (dx / self.length, dy / self.length) if self.length else (1.0, 0.0)
        self.v_max, self.accel, self.decel = v_max, accel, decel
        self.p = 0.0
        self.v = 0.0

    def target(self, dt: float) -> tuple[float, float]:
        left = self.length - self.p
        self.v = min(self.v + self.accel * dt, self.v_max, math.sqrt(2.0 * self.decel * left))
        self.p = min(self.length, self.p + self.v * dt)
        return self.x0 + self.p * self.cos, self.y0 + self.p * self.sin


class SeedStyleRobot:
    """One robot following ``path`` with the slides' controllers on the slides' Cart2D."""

    def __init__(self, start: Sequence[float], path: Sequence[Sequence[float]], dt: float, *,
                 mass: float, radius: float, b: float, beta: float,
                 linear: tuple[float, float, float, float],
                 angular: tuple[float, float, float, float],
                 polar: tuple[float, float, float, float],
                 motion: tuple[float, float, float, float]) -> None:
        self.dt = dt
        self.x, self.y, self.theta = float(start[0]), float(start[1]), float(start[2])
        self.v = self.w = 0.0
        self.mass, self.b, self.beta = mass, b, beta
        self.iz = 0.5 * mass * radius * radius
        self.linear, self.angular = _Pid(*linear), _Pid(*angular)
        self.rho = _Pid(polar[0], 0.0, 0.0, polar[1])
        self.heading = _Pid(polar[2], 0.0, 0.0, polar[3])
        self.v_max, self.accel, self.decel, self.threshold = motion
        self.waypoints = [(float(p[0]), float(p[1])) for p in path]
        self.segment: _Segment | None = None
        self.goal = (self.x, self.y)
        self._next((self.x, self.y))

    def _next(self, start: tuple[float, float]) -> None:
        if self.waypoints:
            self.goal = self.waypoints.pop(0)
            self.segment = _Segment(start, self.goal, self.v_max, self.accel, self.decel)
        else:
            self.segment = None

    def step(self) -> None:
        """One control period and one model step of ``dt`` s."""
        dt = self.dt
        v_target = w_target = 0.0
        if self.segment is not None:
            xt, yt = self.segment.target(dt)
            if math.hypot(self.x - self.goal[0], self.y - self.goal[1]) < self.threshold:
                self._next((xt, yt))
            dx, dy = xt - self.x, yt - self.y
            distance = math.hypot(dx, dy)
            error = _wrap(math.atan2(dy, dx) - self.theta) if distance > 1e-9 else 0.0
            if abs(error) > math.pi / 2:
                distance, error = -distance, _wrap(error + math.pi)
            v_target = self.rho.error(dt, distance)
            w_target = self.heading.error(dt, error)
        force = self.linear.error(dt, v_target - self.v)
        torque = self.angular.error(dt, w_target - self.w)
        new_v = self.v * (1 - self.b * dt / self.mass) + dt * force / self.mass
        new_w = self.w * (1 - self.beta * dt / self.iz) + dt * torque / self.iz
        self.x += self.v * dt * math.cos(self.theta)
        self.y += self.v * dt * math.sin(self.theta)
        self.theta += dt * self.w
        self.v, self.w = new_v, new_w

"""The engine cylinders' arithmetic of one step: the force and torque that make the engine
follow the slides' speed updates (floats for one robot, arrays for all, the same code).

Units SI: m, s, rad, N, N m; velocities in the world frame.
"""

from __future__ import annotations

from dataclasses import dataclass

from robotarena.control._arrays import Numeric
from robotarena.robots.cart2d import Trig


@dataclass(frozen=True)
class SpeedFactors:
    """The per-robot factors of one step ``dt`` (s) of the slides' speed updates: numpy arrays
    (N,) for all robots, or the floats of one robot."""

    lin_keep: Numeric
    """``1 - b dt / M``: what is left of the heading speed after the friction of one step."""
    ang_keep: Numeric
    """``1 - beta dt / Iz``: likewise for the turn rate."""
    mass: Numeric
    """M, kg."""
    moment: Numeric
    """Iz, kg m^2."""
    mass_dt: Numeric
    """M / dt, kg/s: the force that changes the speed by 1 m/s in one step."""
    moment_dt: Numeric
    """Iz / dt, kg m^2/s: the torque that changes the turn rate by 1 rad/s in one step."""


def heading_speed(vx: Numeric, vy: Numeric, cos_theta: Numeric, sin_theta: Numeric) -> Numeric:
    """Speed along the heading (``cos_theta``, ``sin_theta``), m/s, of the world-frame
    velocity (``vx``, ``vy``) in m/s: floats or arrays alike."""
    return vx * cos_theta + vy * sin_theta


def drive(theta: Numeric, vx: Numeric, vy: Numeric, w: Numeric, v: Numeric, force: Numeric,
          torque: Numeric, dt: float, k: SpeedFactors, cos: Trig, sin: Trig
          ) -> tuple[Numeric, Numeric, Numeric, Numeric, Numeric, Numeric]:
    """The engine inputs of one step from the state after the previous one.

    Takes heading ``theta`` (rad), velocity ``vx``, ``vy`` (m/s, world frame), turn rate
    ``w`` (rad/s), heading speed ``v`` (m/s), the driving ``force`` (N, along the heading)
    and ``torque`` (N m), the step ``dt`` (s) and its factors ``k``; floats with
    ``math.cos``/``math.sin`` (one robot) or arrays with ``np.cos``/``np.sin`` (all robots).
    Returns ``(th1, cos th1, sin th1, fx, fy, torque)``: the heading the engine reaches
    with its position update, ``th1 = theta + w dt``, and the world-frame force (N) and
    torque (N m) that make the speed along ``th1`` equal to the slides' ``v1 = v (1 - b dt
    / M) + dt F / M`` and the turn rate ``w1 = w (1 - beta dt / Iz) + dt T / Iz`` (the
    order of :func:`~robotarena.robots.cart2d.linear_speed_update`, so bitwise Cart2D's).
    """
    th1 = theta + w * dt
    c1 = cos(th1)
    s1 = sin(th1)
    v1 = v * k.lin_keep + force * dt / k.mass
    w1 = w * k.ang_keep + torque * dt / k.moment
    f_long = (v1 - heading_speed(vx, vy, c1, s1)) * k.mass_dt
    return th1, c1, s1, f_long * c1, f_long * s1, k.moment_dt * (w1 - w)

"""robotarena.control: the slides' controllers, pure numpy, vectorised over N robots.

Every class takes floats or numpy arrays of shape (N,) for its parameters and inputs;
with all-scalar parameters and inputs it returns Python floats (the same code at N = 1).
Units are SI (m, s, rad); world frame x right, y up, theta counter-clockwise from +x.
"""

from robotarena.control.angles import normalize_angle
from robotarena.control.control2d import (
    Polar2DController,
    SpeedProfileGenerator2D,
    StraightLine2DMotion,
)
from robotarena.control.path import Path2D
from robotarena.control.pid import PIDSat
from robotarena.control.virtual_robot import SpeedProfileGenerator, VirtualRobot

__all__ = [
    "PIDSat",
    "Path2D",
    "Polar2DController",
    "SpeedProfileGenerator",
    "SpeedProfileGenerator2D",
    "StraightLine2DMotion",
    "VirtualRobot",
    "normalize_angle",
]

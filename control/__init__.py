"""robotarena.control: the slides' controllers, pure numpy, vectorised over N robots.

Every class takes floats or numpy arrays of shape (N,) for its parameters and inputs;
with all-scalar parameters and inputs it returns Python floats (the same code at N = 1).
Units are SI (m, s, rad); world frame x right, y up, theta counter-clockwise from +x.

The controller contract (:mod:`robotarena.control.contract`) is here too: write a
controller as a :class:`BaseController` subclass whose ``compute(obs)`` returns
:class:`SpeedTargets` or :class:`Wrench` (see docs/CONTROLLERS.md).
"""

from robotarena.control._arrays import SCALAR_MAX, fclamp, fmax, fmin
from robotarena.control.angles import normalize_angle
from robotarena.control.contract import (
    ArenaInfo,
    BaseController,
    ContactsSeen,
    Controller,
    Neighbours,
    Observation,
    RobotSpecs,
    SpeedTargets,
    Wrench,
)
from robotarena.control.control2d import (
    Polar2DController,
    SpeedProfileGenerator2D,
    StraightLine2DMotion,
)
from robotarena.control.path import Path2D
from robotarena.control.pid import PIDSat
from robotarena.control.virtual_robot import SpeedProfileGenerator, VirtualRobot

__all__ = [
    "SCALAR_MAX",
    "ArenaInfo",
    "BaseController",
    "ContactsSeen",
    "Controller",
    "Neighbours",
    "Observation",
    "PIDSat",
    "Path2D",
    "Polar2DController",
    "RobotSpecs",
    "SpeedProfileGenerator",
    "SpeedProfileGenerator2D",
    "SpeedTargets",
    "StraightLine2DMotion",
    "VirtualRobot",
    "Wrench",
    "fclamp",
    "fmax",
    "fmin",
    "normalize_angle",
]

"""The ``control`` and ``sensors`` sections of a robot (defaults, group or robot entry).

Gains and limits in SI units (m/s, rad/s, N, N m); the controllers are those of the slides
(:mod:`robotarena.control`) or, with ``mode: custom``, a user's controller class.
:mod:`robotarena.scenarios.components` re-exports every model here.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import Field, Strict, field_validator

from robotarena.scenarios.fields import NonNegative, Positive, PositiveInt, StrictModel


class PIDConfig(StrictModel):
    """PIDSat gains: output ``clamp(kp e + ki int e + kd de/dt, +-saturation)``."""

    kp: NonNegative
    ki: NonNegative
    kd: NonNegative
    saturation: Positive
    antiwindup: Annotated[bool, Strict()] = True


class LinearSpeedConfig(PIDConfig):
    """Speed loop v_target -> force (N); saturation in N."""

    kp: NonNegative = 10.0
    ki: NonNegative = 3.5
    kd: NonNegative = 0.0
    saturation: Positive = 5.0


class AngularSpeedConfig(PIDConfig):
    """Speed loop w_target -> torque (N m); saturation in N m."""

    kp: NonNegative = 6.0
    ki: NonNegative = 10.0
    kd: NonNegative = 0.0
    saturation: Positive = 4.0


class PolarConfig(StrictModel):
    """Polar2DController: v = kp_linear * distance (<= v_max m/s), w = kp_heading * error."""

    kp_linear: NonNegative = 0.5
    v_max: Positive = 2.0
    kp_heading: NonNegative = 2.0
    w_max: Positive = 2.0


class MotionConfig(StrictModel):
    """Path2D / StraightLine2DMotion profile (m/s, m/s^2) and waypoint threshold (m)."""

    v_max: Positive = 1.5
    accel: Positive = 2.0
    decel: Positive = 2.0
    threshold: Positive = 0.01


class SpeedProfileConfig(StrictModel):
    """SpeedProfileGenerator2D (linear, m/s, m/s^2) and the heading profile (rad/s, rad/s^2)."""

    v_max: Positive = 0.2
    accel: Positive = 0.5
    decel: Positive = 0.5
    w_max: Positive = 2.0
    w_accel: Positive = 4.0
    w_decel: Positive = 4.0


CONTROLLER_MODULE = re.compile(r"^[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*$")
CONTROLLER_FILE = re.compile(r"^.+\.py:[A-Za-z_]\w*$", re.S)
CONTROLLER_NAME = re.compile(r"^[A-Za-z_][\w\-]*$")
PARAM_NAME = re.compile(r"^[A-Za-z_]\w*$")


def controller_kind(text: str) -> str | None:
    """What a ``control.controller`` text names: ``module`` (``package.module:Class``),
    ``file`` (``path/to/file.py:Class``), ``name`` (a controller given from Python), or
    None when it is none of these."""
    if CONTROLLER_FILE.match(text):
        return "file"
    if CONTROLLER_MODULE.match(text):
        return "module"
    if CONTROLLER_NAME.match(text):
        return "name"
    return None


class ControlConfig(StrictModel):
    """Everything a robot's controllers need; omitted keys take the slides' values.

    ``mode: custom`` hands the robot to ``controller``: ``package.module:Class``,
    ``path/to/file.py:Class`` (relative to the scenario file) or a name given from Python
    (``run_scenario(..., controllers={name: obj})``), built with ``params`` as keyword
    arguments. Robots with the same ``controller`` and ``params`` share one instance.
    The path follower (``motion``, ``stall_timeout``, ``progress_distance``) and the speed
    loops (``linear_speed``, ``angular_speed``) serve every mode.
    """

    mode: Literal["trajectory", "speed_profile", "custom"] = "trajectory"
    controller: Annotated[str, Strict()] | None = None
    params: dict[str, Any] = Field(default_factory=dict)
    linear_speed: LinearSpeedConfig = Field(default_factory=LinearSpeedConfig)
    angular_speed: AngularSpeedConfig = Field(default_factory=AngularSpeedConfig)
    polar: PolarConfig = Field(default_factory=PolarConfig)
    motion: MotionConfig = Field(default_factory=MotionConfig)
    speed_profile: SpeedProfileConfig = Field(default_factory=SpeedProfileConfig)
    stall_timeout: Positive = 3.0
    progress_distance: Positive = 0.01

    @field_validator("controller")
    @classmethod
    def _controller_text(cls, value: str | None) -> str | None:
        if value is not None and controller_kind(value) is None:
            raise ValueError(
                f"must be 'package.module:ClassName', 'path/to/file.py:ClassName' or the name "
                f"of a controller given from Python, got {value!r}")
        return value

    @field_validator("params")
    @classmethod
    def _param_names(cls, value: dict[str, Any]) -> dict[str, Any]:
        bad = [key for key in value if not isinstance(key, str) or not PARAM_NAME.match(key)]
        if bad:
            raise ValueError(f"params keys are the controller's keyword arguments (Python "
                             f"identifiers), got {bad[0]!r}")
        return value


# ---------------------------------------------------------------- sensors


class NeighboursConfig(StrictModel):
    """The neighbour sensor: the ``k`` nearest other robots within ``range`` (m)."""

    range: Positive = 2.0
    k: PositiveInt = 8


class SensorsConfig(StrictModel):
    """What a robot's controller observes beyond its own state (null: not sensed)."""

    neighbours: NeighboursConfig | None = None

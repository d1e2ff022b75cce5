"""The ``control`` and ``sensors`` sections of a robot (defaults, group or robot entry).

Gains and limits in SI units (m/s, rad/s, N, N m); the controllers are those of the slides
(:mod:`robotarena.control`) or, with ``mode: custom``, a user's controller class.
:mod:`robotarena.scenarios.components` re-exports every model here.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import Field, Strict, ValidationInfo, field_validator

from robotarena.scenarios import limits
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


FULL_TURN = 2.0 * math.pi
FOV_TOLERANCE = 1e-9
"""rad: a ``fov`` this far above 2 pi still counts as the full turn (typed-in digits)."""


class LidarConfig(StrictModel):
    """A planar lidar: ``rays`` rays spread over ``fov`` rad (2 pi: all round; less: evenly
    from -fov/2 to +fov/2 about the heading), ranges from the robot's centre up to ``range``
    m (what a ray that hits nothing reads), readings nearer than ``min_range`` m read
    ``min_range``, Gaussian noise of ``noise_std`` m on every hit, a scan every ``1 / rate``
    s (default: every control period)."""

    rays: Annotated[int, Strict(), Field(
        ge=1, le=limits.MAX_LIDAR_RAYS,
        description=f"number of rays (count, 1 to {limits.MAX_LIDAR_RAYS}), spread evenly "
                    f"over fov")] = 64
    fov: Positive = Field(default=FULL_TURN, description=(
        "field of view (rad, in (0, 2 pi]): 2 pi all round, less: from -fov/2 to +fov/2 "
        "about the heading"))
    range: Positive = Field(default=4.0, description=(
        "longest range (m, > min_range), measured from the robot's centre; what a ray that "
        "hits nothing reads"))
    min_range: NonNegative = Field(default=0.0, description=(
        "shortest reading (m, >= 0 and below range): nearer hits read min_range"))
    noise_std: NonNegative = Field(default=0.0, description=(
        "standard deviation of the Gaussian noise on every hit (m, >= 0)"))
    rate: Positive | None = Field(default=None, description=(
        "scans per second (Hz, at most the control rate 1 / control_dt); null: one every "
        "control period"))

    @field_validator("fov")
    @classmethod
    def _fov(cls, value: float) -> float:
        if value > FULL_TURN + FOV_TOLERANCE:
            raise ValueError(f"must be in (0, 2 pi] rad (2 pi = {FULL_TURN!r} is all round), "
                             f"got {value!r}")
        return value

    @field_validator("min_range")
    @classmethod
    def _below_range(cls, value: float, info: ValidationInfo) -> float:
        reach = info.data.get("range")
        if reach is not None and value >= reach:
            raise ValueError(f"must be below range ({reach!r} m), got {value!r}")
        return value


class OdometryConfig(StrictModel):
    """Dead reckoning from the robot's measured heading speed and turn rate, starting at its
    true start pose, with Gaussian drift: ``linear_noise`` (m) and ``angular_noise`` (rad)
    per square root of a second (``noise_per: sqrt_s``) or per update (``noise_per:
    step``); an update every ``1 / rate`` s (default: every control period)."""

    linear_noise: NonNegative = Field(default=0.0, description=(
        "standard deviation of the noise on the distance travelled (m per sqrt(s), or m per "
        "update with noise_per: step; >= 0)"))
    angular_noise: NonNegative = Field(default=0.0, description=(
        "standard deviation of the noise on the heading change (rad per sqrt(s), or rad per "
        "update with noise_per: step; >= 0)"))
    noise_per: Literal["sqrt_s", "step"] = Field(default="sqrt_s", description=(
        "what the noise is given per: sqrt_s (a random walk whose spread grows as the "
        "square root of time, s) or step (per update)"))
    rate: Positive | None = Field(default=None, description=(
        "updates per second (Hz, at most the control rate 1 / control_dt); null: one every "
        "control period"))


class SensorsConfig(StrictModel):
    """What a robot's controller observes beyond its own state (null: not sensed)."""

    neighbours: NeighboursConfig | None = None
    lidar: LidarConfig | None = Field(default=None, description=(
        "a planar lidar: ranges (m) per ray in the robot frame (null: none)"))
    odometry: OdometryConfig | None = Field(default=None, description=(
        "dead-reckoned pose (m, m, rad) from the measured speeds, with drift (null: none)"))

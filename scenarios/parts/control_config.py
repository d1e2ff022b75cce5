"""The ``control`` and ``sensors`` sections of a robot (defaults, group or robot entry).

Gains and limits in SI units (m/s, rad/s, N, N m); the controllers are those of the slides
(:mod:`robotarena.control`) or, with ``mode: custom``, a user's controller class.
:mod:`robotarena.scenarios.parts.components` re-exports every model here.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import Field, Strict, ValidationInfo, field_validator

from robotarena.scenarios import limits
from robotarena.scenarios.parts.fields import (
    Flag,
    NonNegative,
    Positive,
    StrictModel,
    described,
)


class PIDConfig(StrictModel):
    """PIDSat gains: output ``clamp(kp e + ki int e + kd de/dt, +-saturation)``."""

    kp: NonNegative = described("Proportional gain")
    ki: NonNegative = described("Integral gain")
    kd: NonNegative = described("Derivative gain")
    saturation: Positive = described("Largest output magnitude")
    antiwindup: Flag = described(
        "Skip the integrator while the previous output was saturated", "", True)


class LinearSpeedConfig(PIDConfig):
    """Speed loop v_target -> force (N); saturation in N."""

    kp: NonNegative = described("Force per speed error", "N s/m", 10.0)
    ki: NonNegative = described("Force per integrated speed error", "N/m", 3.5)
    kd: NonNegative = described("Force per rate of the speed error", "N s^2/m", 0.0)
    saturation: Positive = described("Largest force the loop commands", "N", 5.0)


class AngularSpeedConfig(PIDConfig):
    """Speed loop w_target -> torque (N m); saturation in N m."""

    kp: NonNegative = described("Torque per turn-rate error", "N m s/rad", 6.0)
    ki: NonNegative = described("Torque per integrated turn-rate error", "N m/rad", 10.0)
    kd: NonNegative = described("Torque per rate of the turn-rate error", "N m s^2/rad", 0.0)
    saturation: Positive = described("Largest torque the loop commands", "N m", 4.0)


class PolarConfig(StrictModel):
    """Polar2DController: v = kp_linear * distance (<= v_max m/s), w = kp_heading * error."""

    kp_linear: NonNegative = described(
        "Speed command per metre of distance to the target", "1/s", 0.5)
    v_max: Positive = described("Largest speed command", "m/s", 2.0)
    kp_heading: NonNegative = described(
        "Turn-rate command per radian of heading error", "1/s", 2.0)
    w_max: Positive = described("Largest turn-rate command", "rad/s", 2.0)


class MotionConfig(StrictModel):
    """Path2D / StraightLine2DMotion profile (m/s, m/s^2) and waypoint threshold (m)."""

    v_max: Positive = described("Cruise speed of the moving target along the path", "m/s", 1.5)
    accel: Positive = described("Acceleration of the moving target", "m/s^2", 2.0)
    decel: Positive = described("Deceleration of the moving target", "m/s^2", 2.0)
    threshold: Positive = described(
        "Distance at which a waypoint counts as reached", "m", 0.01)


class SpeedProfileConfig(StrictModel):
    """SpeedProfileGenerator2D (linear, m/s, m/s^2) and the heading profile (rad/s, rad/s^2)."""

    v_max: Positive = described("Largest speed toward the waypoint", "m/s", 0.2)
    accel: Positive = described("Speed-up rate", "m/s^2", 0.5)
    decel: Positive = described("Slow-down rate near the waypoint", "m/s^2", 0.5)
    w_max: Positive = described("Largest turn rate", "rad/s", 2.0)
    w_accel: Positive = described("Turn-rate speed-up", "rad/s^2", 4.0)
    w_decel: Positive = described("Turn-rate slow-down near the target heading", "rad/s^2", 4.0)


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

    mode: Literal["trajectory", "speed_profile", "custom"] = described(
        "What drives the robot: the polar controller chasing the moving target (trajectory), "
        "the speed profiles (speed_profile) or the class named by controller (custom)",
        "", "trajectory")
    controller: Annotated[str, Strict()] | None = described(
        "With mode custom: 'package.module:Class', 'path/to/file.py:Class' (relative to the "
        "scenario file) or a name given from Python", "", None)
    params: dict[str, Any] = described(
        "Keyword arguments the custom controller is built with", "",
        default_factory=dict)
    linear_speed: LinearSpeedConfig = described(
        "The speed loop: heading-speed target to force", "", default_factory=LinearSpeedConfig)
    angular_speed: AngularSpeedConfig = described(
        "The turn-rate loop: turn-rate target to torque", "",
        default_factory=AngularSpeedConfig)
    polar: PolarConfig = described(
        "The polar controller of mode trajectory: speed targets from the moving target", "",
        default_factory=PolarConfig)
    motion: MotionConfig = described(
        "The path follower's moving target and waypoint threshold (every mode)", "",
        default_factory=MotionConfig)
    speed_profile: SpeedProfileConfig = described(
        "The speed and heading profiles of mode speed_profile", "",
        default_factory=SpeedProfileConfig)
    stall_timeout: Positive = described(
        "A robot that gets less than progress_distance closer to its waypoint in this time "
        "is stalled", "s", 3.0)
    progress_distance: Positive = described(
        "Progress toward the waypoint that resets the stall clock", "m", 0.01)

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

    range: Positive = described("Farthest centre distance of a sensed robot", "m", 2.0)
    k: Annotated[int, Strict(), Field(ge=1, le=limits.MAX_ROBOTS)] = described(
        f"Most robots sensed, nearest first (1 to {limits.MAX_ROBOTS}; rows past the other "
        "robots are NaN)", "", 8)


FULL_TURN = 2.0 * math.pi
FOV_TOLERANCE = 1e-9
"""rad: a ``fov`` this far above 2 pi still counts as the full turn (typed-in digits)."""


class LidarConfig(StrictModel):
    """A planar lidar: ``rays`` rays spread over ``fov`` rad (2 pi: all round; less: evenly
    from -fov/2 to +fov/2 about the heading), ranges from the robot's centre up to ``range``
    m (what a ray that hits nothing reads), readings nearer than ``min_range`` m read
    ``min_range``, Gaussian noise of ``noise_std`` m on every hit, a scan every ``1 / rate``
    s (default: every control period)."""

    rays: Annotated[int, Strict(), Field(ge=1, le=limits.MAX_LIDAR_RAYS)] = described(
        f"Number of rays (1 to {limits.MAX_LIDAR_RAYS}), spread evenly over fov", "", 64)
    fov: Positive = described(
        "Field of view (in (0, 2 pi]): 2 pi all round, less: from -fov/2 to +fov/2 about "
        "the heading", "rad", FULL_TURN)
    range: Positive = described(
        "Longest range (> min_range), from the robot's centre; what a ray that hits nothing "
        "reads", "m", 4.0)
    min_range: NonNegative = described(
        "Shortest reading (below range): nearer hits read min_range", "m", 0.0)
    noise_std: NonNegative = described(
        "Standard deviation of the Gaussian noise on every hit (>= 0)", "m", 0.0)
    rate: Positive | None = described(
        "Scans per second (at most the control rate 1 / control_dt); null: one every "
        "control period", "Hz", None)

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

    linear_noise: NonNegative = described(
        "Standard deviation of the noise on the distance travelled, per sqrt(s) (or per "
        "update with noise_per: step)", "m/sqrt(s) or m", 0.0)
    angular_noise: NonNegative = described(
        "Standard deviation of the noise on the heading change, per sqrt(s) (or per update "
        "with noise_per: step)", "rad/sqrt(s) or rad", 0.0)
    noise_per: Literal["sqrt_s", "step"] = described(
        "What the noise is given per: sqrt_s (a random walk whose spread grows as the square "
        "root of time) or step (per update)", "", "sqrt_s")
    rate: Positive | None = described(
        "Updates per second (at most the control rate 1 / control_dt); null: one every "
        "control period", "Hz", None)


class SensorsConfig(StrictModel):
    """What a robot's controller observes beyond its own state (null: not sensed)."""

    neighbours: NeighboursConfig | None = described(
        "The k nearest other robots within range (null: not sensed)", "", None)
    lidar: LidarConfig | None = described(
        "A planar lidar: ranges per ray in the robot frame (null: none)", "", None)
    odometry: OdometryConfig | None = described(
        "Dead-reckoned pose (x, y, theta) from the measured speeds, with drift (null: none)",
        "", None)

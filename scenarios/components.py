"""The parts of a scenario file: obstacles, arena, controllers, robots, groups, record, render.

Every model rejects unknown keys (``extra="forbid"``) and non-finite numbers; numbers are
strict (``"1.0"`` or ``true`` is not a number). Units are SI (m, kg, s, N, N m, rad);
world frame: x right, y up, origin at the arena's lower-left corner, theta CCW from +x.
:mod:`robotarena.scenarios.schema` assembles these into :class:`Scenario`.
"""

from __future__ import annotations

from dataclasses import fields
from types import SimpleNamespace
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Strict,
    StringConstraints,
    Tag,
    field_validator,
    model_validator,
)

from robotarena.world.render_style import RenderStyle

COLOR_PATTERN = r"^#[0-9a-fA-F]{6}$"
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.\-]*$"

Number = Annotated[float, Strict()]
Positive = Annotated[float, Strict(), Field(gt=0)]
NonNegative = Annotated[float, Strict(), Field(ge=0)]
PositiveInt = Annotated[int, Strict(), Field(ge=1)]
Point = tuple[Number, Number]
Pose = tuple[Number, Number, Number]
Size = tuple[Positive, Positive]
Region = tuple[Point, Point]
Color = Annotated[str, Strict(), StringConstraints(pattern=COLOR_PATTERN)]
Name = Annotated[str, Strict(), StringConstraints(pattern=NAME_PATTERN, max_length=64)]

PHYSICAL_FIELDS = (
    "mass",
    "radius",
    "linear_friction",
    "angular_friction",
    "grip",
    "max_force",
    "max_torque",
)

_STYLE: Any = SimpleNamespace(**{f.name: f.default for f in fields(RenderStyle)})
"""The renderer's defaults, the one source of the ``render`` section's defaults (read from
the dataclass fields, so importing the schema does not import pygame)."""


class StrictModel(BaseModel):
    """Base of every scenario model: unknown keys and NaN/inf are errors; instances are frozen."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


def _check_region(region: Region, what: str) -> None:
    (x0, y0), (x1, y1) = region
    if not (x1 > x0 and y1 > y0):
        raise ValueError(
            f"{what} [[x0, y0], [x1, y1]] needs x1 > x0 and y1 > y0, "
            f"got {[list(p) for p in region]}"
        )


# ---------------------------------------------------------------- obstacles


class BoxObstacle(StrictModel):
    """A rectangle centred at ``center``, ``size`` (width, height), m; turned ``angle`` rad."""

    type: Literal["box"]
    center: Point
    size: Size
    angle: Number = 0.0


class CircleObstacle(StrictModel):
    """A disk of ``radius`` (m) centred at ``center`` (m)."""

    type: Literal["circle"]
    center: Point
    radius: Positive


class PolygonObstacle(StrictModel):
    """A convex polygon, vertices in world coordinates (m), either orientation."""

    type: Literal["polygon"]
    points: Annotated[list[Point], Field(min_length=3)]

    @model_validator(mode="after")
    def _convex(self) -> PolygonObstacle:
        pts = self.points
        n = len(pts)
        signs = set()
        area2 = 0.0
        for i in range(n):
            (ax, ay), (bx, by), (cx, cy) = pts[i], pts[(i + 1) % n], pts[(i + 2) % n]
            cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
            if cross != 0.0:
                signs.add(cross > 0)
            area2 += ax * by - bx * ay
        if abs(area2) <= 1e-12:
            raise ValueError("polygon points enclose no area; give at least 3 non-collinear points")
        if len(signs) > 1:
            raise ValueError(
                "polygon must be convex (the engine uses the convex hull); "
                "split a concave shape into several convex polygons"
            )
        return self


class SegmentObstacle(StrictModel):
    """A wall segment from ``a`` to ``b`` (m), thickened by ``radius`` (m) on each side."""

    type: Literal["segment"]
    a: Point
    b: Point
    radius: NonNegative = 0.01

    @model_validator(mode="after")
    def _not_degenerate(self) -> SegmentObstacle:
        if self.a == self.b:
            raise ValueError(f"segment end points a and b must differ, both are {list(self.a)}")
        return self


Obstacle = Annotated[
    BoxObstacle | CircleObstacle | PolygonObstacle | SegmentObstacle, Field(discriminator="type")
]


class ArenaConfig(StrictModel):
    """The walled rectangle [0, w] x [0, h] (m) and its static obstacles."""

    size: Size
    obstacles: list[Obstacle] = Field(default_factory=list)


# ---------------------------------------------------------------- control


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


class ControlConfig(StrictModel):
    """Everything a robot's controllers need; omitted keys take the slides' values."""

    mode: Literal["trajectory", "speed_profile"] = "trajectory"
    linear_speed: LinearSpeedConfig = Field(default_factory=LinearSpeedConfig)
    angular_speed: AngularSpeedConfig = Field(default_factory=AngularSpeedConfig)
    polar: PolarConfig = Field(default_factory=PolarConfig)
    motion: MotionConfig = Field(default_factory=MotionConfig)
    speed_profile: SpeedProfileConfig = Field(default_factory=SpeedProfileConfig)
    stall_timeout: Positive = 3.0
    progress_distance: Positive = 0.01


# ---------------------------------------------------------------- robots


class RobotDefaults(StrictModel):
    """Physical parameters and control every robot starts from (kg, m, N s/m, N m s/rad, N, N m).

    ``max_force`` / ``max_torque``: null means unlimited.
    """

    mass: Positive = 1.0
    radius: Positive = 0.15
    linear_friction: NonNegative = 0.8
    angular_friction: NonNegative = 0.8
    grip: NonNegative = 0.8
    max_force: Positive | None = None
    max_torque: Positive | None = None
    control: ControlConfig = Field(default_factory=ControlConfig)


class RobotOverrides(StrictModel):
    """Keys a robot or group may override; a key left out inherits ``defaults``.

    ``control`` is partial: only the keys written are taken, the rest come from
    ``defaults.control`` (deep merge). ``max_force: null`` means unlimited.
    """

    mass: Positive | None = None
    radius: Positive | None = None
    linear_friction: NonNegative | None = None
    angular_friction: NonNegative | None = None
    grip: NonNegative | None = None
    max_force: Positive | None = None
    max_torque: Positive | None = None
    control: ControlConfig | None = None

    @field_validator(
        "mass", "radius", "linear_friction", "angular_friction", "grip", "control", mode="before"
    )
    @classmethod
    def _no_null(cls, value: Any) -> Any:
        if value is None:
            raise ValueError("null is not allowed here; leave the key out to inherit from defaults")
        return value


class RobotEntry(RobotOverrides):
    """One robot: ``start`` pose (x m, y m, theta rad) and the waypoints it visits in order."""

    name: Name
    start: Pose
    path: list[Point] = Field(default_factory=list)
    color: Color | None = None


class GridLayout(StrictModel):
    """Robots on the centres of a grid filling ``region`` [[x0, y0], [x1, y1]] (m).

    The grid shape makes the cells as square as possible; cells fill row by row from the
    lower-left. ``heading`` (rad): null faces each robot toward its goal.
    """

    type: Literal["grid"]
    region: Region
    heading: Number | None = None

    @model_validator(mode="after")
    def _region(self) -> GridLayout:
        _check_region(self.region, "region")
        return self


class CircleLayout(StrictModel):
    """Robots evenly on a circle, the first at ``start_angle`` (rad), heading toward the centre."""

    type: Literal["circle"]
    center: Point
    radius: Positive
    start_angle: Number = 0.0


Layout = Annotated[GridLayout | CircleLayout, Field(discriminator="type")]


class AntipodalGoals(StrictModel):
    """Goal = start reflected through the layout centre (circle centre or grid region centre).

    ``via_angle`` (rad), when non-zero, adds a first waypoint: the start rotated about the
    centre by that angle, so the robots go round a central obstacle instead of through it.
    """

    type: Literal["antipodal"]
    via_angle: Number = 0.0


class MirrorGoals(StrictModel):
    """Goal = start mirrored across the arena centre: ``x`` flips x, ``y`` flips y, or ``both``."""

    type: Literal["mirror"]
    axis: Literal["x", "y", "both"]


class RandomGoals(StrictModel):
    """Goals drawn uniformly in ``region`` from the scenario's seed, kept a diameter apart."""

    type: Literal["random"]
    region: Region

    @model_validator(mode="after")
    def _region(self) -> RandomGoals:
        _check_region(self.region, "region")
        return self


class OffsetGoals(StrictModel):
    """Goal = start + ``offset`` (m): the group moves as a block and keeps its order."""

    type: Literal["offset"]
    offset: Point


Goals = Annotated[
    AntipodalGoals | MirrorGoals | RandomGoals | OffsetGoals, Field(discriminator="type")
]


class GroupEntry(RobotOverrides):
    """``count`` robots named ``<group>_000``, ``<group>_001``, ... placed by ``layout``.

    Without ``goals`` the robots hold their start pose. Without ``color`` each robot gets the
    next palette colour.
    """

    group: Name
    count: PositiveInt
    layout: Layout
    goals: Goals | None = None
    color: Color | None = None


def entry_kind(value: Any) -> str:
    """Discriminator of a ``robots`` list entry: ``group`` when it has the key ``group``."""
    if isinstance(value, GroupEntry) or (isinstance(value, dict) and "group" in value):
        return "group"
    return "robot"


RobotOrGroup = Annotated[
    Annotated[RobotEntry, Tag("robot")] | Annotated[GroupEntry, Tag("group")],
    Discriminator(entry_kind),
]


# ---------------------------------------------------------------- outputs


class RecordConfig(StrictModel):
    """How often the state is sampled into trajectory.parquet, Hz."""

    rate: Positive = 100.0


class RenderConfig(StrictModel):
    """Frames: ``fps`` (1/s), ``size`` (px), background colour, ``trail`` length (s, 0 = none),
    ``flash`` (s a contact flash stays visible), colours of border, obstacles, text and
    flashes, robot ``labels`` (auto: only when a robot is at least 6 px in radius),
    whether planned ``paths`` and moving ``targets`` are drawn, and a ``legend`` of the
    marks. Defaults are the renderer's own (:class:`robotarena.world.render_style.RenderStyle`)."""

    fps: Positive = _STYLE.fps
    size: tuple[PositiveInt, PositiveInt] = _STYLE.size
    background: Color = _STYLE.background
    trail: NonNegative = _STYLE.trail
    flash: NonNegative = _STYLE.flash
    border_color: Color = _STYLE.border_color
    obstacle_color: Color = _STYLE.obstacle_color
    text_color: Color = _STYLE.text_color
    flash_color: Color = _STYLE.flash_color
    labels: Literal["auto", "all", "none"] = "auto"
    paths: bool = _STYLE.paths
    targets: bool = _STYLE.targets
    legend: bool = _STYLE.legend

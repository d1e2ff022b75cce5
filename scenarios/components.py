"""The parts of a scenario file: obstacles, arena, controllers, robots, groups, record, render.

The number types and :class:`StrictModel` live in :mod:`~robotarena.scenarios.fields`, the
``control`` and ``sensors`` sections in :mod:`~robotarena.scenarios.control_config`; both
are re-exported here.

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
    Discriminator,
    Field,
    Strict,
    StringConstraints,
    Tag,
    field_validator,
    model_validator,
)

from robotarena.scenarios import limits
from robotarena.scenarios.control_config import (
    AngularSpeedConfig,
    ControlConfig,
    LidarConfig,
    LinearSpeedConfig,
    MotionConfig,
    NeighboursConfig,
    OdometryConfig,
    PIDConfig,
    PolarConfig,
    SensorsConfig,
    SpeedProfileConfig,
    controller_kind,
)
from robotarena.scenarios.fields import (
    COLOR_PATTERN,
    NAME_PATTERN,
    Color,
    Name,
    NonNegative,
    Number,
    Point,
    Pose,
    Positive,
    PositiveInt,
    Region,
    Size,
    StrictModel,
)
from robotarena.scenarios.shapes import convex_polygon_problem
from robotarena.world.render_style import RenderStyle

# the imported names are part of this module's interface too (re-exported)
__all__ = [
    "COLOR_PATTERN",
    "NAME_PATTERN",
    "PHYSICAL_FIELDS",
    "AngularSpeedConfig",
    "AntipodalGoals",
    "ArenaConfig",
    "BoxObstacle",
    "CircleLayout",
    "CircleObstacle",
    "Color",
    "ControlConfig",
    "Goals",
    "GridLayout",
    "GroupEntry",
    "Layout",
    "LidarConfig",
    "LinearSpeedConfig",
    "MirrorGoals",
    "MotionConfig",
    "Name",
    "NeighboursConfig",
    "NonNegative",
    "Number",
    "Obstacle",
    "OdometryConfig",
    "OffsetGoals",
    "PIDConfig",
    "Point",
    "PolarConfig",
    "PolygonObstacle",
    "Pose",
    "Positive",
    "PositiveInt",
    "RandomGoals",
    "RecordConfig",
    "Region",
    "RenderConfig",
    "RobotDefaults",
    "RobotEntry",
    "RobotOrGroup",
    "RobotOverrides",
    "SegmentObstacle",
    "SensorsConfig",
    "Size",
    "SpeedProfileConfig",
    "StrictModel",
    "controller_kind",
    "entry_kind",
]

GroupName = Annotated[str, Strict(), StringConstraints(pattern=NAME_PATTERN,
                                                       max_length=limits.max_group_name_length(1))]
"""A group's name: short enough that its members' names ``<group>_000`` are valid names."""
FrameSide = Annotated[int, Strict(), Field(ge=1, le=limits.MAX_FRAME_SIDE)]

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
    """A convex polygon, vertices in world coordinates (m), either orientation, each once."""

    type: Literal["polygon"]
    points: Annotated[list[Point], Field(min_length=3, max_length=limits.MAX_POLYGON_POINTS)]

    @model_validator(mode="after")
    def _convex(self) -> PolygonObstacle:
        problem = convex_polygon_problem(self.points)
        if problem:
            raise ValueError(problem)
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
    obstacles: Annotated[list[Obstacle], Field(max_length=limits.MAX_OBSTACLES)] = Field(
        default_factory=list)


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
    sensors: SensorsConfig = Field(default_factory=SensorsConfig)


class RobotOverrides(StrictModel):
    """Keys a robot or group may override; a key left out inherits ``defaults``.

    ``control`` and ``sensors`` are partial: only the keys written are taken, the rest come
    from ``defaults.control`` / ``defaults.sensors`` (deep merge; ``control.params`` merges
    key by key). ``max_force: null`` means unlimited.
    """

    mass: Positive | None = None
    radius: Positive | None = None
    linear_friction: NonNegative | None = None
    angular_friction: NonNegative | None = None
    grip: NonNegative | None = None
    max_force: Positive | None = None
    max_torque: Positive | None = None
    control: ControlConfig | None = None
    sensors: SensorsConfig | None = None

    @field_validator(
        "mass", "radius", "linear_friction", "angular_friction", "grip", "control", "sensors",
        mode="before",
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
    path: Annotated[list[Point], Field(max_length=limits.MAX_WAYPOINTS)] = Field(
        default_factory=list)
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

    group: GroupName
    count: Annotated[int, Strict(), Field(ge=1, le=limits.MAX_ROBOTS)]
    layout: Layout
    goals: Goals | None = None
    color: Color | None = None

    @model_validator(mode="after")
    def _member_names_fit(self) -> GroupEntry:
        problem = limits.group_name_problem(self.group, self.count)
        if problem:
            raise ValueError(problem)
        return self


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
    """How often the state is sampled into trajectory.parquet, Hz; ``sensors: true`` also
    writes every lidar scan and odometry pose at those ticks into sensors.parquet."""

    rate: Positive = 100.0
    sensors: bool = Field(default=False, description=(
        "also write sensors.parquet: every lidar scan (m) and odometry pose (m, m, rad) at "
        "the record rate (Hz)"))


class RenderConfig(StrictModel):
    """Frames: ``fps`` (1/s), ``size`` (px), background colour, ``trail`` length (s, 0 = none),
    ``flash`` (s a contact flash stays visible), colours of border, obstacles, text and
    flashes, robot ``labels`` (auto: only when a robot is at least 6 px in radius),
    whether planned ``paths`` and moving ``targets`` are drawn, a ``legend`` of the marks,
    and from ``sensors.parquet`` each robot's ``lidar`` hits and ``odometry`` pose.
    Defaults are the renderer's own (:class:`robotarena.world.render_style.RenderStyle`)."""

    fps: Annotated[float, Strict(), Field(ge=limits.MIN_FPS, le=limits.MAX_FPS)] = _STYLE.fps
    size: tuple[FrameSide, FrameSide] = _STYLE.size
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
    lidar: bool = Field(default=_STYLE.lidar, description=(
        "draw each robot's recorded lidar hits (points, m in the world frame); needs "
        "record: {sensors: true}"))
    odometry: bool = Field(default=_STYLE.odometry, description=(
        "draw each robot's recorded odometry pose (m, m, rad, world frame) as a ghost "
        "outline; needs record: {sensors: true}"))

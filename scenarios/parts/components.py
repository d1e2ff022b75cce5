"""The parts of a scenario file: obstacles, arena, controllers, robots, groups, record, render.

The number types and :class:`StrictModel` live in :mod:`~robotarena.scenarios.parts.fields`, the
``control`` and ``sensors`` sections in :mod:`~robotarena.scenarios.parts.control_config`, the
``arena`` and its obstacles in :mod:`~robotarena.scenarios.parts.arena_config`; all are
re-exported here. Every field carries ``described(meaning, unit)``, so the JSON Schema and
``docs/SCENARIOS.md`` say what it is.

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
from robotarena.scenarios.parts.arena_config import (
    ArenaConfig,
    BoxObstacle,
    CircleObstacle,
    Obstacle,
    PolygonObstacle,
    SegmentObstacle,
)
from robotarena.scenarios.parts.control_config import (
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
from robotarena.scenarios.parts.fields import (
    COLOR_PATTERN,
    NAME_PATTERN,
    Color,
    Flag,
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
    described,
)
from robotarena.scenarios.parts.layouts import (
    AntipodalGoals,
    CircleLayout,
    Goals,
    GridLayout,
    Layout,
    MirrorGoals,
    OffsetGoals,
    RandomGoals,
)
from robotarena.scenarios.parts.task_config import StallConfig, TaskConfig
from robotarena.world.render.style import RenderStyle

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
    "Flag",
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
    "StallConfig",
    "StrictModel",
    "TaskConfig",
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

# Any: the defaults read as attributes, each of its own type
_STYLE: Any = SimpleNamespace(**{f.name: f.default for f in fields(RenderStyle)})
"""The renderer's defaults, the one source of the ``render`` section's defaults (read from
the dataclass fields, so importing the schema does not import pygame)."""

_MEANING: dict[str, tuple[str, str]] = {
    "mass": ("Robot mass", "kg"),
    "radius": ("Robot radius (a uniform cylinder: moment M r^2 / 2)", "m"),
    "linear_friction": ("Viscous friction b on the heading speed", "N s/m"),
    "angular_friction": ("Viscous friction beta on the turn rate", "N m s/rad"),
    "grip": ("Lateral Coulomb coefficient mu: sideways pushes up to mu M g are resisted", ""),
    "max_force": ("Limit on the commanded force along the heading (null: unlimited)", "N"),
    "max_torque": ("Limit on the commanded torque (null: unlimited)", "N m"),
    "control": ("Controllers and the path follower", ""),
    "sensors": ("What the robot's controller observes beyond its own state", ""),
    "task": ("What the robot is for: follow its path, reach a goal, or free", ""),
}
"""Meaning and unit of each key a robot shares with ``defaults`` (the fields' descriptions)."""


def _override(key: str) -> Any:
    meaning, unit = _MEANING[key]
    return described(f"{meaning}; left out: from defaults", unit, None)


# ---------------------------------------------------------------- robots


class RobotDefaults(StrictModel):
    """Physical parameters and control every robot starts from (kg, m, N s/m, N m s/rad, N, N m).

    ``max_force`` / ``max_torque``: null means unlimited.
    """

    mass: Positive = described(*_MEANING["mass"], 1.0)
    radius: Positive = described(*_MEANING["radius"], 0.15)
    linear_friction: NonNegative = described(*_MEANING["linear_friction"], 0.8)
    angular_friction: NonNegative = described(*_MEANING["angular_friction"], 0.8)
    grip: NonNegative = described(*_MEANING["grip"], 0.8)
    max_force: Positive | None = described(*_MEANING["max_force"], None)
    max_torque: Positive | None = described(*_MEANING["max_torque"], None)
    control: ControlConfig = described(*_MEANING["control"], default_factory=ControlConfig)
    sensors: SensorsConfig = described(*_MEANING["sensors"], default_factory=SensorsConfig)
    task: TaskConfig = described(*_MEANING["task"], default_factory=TaskConfig)


class RobotOverrides(StrictModel):
    """Keys a robot or group may override; a key left out inherits ``defaults``.

    ``control``, ``sensors`` and ``task`` are partial: only the keys written are taken, the
    rest come from ``defaults.control`` / ``defaults.sensors`` / ``defaults.task`` (deep
    merge; ``control.params`` merges key by key). ``max_force: null`` means unlimited.
    """

    mass: Positive | None = _override("mass")
    radius: Positive | None = _override("radius")
    linear_friction: NonNegative | None = _override("linear_friction")
    angular_friction: NonNegative | None = _override("angular_friction")
    grip: NonNegative | None = _override("grip")
    max_force: Positive | None = _override("max_force")
    max_torque: Positive | None = _override("max_torque")
    control: ControlConfig | None = _override("control")
    sensors: SensorsConfig | None = _override("sensors")
    task: TaskConfig | None = _override("task")

    @field_validator(
        "mass", "radius", "linear_friction", "angular_friction", "grip", "control", "sensors",
        "task", mode="before",
    )
    @classmethod
    def _no_null(cls, value: object) -> object:
        if value is None:
            raise ValueError("null is not allowed here; leave the key out to inherit from defaults")
        return value


class RobotEntry(RobotOverrides):
    """One robot: ``start`` pose (x m, y m, theta rad) and the waypoints it visits in order."""

    name: Name = described("Unique robot name, used in every output")
    start: Pose = described("Start pose (x, y, theta), world frame", "m, m, rad")
    path: Annotated[list[Point], Field(max_length=limits.MAX_WAYPOINTS)] = described(
        "Waypoints (x, y) visited in order, world frame; empty: hold the start", "m",
        default_factory=list)
    color: Color | None = described("Drawing colour '#rrggbb' (null: the next palette colour)",
                                    "", None)


class GroupEntry(RobotOverrides):
    """``count`` robots named ``<group>_000``, ``<group>_001``, ... placed by ``layout``.

    Without ``goals`` the robots hold their start pose. Without ``color`` each robot gets the
    next palette colour.
    """

    group: GroupName = described("Group name; members are named <group>_000, <group>_001, ...")
    count: Annotated[int, Strict(), Field(ge=1, le=limits.MAX_ROBOTS)] = described(
        "Number of robots in the group")
    layout: Layout = described("Where the members start: a grid or a circle")
    goals: Goals | None = described(
        "Each member's single waypoint, from its start (null: hold the start)", "", None)
    color: Color | None = described(
        "Drawing colour '#rrggbb' of every member (null: palette colours)", "", None)

    @model_validator(mode="after")
    def _member_names_fit(self) -> GroupEntry:
        problem = limits.group_name_problem(self.group, self.count)
        if problem:
            raise ValueError(problem)
        return self


def entry_kind(value: object) -> str:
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

    rate: Positive = described("Samples per simulated second", "Hz", 100.0)
    sensors: Flag = described(
        "Also write sensors.parquet: every lidar scan and odometry pose at the record rate "
        "(read back for frames)", "", False)


class RenderConfig(StrictModel):
    """Frames: ``fps`` (1/s), ``size`` (px: the bound the frame fits inside with the arena's
    aspect ratio, or exactly with ``fit: exact``), background colour, ``trail`` length (s,
    0 = none), ``flash`` (s a contact flash stays visible), colours of border, obstacles,
    text and flashes, robot ``labels`` (auto: only when a robot is at least 6 px in radius
    and where no two names overlap), whether planned ``paths`` and moving ``targets`` are
    drawn, a ``legend`` of the marks, and from ``sensors.parquet`` each robot's ``lidar``
    hits and ``odometry`` pose.
    Defaults are the renderer's own (:class:`robotarena.world.render.style.RenderStyle`)."""

    fps: Annotated[float, Strict(), Field(ge=limits.MIN_FPS, le=limits.MAX_FPS)] = described(
        "Frames per simulated second", "1/s", _STYLE.fps)
    size: tuple[FrameSide, FrameSide] = described(
        "Frame width and height: a bound the frame fits inside (see fit)", "px", _STYLE.size)
    fit: Literal["arena", "exact"] = described(
        "Frame shape: arena (the arena's aspect ratio, inside size) or exact (size itself)",
        "", "arena")
    background: Color = described("Background colour '#rrggbb'", "", _STYLE.background)
    trail: NonNegative = described(
        "Length of the trail behind each robot (0: none)", "s", _STYLE.trail)
    flash: NonNegative = described(
        "How long a contact flash stays visible", "s", _STYLE.flash)
    border_color: Color = described("Arena wall colour '#rrggbb'", "", _STYLE.border_color)
    obstacle_color: Color = described("Obstacle colour '#rrggbb'", "", _STYLE.obstacle_color)
    text_color: Color = described("Label and clock colour '#rrggbb'", "", _STYLE.text_color)
    flash_color: Color = described("Contact flash colour '#rrggbb'", "", _STYLE.flash_color)
    labels: Literal["auto", "all", "none"] = described(
        "Robot name labels: auto (robots at least 6 px in radius, where no two names "
        "overlap), all or none", "",
        "auto")
    paths: Flag = described("Draw each robot's planned path", "", _STYLE.paths)
    targets: Flag = described("Draw each robot's moving target", "", _STYLE.targets)
    legend: Flag = described("Draw a key to the marks", "", _STYLE.legend)
    lidar: Flag = described(
        "Draw each robot's recorded lidar hits (world frame); needs record: {sensors: true}",
        "", _STYLE.lidar)
    odometry: Flag = described(
        "Draw each robot's recorded odometry pose as a ghost outline (world frame); needs "
        "record: {sensors: true}", "", _STYLE.odometry)

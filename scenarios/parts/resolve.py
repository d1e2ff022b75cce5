"""From scenario entries to fully specified robots: defaults merged, groups expanded."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from pydantic import BaseModel

from robotarena.scenarios.parts.components import (
    PHYSICAL_FIELDS,
    ControlConfig,
    GroupEntry,
    RobotDefaults,
    RobotEntry,
    RobotOverrides,
    SensorsConfig,
    TaskConfig,
)
from robotarena.scenarios.parts.groups import expand_group, palette_color

if TYPE_CHECKING:
    from robotarena.robots import RobotSpec

ModelT = TypeVar("ModelT", bound=BaseModel)


@dataclass(frozen=True)
class ResolvedRobot:
    """One robot with every parameter filled in (SI units, world frame).

    Attributes:
        name: unique robot name; color: ``#rrggbb``.
        start: (x m, y m, theta rad); path: waypoints (x m, y m) in visiting order.
        mass kg, radius m, linear_friction b N s/m, angular_friction beta N m s/rad,
        grip (lateral Coulomb mu), max_force N and max_torque N m (``inf`` = unlimited).
        control: the robot's full controller configuration; sensors: what its controller
        observes beyond its own state; task: what it is for (a goal task carries its own
        goal, and its path is the planned one).
    """

    name: str
    color: str
    start: tuple[float, float, float]
    path: list[tuple[float, float]]
    mass: float
    radius: float
    linear_friction: float
    angular_friction: float
    grip: float
    max_force: float
    max_torque: float
    control: ControlConfig
    sensors: SensorsConfig
    task: TaskConfig

    @property
    def moment(self) -> float:
        """Moment of inertia M r^2 / 2, kg m^2."""
        return 0.5 * self.mass * self.radius * self.radius

    def spec(self) -> RobotSpec:
        """The robot as a :class:`robotarena.robots.RobotSpec`."""
        from robotarena.robots import RobotSpec

        return RobotSpec(
            mass=self.mass,
            radius=self.radius,
            linear_friction=self.linear_friction,
            angular_friction=self.angular_friction,
            grip=self.grip,
            max_force=self.max_force,
            max_torque=self.max_torque,
            name=self.name,
            color=self.color,
        )

    def entry_fields(self, fields: Iterable[str]) -> dict[str, Any] | None:
        """The values of a complete ``RobotEntry`` with these field names (``control`` as
        the model, unlimited ``max_*`` as None), or None if one has no value here."""
        values: dict[str, Any] = {}
        for name in fields:
            if not hasattr(self, name):
                return None
            value = getattr(self, name)
            if name in ("max_force", "max_torque") and math.isinf(value):
                value = None
            values[name] = value
        return values

    def to_entry(self, dumps: dict[int, Any] | None = None) -> dict[str, Any]:
        """The robot as a plain, complete ``robots`` entry (JSON/YAML types).

        With ``dumps`` (id of a model -> its plain data, filled as it goes), robots that
        share a control or sensors model (a group's members) share its plain data too: for
        writing many robots at once, never for data that anyone may change.
        """
        if dumps is None:
            control = self.control.model_dump(mode="json")
            sensors = self.sensors.model_dump(mode="json")
            task = self.task.model_dump(mode="json")
        else:
            control, sensors = _dumped(self.control, dumps), _dumped(self.sensors, dumps)
            task = _dumped(self.task, dumps)
        return {
            "name": self.name,
            "start": list(self.start),
            "path": [list(p) for p in self.path],
            "color": self.color,
            "mass": self.mass,
            "radius": self.radius,
            "linear_friction": self.linear_friction,
            "angular_friction": self.angular_friction,
            "grip": self.grip,
            "max_force": None if math.isinf(self.max_force) else self.max_force,
            "max_torque": None if math.isinf(self.max_torque) else self.max_torque,
            "control": control,
            "sensors": sensors,
            "task": task,
        }


def _dumped(model: BaseModel, dumps: dict[int, Any]) -> Any:
    """``model.model_dump(mode="json")``, once per model object (``dumps`` keeps them)."""
    data = dumps.get(id(model))
    if data is None:
        data = dumps[id(model)] = model.model_dump(mode="json")
    return data


def _whole(model: BaseModel) -> bool:
    """True when every field of ``model`` and of its sub-models was given explicitly and
    none holds a non-empty mapping: then nothing of a base shows through ``model`` laid
    over it. One pass with plain loops (a resolved 10,000-robot file asks it 20,000 times)."""
    if len(model.model_fields_set) < len(type(model).model_fields):
        return False
    for value in model.__dict__.values():
        if isinstance(value, dict):
            if value:
                return False
        elif isinstance(value, BaseModel) and not _whole(value):
            return False
    return True


def overlay(base: ModelT, patch: BaseModel) -> ModelT:
    """``base`` with the keys explicitly set in ``patch`` laid over it, recursively
    (mappings such as ``control.params`` merge key by key)."""
    if type(patch) is type(base) and _whole(patch):
        return patch
    updates: dict[str, Any] = {}
    for name in patch.model_fields_set:
        value = getattr(patch, name)
        current = getattr(base, name)
        if isinstance(value, BaseModel) and isinstance(current, BaseModel):
            updates[name] = overlay(current, value)
        elif isinstance(value, dict) and isinstance(current, dict):
            updates[name] = _merge(current, value)
        else:
            updates[name] = value
    return base.model_copy(update=updates)


def _merge(base: dict[str, Any], patch: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``patch``'s keys laid over it; nested mappings merge too."""
    out = dict(base)
    for key, value in patch.items():
        current = out.get(key)
        out[key] = (_merge(current, value) if isinstance(value, dict)
                    and isinstance(current, dict) else value)
    return out


def merged_parameters(defaults: RobotDefaults, entry: RobotOverrides) -> dict[str, Any]:
    """Physical parameters, control, sensors and task of ``entry`` after inheriting
    ``defaults``."""
    params: dict[str, Any] = {}
    for name in PHYSICAL_FIELDS:
        value = getattr(entry if name in entry.model_fields_set else defaults, name)
        if name in ("max_force", "max_torque") and value is None:
            value = math.inf
        params[name] = value
    control = defaults.control
    if entry.control is not None:
        control = overlay(control, entry.control)
    if control.mode != "custom" and (control.controller is not None or control.params):
        # an inherited user controller that this robot's built-in mode does not use
        control = control.model_copy(update={"controller": None, "params": {}})
    params["control"] = control
    sensors = defaults.sensors
    if entry.sensors is not None:
        sensors = overlay(sensors, entry.sensors)
    params["sensors"] = sensors
    task = defaults.task
    if entry.task is not None:
        task = overlay(task, entry.task)
    params["task"] = task
    return params


class GroupExpansionError(ValueError):
    """A group that cannot be expanded (e.g. a region too small for its random goals)."""

    def __init__(self, path: str, message: str) -> None:
        self.path = path
        self.message = message
        super().__init__(f"{path}: {message}")


@dataclass(frozen=True)
class Placed:
    """A resolved robot and the scenario path of the entry it came from (``robots[3]``)."""

    robot: ResolvedRobot
    source: str


def resolve_entries(
    defaults: RobotDefaults,
    entries: list[RobotEntry | GroupEntry],
    arena_size: tuple[float, float],
    seed: int,
) -> list[Placed]:
    """Every robot in scenario order, groups expanded (random goals from ``seed``).

    Raises GroupExpansionError (a ValueError naming the entry) when a group cannot be expanded.
    """
    rng = np.random.default_rng(seed)
    placed: list[Placed] = []
    for index, entry in enumerate(entries):
        source = f"robots[{index}]"
        params = merged_parameters(defaults, entry)
        if isinstance(entry, RobotEntry):
            robot = ResolvedRobot(
                name=entry.name,
                color=entry.color or palette_color(len(placed)),
                start=entry.start,
                path=list(entry.path),
                **params,
            )
            placed.append(Placed(robot, source))
            continue
        try:
            members = expand_group(entry, arena_size, params["radius"], rng)
        except ValueError as exc:
            raise GroupExpansionError(f"{source}.goals", str(exc)) from exc
        for member in members:
            robot = ResolvedRobot(
                name=member.name,
                color=entry.color or palette_color(len(placed)),
                start=member.start,
                path=member.path,
                **params,
            )
            placed.append(Placed(robot, source))
    return placed

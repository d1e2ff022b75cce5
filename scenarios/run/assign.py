"""Which controller drives which robot: the controller groups of a scenario.

All robots on the built-in modes (``trajectory``, ``speed_profile``) form one group,
driven by :class:`~robotarena.scenarios.run.fleet.Fleet`. Robots with ``mode: custom``
and the same ``controller`` and ``params`` share one instance: built from
``module:Class`` or ``file.py:Class`` with the params as keyword arguments, or given from
Python in ``controllers`` (an instance used as it is, or a class built with the params).
Groups come in the order of their first robot.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from robotarena.control.contract import RobotSpecs
from robotarena.scenarios.controllers import (
    ControllerSetupError,
    build,
    build_spec,
    canonical_params,
    check_interface,
)
from robotarena.scenarios.parts.components import controller_kind
from robotarena.scenarios.run.fleet import Fleet
from robotarena.scenarios.run.observe import group_view
from robotarena.scenarios.run.outputs import ControllerGroup

if TYPE_CHECKING:
    from robotarena.scenarios.parts.resolve import ResolvedRobot


BUILTIN = ("", "")
"""The group key of the built-in modes."""


def _sensor(robot: ResolvedRobot) -> tuple[int, float] | None:
    sensors = getattr(robot, "sensors", None)
    neighbours = None if sensors is None else sensors.neighbours
    return None if neighbours is None else (int(neighbours.k), float(neighbours.range))


def _instance(spec: str, params: Mapping[str, Any], robot: str,
              controllers: Mapping[str, object], sources: Mapping[str, str] | None,
              used: dict[int, str], trust: bool | None) -> object:
    where = f"robot {robot!r}: control"
    try:
        if controller_kind(spec) != "name":
            return build_spec(spec, params, sources, trust)
        if spec not in controllers:
            given = ", ".join(repr(k) for k in controllers) or "none"
            raise ControllerSetupError(
                "controller", f"{spec!r} is a name, and no controller of that name was given "
                f"(controllers given from Python: {given}); from a file use "
                "'package.module:ClassName' or 'path/to/file.py:ClassName'")
        given_obj = controllers[spec]
        if isinstance(given_obj, type):
            return build(given_obj, params, spec)
        if params:
            raise ControllerSetupError(
                "params", f"controller {spec!r} was given as an object, which is built "
                "already; drop params, or give its class to build it with them")
        if id(given_obj) in used:
            raise ControllerSetupError(
                "controller", f"the object given as {spec!r} is also given as "
                f"{used[id(given_obj)]!r}; one object can drive one group")
        check_interface(given_obj, repr(spec))
        used[id(given_obj)] = spec
        return given_obj
    except ControllerSetupError as exc:
        raise ControllerSetupError(exc.field, f"{where}.{exc.field}: {exc.message}") from None


def controller_groups(robots: Sequence[Any], specs: RobotSpecs,
                      controllers: Mapping[str, object] | None = None,
                      sources: Mapping[str, str] | None = None,
                      trust: bool | None = None) -> list[ControllerGroup]:
    """The controller groups of ``robots`` (resolved, scenario order), each with its
    instance (code outside robotarena imported only with ``trust``: see
    :mod:`robotarena.scenarios.guard.trust`). ControllerSetupError (a ValueError) names the
    robot and field when a controller cannot be built or a name in ``controllers`` is not
    used."""
    given = dict(controllers or {})
    keys: dict[tuple[str, str], list[int]] = {}
    for i, robot in enumerate(robots):
        ctl = robot.control
        key = BUILTIN if ctl.mode != "custom" else (str(ctl.controller),
                                                    canonical_params(ctl.params))
        if ctl.mode == "custom" and ctl.controller is None:
            raise ControllerSetupError("controller", f"robot {robot.name!r}: mode: custom "
                                       "needs control.controller")
        keys.setdefault(key, []).append(i)
    names_used = {spec for spec, _ in keys if controller_kind(spec) == "name"}
    unused = [name for name in given if name not in names_used]
    if unused:
        raise ControllerSetupError(
            "controller", f"controllers={{{unused[0]!r}: ...}}: no robot has control.controller "
            f"{unused[0]!r}; names the scenario uses: {', '.join(sorted(names_used)) or 'none'}")
    names = [r.name for r in robots]
    sensed = [_sensor(r) for r in robots]
    groups = []
    used: dict[int, str] = {}
    for key, rows in keys.items():
        view = group_view(rows, len(robots), names, specs, sensed)
        if key == BUILTIN:
            groups.append(ControllerGroup(Fleet.label, Fleet([robots[i] for i in rows]), view,
                                          trusted=True))
            continue
        spec = key[0]
        first = robots[rows[0]]
        obj = _instance(spec, first.control.params, first.name, given, sources, used, trust)
        groups.append(ControllerGroup(repr(spec), obj, view))
    return groups

"""User controllers named in a scenario: finding the class, building it, checking it.

``control.controller`` is one of

- ``package.module:ClassName``: imported with :func:`importlib.import_module`;
- ``path/to/file.py:ClassName``: a single Python file, relative to the scenario file
  (the loader stores it as an absolute path, so a run's ``scenario.yaml`` still works);
  it is executed as a module of its own, named after the file and a hash of its text;
- a bare ``name``: a controller given from Python (``run_scenario(..., controllers=...)``).

``params`` are passed to the class as keyword arguments; the class validates them. Every
problem is a :class:`ControllerSetupError` (a ValueError) naming what is wrong and what is
allowed; the loader turns them into scenario errors naming the field, exit status 2.
"""

from __future__ import annotations

import inspect
import types
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robotarena.scenarios.guard.trust import is_own_module
from robotarena.scenarios.guard.usercode import (
    USER_MODULE_PREFIX,
    ControllerSetupError,
    load_module,
    own_object_check,
    raised,
    read_source,
    split_spec,
    trust_gate,
)
from robotarena.scenarios.parts.components import controller_kind

if TYPE_CHECKING:
    from robotarena.scenarios.parts.components import GroupEntry, RobotDefaults, RobotEntry
    from robotarena.scenarios.parts.control_config import ControlConfig
    from robotarena.scenarios.parts.resolve import Placed
    from robotarena.scenarios.schema import Scenario

__all__ = ["USER_MODULE_PREFIX", "ControllerSetupError", "read_source", "split_spec",
           "trust_gate"]  # loading lives in usercode; these names are used from here too

RESET_ARGS = ("names", "specs", "dt", "rng", "arena")


def absolute_spec(text: str, base_dir: Path) -> str:
    """A ``file.py:Class`` spec with its path made absolute against ``base_dir``; any
    other spec unchanged."""
    if controller_kind(text) != "file":
        return text
    target, _, cls = text.rpartition(":")
    path = Path(target).expanduser()
    if not path.is_absolute():
        path = base_dir / path
    return f"{path.resolve()}:{cls}"


def _defined(module: types.ModuleType, test: Callable[[Any], bool]) -> str:
    names = sorted(n for n, v in vars(module).items()
                   if test(v) and not n.startswith("_")
                   and getattr(v, "__module__", None) == module.__name__)
    return ", ".join(names) if names else "none"


def load_class(spec: str, sources: Mapping[str, str] | None = None,
               trust: bool | None = None) -> Any:
    """The controller class that ``spec`` (``module:Class`` or ``file.py:Class``) names,
    imported only if ``trust`` allows (:mod:`robotarena.scenarios.guard.trust`) and checked to be
    a class with ``reset`` and ``compute`` before anything calls it."""
    kind, target, cls_name = split_spec(spec)
    if kind == "name":
        raise ControllerSetupError("controller", f"{spec!r} is a name, not a class path")
    module = load_module(kind, target, sources, trust=trust)
    try:
        cls = getattr(module, cls_name)
    except AttributeError:
        listed = _defined(module, lambda v: isinstance(v, type))
        raise ControllerSetupError("controller", f"{target} has no {cls_name!r}; classes "
                                   f"defined there: {listed}") from None
    own_object_check(spec, cls, trust, "controller")
    if not isinstance(cls, type):
        raise ControllerSetupError("controller", f"{spec} is a {type(cls).__name__}, not a "
                                   "class")
    for method in ("reset", "compute"):
        if not callable(getattr(cls, method, None)):
            raise ControllerSetupError(
                "controller", f"{spec} has no {method}() method; a controller needs "
                "reset(names, specs, dt, rng, arena) and compute(obs) (see "
                "robotarena.control.contract.Controller)")
    return cls


def load_function(spec: str, sources: Mapping[str, str] | None = None,
                  field: str = "success", trust: bool | None = None) -> Callable[..., Any]:
    """The function that ``spec`` (``module:function`` or ``file.py:function``) names,
    loaded like a controller class (the same trust gate, import and file handling) and
    checked to be a function of one argument before it is called."""
    kind, target, fn_name = split_spec(spec)
    if kind == "name":
        raise ControllerSetupError(field, f"{spec!r} is not 'package.module:function' or "
                                   "'path/to/file.py:function'")
    module = load_module(kind, target, sources, field, trust, "success function")
    fn = getattr(module, fn_name, None)
    if fn is None:
        listed = _defined(module, lambda v: inspect.isfunction(v))
        raise ControllerSetupError(field, f"{target} has no {fn_name!r}; functions defined "
                                   f"there: {listed}")
    own_object_check(spec, fn, trust, field)
    if isinstance(fn, type) or not callable(fn):
        raise ControllerSetupError(field, f"{spec} is a {type(fn).__name__}, not a function")
    try:
        inspect.signature(fn).bind(None)
    except TypeError as exc:
        raise ControllerSetupError(field, f"{spec}{inspect.signature(fn)} cannot be called as "
                                   f"{fn_name}(obs): {exc}") from None
    except ValueError:
        pass
    return fn


def _signature(cls: Callable[..., Any]) -> str:
    try:
        sig = inspect.signature(cls).replace(return_annotation=inspect.Signature.empty)
    except (TypeError, ValueError):
        return f"{cls.__name__}(...)"
    return f"{cls.__name__}{sig}"


def build(cls: Callable[..., object], params: Mapping[str, Any], label: str) -> object:
    """``cls(**params)``, checked to be a controller; ControllerSetupError otherwise."""
    try:
        inspect.signature(cls).bind(**params)
    except TypeError as exc:
        raise ControllerSetupError("params", f"{label}: {exc}; its signature is "
                                   f"{_signature(cls)}") from None
    except ValueError:
        pass  # no signature to inspect (a C type): let the call tell
    try:
        obj = cls(**params)
    except (TypeError, ValueError) as exc:
        raise ControllerSetupError("params", f"{label} rejected its params "
                                   f"{dict(params)!r}: {exc}") from None
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # SystemExit too: the class cannot end robotarena
        raise ControllerSetupError("params", f"{label}({_kwargs(params)}) raised "
                                   f"{raised(exc)}") from None
    check_interface(obj, label)
    return obj


def _kwargs(params: Mapping[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in params.items())


def check_interface(obj: object, label: str) -> None:
    """ControllerSetupError unless ``obj`` has ``reset(names, specs, dt, rng, arena)`` and
    ``compute(obs)`` methods that accept those arguments."""
    wanted = {"reset": RESET_ARGS, "compute": ("obs",)}
    for method, args in wanted.items():
        fn = getattr(obj, method, None)
        if not callable(fn):
            raise ControllerSetupError(
                "controller", f"{label} has no {method}() method; a controller needs "
                "reset(names, specs, dt, rng, arena) and compute(obs) (see "
                "robotarena.control.contract.Controller)")
        try:
            inspect.signature(fn).bind(*args)
        except TypeError as exc:
            raise ControllerSetupError(
                "controller", f"{label}.{method}{inspect.signature(fn)} cannot be called as "
                f"{method}({', '.join(args)}): {exc}") from None
        except ValueError:
            pass


def build_spec(spec: str, params: Mapping[str, Any],
               sources: Mapping[str, str] | None = None, trust: bool | None = None) -> object:
    """A controller instance for ``spec`` (``module:Class`` or ``file.py:Class``) and
    ``params``; ``trust`` as for :func:`robotarena.scenarios.guard.trust.granted`."""
    return build(load_class(spec, sources, trust), params, spec)


# ---------------------------------------------------------------- checking a scenario


def canonical_params(params: Mapping[str, Any]) -> str:
    """A stable text of ``params`` (robots with equal texts share one controller)."""
    import json

    return json.dumps(params, sort_keys=True, separators=(",", ":"), default=repr)


def _origin(entry: RobotEntry | GroupEntry, source: str, key: str) -> str:
    """Where ``control.<key>`` of a robot was written: its entry or ``defaults``."""
    control = getattr(entry, "control", None)
    if control is not None and key in control.model_fields_set:
        return f"{source}.control.{key}"
    return f"defaults.control.{key}"


def check_controllers(defaults: RobotDefaults, entries: Sequence[RobotEntry | GroupEntry],
                      placed: Sequence[Placed], sources: dict[str, str],
                      trust: bool | None = None) -> list[tuple[str, str]]:
    """``(field path, message)`` for every controller problem of a validated scenario.

    ``defaults``, ``entries`` and ``placed`` are the scenario's ``defaults``, ``robots``
    and resolved robots (each with the ``robots[i]`` it came from). Each distinct
    ``(controller, params)`` is built once, to check it; the text of every controller
    file read is added to ``sources`` (path -> text); nothing is read or imported unless
    :func:`trust_gate` allows it (``trust``). Bare names are not checked here (only
    Python can give them, at run time).
    """
    problems: list[tuple[str, str]] = []
    built: dict[tuple[str, str], ControllerSetupError | None] = {}
    inherited_used = False
    for item in placed:
        robot, source = item.robot, item.source
        entry = entries[int(source[len("robots["):-1])]
        ctl = robot.control
        if ctl.mode != "custom":
            own = getattr(entry, "control", None)
            written = [] if own is None else [k for k in ("controller", "params")
                                              if k in own.model_fields_set and getattr(own, k)]
            if written:
                problems.append((f"{source}.control.{written[0]}",
                                 f"is used only with mode: custom; this robot's mode is "
                                 f"{ctl.mode!r}"))
            continue
        if ctl.controller is None:
            problems.append((_origin(entry, source, "controller"),
                             "mode: custom needs a controller: 'package.module:ClassName', "
                             "'path/to/file.py:ClassName' or a name given from Python"))
            continue
        if _origin(entry, source, "controller").startswith("defaults"):
            inherited_used = True
        kind = controller_kind(ctl.controller)
        if kind == "name":
            continue
        key = (ctl.controller, canonical_params(ctl.params))
        if key not in built:
            built[key] = None
            try:
                trust_gate(ctl.controller, trust)
                if kind == "file":
                    path = ctl.controller.rpartition(":")[0]
                    sources[path] = read_source(path, sources)
                build_spec(ctl.controller, ctl.params, sources, trust)
            except ControllerSetupError as exc:
                built[key] = exc
                problems.append((_origin(entry, source, exc.field), exc.message))
    return problems + _unused_default(defaults.control, inherited_used)


def _unused_default(dctl: ControlConfig, inherited_used: bool) -> list[tuple[str, str]]:
    """A ``defaults.control.controller`` no robot uses: forgotten ``mode: custom``, or a
    built-in mode that would ignore it (robotarena's own controllers may stay, as the
    built-ins leave them for a ``mode:`` switch)."""
    if dctl.controller is None or inherited_used:
        return []
    own = controller_kind(dctl.controller) == "module" and is_own_module(
        dctl.controller.partition(":")[0])
    if "mode" in dctl.model_fields_set and dctl.mode != "custom" and not own:
        return [("defaults.control.controller", f"is used only with mode: custom; "
                 f"defaults.control.mode is {dctl.mode!r} and no robot with mode: custom "
                 "inherits it (drop it, or set mode: custom)")]
    if "controller" in dctl.model_fields_set and "mode" not in dctl.model_fields_set:
        return [("defaults.control.controller", "is set but no robot has mode: custom "
                 "(set defaults.control.mode: custom, or mode: custom on a group)")]
    return []


def check_success(entries: Sequence[RobotEntry | GroupEntry], placed: Sequence[Placed],
                  sources: dict[str, str], trust: bool | None = None) -> list[tuple[str, str]]:
    """``(field path, message)`` for every ``task.success`` function that cannot be loaded
    (or may not: ``trust``); each distinct one is loaded once, the text of its file added
    to ``sources``."""
    problems: list[tuple[str, str]] = []
    seen: set[str] = set()
    for item in placed:
        spec = item.robot.task.success
        if spec is None or spec in seen:
            continue
        seen.add(spec)
        entry = entries[int(item.source[len("robots["):-1])]
        own = entry.task is not None and "success" in entry.task.model_fields_set
        where = f"{item.source}.task.success" if own else "defaults.task.success"
        try:
            trust_gate(spec, trust, "success function", "success")
            if controller_kind(spec) == "file":
                path = spec.rpartition(":")[0]
                sources[path] = read_source(path, sources)
            load_function(spec, sources, trust=trust)
        except ControllerSetupError as exc:
            problems.append((where, exc.message))
    return problems


def python_names(scenario: Scenario) -> list[str]:
    """The controllers that ``scenario``'s robots name by a bare name (only Python's
    ``controllers=`` can give them), in order of first use."""
    names: list[str] = []
    for robot in scenario.robots_resolved():
        spec = robot.control.controller
        named = robot.control.mode == "custom" and spec and controller_kind(spec) == "name"
        if named and spec is not None and spec not in names:
            names.append(spec)
    return names


def absolute_controller_paths(raw: dict[str, Any], base_dir: Path) -> dict[str, Any]:
    """``raw`` with every ``control.controller`` and ``task.success`` that names a relative
    ``.py`` file made absolute against ``base_dir`` (the scenario file's folder); ``raw``
    itself is not changed (the parts that change are copied)."""

    def fixed_key(section: dict[str, Any], block: str, key: str) -> dict[str, Any]:
        inner = section.get(block)
        if not isinstance(inner, dict) or not isinstance(inner.get(key), str):
            return section
        spec = absolute_spec(inner[key], base_dir)
        if spec == inner[key]:
            return section
        return {**section, block: {**inner, key: spec}}

    def fixed(section: object) -> object:
        if not isinstance(section, dict):
            return section
        return fixed_key(fixed_key(section, "control", "controller"), "task", "success")

    out = dict(raw)
    if "defaults" in raw:
        out["defaults"] = fixed(raw["defaults"])
    robots = raw.get("robots")
    if isinstance(robots, list):
        out["robots"] = [fixed(entry) for entry in robots]
    return out

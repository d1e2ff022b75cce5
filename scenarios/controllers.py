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

import hashlib
import importlib
import inspect
import sys
import types
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robotarena.scenarios.components import controller_kind

if TYPE_CHECKING:
    from robotarena.scenarios.components import GroupEntry, RobotDefaults, RobotEntry
    from robotarena.scenarios.resolve import Placed
    from robotarena.scenarios.schema import Scenario


USER_MODULE_PREFIX = "robotarena_user_controller"
"""Modules loaded from controller files are registered in ``sys.modules`` under
``<prefix>_<file stem>_<hash of the text>`` (dataclasses and pickling need an entry)."""

RESET_ARGS = ("names", "specs", "dt", "rng", "arena")


class ControllerSetupError(ValueError):
    """A controller that cannot be found, built or used; ``field`` is ``controller`` or
    ``params`` (the key of ``control`` that is wrong)."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(message)


def split_spec(text: str) -> tuple[str, str, str]:
    """``(kind, target, class name)``: kind ``module``, ``file`` or ``name`` (then the class
    name is empty). ControllerSetupError for any other text."""
    kind = controller_kind(text)
    if kind is None:
        raise ControllerSetupError("controller", f"{text!r} is not 'package.module:ClassName', "
                                   "'path/to/file.py:ClassName' or a name")
    if kind == "name":
        return kind, text, ""
    target, _, cls = text.rpartition(":")
    return kind, target, cls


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


def read_source(path: str, sources: Mapping[str, str] | None) -> str:
    """The text of controller file ``path``: from ``sources`` when it has it (a sweep task
    carries the files it needs), else from disk."""
    if sources is not None and path in sources:
        return sources[path]
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ControllerSetupError("controller", f"no such file {path}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ControllerSetupError("controller", f"cannot read {path}: {exc}") from None


def _module_from_text(path: str, text: str) -> types.ModuleType:
    digest = hashlib.sha256(text.encode()).hexdigest()[:12]
    stem = "".join(c if c.isalnum() else "_" for c in Path(path).stem)
    name = f"{USER_MODULE_PREFIX}_{stem}_{digest}"
    module = sys.modules.get(name)
    if module is not None:
        return module
    module = types.ModuleType(name)
    module.__file__ = path
    sys.modules[name] = module
    folder = str(Path(path).parent)
    beside = folder not in sys.path  # the file may import the modules that sit beside it
    if beside:
        sys.path.insert(0, folder)
    try:
        # dont_inherit: the file gets only its own __future__ imports, not this module's
        exec(compile(text, path, "exec", dont_inherit=True), module.__dict__)  # noqa: S102
    except BaseException as exc:
        del sys.modules[name]
        if isinstance(exc, SyntaxError):
            raise ControllerSetupError("controller", f"{path} line {exc.lineno}: syntax error: "
                                       f"{exc.msg}") from None
        if not isinstance(exc, Exception):
            raise
        raise ControllerSetupError("controller", f"loading {path} raised "
                                   f"{type(exc).__name__}: {exc}") from None
    finally:
        if beside and folder in sys.path:
            sys.path.remove(folder)
    return module


def load_module(kind: str, target: str, sources: Mapping[str, str] | None = None,
                field: str = "controller") -> types.ModuleType:
    """The module ``target`` names: imported (kind ``module``) or run from a file's text
    (kind ``file``). Controllers and success functions load through here alike."""
    if kind == "module":
        try:
            return importlib.import_module(target)
        except ImportError as exc:
            raise ControllerSetupError(field, f"cannot import module {target!r} "
                                       f"({exc}); is it installed or on the Python path?"
                                       ) from None
        except Exception as exc:
            raise ControllerSetupError(field, f"importing {target!r} raised "
                                       f"{type(exc).__name__}: {exc}") from None
    try:
        return _module_from_text(target, read_source(target, sources))
    except ControllerSetupError as exc:
        raise ControllerSetupError(field, exc.message) from None


def _defined(module: types.ModuleType, test: Callable[[Any], bool]) -> str:
    names = sorted(n for n, v in vars(module).items()
                   if test(v) and not n.startswith("_")
                   and getattr(v, "__module__", None) == module.__name__)
    return ", ".join(names) if names else "none"


def load_class(spec: str, sources: Mapping[str, str] | None = None) -> Any:
    """The class that ``spec`` (``module:Class`` or ``file.py:Class``) names."""
    kind, target, cls_name = split_spec(spec)
    if kind == "name":
        raise ControllerSetupError("controller", f"{spec!r} is a name, not a class path")
    module = load_module(kind, target, sources)
    try:
        cls = getattr(module, cls_name)
    except AttributeError:
        listed = _defined(module, lambda v: isinstance(v, type))
        raise ControllerSetupError("controller", f"{target} has no {cls_name!r}; classes "
                                   f"defined there: {listed}") from None
    if not isinstance(cls, type):
        raise ControllerSetupError("controller", f"{spec} is a {type(cls).__name__}, not a "
                                   "class")
    return cls


def load_function(spec: str, sources: Mapping[str, str] | None = None,
                  field: str = "success") -> Callable[..., Any]:
    """The function that ``spec`` (``module:function`` or ``file.py:function``) names,
    loaded like a controller class (the same import, the same file handling)."""
    kind, target, fn_name = split_spec(spec)
    if kind == "name":
        raise ControllerSetupError(field, f"{spec!r} is not 'package.module:function' or "
                                   "'path/to/file.py:function'")
    module = load_module(kind, target, sources, field)
    fn = getattr(module, fn_name, None)
    if fn is None:
        listed = _defined(module, lambda v: inspect.isfunction(v))
        raise ControllerSetupError(field, f"{target} has no {fn_name!r}; functions defined "
                                   f"there: {listed}")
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
    except Exception as exc:
        raise ControllerSetupError("params", f"{label}({_kwargs(params)}) raised "
                                   f"{type(exc).__name__}: {exc}") from None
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
               sources: Mapping[str, str] | None = None) -> object:
    """A controller instance for ``spec`` (``module:Class`` or ``file.py:Class``) and
    ``params``."""
    return build(load_class(spec, sources), params, spec)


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
                      placed: Sequence[Placed],
                      sources: dict[str, str]) -> list[tuple[str, str]]:
    """``(field path, message)`` for every controller problem of a validated scenario.

    ``defaults``, ``entries`` and ``placed`` are the scenario's ``defaults``, ``robots``
    and resolved robots (each with the ``robots[i]`` it came from). Each distinct
    ``(controller, params)`` is built once, to check it; the text of every controller
    file read is added to ``sources`` (path -> text). Bare names are not checked here
    (only Python can give them, at run time).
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
                if kind == "file":
                    path = ctl.controller.rpartition(":")[0]
                    sources[path] = read_source(path, sources)
                build_spec(ctl.controller, ctl.params, sources)
            except ControllerSetupError as exc:
                built[key] = exc
                problems.append((_origin(entry, source, exc.field), exc.message))
    dctl = defaults.control
    forgot_mode = "controller" in dctl.model_fields_set and "mode" not in dctl.model_fields_set
    if dctl.controller is not None and forgot_mode and not inherited_used:
        problems.append(("defaults.control.controller", "is set but no robot has mode: custom "
                         "(set defaults.control.mode: custom, or mode: custom on a group)"))
    return problems


def check_success(entries: Sequence[RobotEntry | GroupEntry], placed: Sequence[Placed],
                  sources: dict[str, str]) -> list[tuple[str, str]]:
    """``(field path, message)`` for every ``task.success`` function that cannot be loaded;
    each distinct one is loaded once, the text of its file added to ``sources``."""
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
            if controller_kind(spec) == "file":
                path = spec.rpartition(":")[0]
                sources[path] = read_source(path, sources)
            load_function(spec, sources)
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

"""Code a scenario names, found and imported: ``package.module:Name`` or
``path/to/file.py:Name``, behind the trust gate.

:func:`load_module` is the one loader every user of such code goes through (controller
classes, success functions): it asks :func:`robotarena.scenarios.guard.trust.trust_problem`
before it reads a file or imports a module, reads files with
:func:`robotarena.scenarios.guard.readfile.read_regular` (no FIFO or device is opened for
reading) and turns whatever the code raises on import (``SystemExit`` too; only Ctrl-C
passes) into a :class:`ControllerSetupError`.
"""

from __future__ import annotations

import hashlib
import importlib
import sys
import types
from collections.abc import Mapping
from pathlib import Path

from robotarena.scenarios.guard.readfile import NotRegularFileError, TooLargeError, read_regular
from robotarena.scenarios.guard.trust import foreign_object_problem, is_own_module, trust_problem
from robotarena.scenarios.limits import MAX_FILE_BYTES
from robotarena.scenarios.parts.components import controller_kind

USER_MODULE_PREFIX = "robotarena_user_controller"
"""Modules loaded from controller files are registered in ``sys.modules`` under
``<prefix>_<file stem>_<hash of the text>`` (dataclasses and pickling need an entry)."""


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


def raised(exc: BaseException) -> str:
    """``Type: text`` of what user code raised (just the type when it carries no text)."""
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


def trust_gate(spec: str, trust: bool | None, what: str = "controller",
               field: str = "controller") -> None:
    """ControllerSetupError unless the code ``spec`` (``module:Name`` or ``file.py:Name``)
    names may be imported (:func:`~robotarena.scenarios.guard.trust.trust_problem`); called
    before anything of it is read or imported."""
    kind, target, _ = split_spec(spec)
    if kind == "name":
        return
    problem = trust_problem(kind, target, trust, what)
    if problem is not None:
        raise ControllerSetupError(field, problem)


def own_object_check(spec: str, found: object, trust: bool | None, field: str) -> None:
    """ControllerSetupError when ``robotarena.module:Name`` names an object defined outside
    robotarena (another package's, imported there) and the scenario is not trusted."""
    kind, target, _ = split_spec(spec)
    if kind == "module" and is_own_module(target):
        problem = foreign_object_problem(spec, getattr(found, "__module__", None), trust)
        if problem is not None:
            raise ControllerSetupError(field, problem)


def read_source(path: str, sources: Mapping[str, str] | None) -> str:
    """The text of controller file ``path``: from ``sources`` when it has it (a sweep task
    carries the files it needs), else from disk (a FIFO, device or directory is refused
    before it is opened for reading: it would block or never end)."""
    if sources is not None and path in sources:
        return sources[path]
    try:
        data = read_regular(path, MAX_FILE_BYTES)
    except FileNotFoundError:
        raise ControllerSetupError("controller", f"no such file {path}") from None
    except NotRegularFileError as exc:
        raise ControllerSetupError("controller", f"{path} {exc}; a controller file is a "
                                   "Python source file") from None
    except TooLargeError as exc:
        raise ControllerSetupError("controller", f"{path} has {exc.size:,} bytes; allowed: a "
                                   f"Python file of at most {MAX_FILE_BYTES:,} bytes") from None
    except OSError as exc:
        raise ControllerSetupError("controller", f"cannot read {path}: "
                                   f"{exc.strerror or exc}") from None
    try:
        return data[:MAX_FILE_BYTES].decode("utf-8")
    except UnicodeDecodeError as exc:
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
        if isinstance(exc, KeyboardInterrupt):
            raise
        # SystemExit, GeneratorExit...: the file's own code cannot end robotarena
        raise ControllerSetupError("controller", f"loading {path} raised "
                                   f"{raised(exc)}") from None
    finally:
        if beside and folder in sys.path:
            sys.path.remove(folder)
    return module


def load_module(kind: str, target: str, sources: Mapping[str, str] | None = None,
                field: str = "controller", trust: bool | None = None,
                what: str = "controller") -> types.ModuleType:
    """The module ``target`` names: imported (kind ``module``) or run from a file's text
    (kind ``file``), once the trust gate allows it (``what`` the code is for, in the
    message). Controllers and success functions load through here alike."""
    problem = trust_problem(kind, target, trust, what)
    if problem is not None:
        raise ControllerSetupError(field, problem)
    if kind == "module":
        try:
            return importlib.import_module(target)
        except ImportError as exc:
            raise ControllerSetupError(field, f"cannot import module {target!r} "
                                       f"({exc}); is it installed or on the Python path?"
                                       ) from None
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # SystemExit on import too
            raise ControllerSetupError(field, f"importing {target!r} raised "
                                       f"{raised(exc)}") from None
    try:
        return _module_from_text(target, read_source(target, sources))
    except ControllerSetupError as exc:
        raise ControllerSetupError(field, exc.message) from None

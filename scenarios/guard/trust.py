"""Whether code named by a scenario may run: the user's opt-in (``--trust``, ``trust=True``).

A scenario can name Python code: a controller (``package.module:Class`` or
``path/to/file.py:Class``) or any other function a scenario refers to by the same kind of
spec. Importing that code runs it (a module's top level runs on import), so it is done only
when the user trusts the scenario, as with :mod:`pickle`: ``--trust`` on the command line
(or ``ROBOTARENA_TRUST=1`` in the environment), ``trust=True`` in the Python API. Code in
the ``robotarena`` package itself (``robotarena.control.examples:ReactiveAvoidance``) needs
no opt-in. :func:`trust_problem` is the one gate every loader of such code calls before it
reads, imports or builds anything.
"""

from __future__ import annotations

import importlib.machinery
import os

TRUST_ENV = "ROBOTARENA_TRUST"
"""Environment variable: ``1`` trusts every scenario's code, ``0`` or unset trusts none."""

OWN_PACKAGE = "robotarena"
"""Modules of this package (and below it) are robotarena's own: imported without opt-in."""

HOW_TO_TRUST = (f"pass --trust (or set {TRUST_ENV}=1; from Python, load_scenario(..., "
                "trust=True), or give the controller as an object: controllers={name: obj})")
HOW_TO_TRUST_CODE = (f"pass --trust (or set {TRUST_ENV}=1; from Python, load_scenario(..., "
                     "trust=True))")
"""The same without the object alternative, for code other than a controller."""


class TrustSettingError(ValueError):
    """``ROBOTARENA_TRUST`` holds a value that is neither 1 nor 0."""


def granted(trust: bool | None) -> bool:
    """Whether the user trusts the scenario's code: ``trust`` when it is a bool, else the
    environment variable :data:`TRUST_ENV` (TrustSettingError for a value other than
    ``1``, ``0`` or empty)."""
    if trust is not None:
        return bool(trust)
    value = os.environ.get(TRUST_ENV, "").strip()
    if value in ("", "0"):
        return False
    if value == "1":
        return True
    raise TrustSettingError(f"{TRUST_ENV}={value!r} is not allowed; use {TRUST_ENV}=1 to "
                            "trust the code scenarios name, 0 (or unset) to trust none")


def is_own_module(name: str) -> bool:
    """Whether module ``name`` is part of the robotarena package."""
    return name == OWN_PACKAGE or name.startswith(OWN_PACKAGE + ".")


def module_origin(name: str) -> str:
    """Where module ``name`` would be imported from, found without importing anything
    (only its top-level package is looked up: finding ``a.b`` would import ``a``)."""
    top = name.partition(".")[0]
    try:
        spec = importlib.machinery.PathFinder.find_spec(top)
    except (ImportError, ValueError):
        spec = None
    if spec is None:
        return "not found on the Python path"
    where = spec.origin if spec.origin not in (None, "namespace") else ", ".join(
        spec.submodule_search_locations or [])
    package = "" if top == name else f"package {top!r} "
    return f"{package}from {where}"


def trust_problem(kind: str, target: str, trust: bool | None, what: str = "controller"
                  ) -> str | None:
    """Why ``target`` may not be imported, or None when it may.

    ``kind`` is ``module`` (``target`` a dotted module name) or ``file`` (an absolute path);
    ``what`` says what the code is for (``controller``, ``success function``) in the
    message. robotarena's own modules are always allowed; anything else only when
    :func:`granted`.
    """
    if kind == "module" and is_own_module(target):
        return None
    try:
        if granted(trust):
            return None
    except TrustSettingError as exc:
        return str(exc)
    if kind == "file":
        code = f"would run the Python file {target} (its top-level code, then the {what})"
    else:
        code = f"would import module {target!r} ({module_origin(target)}) for the {what}"
    how = HOW_TO_TRUST if what == "controller" else HOW_TO_TRUST_CODE
    return f"{code}; robotarena runs a scenario's code only if you trust it: {how}"


def foreign_object_problem(spec: str, defined_in: object, trust: bool | None) -> str | None:
    """Why ``spec``, a robotarena module's attribute defined in module ``defined_in``
    (another package's class imported there), may not be used without trust, or None."""
    if isinstance(defined_in, str) and is_own_module(defined_in):
        return None
    try:
        if granted(trust):
            return None
    except TrustSettingError as exc:
        return str(exc)
    return (f"{spec} is defined in {defined_in!r}, outside robotarena; robotarena runs a "
            f"scenario's code only if you trust it: {HOW_TO_TRUST}")

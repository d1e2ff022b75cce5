"""A package's public names loaded on first use (PEP 562), written once for every package.

``robots``, ``world`` and ``scenarios`` re-export names from their modules without
importing them all up front (``RobotSpec`` alone does not import pymunk; the CLI's ``list``
does not import the run machinery). It lives in the lowest package whose import is cheap
(``robotarena.control`` imports numpy and every controller when loaded).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(package: str, homes: Mapping[str, str]) -> Callable[[str], Any]:
    """The module ``__getattr__`` of ``package``: name ``n`` loads from
    ``package + "." + homes[n]`` on first use and is kept in the package's namespace;
    any other name is an AttributeError, as for a plain module."""

    def load(name: str) -> Any:
        home = homes.get(name)
        if home is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{home}"), name)
        setattr(sys.modules[package], name, value)
        return value

    return load

"""Scenario files and what runs them; the public Python API.

``from robotarena.scenarios import load_scenario, run_scenario, read_run`` and the other
names of :mod:`robotarena.scenarios.api` (see ``__all__``). They load on first use, so
importing one part of the package (the CLI's ``list``, say) does not import them all.

Folders: the scenario format at this level (``schema``, ``components``, ``loader``,
``overrides``, ...) and ``builtin/`` (the built-in YAML files); ``run/`` (one step, the run
directory), ``report/`` (report, frames, video), ``compare/`` (analytic vs engine),
``sweep/``, ``bench/``, ``cli/`` (one module per command).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from robotarena.scenarios.api import (
        LiveTrack,
        RunRecording,
        RunResult,
        Scenario,
        ScenarioError,
        Simulation,
        UserError,
        builtin_names,
        load_scenario,
        read_run,
        render_frame,
        render_run,
        run_scenario,
        with_overrides,
        write_report,
    )

__all__ = [
    "LiveTrack",
    "RunRecording",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "UserError",
    "builtin_names",
    "load_scenario",
    "read_run",
    "render_frame",
    "render_run",
    "run_scenario",
    "with_overrides",
    "write_report",
]


def __getattr__(name: str) -> Any:
    """Load a public name from :mod:`robotarena.scenarios.api` on first use (PEP 562)."""
    if name not in __all__:
        raise AttributeError(f"module 'robotarena.scenarios' has no attribute {name!r}")
    value = getattr(importlib.import_module("robotarena.scenarios.api"), name)
    globals()[name] = value
    return value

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

from typing import TYPE_CHECKING

from robotarena.robots._lazy import lazy_exports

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

__getattr__ = lazy_exports(__name__, dict.fromkeys(__all__, "api"))

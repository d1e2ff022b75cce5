"""The Python API: the few functions a script or notebook needs, the same ones the CLI calls.

>>> from robotarena.scenarios import load_scenario, with_overrides
>>> scenario = with_overrides(load_scenario("crossing"), {"defaults.mass": 2.0})
>>> [robot.mass for robot in scenario.robots_resolved()]
[2.0, 2.0, 2.0, 2.0]

Units are SI everywhere (m, kg, s, N, N m, rad); world frame: x right, y up, origin at the
arena's lower-left corner, theta counter-clockwise from +x.

- :func:`load_scenario` (built-in name, YAML path or mapping) and :func:`with_overrides`;
- :func:`run_scenario`: run into a run directory; :class:`Simulation`: step by hand; both
  take ``controllers={"name": obj}`` for robots whose ``control.controller`` is ``name``
  (an object with ``reset`` and ``compute``, or a class built with ``control.params``;
  see :mod:`robotarena.control.contract` and docs/CONTROLLERS.md);
- :func:`read_run`: a run directory back as numpy arrays (:class:`RunRecording`);
- :func:`render_run` (frames, MP4 or GIF files) and :func:`render_frame` (one RGB array, of
  a run directory or of a running :class:`Simulation`; a :class:`LiveTrack` adds its trails);
- :func:`write_report`: ``report.html`` for a run (or a ``compare`` output directory).
"""

from __future__ import annotations

from pathlib import Path

from robotarena.scenarios.compare.report import write_compare_report
from robotarena.scenarios.errors import ScenarioError, UserError
from robotarena.scenarios.loader import builtin_names, load_scenario, with_overrides
from robotarena.scenarios.report.frames import render_frame, render_run
from robotarena.scenarios.report.page import write_report as write_run_report
from robotarena.scenarios.run.live import LiveTrack
from robotarena.scenarios.run.recording import RunRecording
from robotarena.scenarios.run.runner import RunResult, run_scenario
from robotarena.scenarios.run.simulation import Simulation
from robotarena.scenarios.schema import Scenario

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


def read_run(run_dir: Path | str) -> RunRecording:
    """A run directory read back: ``.trajectory()`` gives (T, N) numpy arrays per column.

    Also ``.summary`` (``summary.json``), ``.events`` (``events.csv`` rows), ``.scenario``
    (the resolved scenario as data), ``.robot_names`` and, with pandas installed,
    ``.dataframe()``. A missing or unreadable file is a UserError naming it.
    """
    return RunRecording(run_dir)


def write_report(directory: Path | str, out: Path | str | None = None) -> Path:
    """Write ``report.html`` for a run directory or a ``compare`` output directory.

    ``out`` defaults to ``directory/report.html``; returns the path written.
    """
    directory = Path(directory)
    target = Path(out) if out is not None else None
    if (directory / "compare.json").is_file():
        return write_compare_report(directory, target)
    return write_run_report(directory, target)

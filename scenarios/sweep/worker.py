"""The work of one sweep run, as a picklable task for a process pool or a Dask worker.

:func:`execute_run` never raises: whatever goes wrong (a scenario the engine rejects, a
crash, a failing video encoder) comes back as a :class:`RunOutcome` with status
``failed`` and the error, so one bad run never stops the others.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import multiprocessing
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robotarena.scenarios.errors import UserError

FINAL_STATUSES = frozenset({"completed", "timed_out", "stalled", "ended", "parked",
                            "diverged", "failed"})
"""Run statuses a resumed sweep keeps; ``interrupted`` runs (and missing ones) are redone."""

VIDEO_NAME = "animation.mp4"
REPORT_NAME = "report.html"


@dataclass(frozen=True)
class RunTask:
    """Everything a worker needs, with no file access but the run directory.

    ``raw`` is the scenario file's data and ``overrides`` this run's ``key=value`` list,
    so workers on other machines need not see the scenario file; ``sources`` holds the
    text of its controller files (absolute path -> text, paths relative to ``base_dir``),
    so they need not see those either; ``run_dir`` is an absolute path that every worker
    must reach (a shared file system).
    """

    run_id: str
    run_dir: str
    raw: dict[str, Any]
    label: str
    overrides: tuple[str, ...]
    model: str = "engine"
    video: bool = False
    render_only: bool = False
    base_dir: str = ""
    sources: dict[str, str] = field(default_factory=dict)
    report: bool = False


@dataclass
class RunOutcome:
    """What a run produced: its status, error message and ``summary.json`` (None if none)."""

    run_id: str
    status: str
    message: str = ""
    summary: dict[str, Any] | None = None
    task_time: float = 0.0
    skipped: bool = False


def init_local_worker() -> None:
    """Process-pool initializer: an idle worker ignores Ctrl-C (the parent handles it), and
    the worker gets SIGTERM when its parent dies, even by SIGKILL (Linux), so no worker
    outlives the sweep.

    While a run is in progress the runner installs its own handler, so Ctrl-C or that
    SIGTERM still ends the run as ``interrupted`` with its directory written;
    :func:`execute_local_run` then exits the orphaned worker.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for name in ("SIGTERM", "SIGHUP"):  # not the sweep's handlers, inherited by fork
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        import ctypes

        pr_set_pdeathsig = 1
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, int(signal.SIGTERM))
    if not _parent_alive():  # it died before prctl took effect
        os._exit(1)


def _parent_alive() -> bool:
    """False once the process that started this one is gone (this one was re-parented)."""
    parent = multiprocessing.parent_process()
    return parent is None or parent.pid is None or os.getppid() == parent.pid


def execute_local_run(task: RunTask) -> RunOutcome:
    """:func:`execute_run` in a local pool worker; a worker whose sweep is gone exits
    after writing its run directory (nobody would read the outcome)."""
    outcome = execute_run(task)
    if not _parent_alive():
        os._exit(0)
    return outcome


def _error_text(exc: BaseException) -> str:
    if isinstance(exc, UserError):
        return str(exc)
    return f"{type(exc).__name__}: {exc}"


def _render(run_dir: Path) -> str:
    """Write the run's MP4; an empty string or the reason it failed."""
    try:
        from robotarena.scenarios.report.frames import render_run

        render_run(run_dir, fps=None, size=None, fmt="mp4", frames=False, t_from=None,
                   t_to=None, progress=False)
    except Exception as exc:  # the run itself is fine; report the video problem
        return f"video failed: {_error_text(exc)}"
    return ""


def _report(run_dir: Path) -> str:
    """Write the run's report.html (after its video, which it then plays); an empty string
    or the reason it failed."""
    try:
        from robotarena.scenarios.report.page import write_report

        write_report(run_dir)
    except Exception as exc:  # the run itself is fine; report the page problem
        return f"report failed: {_error_text(exc)}"
    return ""


def execute_run(task: RunTask) -> RunOutcome:
    """Validate, run (unless ``render_only``) and optionally render and report one run;
    never raises."""
    from robotarena.scenarios.loader import scenario_from_dict
    from robotarena.scenarios.overrides import apply_overrides
    from robotarena.scenarios.run.runner import run_scenario

    start = time.perf_counter()
    run_dir = Path(task.run_dir)
    try:
        if task.render_only:
            summary = json.loads((run_dir / "summary.json").read_text(encoding="utf-8"))
            status = str(summary["run"]["status"])
            message = str(summary["run"].get("message", ""))
        else:
            raw = apply_overrides(task.raw, task.overrides, label=task.label)
            base_dir = Path(task.base_dir) if task.base_dir else None
            scenario = scenario_from_dict(raw, task.label, task.overrides, base_dir=base_dir,
                                          sources=task.sources)
            result = run_scenario(scenario, run_dir, model=task.model, force=True)
            summary, status, message = result.summary, result.status, result.message
        if task.video and status != "interrupted":
            problem = _render(run_dir)
            message = "; ".join(m for m in (message, problem) if m)
        if task.report and status != "interrupted":
            problem = _report(run_dir)
            message = "; ".join(m for m in (message, problem) if m)
    except Exception as exc:
        return RunOutcome(task.run_id, "failed", _error_text(exc), None,
                          time.perf_counter() - start)
    return RunOutcome(task.run_id, status, message, summary, time.perf_counter() - start)


def finished_outcome(run_id: str, run_dir: Path, scenario_sha: str) -> RunOutcome | None:
    """The recorded outcome of a run that is already done, or None if it must be (re)run.

    Done means ``summary.json`` with a final status and a ``scenario.yaml`` identical to
    the one this run would write (so a changed scenario file or ``--duration`` reruns it).
    """
    try:
        summary = json.loads((run_dir / "summary.json").read_text(encoding="utf-8"))
        yaml_text = (run_dir / "scenario.yaml").read_text(encoding="utf-8")
        status = str(summary["run"]["status"])
        message = str(summary["run"].get("message", ""))
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if status not in FINAL_STATUSES:
        return None
    if hashlib.sha256(yaml_text.encode()).hexdigest() != scenario_sha:
        return None
    return RunOutcome(run_id, status, message, summary, 0.0, skipped=True)

"""Parameter sweeps: many runs of one scenario over a grid of overrides.

:func:`run_sweep` validates every run first (nothing is written if any is invalid or the
Dask scheduler cannot be reached), then executes the runs that are not already finished
in ``DIR/runs/<run_id>/``, on local processes or a Dask cluster, and writes
``DIR/results.parquet``, ``DIR/results.csv``, ``DIR/sweep.html`` and ``DIR/sweep.json``
(what was swept). Re-running the same sweep (scenario, grid, repeat, overrides and model
as in ``sweep.json``) into the same directory resumes it; a different one is refused, even
with ``--force``; Ctrl-C stops it with the table of what finished written.

Layout of the sweep directory::

    DIR/sweep.json         scenario, grid, repeat, fixed overrides and model of the sweep
    DIR/results.parquet    one row per run (columns: see sweep_results)
    DIR/results.csv        the same table as CSV
    DIR/sweep.html         table and plots of each metric against each swept parameter
    DIR/runs/<run_id>/     a full run directory per run (scenario.yaml, summary.json, ...;
                           report.html with --report, animation.mp4 with --video)
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import sys
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robotarena.scenarios.compare.pool import available_cores
from robotarena.scenarios.errors import ScenarioError, UserError
from robotarena.scenarios.guard.safeio import (
    check_file_target,
    lstat_output,
    output_dir,
    output_path,
    write_file,
)
from robotarena.scenarios.guard.trust import TrustSettingError, granted
from robotarena.scenarios.loader import base_dir_of, read_raw
from robotarena.scenarios.run.outdir import (
    MARKER,
    output_kind,
    read_marker,
    stale_partials,
    write_marker,
)
from robotarena.scenarios.run.signals import StopFlag, interrupt_on_signals, stop_on_signals
from robotarena.scenarios.sweep.executors import (
    SweepProgress,
    connect_scheduler,
    run_dask,
    run_local,
    worker_count,
)
from robotarena.scenarios.sweep.grid import GridAxis, RunSpec, parse_grids, plan_runs
from robotarena.scenarios.sweep.page import write_sweep_html
from robotarena.scenarios.sweep.results import build_rows, to_table, write_tables
from robotarena.scenarios.sweep.worker import (
    REPORT_NAME,
    VIDEO_NAME,
    RunOutcome,
    RunTask,
    check_finished,
    finished_outcome,
)

MANIFEST = "sweep.json"


@dataclass
class SweepConfig:
    """A sweep as the command line gives it.

    ``out`` None means ``sweeps/<scenario name>``; ``overrides`` apply to every run
    before the grid (``--set``, ``--duration``); ``workers`` None means one per
    available core; ``force`` reruns runs that are already finished; ``trust`` lets the
    runs import the code the scenario names (None: ``ROBOTARENA_TRUST`` decides).
    """

    scenario: str
    grid: Sequence[str]
    out: Path | None = None
    repeat: int = 1
    workers: int | None = None
    scheduler: str | None = None
    scheduler_timeout: float = 10.0
    overrides: Sequence[str] = ()
    model: str = "engine"
    video: bool = False
    report: bool = False
    force: bool = False
    progress: bool = True
    trust: bool | None = None


@dataclass
class SweepResult:
    """What a sweep did: the table's rows, how many runs ran or were reused, and whether
    Ctrl-C stopped it."""

    out: Path
    rows: list[dict[str, Any]]
    total: int
    ran: int
    skipped: int
    interrupted: bool
    files: list[Path] = field(default_factory=list)
    problem: str = ""
    """Why the tables could not be written (then ``files`` is empty), or ""."""

    @property
    def counts(self) -> Counter[str]:
        """Runs in the table per status."""
        return Counter(row["status"] for row in self.rows)


@dataclass
class SweepPlan:
    """The validated runs of a sweep and the scenario data they start from; ``base_dir``
    (absolute) is what relative controller files are relative to and ``sources`` the text
    of those files, which every task carries to its worker (only when ``trusted``: then
    the workers import them without asking again)."""

    raw: dict[str, Any]
    label: str
    name: str
    axes: list[GridAxis]
    specs: list[RunSpec]
    base_dir: str = ""
    sources: dict[str, str] = field(default_factory=dict)
    depends: dict[str, str] = field(default_factory=dict)
    """SHA-256 of the scenario file and each controller or function file (path -> hex)."""
    trusted: bool = False


def dependency_hashes(label: str, sources: dict[str, str]) -> dict[str, str]:
    """``{path: sha256}`` of the scenario file ``label`` (when it is a file) and of the text
    of each file in ``sources`` (path -> text), as read when the sweep was planned."""
    from robotarena.scenarios.run.digests import sha256_file, text_sha256

    found = {path: text_sha256(text) for path, text in sources.items()}
    scenario = Path(label)
    if not label.startswith("<") and scenario.is_file():
        try:
            found[str(scenario)] = sha256_file(scenario)
        except OSError as exc:
            raise UserError(f"cannot read {scenario}: {exc.strerror or exc}") from None
    return dict(sorted(found.items()))


def plan_sweep(config: SweepConfig) -> SweepPlan:
    """Parse and validate everything; UserError (exit 2) before anything is written."""
    from robotarena.scenarios.run.runner import require_model

    require_model(config.model)
    axes = parse_grids(config.grid)
    raw, label = read_raw(config.scenario)
    sources: dict[str, str] = {}
    specs = plan_runs(raw, label, axes, config.repeat, config.overrides, sources,
                      trust=config.trust)
    name = str(raw.get("name", Path(label).stem))
    try:
        trusted = granted(config.trust)
    except TrustSettingError as exc:
        raise UserError(str(exc)) from None
    # the hashes cover every file the runs depend on, trusted or not; only trusted
    # sweeps ship the files' text to the workers
    return SweepPlan(raw, label, name, axes, specs, str(base_dir_of(label)),
                     sources if trusted else {}, dependency_hashes(label, sources), trusted)


def check_out_dir(out: Path) -> None:
    """The sweep directory must be new, empty or a previous sweep's, writable and not a
    symbolic link."""
    top = lstat_output(out, "sweep folder")
    if top is not None and stat.S_ISLNK(top.st_mode):
        raise UserError(f"--out {out} is a symbolic link; a sweep never writes through a link "
                        "(as run and compare never replace one): give the real directory")
    if out.exists():
        if not out.is_dir():
            raise UserError(f"--out {out} exists and is not a directory")
        if any(out.iterdir()) and output_kind(out) != "sweep":
            raise UserError(f"--out {out} is not empty and holds no sweep ({MANIFEST}); "
                            "choose a new or empty directory")
        if not os.access(out, os.W_OK):
            raise UserError(f"--out {out} is not writable")
        return
    parent = out.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not os.access(parent, os.W_OK):
        raise UserError(f"cannot create --out {out}: {parent} is not writable")


SWEEP_FILES = (MANIFEST, "results.parquet", "results.csv", "sweep.html", MARKER)
"""The files a sweep writes at the top of its directory."""


def check_sweep_paths(out: Path, run_ids: Sequence[str]) -> None:
    """Nothing a sweep writes into ``out`` is a symbolic link (or of the wrong type): its
    files, ``runs/`` and each run's directory; a UserError naming the first, before
    anything is written (a link there would redirect the sweep's writes)."""
    for name in SWEEP_FILES:
        check_file_target(out / name, "sweep file")
    runs = out / "runs"
    info = lstat_output(runs, "sweep folder")
    if info is None:
        return
    if not stat.S_ISDIR(info.st_mode):
        output_dir(runs, "sweep runs folder")  # the refusal that says what it is
    for run_id in run_ids:
        found = lstat_output(runs / run_id, "sweep run")
        if found is not None and not stat.S_ISDIR(found.st_mode):
            raise UserError(f"{runs / run_id} is "
                            + ("a symbolic link" if stat.S_ISLNK(found.st_mode) else "not a "
                               "directory") + "; a sweep writes each run into a directory of "
                            "its own and never through a link: remove it or choose another "
                            "--out")


SAME_SWEEP_KEYS = ("scenario", "grid", "repeat", "overrides", "model")
"""What ``sweep.json`` must agree on for a sweep into an existing one to resume it."""


def _same_value(key: str, old: object, new: object) -> bool:
    if key == "scenario" and isinstance(old, str) and isinstance(new, str):
        return old == new or Path(old).resolve() == Path(new).resolve()
    return old == new


def check_same_sweep(out: Path, manifest: dict[str, Any]) -> None:
    """An existing sweep directory ``out`` is resumed only by the same sweep: its
    :data:`MANIFEST` must agree on :data:`SAME_SWEEP_KEYS`; else a UserError naming it and
    what differs (``--force`` does not lift this: it reruns a sweep's own runs)."""
    path = out / MANIFEST
    if not out.is_dir() or not any(out.iterdir()):
        return
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        old = None
    if not isinstance(old, dict):
        runs = out / "runs"
        if not (runs.is_dir() and any(runs.iterdir())):
            return  # a sweep stopped before its manifest was written: nothing to replace
        raise UserError(f"--out {out} holds sweep runs but no readable {path}, so robotarena "
                        "cannot tell whether this is the same sweep: choose another --out")
    differ = [f"{key} {old.get(key)!r} there, {manifest[key]!r} now"
              for key in SAME_SWEEP_KEYS if not _same_value(key, old.get(key), manifest[key])]
    if differ:
        raise UserError(f"--out {out} holds a different sweep ({path}: " + "; ".join(differ)
                        + "); a sweep into an existing one only resumes the same sweep, and "
                        "--force (which reruns its finished runs) does not change that: "
                        "choose another --out")


def _manifest(config: SweepConfig, plan: SweepPlan) -> dict[str, Any]:
    return {"scenario": plan.label, "name": plan.name, "grid": list(config.grid),
            "repeat": config.repeat, "overrides": list(config.overrides),
            "model": config.model, "runs": len(plan.specs),
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}


def _tasks(config: SweepConfig, plan: SweepPlan, runs_dir: Path,
           outcomes: dict[str, RunOutcome]) -> list[RunTask]:
    """Tasks for the runs to do; finished runs go straight into ``outcomes``."""
    tasks = []
    for spec in plan.specs:
        run_dir = runs_dir / spec.run_id
        done, why = (None, "") if config.force else check_finished(
            spec.run_id, run_dir, spec.scenario_sha, plan.depends)
        if why:
            print(f"rerunning {spec.run_id}: {why}", file=sys.stderr)
        needs_video = config.video and not (run_dir / VIDEO_NAME).exists()
        needs_report = config.report and (needs_video or not (run_dir / REPORT_NAME).exists())
        if done is not None and not needs_video and not needs_report:
            outcomes[spec.run_id] = done
            continue
        tasks.append(RunTask(spec.run_id, str(run_dir), plan.raw, plan.label, spec.overrides,
                             config.model, config.video and (done is None or needs_video),
                             render_only=done is not None, base_dir=plan.base_dir,
                             sources=plan.sources, report=config.report,
                             depends=plan.depends, trust=plan.trusted))
    return tasks


def write_results(out: Path, config: SweepConfig, plan: SweepPlan,
                  outcomes: dict[str, RunOutcome]
                  ) -> tuple[list[dict[str, Any]], list[Path], str]:
    """Write the tables and sweep.html for every run with an outcome (grid order): the rows,
    the files written and, if writing failed (a full disk), why."""
    runs_dir = out / "runs"
    for spec in plan.specs:  # runs finished but not reported (e.g. around a Ctrl-C)
        if spec.run_id not in outcomes:
            found = finished_outcome(spec.run_id, runs_dir / spec.run_id, spec.scenario_sha,
                                     plan.depends)
            if found is not None:
                outcomes[spec.run_id] = found
    keys = [axis.key for axis in plan.axes]
    table = to_table(build_rows(plan.specs, outcomes), keys)
    rows = table.to_pylist()
    info = {"scenario": plan.label, "grid": "  ".join(f"--grid {g}" for g in config.grid),
            "repeat": str(config.repeat),
            "fixed overrides": ", ".join(config.overrides) or "none",
            "model": config.model, "written": time.strftime("%Y-%m-%d %H:%M:%S")}
    try:
        parquet, csv_path = write_tables(table, out)
        page = write_sweep_html(out, rows, table.column_names, keys, f"Sweep of {plan.name}",
                                info)
    except (OSError, UserError) as exc:
        why = exc.strerror or exc if isinstance(exc, OSError) else exc
        return rows, [], (f"cannot write the sweep's tables in {out} ({why}); "
                          f"the runs are kept in {out / 'runs'}: run the same command again "
                          "to write them")
    return rows, [parquet, csv_path, page], ""


def run_sweep(config: SweepConfig) -> SweepResult:
    """Validate, execute (resuming) and tabulate a sweep; see the module docstring."""
    try:
        plan = plan_sweep(config)
    except ScenarioError as exc:
        raise UserError(str(exc)) from None
    target = config.out if config.out is not None else Path("sweeps") / plan.name
    check_out_dir(target)
    manifest_data = _manifest(config, plan)
    check_same_sweep(target, manifest_data)
    if config.scheduler is not None and config.workers is not None:
        raise UserError("--workers is for local runs; with --scheduler the Dask cluster's "
                        "workers decide how many runs go at once")
    workers = config.workers if config.workers is not None else available_cores()
    if workers < 1:
        raise UserError(f"--workers must be >= 1, got {workers}")
    client = (connect_scheduler(config.scheduler, config.scheduler_timeout)
              if config.scheduler is not None else None)
    try:
        if client is not None and worker_count(client) == 0:
            print(f"note: the Dask cluster at {config.scheduler} has no workers yet; runs "
                  "start when workers join", file=sys.stderr)
        out = output_path(target)
        check_sweep_paths(out, [spec.run_id for spec in plan.specs])
        runs_dir = out / "runs"
        output_dir(runs_dir, "sweep runs folder")
        if read_marker(out) is None:
            write_marker(out, "sweep")
        write_file(out / MANIFEST, json.dumps(manifest_data, indent=2) + "\n", "sweep file")
        for stale in stale_partials(runs_dir):  # runs of this sweep killed mid-way: redone
            shutil.rmtree(stale, ignore_errors=True)
        outcomes: dict[str, RunOutcome] = {}
        tasks = _tasks(config, plan, runs_dir, outcomes)
        skipped = len(outcomes)
        bar = SweepProgress(len(plan.specs), skipped, config.progress)

        def on_outcome(outcome: RunOutcome) -> None:
            outcomes[outcome.run_id] = outcome
            bar.add(outcome)

        interrupted = False
        try:
            with interrupt_on_signals():  # SIGTERM and SIGHUP stop it like Ctrl-C
                if tasks and client is not None:
                    interrupted = run_dask(client, tasks, on_outcome)
                elif tasks:
                    interrupted = run_local(tasks, min(workers, len(tasks)), on_outcome)
        except KeyboardInterrupt:
            interrupted = True
        with stop_on_signals(StopFlag()):  # a further Ctrl-C waits for the tables
            bar.draw(end=True)
            for stale in stale_partials(runs_dir):  # left by workers stopped mid-run
                shutil.rmtree(stale, ignore_errors=True)
            ran = len(outcomes) - skipped
            rows, files, problem = write_results(out, config, plan, outcomes)
    finally:
        if client is not None:
            client.close()
    return SweepResult(out, rows, len(plan.specs), ran, skipped, interrupted, files, problem)

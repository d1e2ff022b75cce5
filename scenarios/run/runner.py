"""Run a scenario into a run directory: trajectory, events, summary, resolved scenario.

The directory is written under a temporary name beside the target and renamed
when complete. An interruption (Ctrl-C, SIGTERM, SIGHUP), a diverging simulation, a
crash or a failed write (a full disk) still closes the recorders, writes
``summary.json`` with what happened, and renames the directory, so nothing recorded
is lost; robots still under way when a run is interrupted or fails get that status.
"""

from __future__ import annotations

import math
import os
import shutil
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from robotarena.control import Path2D
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.gcpause import gc_frozen, gc_paused
from robotarena.scenarios.guard.safeio import output_path, write_file
from robotarena.scenarios.run.digests import file_digests, text_sha256
from robotarena.scenarios.run.jsontext import dumps_indented
from robotarena.scenarios.run.outdir import (
    finish_out_dir,
    prepare_out_dir,
    source_files,
    stale_partials,
    update_marker,
)
from robotarena.scenarios.run.outputs import ControllerError
from robotarena.scenarios.run.progress import Progress
from robotarena.scenarios.run.signals import StopFlag, StopRun, stop_on_signals
from robotarena.scenarios.run.simulation import Simulation
from robotarena.scenarios.run.versions import versions
from robotarena.world import partner_name
from robotarena.world.models import MODELS
from robotarena.world.record.data_dictionary import format_time, time_decimals
from robotarena.world.record.recorder import EventRecorder, TrajectoryRecorder
from robotarena.world.record.sensor_recorder import SensorRecorder

if TYPE_CHECKING:
    from numpy.typing import NDArray

    from robotarena.scenarios.schema import Scenario
    from robotarena.world.contacts import ContactEvents

STATUS_NAMES = {Path2D.ACTIVE: "timed_out", Path2D.COMPLETED: "completed",
                Path2D.STALLED: "stalled", Path2D.EMPTY: "parked"}
"""A robot's status from its path follower's, for a run that ended by its duration (a
free robot still under way at the end is ``ended``; one without a path is ``parked``)."""

CUT_SHORT = ("interrupted", "failed")
"""Run endings that also end the robots still under way (they did not time out)."""


@dataclass
class RunResult:
    """What a finished run reports."""

    run_dir: Path
    status: str
    summary: dict[str, Any]
    message: str = ""
    stale: list[Path] = field(default_factory=list)
    """``.partial`` folders beside ``run_dir`` left by runs whose process is gone."""


@dataclass
class _Recorders:
    """The files a run streams to: the trajectory, the events and, with ``record:
    {sensors: true}``, the sensors (their rows: the robots ``sensing_rows``)."""

    trajectory: TrajectoryRecorder
    events: EventRecorder
    sensors: SensorRecorder | None = None
    sensing_rows: NDArray[np.int64] | None = None

    def named(self) -> list[tuple[TrajectoryRecorder | EventRecorder | SensorRecorder, str]]:
        """Each recorder with its file name."""
        out: list[tuple[TrajectoryRecorder | EventRecorder | SensorRecorder, str]] = [
            (self.trajectory, "trajectory.parquet"), (self.events, "events.csv")]
        if self.sensors is not None:
            out.append((self.sensors, "sensors.parquet"))
        return out


def _open_sensors(tmp: Path, sim: Simulation) -> tuple[SensorRecorder, NDArray[np.int64]]:
    """The sensors recorder of a run that records them (rows: the sensing robots)."""
    sensing = sim.sensing
    rows = np.zeros(0, dtype=np.int64) if sensing is None else sensing.carriers()
    counts, angles = ([], []) if sensing is None else sensing.ray_layout(rows)
    names = [sim.names[i] for i in rows.tolist()]
    return SensorRecorder(tmp / "sensors.parquet", names, counts, angles), rows


def _record(rec: _Recorders, sim: Simulation) -> None:
    w = sim.world
    parts = rec.trajectory.parts
    rec.trajectory.record(sim.t, (w.x, w.y, w.theta, w.v, w.w, sim.force, sim.torque,
                                  sim.bank.target_x, sim.bank.target_y))
    if rec.sensors is not None and sim.sensing is not None and rec.sensing_rows is not None:
        poses, origins, scans = sim.sensing.readings(rec.sensing_rows)
        rec.sensors.record(sim.t, poses, origins, scans)
    if rec.trajectory.parts != parts:
        rec.events.flush()  # events reach the disk with the trajectory part they belong to


def _write_problem(exc: OSError, name: str, when: str) -> str:
    reason = (os.strerror(exc.errno) if exc.errno else "") or exc.strerror or str(exc)
    return f"writing {name} failed ({reason}) {when}; the data written before is kept"


def _failure(exc: Exception, t: float, rec: _Recorders) -> str:
    """What made a run fail, in a sentence."""
    for recorder, name in rec.named():
        failed = recorder.failed
        if failed is not None and exc is failed:
            return _write_problem(failed, name,
                                  f"at t = {t:.3f} s, and the run stopped there")
    if isinstance(exc, MemoryError):
        return (f"ran out of memory at t = {t:.3f} s ({type(exc).__name__}: {exc}); the "
                "data recorded until then is kept")
    return f"{type(exc).__name__}: {exc}"


def _close_recorders(rec: _Recorders, t: float) -> tuple[str, str]:
    """Close every file whatever happened: the first problem closing them (or ""), and a
    note if the trajectory stayed a directory of parts (or "")."""
    problem = ""
    traj = rec.trajectory
    for recorder, name in rec.named():
        try:
            recorder.close()
        except OSError as exc:
            problem = problem or _write_problem(exc, name,
                                                f"while closing the run at t = {t:.3f} s")
        except MemoryError:  # merging the parts: they stay, readable as one table
            problem = problem or (f"closing {name} ran out of memory at t = {t:.3f} s; "
                                  "the data written before is kept")
        except Exception as exc:  # pyarrow short of threads or memory (ulimit -v): the same
            problem = problem or (f"closing {name} failed at t = {t:.3f} s "
                                  f"({type(exc).__name__}: {exc}); the data written before "
                                  "is kept")
    note = ""
    if traj.segmented:
        note = (f"trajectory.parquet is a directory of {traj.parts} Parquet parts "
                "(pyarrow.parquet.read_table and pandas.read_parquet read it as one table)")
    return problem, note


def _events(ev: EventRecorder, sim: Simulation, change: ContactEvents) -> None:
    names = sim.names
    t = sim.t
    for a, b, imp in zip(change.begin_a, change.begin_b, change.begin_impulse, strict=True):
        ev.add(t, "contact_begin", names[a], partner_name(int(b), names), float(imp))
    for a, b in zip(change.end_a, change.end_b, strict=True):
        ev.add(t, "contact_end", names[a], partner_name(int(b), names))
    if sim.reached.any():
        for i in np.flatnonzero(sim.reached):
            ev.add(t, "waypoint_reached", names[i])
    for i in np.flatnonzero(sim.newly_completed):
        ev.add(t, "completed", names[i])
    for i in np.flatnonzero(sim.newly_stalled):
        ev.add(t, "stalled", names[i])


def _summary(sim: Simulation, status: str, wall: float, robot_status: list[str],
             message: str) -> dict[str, Any]:
    m = sim.metrics
    rms = sim.tracking_error_rms()
    decimals = time_decimals(sim.dt)

    def num(value: float) -> float | None:
        return None if not math.isfinite(value) else float(value)

    def step_time(value: float) -> float | None:  # a multiple of dt, without float noise
        return None if not math.isfinite(value) else float(format_time(value, decimals))

    robots = {
        name: {"status": robot_status[i], "completion_time": step_time(m.completion_time[i]),
               "path_length": float(m.path_length[i]), "collisions": int(m.collisions[i]),
               "tracking_error_rms": num(rms[i]), "max_speed": num(m.max_speed[i])}
        for i, name in enumerate(sim.names)
    }
    run = {"status": status, "message": message, "sim_time": step_time(sim.t), "wall_time": wall,
           "steps": sim.steps, "real_time_factor": sim.t / wall if wall > 0 else None,
           "seed": sim.scenario.seed, "model": sim.model, "dt": sim.dt,
           "control_dt": sim.control_dt, "robots": sim.n, "versions": versions()}
    return {"scenario": sim.scenario.name, "run": run, "robots": robots}


def _finish(tmp: Path, out: Path, text: str, status: str, force: bool,
            marker: Mapping[str, object] | None) -> None:
    """Write ``summary.json`` (``text``), its digest into the marker (with ``marker``'s
    keys) and rename ``tmp`` onto ``out``; a UserError keeping ``tmp`` if that fails."""
    try:
        write_file(tmp / "summary.json", text, "run file")
        # the summary's own digest, kept beside it: render and report check it
        update_marker(tmp, summary_sha256=text_sha256(text), **(marker or {}))
    except UserError as exc:
        raise UserError(f"run {status}, but finishing {out} failed ({exc}); the data "
                        f"recorded so far is in {tmp}") from None
    try:
        finish_out_dir(tmp, out, force)  # a UserError if another run finished there first
    except OSError as exc:
        raise UserError(f"run {status}, but finishing {out} failed ({exc.strerror or exc}); "
                        f"the data recorded so far is in {tmp}") from None


def robot_statuses(statuses: NDArray[np.int8], stopped: str,
                   free: NDArray[np.bool_] | None = None) -> list[str]:
    """Each robot's status from its path follower's (``statuses``, Path2D codes) and why the
    run stopped: a robot still under way in an interrupted or failed run has that status;
    else a free robot (``free``, bools) still under way has ``ended``."""
    names = [STATUS_NAMES[int(s)] for s in statuses]
    if free is not None:
        names = ["ended" if f and int(s) == Path2D.ACTIVE else name
                 for s, name, f in zip(statuses, names, free, strict=True)]
    if stopped in CUT_SHORT:
        names = [stopped if int(s) == Path2D.ACTIVE else name
                 for s, name in zip(statuses, names, strict=True)]
    return names


def run_status(robot_status: list[str], stopped: str) -> str:
    """The run's status from its robots' statuses and why the loop stopped: ``completed``
    when every robot completed (parked ones had nothing to do), else ``timed_out`` or
    ``stalled`` when a robot did, else ``ended`` (free robots ran to the duration)."""
    if stopped:
        return stopped
    if all(s in ("completed", "parked") for s in robot_status):
        return "completed" if "completed" in robot_status else "parked"
    if "timed_out" in robot_status:
        return "timed_out"
    if "stalled" in robot_status:
        return "stalled"
    return "ended"


def record_tick(step: int, ticks_per_step: float) -> int:
    """Index of the last record tick (every ``1 / rate`` s) at or before physics step ``step``.

    Ticks are scheduled by time, so the mean record rate is exact even when ``1 / rate`` is
    not a whole number of steps (30 Hz at dt = 1 ms: rows 33 or 34 steps apart, 30 a
    second); the tolerance keeps ``k / rate`` that falls on a step from rounding down.
    """
    return math.floor(step * ticks_per_step + 1e-9)


def require_model(model: str) -> None:
    """UserError (exit 2) naming the registered models when ``model`` is not one of them
    (:data:`robotarena.world.models.MODELS`)."""
    if model not in MODELS:
        raise UserError(f"--model {model!r} is not one of {', '.join(MODELS)}")


def _set_up(scenario: Scenario, out: Path, model: str, force: bool,
            controllers: Mapping[str, object] | None,
            trust: bool | None) -> tuple[Simulation, Path, _Recorders]:
    """The simulation, the temporary run directory and its open recorders; a UserError
    (nothing left on disk) if any of them cannot be made."""
    require_model(model)
    try:
        sim = Simulation(scenario, model, controllers=controllers, trust=trust)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    except MemoryError as exc:
        raise UserError(f"not enough memory to set up {scenario.name} ({exc or 'MemoryError'})"
                        "; fewer robots, rays or obstacles would fit") from None
    tmp = prepare_out_dir(out, force, "run", source_files(scenario))
    try:
        with gc_paused():
            write_file(tmp / "scenario.yaml", scenario.to_yaml(), "run file")
        rec = _Recorders(TrajectoryRecorder(tmp / "trajectory.parquet", sim.names),
                         EventRecorder(tmp / "events.csv", sim.dt))
        if scenario.record.sensors:
            rec.sensors, rec.sensing_rows = _open_sensors(tmp, sim)
    except (OSError, UserError) as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        why = exc.strerror or exc if isinstance(exc, OSError) else exc
        raise UserError(f"cannot write the run directory {out}: {why}") from None
    return sim, tmp, rec


def _loop(sim: Simulation, rec: _Recorders, flag: StopFlag, bar: Progress,
          on_step: Callable[[Simulation], None] | None) -> tuple[str, str]:
    """Step ``sim`` to the duration (or all done, or a stop), recording as it goes; why it
    stopped early (``diverged``, ``interrupted`` or "") and the message."""
    scenario = sim.scenario
    ticks_per_step = float(scenario.record.rate) * sim.dt
    total_steps = round(scenario.duration / sim.dt)
    until_done = getattr(scenario, "end", "all_done") == "all_done"
    stopped, message = "", ""
    recorded_tick = 0  # record ticks fall at the first step at or after each k / rate
    _record(rec, sim)
    recorded_step = 0
    while sim.steps < total_steps:
        change = sim.step()
        if change.begin_a.size or change.end_a.size or sim.path_events:
            _events(rec.events, sim, change)
        problem = sim.divergence()
        if problem is not None:
            stopped, message = "diverged", problem
            rec.events.add(sim.t, "diverged", sim.names[sim.diverged_index], "", 0.0)
            break
        tick = record_tick(sim.steps, ticks_per_step)
        if tick > recorded_tick:
            _record(rec, sim)
            recorded_step, recorded_tick = sim.steps, tick
        if on_step is not None:
            on_step(sim)
        if flag:
            stopped, message = "interrupted", f"stopped by {flag.reason}"
            break
        if sim.all_done and until_done:
            break
        if bar.enabled:
            bar.update(sim.t, int((sim.status != Path2D.ACTIVE).sum()), sim.n)
    if recorded_step != sim.steps:
        _record(rec, sim)  # the final state, whatever ended the run
    return stopped, message


def run_scenario(scenario: Scenario, out: Path | str, *, model: str = "engine",
                 force: bool = False, progress: bool = False,
                 on_step: Callable[[Simulation], None] | None = None,
                 controllers: Mapping[str, object] | None = None,
                 marker: Mapping[str, object] | None = None,
                 trust: bool | None = None) -> RunResult:
    """Run a loaded scenario and write its run directory at ``out``.

    ``model`` is ``engine`` (pymunk, collisions) or ``analytic`` (the slides' Cart2D);
    ``force`` replaces an existing run or compare directory (never anything robotarena did
    not write: :mod:`~robotarena.scenarios.run.outdir`); ``progress`` draws a bar on stderr;
    ``on_step(sim)`` is called after every physics step; ``controllers`` gives the
    controllers that robots name in ``control.controller`` (see :class:`Simulation`) and
    ``trust`` whether the code the scenario names may be imported (default: the
    scenario's); ``marker`` adds keys to the directory's marker (a sweep's ``depends``).
    ``out`` is made absolute first (``~`` expanded), so a controller that changes the
    working directory does not move it; the result's ``run_dir`` is that absolute path.
    Returns the run's status and summary (times in s); ``interrupted``, ``diverged`` and
    ``failed`` runs (a controller that raised or returned something unusable, say) still
    produce a complete directory with the data recorded so far.
    """
    out = output_path(out)
    sim, tmp, rec = _set_up(scenario, out, model, force, controllers, trust)
    flag = StopFlag()
    bar = Progress(scenario.duration, progress)
    wall0 = time.perf_counter()
    # until the directory is in place a second Ctrl-C waits; the set-up's objects stay
    # out of the collector's walks while the loop runs
    with stop_on_signals(flag), gc_frozen():
        try:
            flag.abortable = True  # a second signal ends even a compute() that never returns
            stopped, message = _loop(sim, rec, flag, bar, on_step)
        except KeyboardInterrupt as exc:
            flag.abortable = False
            stopped, message = "interrupted", f"stopped by {flag.reason or 'SIGINT'}"
            if isinstance(exc, StopRun):
                message += f" ({exc} ended the step that had not finished)"
        except ControllerError as exc:  # the message names the controller and its robots
            stopped, message = "failed", str(exc)
        except Exception as exc:  # keep what was recorded and say what happened
            stopped, message = "failed", _failure(exc, sim.t, rec)
        flag.abortable = False
        statuses = sim.status.copy()
        closing, note = _close_recorders(rec, sim.t)
        if closing and stopped != "failed":
            stopped, message = "failed", closing
        message = "; ".join(m for m in (message, note) if m)
        bar.update(sim.t, int((statuses != Path2D.ACTIVE).sum()), sim.n, force=True)
        robot_status = robot_statuses(statuses, stopped, sim.free)
        if stopped == "diverged":
            robot_status[sim.diverged_index] = "diverged"
        status = run_status(robot_status, stopped)
        wall = time.perf_counter() - wall0
        with gc_paused():
            summary = _summary(sim, status, wall, robot_status, message)
            summary["files"] = file_digests(tmp)  # render and report check what they read
            text = dumps_indented(summary) + "\n"  # json.dumps(indent=2), faster
        _finish(tmp, out, text, status, force, marker)
    return RunResult(out, status, summary, message, stale_partials(out.parent))

"""Analytic vs engine vs continuous time: the cross-check behind ``robotarena compare``.

For each step ``dt`` of a list, and every robot of a scenario:

1. the closed loop on the analytic model (Cart2D) runs until every robot is done
   or the duration is over; its step count K fixes the horizon for the rest;
2. the closed loop on the engine runs the same K steps;
3. the analytic run's force/torque sequence is replayed open loop on a fresh
   engine world;
4. the continuous-time model is integrated under the same zero-order-hold
   inputs (:mod:`robotarena.scenarios.compare.continuous`).

Errors are sampled after every step (k = 1..K; the common start is left out):
position error is the distance between the two models' positions (m), heading
error the wrapped difference of headings (rad). Comparisons:
``closed_loop`` (engine vs analytic, both closed loop), ``open_loop`` (engine
replay vs analytic), ``analytic_vs_continuous``, ``engine_vs_continuous``
(engine replay vs continuous). As with any ``dt`` override of
:class:`~robotarena.scenarios.run.simulation.Simulation`, the controllers run at
every physics step (the scenario's ``control_dt`` is not used).

The convergence order of each model against the continuous one is the
least-squares slope of log(max position error) against log(dt), with the worst
robot's error at each dt.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, Any

import numpy as np

from robotarena.control import normalize_angle
from robotarena.control._arrays import FloatArray
from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.checking.robot_errors import check_all_stable
from robotarena.scenarios.compare.pool import run_tasks
from robotarena.scenarios.compare.track import Poses, Track
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.run.simulation import Simulation, build_world
from robotarena.scenarios.run.versions import versions as run_versions

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario

DEFAULT_DTS = (2e-3, 1e-3, 5e-4, 2.5e-4)
COMPARISONS = ("closed_loop", "open_loop", "analytic_vs_continuous", "engine_vs_continuous")
MAX_SAMPLES = 2_000_000
"""Largest steps x robots per dt: compare keeps every step of four runs in memory."""


@dataclass
class DtRun:
    """Everything computed at one dt (arrays over steps 0..K and robots)."""

    dt: float
    steps: int
    analytic: Poses
    engine: Poses
    replay: Poses
    continuous: Poses
    force: FloatArray
    torque: FloatArray
    position_error: dict[str, FloatArray]  # comparison -> (K, N), after each step
    heading_error: dict[str, FloatArray]

    @property
    def t(self) -> FloatArray:
        """Times of rows 1..K, s."""
        return np.arange(1, self.steps + 1, dtype=np.float64) * self.dt


@dataclass
class CompareResult:
    """The JSON-ready report and the runs behind it (for tables and plots)."""

    report: dict[str, Any]
    runs: list[DtRun]
    names: list[str]
    paths: list[list[tuple[float, float]]]


def parse_dts(text: str) -> list[float]:
    """``"2e-3,1e-3"`` -> ``[0.002, 0.001]``; UserError for anything but positive numbers."""
    items = [item.strip() for item in text.split(",")]
    if not items or any(item == "" for item in items):
        raise UserError(f"--dt {text!r}: give a comma-separated list of steps in s, "
                        "e.g. 2e-3,1e-3")
    dts = []
    for item in items:
        try:
            value = float(item)
        except ValueError:
            raise UserError(f"--dt value {item!r} is not a number; give steps in s, "
                            "e.g. 2e-3,1e-3") from None
        if not (math.isfinite(value) and value > 0):
            raise UserError(f"--dt value {item!r} must be a finite number > 0 s")
        dts.append(value)
    if len(set(dts)) != len(dts):
        raise UserError(f"--dt {text!r} lists a step twice")
    return dts


def check_dts(dts: Sequence[float], specs: Sequence[RobotSpec], duration: float) -> None:
    """UserError when a dt makes a robot's friction update unstable or the run too big."""
    for dt in dts:
        try:
            check_all_stable(specs, dt)
        except ValueError as exc:
            raise UserError(f"--dt {dt!r}: {exc}") from None
        samples = max(1, round(duration / dt)) * len(specs)
        if samples > MAX_SAMPLES:
            raise UserError(
                f"--dt {dt!r}: {samples} steps x robots exceeds {MAX_SAMPLES} (compare keeps "
                "every step in memory); use a shorter --duration, a coarser --dt or fewer robots")


def run_analytic(scenario: Scenario, dt: float, total: int
                 ) -> tuple[Poses, FloatArray, FloatArray]:
    """Closed loop on Cart2D for at most ``total`` steps, stopping when all robots are done.

    Returns the poses (K+1, N) and the applied force (N) and torque (N m), (K, N).
    """
    sim = Simulation(scenario, "analytic", dt)
    track = Track(sim.world, total)
    forces: list[FloatArray] = []
    torques: list[FloatArray] = []
    while sim.steps < total:
        sim.advance()  # no metrics or contact events: compare reads neither
        forces.append(sim.force)  # a new array every control period (not written in place)
        torques.append(sim.torque)
        track.add()
        if sim.all_done:
            break
    shape = (len(forces), sim.n)
    force = np.array(forces).reshape(shape) if forces else np.empty(shape)
    torque = np.array(torques).reshape(shape) if torques else np.empty(shape)
    return track.poses(), force, torque


def run_engine_closed(scenario: Scenario, dt: float, steps: int) -> Poses:
    """Closed loop on the engine for exactly ``steps`` steps."""
    sim = Simulation(scenario, "engine", dt)
    track = Track(sim.world, steps)
    while sim.steps < steps:
        sim.advance()
        track.add()
    return track.poses()


def replay_engine(scenario: Scenario, specs: list[RobotSpec], starts: FloatArray, dt: float,
                  force: FloatArray, torque: FloatArray) -> Poses:
    """The force/torque sequence (K, N) replayed open loop on a fresh engine world."""
    world = build_world(scenario, specs, starts, "engine")
    track = Track(world, force.shape[0])
    for k in range(force.shape[0]):
        world.step(dt, force[k], torque[k], contacts=False)  # the replay never reads them
        track.add()
    return track.poses()


def continuous_poses(specs: list[RobotSpec], starts: FloatArray, dt: float,
                     force: FloatArray, torque: FloatArray) -> Poses:
    """The continuous-time model under the zero-order-hold inputs (K, N)."""
    # imported here: scipy.integrate takes ~0.5 s, which compare's parent process spends
    # while its workers run the models (see run_dts)
    from robotarena.scenarios.compare.continuous import integrate_zoh

    state = integrate_zoh(starts, force, torque, dt,
                          np.array([s.mass for s in specs]),
                          np.array([s.linear_friction for s in specs]),
                          np.array([s.angular_friction for s in specs]),
                          np.array([s.moment for s in specs]))
    return Poses(state.x, state.y, state.theta)


def errors(a: Poses, b: Poses) -> tuple[FloatArray, FloatArray]:
    """Position error (m) and absolute heading error (rad) after each step, (K, N)."""
    pos = np.hypot(a.x[1:] - b.x[1:], a.y[1:] - b.y[1:])
    head = np.abs(normalize_angle(a.theta[1:] - b.theta[1:]))
    return pos, head


def metrics(pos: FloatArray, head: FloatArray) -> dict[str, float | None]:
    """``max_position_error`` and ``rms_position_error`` (m), ``max_heading_error`` (rad).

    Over the samples given (one per step); None where a model diverged (non-finite).
    """
    if pos.size == 0:
        return {"max_position_error": 0.0, "rms_position_error": 0.0, "max_heading_error": 0.0}
    values = {"max_position_error": float(pos.max()),
              "rms_position_error": float(np.sqrt(np.mean(pos * pos))),
              "max_heading_error": float(head.max())}
    # a diverged run gives nan/inf, which JSON cannot hold: report it as null
    return {key: (v if math.isfinite(v) else None) for key, v in values.items()}


def convergence_order(dts: Sequence[float], errs: Sequence[float]) -> float | None:
    """Least-squares slope of log(err) against log(dt); None with < 2 dts or an error <= 0."""
    if len(dts) < 2:
        return None
    e = np.asarray(errs, dtype=np.float64)
    if not (np.isfinite(e).all() and (e > 0).all()):
        return None
    slope = np.polyfit(np.log(np.asarray(dts, dtype=np.float64)), np.log(e), 1)[0]
    return float(slope)


@dataclass
class ModelRuns:
    """The three simulated runs at one dt (steps 1-3 of the module docstring): what a
    worker process of :func:`run_dts` sends back."""

    dt: float
    steps: int
    analytic: Poses
    engine: Poses
    replay: Poses
    force: FloatArray
    torque: FloatArray


def _specs_starts(scenario: Scenario) -> tuple[list[RobotSpec], FloatArray]:
    robots = scenario.robots_resolved()
    starts = np.array([r.start for r in robots], dtype=np.float64).reshape(-1, 3)
    return [r.spec() for r in robots], starts


def run_models(scenario: Scenario, dt: float) -> ModelRuns:
    """The analytic and engine closed loops and the engine replay at one ``dt`` (s)."""
    total = max(1, round(scenario.duration / dt))
    specs, starts = _specs_starts(scenario)
    analytic, force, torque = run_analytic(scenario, dt, total)
    steps = force.shape[0]
    engine = run_engine_closed(scenario, dt, steps)
    replay = replay_engine(scenario, specs, starts, dt, force, torque)
    return ModelRuns(dt, steps, analytic, engine, replay, force, torque)


def finish_dt(scenario: Scenario, runs: ModelRuns) -> DtRun:
    """The continuous-time model under ``runs``' inputs (step 4) and every error."""
    specs, starts = _specs_starts(scenario)
    cont = continuous_poses(specs, starts, runs.dt, runs.force, runs.torque)
    pairs = {"closed_loop": (runs.engine, runs.analytic),
             "open_loop": (runs.replay, runs.analytic),
             "analytic_vs_continuous": (runs.analytic, cont),
             "engine_vs_continuous": (runs.replay, cont)}
    pos_err: dict[str, FloatArray] = {}
    head_err: dict[str, FloatArray] = {}
    for key, (a, b) in pairs.items():
        pos_err[key], head_err[key] = errors(a, b)
    return DtRun(runs.dt, runs.steps, runs.analytic, runs.engine, runs.replay, cont,
                 runs.force, runs.torque, pos_err, head_err)


def run_dt(scenario: Scenario, dt: float) -> DtRun:
    """The four runs and their errors at one ``dt`` (s)."""
    return finish_dt(scenario, run_models(scenario, dt))


def versions() -> dict[str, str]:
    """Versions of the pieces that decide the numbers (the run's, plus scipy)."""
    return run_versions("scipy")


def _import_continuous() -> None:
    import robotarena.scenarios.compare.continuous  # noqa: F401


def run_dts(scenario: Scenario, dts: Sequence[float], on_dt: Callable[[DtRun], None] | None = None,
            workers: int = 1, while_busy: Callable[[], object] | None = None
            ) -> list[DtRun]:
    """:func:`run_dt` at every ``dt`` (s), in the order given.

    With ``workers`` > 1 the simulated runs of each dt (:func:`run_models`) go to that
    many worker processes (the finest first: it takes longest) and this process adds the
    continuous-time model and the errors (:func:`finish_dt`) as each comes back, while
    the others still run; it imports scipy.integrate and calls ``while_busy()`` once the
    workers have started (in one process, with one worker or one dt, ``while_busy`` is
    not called). The computation is the serial one, so the runs are bitwise
    those of the serial loop; ``on_dt`` is called as each dt finishes. Ctrl-C kills the
    workers and raises KeyboardInterrupt, as it would stop the serial loop.
    """
    values = [float(dt) for dt in dts]
    if workers <= 1 or len(values) <= 1:
        runs = []
        for dt in values:
            runs.append(run_dt(scenario, dt))
            if on_dt is not None:
                on_dt(runs[-1])
        return runs
    finished: dict[float, DtRun] = {}

    def done(dt: float, fut: Future[ModelRuns]) -> None:
        try:
            models = fut.result()
        except BrokenProcessPool:
            raise RuntimeError(f"the worker process computing dt = {dt:g} s died (a crash "
                               "or out of memory); --workers 1 runs in this process") from None
        run = finished[dt] = finish_dt(scenario, models)
        if on_dt is not None:
            on_dt(run)

    def busy() -> None:
        _import_continuous()
        if while_busy is not None:
            while_busy()

    if run_tasks(partial(run_models, scenario), sorted(values), min(workers, len(values)),
                 done, busy):
        raise KeyboardInterrupt
    return [finished[dt] for dt in values]


def compare_scenario(scenario: Scenario, dts: Sequence[float],
                     on_dt: Callable[[DtRun], None] | None = None,
                     workers: int = 1, while_busy: Callable[[], object] | None = None
                     ) -> CompareResult:
    """Run the cross-check of a validated scenario at every ``dt`` (s), the dt values in
    ``workers`` processes (see :func:`run_dts`, also for ``while_busy``, called only
    with workers; the result is the serial one).

    Raises UserError for an unstable or too large ``dt`` before running anything.
    """
    robots = scenario.robots_resolved()
    names = [r.name for r in robots]
    check_dts(dts, [r.spec() for r in robots], float(scenario.duration))
    runs = run_dts(scenario, dts, on_dt, workers, while_busy)
    results: list[dict[str, Any]] = []
    for dt, run in zip(dts, runs, strict=True):
        for i, name in enumerate(names):
            entry: dict[str, Any] = {"dt": float(dt), "robot": name, "steps": run.steps,
                                     "t_end": run.steps * float(dt)}
            for key in COMPARISONS:
                entry[key] = metrics(run.position_error[key][:, i],
                                     run.heading_error[key][:, i])
            results.append(entry)
    order = {}
    for model, key in (("analytic", "analytic_vs_continuous"),
                       ("engine", "engine_vs_continuous")):
        worst = [float(r.position_error[key].max()) if r.steps else 0.0 for r in runs]
        order[model] = convergence_order([r.dt for r in runs], worst)
    report = {"scenario": scenario.name, "dts": [float(d) for d in dts],
              "duration": float(scenario.duration), "results": results,
              "convergence_order": order, "versions": versions()}
    paths = [[(float(p[0]), float(p[1])) for p in r.path] for r in robots]
    return CompareResult(report, runs, names, paths)

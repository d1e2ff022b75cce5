"""PNG plots of a ``compare`` result (matplotlib, Agg backend).

- ``paths.png``: x-y paths (m, world frame) at the finest dt of the analytic and
  engine closed loops, the engine open-loop replay and the continuous model,
  with the scenario's waypoints;
- ``error_vs_time.png``: position error (m) against time (s) for each comparison,
  one line per dt (the worst robot at each instant);
- ``convergence.png``: log-log max position error against dt for the analytic
  model and the engine against the continuous model, with the fitted orders and a
  first-order reference slope (error proportional to dt).
"""

from __future__ import annotations

import math
from concurrent.futures import Future
from functools import partial
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.ticker import LogLocator, NullLocator  # noqa: E402

from robotarena.scenarios.compare.crosscheck import COMPARISONS, CompareResult, DtRun  # noqa: E402
from robotarena.scenarios.guard.safeio import atomic_target

ERROR_FLOOR = 1e-18
"""In error_vs_time.png, errors below this (m), exact zeros included, are drawn at it."""

MAX_ROBOTS_DRAWN = 20

ENVELOPE_BINS = 1000
"""error_vs_time.png draws each line through its lowest and highest point in each of this
many runs of samples (twice the panels' width in pixels), so the picture shows the same
band while the renderer draws thousands, not tens of thousands, of segments."""

_TITLES = {"closed_loop": "engine vs analytic, closed loop",
           "open_loop": "engine replay vs analytic, open loop",
           "analytic_vs_continuous": "analytic vs continuous",
           "engine_vs_continuous": "engine replay vs continuous"}


def envelope(t: np.ndarray, y: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """The samples of ``y(t)`` that are the lowest or highest of each of ``bins`` equal runs
    (and every sample after the last whole run), in time order; all samples when there are
    fewer than four per run.

    >>> t = np.arange(8.0)
    >>> envelope(t, np.array([0, 5, 1, 1, 2, 2, 9, 3.0]), 2)[1].tolist()
    [0.0, 5.0, 2.0, 9.0]
    """
    per_bin = y.size // max(1, bins)
    if per_bin < 4:
        return t, y
    whole = per_bin * bins
    runs = y[:whole].reshape(bins, per_bin)
    start = np.arange(bins) * per_bin
    keep = np.concatenate([start + runs.argmin(axis=1), start + runs.argmax(axis=1),
                           np.arange(whole, y.size)])
    keep = np.unique(keep)
    return t[keep], y[keep]


def _finest(result: CompareResult) -> DtRun:
    return min(result.runs, key=lambda r: r.dt)


def plot_paths(result: CompareResult, path: Path) -> None:
    """``paths.png``: the four models' x-y paths at the finest dt."""
    run = _finest(result)
    fig, ax = plt.subplots(figsize=(7, 6), dpi=100)
    n = min(len(result.names), MAX_ROBOTS_DRAWN)
    styles: list[tuple[str, Any, dict[str, Any]]] = [
        ("analytic, closed loop", run.analytic, {"lw": 2.5, "alpha": 0.5}),
        ("engine, closed loop", run.engine, {"lw": 1.5, "ls": "--"}),
        ("engine, open-loop replay", run.replay, {"lw": 1.2, "ls": ":"}),
        ("continuous time", run.continuous, {"lw": 1.0, "ls": "-."}),
    ]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i in range(n):
        for j, (label, poses, kw) in enumerate(styles):
            ax.plot(poses.x[:, i], poses.y[:, i], color=colors[j % len(colors)],
                    label=label if i == 0 else None, **kw)
        ax.plot(run.analytic.x[0, i], run.analytic.y[0, i], "ko", ms=4,
                label="start" if i == 0 else None)
        waypoints = np.array(result.paths[i]).reshape(-1, 2)
        if waypoints.size:
            ax.plot(waypoints[:, 0], waypoints[:, 1], "kx", ms=7,
                    label="waypoints" if i == 0 else None)
    shown = "" if n == len(result.names) else f" (first {n} of {len(result.names)} robots)"
    ax.set_title(f"{result.report['scenario']}: paths at dt = {run.dt:g} s{shown}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    with atomic_target(path, "plot") as tmp:  # by rename, never through a link
        fig.savefig(tmp, format="png")
    plt.close(fig)


def plot_error_vs_time(result: CompareResult, path: Path) -> None:
    """``error_vs_time.png``: position error against time, one panel per comparison."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), dpi=100, sharex=True)
    for ax, key in zip(axes.ravel(), COMPARISONS, strict=True):
        for run in sorted(result.runs, key=lambda r: -r.dt):
            err = run.position_error[key]
            worst = err.max(axis=1) if err.size else np.zeros(0)
            t, drawn = envelope(run.t, np.maximum(worst, ERROR_FLOOR), ENVELOPE_BINS)
            ax.semilogy(t, drawn, lw=1, label=f"dt = {run.dt:g} s")
        ax.set_title(_TITLES[key], fontsize=10)
        ax.set_ylabel("position error (m)")
        # errors span many decades: a labelled tick every few of them and no minor ticks
        # (matplotlib's default places and measures hundreds, most of the figure's time)
        ax.yaxis.set_major_locator(LogLocator(numticks=7))
        ax.yaxis.set_minor_locator(NullLocator())
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{result.report['scenario']}: position error vs time "
                 f"(worst robot; zeros drawn at {ERROR_FLOOR:g} m)", fontsize=11)
    # the margins tight_layout finds for these labels, fixed: measuring every tick label of
    # the four log axes took about a third of the figure's time
    fig.subplots_adjust(left=0.076, right=0.986, bottom=0.084, top=0.907, wspace=0.182,
                        hspace=0.146)
    with atomic_target(path, "plot") as tmp:  # by rename, never through a link
        fig.savefig(tmp, format="png")
    plt.close(fig)


def _first_order_reference(ax: Axes, runs: list[DtRun], dts: np.ndarray) -> None:
    """A slope-1 line (error proportional to dt) through the analytic model's error at the
    finest dt, a little below it: what a first-order method's points run parallel to."""
    worst = [float(r.position_error["analytic_vs_continuous"].max()) if r.steps else 0.0
             for r in runs]  # fmt: skip
    anchor = next(((dt, e) for dt, e in zip(dts, worst, strict=True)
                   if math.isfinite(e) and e > 0), None)  # fmt: skip
    if anchor is None:
        return
    low, high = (dts.min(), dts.max()) if dts.size > 1 else (dts[0] / 2, dts[0] * 2)
    span = np.geomspace(low, high, 2)
    ax.loglog(span, 0.5 * anchor[1] * span / anchor[0], "-", color="#2ca02c", lw=2, alpha=0.5,
              label="first-order reference: error proportional to dt (slope 1)")


def plot_convergence(result: CompareResult, path: Path) -> None:
    """``convergence.png``: log-log max position error against dt with the fitted orders."""
    runs = sorted(result.runs, key=lambda r: r.dt)
    dts = np.array([r.dt for r in runs])
    order = result.report["convergence_order"]
    fig, ax = plt.subplots(figsize=(7, 5), dpi=100)
    series = [("analytic", "analytic_vs_continuous", "o-"),
              ("engine", "engine_vs_continuous", "s--")]
    for model, key, style in series:
        worst = np.array([r.position_error[key].max() if r.steps else 0.0 for r in runs])
        slope = order[model]
        label = f"{model} vs continuous" + ("" if slope is None else f" (order {slope:.3f})")
        ax.loglog(dts, np.maximum(worst, ERROR_FLOOR), style, label=label)
        if slope is not None:
            intercept = np.mean(np.log(worst) - slope * np.log(dts))
            fine = np.geomspace(dts.min(), dts.max(), 20)
            ax.loglog(fine, np.exp(intercept) * fine**slope, ":", color="grey", lw=1)
    _first_order_reference(ax, runs, dts)
    for key, marker in (("closed_loop", "^"), ("open_loop", "v")):
        worst = np.array([r.position_error[key].max() if r.steps else 0.0 for r in runs])
        label = f"engine vs analytic, {key.replace('_', ' ')}"
        nonzero = worst > 0
        if not nonzero.any():
            label += ": exactly 0 at every dt"
        ax.loglog(dts[nonzero], worst[nonzero], marker, color="grey", alpha=0.7, label=label)
    ax.set_xlabel("dt (s)")
    ax.set_ylabel("max position error (m)")
    ax.set_title(f"{result.report['scenario']}: convergence against continuous time "
                 "(exact zeros not drawn)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    with atomic_target(path, "plot") as tmp:  # by rename, never through a link
        fig.savefig(tmp, format="png")
    plt.close(fig)


PLOTS = {"paths.png": plot_paths, "error_vs_time.png": plot_error_vs_time,
         "convergence.png": plot_convergence}
"""Each PNG and the function that draws it."""


def _draw(result: CompareResult, out_dir: Path, name: str) -> Path:
    """Draw one PNG of :data:`PLOTS` into ``out_dir``; its path."""
    target = out_dir / name
    PLOTS[name](result, target)
    return target


def write_plots(result: CompareResult, out_dir: Path, workers: int = 1) -> list[Path]:
    """Write the three PNGs into ``out_dir``; returns their paths. With ``workers`` > 1
    they are drawn in that many worker processes at once (each figure is the same)."""
    names = list(PLOTS)
    if workers <= 1:
        return [_draw(result, out_dir, name) for name in names]
    from robotarena.scenarios.compare.pool import run_tasks

    def done(name: str, fut: Future[Path]) -> None:
        fut.result()  # a failed figure raises here

    # the longest figure first, so two workers finish together
    order = ["error_vs_time.png", "convergence.png", "paths.png"]
    if run_tasks(partial(_draw, result, out_dir), order, min(workers, len(order)), done):
        raise KeyboardInterrupt
    return [out_dir / name for name in names]

"""Matplotlib (Agg) figures of a recorded run for ``report.html``, each returned as PNG bytes.

Units: m, s, rad, N, N m; world frame (x right, y up, origin lower-left).
Time series show at most :data:`MAX_SERIES_ROBOTS` robots and
:data:`MAX_SERIES_POINTS` samples per robot so big swarms stay quick to plot.
"""

from __future__ import annotations

import io
import math
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Circle as CirclePatch  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from robotarena.scenarios.run.recording import RunRecording  # noqa: E402
from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment  # noqa: E402
from robotarena.world.render_style import parse_color, to_hex  # noqa: E402

MAX_SERIES_ROBOTS = 40
MAX_SERIES_POINTS = 1500
LEGEND_MAX_ROBOTS = 10


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (100 dpi); closes it."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    return buffer.getvalue()


def robot_colors(rec: RunRecording) -> list[str]:
    """Each robot's colour as ``#rrggbb`` (matplotlib-safe)."""
    return [to_hex(parse_color(look.color)) for look in rec.scene().robots]


def _stride(n: int) -> int:
    return max(1, math.ceil(n / MAX_SERIES_POINTS))


def draw_obstacle(ax: Axes, obstacle: Obstacle, color: str = "#9e9e9e") -> None:
    """Add ``obstacle`` to ``ax`` as a filled patch (world coordinates, m)."""
    if isinstance(obstacle, Circle):
        ax.add_patch(CirclePatch(obstacle.center, obstacle.radius, color=color))
    elif isinstance(obstacle, Box | Polygon):
        ax.add_patch(PolygonPatch(obstacle.vertices(), closed=True, color=color))
    elif isinstance(obstacle, Segment):
        (ax_, ay), (bx, by) = obstacle.a, obstacle.b
        ax.plot([ax_, bx], [ay, by], color=color, linewidth=2, solid_capstyle="round")


def xy_plot(rec: RunRecording) -> bytes:
    """x-y trajectories over the arena with obstacles, planned paths (dashed) and starts."""
    scene = rec.scene()
    w, h = scene.arena_size
    fig, ax = plt.subplots(figsize=(6.4, 6.4 * min(1.6, max(0.5, h / w))))
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="#222222", linewidth=1.5))
    for obstacle in scene.obstacles:
        draw_obstacle(ax, obstacle)
    x, y = rec.column("x"), rec.column("y")
    colors = robot_colors(rec)
    step = _stride(x.shape[0])
    segments = [np.column_stack((x[::step, j], y[::step, j])) for j in range(x.shape[1])]
    ax.add_collection(LineCollection(segments, colors=colors, linewidths=1.2))
    for look, color in zip(scene.robots, colors, strict=True):
        if look.path:
            points = ([look.start] if look.start else []) + list(look.path)
            px, py = zip(*points, strict=True)
            ax.plot(px, py, linestyle="--", linewidth=0.8, color=color, alpha=0.6)
            ax.plot([p[0] for p in look.path], [p[1] for p in look.path], "o", markersize=3,
                    markerfacecolor="none", color=color, alpha=0.7)  # fmt: skip
        if look.start:
            ax.plot(*look.start, "s", markersize=3, color=color)
    if len(colors) <= LEGEND_MAX_ROBOTS:
        for look, color in zip(scene.robots, colors, strict=True):
            ax.plot([], [], color=color, label=look.name)
        ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
    ax.set_xlim(-0.02 * w, 1.02 * w)
    ax.set_ylim(-0.02 * h, 1.02 * h)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Trajectories (solid), planned paths (dashed)")
    fig.tight_layout()
    return figure_png(fig)


def _series(ax: Axes, t: np.ndarray, values: np.ndarray, colors: list[str], **style: Any) -> None:
    step = _stride(t.size)
    n = min(values.shape[1], MAX_SERIES_ROBOTS)
    segments = [np.column_stack((t[::step], values[::step, j])) for j in range(n)]
    ax.add_collection(LineCollection(segments, colors=colors[:n], **style), autolim=True)
    ax.autoscale_view()


def _series_note(rec: RunRecording) -> str:
    n = len(rec.robot_names)
    return f" (first {MAX_SERIES_ROBOTS} of {n} robots)" if n > MAX_SERIES_ROBOTS else ""


def speeds_plot(rec: RunRecording) -> bytes:
    """v (m/s) and w (rad/s) against time; dashed targets when the trajectory has them."""
    t, colors = rec.ticks, robot_colors(rec)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.2), sharex=True)
    for ax, name, unit in ((axes[0], "v", "m/s"), (axes[1], "w", "rad/s")):
        if rec.has_column(name):
            _series(ax, t, rec.column(name), colors, linewidths=1.0)
        target = f"{name}_target"
        if rec.has_column(target):
            _series(ax, t, rec.column(target), colors, linewidths=0.8, linestyles="dashed")
        ax.set_ylabel(f"{name} ({unit})")
        ax.grid(alpha=0.3)
    has_targets = rec.has_column("v_target") or rec.has_column("w_target")
    axes[0].set_title("Speeds" + (" (dashed: targets)" if has_targets else "") + _series_note(rec))
    axes[1].set_xlabel("t (s)")
    fig.tight_layout()
    return figure_png(fig)


def robot_limits(rec: RunRecording, key: str) -> list[float]:
    """Each robot's ``max_force`` or ``max_torque`` from the scenario (inf when unlimited)."""
    defaults = rec.scenario.get("defaults") or {}
    entries = {r.get("name"): r for r in rec.scenario.get("robots") or [] if isinstance(r, dict)}
    limits = []
    for name in rec.robot_names:
        value = entries.get(name, {}).get(key, defaults.get(key))
        limits.append(float(value) if isinstance(value, int | float) else math.inf)
    return limits


def force_plot(rec: RunRecording) -> bytes:
    """Force (N) and torque (N m) against time, with the robots' limits dotted."""
    t, colors = rec.ticks, robot_colors(rec)
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.2), sharex=True)
    for ax, name, limit_key, unit in ((axes[0], "force", "max_force", "N"),
                                      (axes[1], "torque", "max_torque", "N m")):  # fmt: skip
        if rec.has_column(name):
            _series(ax, t, rec.column(name), colors, linewidths=1.0)
        finite_limits = sorted({v for v in robot_limits(rec, limit_key) if math.isfinite(v)})
        for value in finite_limits:
            for sign in (1, -1):
                ax.axhline(sign * value, color="#444444", linestyle=":", linewidth=1)
        if finite_limits:
            low, high = ax.get_ylim()
            top = max(finite_limits) * 1.1
            ax.set_ylim(min(low, -top), max(high, top))
        ax.set_ylabel(f"{name} ({unit})")
        ax.grid(alpha=0.3)
    axes[0].set_title("Force and torque (dotted: limits)" + _series_note(rec))
    axes[1].set_xlabel("t (s)")
    fig.tight_layout()
    return figure_png(fig)


def tracking_error(rec: RunRecording) -> np.ndarray:
    """Distance (m) from each robot to its controller's target point, shape (T, N)."""
    if not (rec.has_column("target_x") and rec.has_column("target_y")):
        return np.full((rec.ticks.size, len(rec.robot_names)), np.nan)
    dx = rec.column("x") - rec.column("target_x")
    return np.hypot(dx, rec.column("y") - rec.column("target_y"))


def tracking_plot(rec: RunRecording) -> bytes:
    """Tracking error (m) against time."""
    fig, ax = plt.subplots(figsize=(7.5, 3.2))
    _series(ax, rec.ticks, tracking_error(rec), robot_colors(rec), linewidths=1.0)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("distance to target (m)")
    ax.set_title("Tracking error" + _series_note(rec))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return figure_png(fig)


def contact_intervals(rec: RunRecording) -> dict[str, list[tuple[float, float, str]]]:
    """Per robot, (begin, end, other) of each contact, from both robots' sides of a
    robot-robot contact; an open contact lasts to the run's end."""
    open_: dict[tuple[str, str], float] = {}
    spans: dict[str, list[tuple[float, float, str]]] = {}
    for event in rec.events_both_sides():
        key = (event.robot, event.other)
        if event.kind == "contact_begin":
            open_.setdefault(key, event.t)
        elif event.kind == "contact_end" and key in open_:
            spans.setdefault(event.robot, []).append((open_.pop(key), event.t, event.other))
    for (robot, other), begin in open_.items():
        spans.setdefault(robot, []).append((begin, rec.t_end, other))
    return spans


def contact_plot(rec: RunRecording) -> bytes | None:
    """Contact timeline, one row per robot that touched anything; None without contacts."""
    spans = contact_intervals(rec)
    if not spans:
        return None
    names = [n for n in rec.robot_names if n in spans][:MAX_SERIES_ROBOTS]
    colors = dict(zip(rec.robot_names, robot_colors(rec), strict=True))
    fig, ax = plt.subplots(figsize=(7.5, 1.2 + 0.3 * len(names)))
    min_width = max(1e-3, 0.002 * (rec.t_end - rec.t_start))
    for row, name in enumerate(names):
        bars = [(b, max(e - b, min_width)) for b, e, _ in spans[name]]
        ax.broken_barh(bars, (row - 0.35, 0.7), facecolors=colors.get(name, "#1f77b4"))
        for begin, _, other in spans[name]:
            if other == "wall" or other.startswith("obstacle"):
                ax.plot(begin, row, "k|", markersize=9)
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_ylim(-0.8, len(names) - 0.2)
    ax.set_xlim(rec.t_start, max(rec.t_end, rec.t_start + 1e-6))
    ax.set_xlabel("t (s)")
    ax.set_title("Contacts (bars: touching; ticks: wall or obstacle)")
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return figure_png(fig)

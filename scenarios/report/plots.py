"""Matplotlib (Agg) figures of a recorded run for ``report.html``, each returned as PNG bytes.

Units: m, s, rad, N, N m; world frame (x right, y up, origin lower-left). Each robot keeps
its scenario colour, shaded and dashed apart from robots of the same colour, with a legend;
many robots go in small multiples, one panel per group (:mod:`robotarena.scenarios.report.
styles`). Series are thinned to :data:`MAX_SERIES_POINTS` samples so big swarms stay quick.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle as CirclePatch  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from robotarena.scenarios.report.styles import (  # noqa: E402
    LEGEND_MAX,
    Panel,
    RobotStyle,
    panels,
    panels_note,
    robot_styles,
)
from robotarena.scenarios.run import events  # noqa: E402
from robotarena.scenarios.run.recording import RunRecording  # noqa: E402
from robotarena.world.obstacles import Obstacle  # noqa: E402

MAX_SERIES_POINTS = 1500
XY_LEGEND_MAX = 24  # the x-y plot names every robot up to this many, else each group
MAX_CONTACT_ROWS = 40


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (100 dpi); closes it."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    return buffer.getvalue()


def styles_of(rec: RunRecording) -> list[RobotStyle]:
    """Each robot's plot style (its scenario colour, shaded apart from same-coloured ones)."""
    return robot_styles(rec.robot_names, [look.color for look in rec.scene().robots])


def panels_of(rec: RunRecording) -> list[Panel]:
    """The small multiples of the run's time-series plots (one panel for few robots)."""
    return panels(rec.robot_names, [look.color for look in rec.scene().robots])


def _stride(n: int) -> int:
    return max(1, math.ceil(n / MAX_SERIES_POINTS))


@dataclass
class _AxesPen:
    """Draws obstacle outlines (:class:`~robotarena.world.obstacles.Pen`) on matplotlib axes."""

    ax: Axes
    color: str

    def disc(self, center: tuple[float, float], radius: float) -> None:
        """A filled circle patch."""
        self.ax.add_patch(CirclePatch(center, radius, color=self.color))

    def capsule(self, a: tuple[float, float], b: tuple[float, float], radius: float) -> None:
        """A 2-point line with round caps (its thickness is not to scale)."""
        self.ax.plot([a[0], b[0]], [a[1], b[1]], color=self.color, linewidth=2,
                     solid_capstyle="round")

    def polygon(self, points: list[tuple[float, float]]) -> None:
        """A filled polygon patch."""
        self.ax.add_patch(PolygonPatch(points, closed=True, color=self.color))


def draw_obstacle(ax: Axes, obstacle: Obstacle, color: str = "#9e9e9e") -> None:
    """Add ``obstacle`` to ``ax`` as a filled patch (world coordinates, m)."""
    obstacle.trace(_AxesPen(ax, color))


def _handles(styles: Sequence[RobotStyle], robots: Sequence[int]) -> list[Line2D]:
    dashes: list[Any] = [styles[j].dash for j in robots]  # matplotlib types them as Literal
    return [Line2D([], [], color=styles[j].color, linestyle=dash, label=styles[j].name)
            for j, dash in zip(robots, dashes, strict=True)]


def xy_plot(rec: RunRecording) -> bytes:
    """x-y trajectories over the arena with obstacles, planned paths (dotted) and starts."""
    scene = rec.scene()
    w, h = scene.arena_size
    styles = styles_of(rec)
    n = len(styles)
    fig, ax = plt.subplots(figsize=(8.4, 6.4 * min(1.6, max(0.5, h / w))))
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="#222222", linewidth=1.5))
    for obstacle in scene.obstacles:
        draw_obstacle(ax, obstacle)
    x, y = rec.column("x"), rec.column("y")
    step = _stride(x.shape[0])
    segments = [np.column_stack((x[::step, j], y[::step, j])) for j in range(n)]
    ax.add_collection(LineCollection(segments, colors=[s.color for s in styles],
                                     linestyles=[s.dash for s in styles], linewidths=1.2))
    for look, style in zip(scene.robots, styles, strict=True):
        if look.path and n <= XY_LEGEND_MAX:
            points = ([look.start] if look.start else []) + list(look.path)
            px, py = zip(*points, strict=True)
            ax.plot(px, py, linestyle=":", linewidth=0.8, color=style.color, alpha=0.6)
            ax.plot([p[0] for p in look.path], [p[1] for p in look.path], "o", markersize=3,
                    markerfacecolor="none", color=style.color, alpha=0.7)  # fmt: skip
        if look.start:
            ax.plot(*look.start, "s", markersize=3, color=style.color)
    if n <= XY_LEGEND_MAX:
        handles = _handles(styles, range(n))
    else:
        handles = [Line2D([], [], color=styles[p.robots[0]].color, label=p.title)
                   for p in panels_of(rec)]  # fmt: skip
    handles += [Line2D([], [], color="#555555", marker="s", linestyle="", markersize=3,
                       label="start")]  # fmt: skip
    if n <= XY_LEGEND_MAX:
        handles += [Line2D([], [], color="#555555", linestyle=":", marker="o", markersize=3,
                           markerfacecolor="none", label="planned path, waypoint")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
              ncols=2 if len(handles) > 16 else 1, frameon=False)  # fmt: skip
    ax.set_xlim(-0.02 * w, 1.02 * w)
    ax.set_ylim(-0.02 * h, 1.02 * h)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Trajectories" + ("" if n > XY_LEGEND_MAX else " and planned paths (dotted)"))
    fig.tight_layout()
    return figure_png(fig)


@dataclass(frozen=True)
class Quantity:
    """One column of a time-series figure: trajectory ``column``, axis ``label``, dashed
    ``target`` column (drawn thin, if recorded) and the robots' limits (dotted lines)."""

    column: str
    label: str
    target: str = ""
    limit_key: str = ""


def _series(ax: Axes, t: np.ndarray, values: np.ndarray, styles: Sequence[RobotStyle],
            robots: Sequence[int], width: float, dashed: bool = False) -> None:  # fmt: skip
    step = _stride(t.size)
    segments = [np.column_stack((t[::step], values[::step, j])) for j in robots]
    dashes = ["--" if dashed else styles[j].dash for j in robots]
    ax.add_collection(LineCollection(segments, colors=[styles[j].color for j in robots],
                                     linestyles=dashes, linewidths=width), autolim=True)
    ax.autoscale_view()


def _limits(ax: Axes, rec: RunRecording, key: str, robots: Sequence[int]) -> None:
    limits = robot_limits(rec, key)
    finite = sorted({limits[j] for j in robots if math.isfinite(limits[j])})
    for value in finite:
        for sign in (1, -1):
            ax.axhline(sign * value, color="#444444", linestyle=":", linewidth=1)
    if finite:
        low, high = ax.get_ylim()
        top = max(finite) * 1.1
        ax.set_ylim(min(low, -top), max(high, top))


def series_figure(rec: RunRecording, quantities: Sequence[Quantity], title: str,
                  values: dict[str, np.ndarray] | None = None) -> bytes:  # fmt: skip
    """One row per panel, one column per quantity, each robot in its style, legends right.

    ``values`` supplies arrays (T, N) for columns that are computed rather than recorded.
    """
    t, styles, shown = rec.ticks, styles_of(rec), panels_of(rec)
    rows, cols = len(shown), len(quantities)
    single = rows == 1
    if single:  # quantities stacked, as before: wide panels read best
        rows, cols = cols, 1
    fig, grid = plt.subplots(rows, cols, figsize=(10.0 if cols > 1 else 8.6, 0.6 + 2.4 * rows),
                             sharex=True, squeeze=False)  # fmt: skip
    for p, panel in enumerate(shown):
        for q, quantity in enumerate(quantities):
            ax = grid[q, 0] if single else grid[p, q]
            data = (values or {}).get(quantity.column)
            if data is None and rec.has_column(quantity.column):
                data = rec.column(quantity.column)
            if data is not None:
                _series(ax, t, data, styles, panel.robots, 1.0)
            if quantity.target and rec.has_column(quantity.target):
                _series(ax, t, rec.column(quantity.target), styles, panel.robots, 0.7, True)
            if quantity.limit_key:
                _limits(ax, rec, quantity.limit_key, panel.robots)
            ax.set_ylabel(quantity.label, fontsize=8)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
            if panel.title and q == 0:
                ax.set_title(panel.title, fontsize=8, loc="left")
        legend_ax = grid[0, 0] if single else grid[p, cols - 1]
        handles = (_handles(styles, panel.robots) if panel.legend else
                   [Line2D([], [], color=styles[panel.robots[0]].color,
                           label=f"{len(panel.robots)} of {panel.total} robots drawn")])
        legend_ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                         fontsize=7, frameon=False, ncols=2 if len(handles) > LEGEND_MAX else 1)
    for ax in grid[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(title + panels_note(rec.robot_names, shown), fontsize=10)
    fig.tight_layout()
    return figure_png(fig)


def speeds_plot(rec: RunRecording) -> bytes:
    """v (m/s) and w (rad/s) against time; dashed targets when the trajectory has them."""
    has_targets = rec.has_column("v_target") or rec.has_column("w_target")
    return series_figure(rec, [Quantity("v", "v (m/s)", "v_target"),
                               Quantity("w", "w (rad/s)", "w_target")],
                         "Speeds" + (" (dashed: targets)" if has_targets else ""))  # fmt: skip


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
    return series_figure(rec, [Quantity("force", "force (N)", limit_key="max_force"),
                               Quantity("torque", "torque (N m)", limit_key="max_torque")],
                         "Commanded force and torque (dotted: limits)")  # fmt: skip


def tracking_error(rec: RunRecording) -> np.ndarray:
    """Distance (m) from each robot to its controller's target point, shape (T, N)."""
    if not (rec.has_column("target_x") and rec.has_column("target_y")):
        return np.full((rec.ticks.size, len(rec.robot_names)), np.nan)
    dx = rec.column("x") - rec.column("target_x")
    return np.hypot(dx, rec.column("y") - rec.column("target_y"))


def tracking_plot(rec: RunRecording) -> bytes:
    """Tracking error (m) against time."""
    return series_figure(rec, [Quantity("tracking_error", "distance to target (m)")],
                         "Tracking error: distance from each robot to its target point",
                         {"tracking_error": tracking_error(rec)})  # fmt: skip


def contact_intervals(rec: RunRecording) -> dict[str, list[tuple[float, float, str]]]:
    """Per robot, (begin, end, other) of each contact, each robot from its own side;
    an open contact lasts to the run's end."""
    return events.contact_intervals(rec.events_both_sides(), rec.t_end)


def contact_plot(rec: RunRecording) -> bytes | None:
    """Contact timeline, one row per robot that touched anything; None without contacts."""
    spans = contact_intervals(rec)
    if not spans:
        return None
    took_part = [n for n in rec.robot_names if n in spans]
    names = took_part[:MAX_CONTACT_ROWS]
    colors = {s.name: s.color for s in styles_of(rec)}
    fig, ax = plt.subplots(figsize=(8.6, 1.3 + 0.3 * len(names)))
    min_width = max(1e-3, 0.002 * (rec.t_end - rec.t_start))
    for row, name in enumerate(names):
        bars = [(b, max(e - b, min_width)) for b, e, _ in spans[name]]
        ax.broken_barh(bars, (row - 0.35, 0.7), facecolors=colors.get(name, "#1f77b4"))
        for begin, _, other in spans[name]:
            if other == "wall" or other.startswith("obstacle"):
                ax.plot(begin, row, "k|", markersize=9)
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.set_ylim(-0.8, len(names) - 0.2)
    ax.invert_yaxis()  # scenario order, top to bottom
    ax.set_xlim(rec.t_start, max(rec.t_end, rec.t_start + 1e-6))
    ax.set_xlabel("t (s)")
    shown = "" if len(names) == len(took_part) else f"; first {len(names)} of {len(took_part)}"
    ax.set_title(f"Contacts of every robot that touched something (bars: touching; ticks: "
                 f"a wall or obstacle{shown})", fontsize=9)  # fmt: skip
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return figure_png(fig)

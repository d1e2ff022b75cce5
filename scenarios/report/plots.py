"""Matplotlib (Agg) figures of a recorded run for ``report.html``, each returned as PNG bytes.

Units: m, s, rad, N, N m; world frame (x right, y up, origin lower-left). Robots are
coloured as everywhere in the report (:mod:`robotarena.scenarios.report.styles`): up to
:data:`~robotarena.scenarios.report.styles.PER_ROBOT_MAX` robots, a line per robot in its
own colour and dash with a legend; beyond that, one panel per group with the group's
median, 10-90 % band and the robots farthest from the median, named
(:mod:`robotarena.scenarios.report.bands`). Series are thinned to
:data:`MAX_SERIES_POINTS` samples so big swarms stay quick.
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

from robotarena.scenarios.report.bands import draw_group  # noqa: E402
from robotarena.scenarios.report.styles import RobotStyle, Styling, styling  # noqa: E402
from robotarena.scenarios.run import events  # noqa: E402
from robotarena.scenarios.run.recording import RunRecording  # noqa: E402
from robotarena.world.obstacles import Obstacle  # noqa: E402

MAX_SERIES_POINTS = 1500
MAX_CONTACT_ROWS = 40
STALL_MARK = "#d62728"


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (100 dpi); closes it."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    return buffer.getvalue()


def styling_of(rec: RunRecording) -> Styling:
    """The report's colouring of the run's robots (:func:`~robotarena.scenarios.report.
    styles.styling` of their names and scenario colours)."""
    return styling(rec.robot_names, [look.color for look in rec.scene().robots])


def styles_of(rec: RunRecording) -> tuple[RobotStyle, ...]:
    """Each robot's style, in scenario order (see :func:`styling_of`)."""
    return styling_of(rec).styles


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
    """x-y trajectories over the arena with obstacles, starts, planned paths (dotted, up
    to :data:`PER_ROBOT_MAX` robots) and where robots stalled (crosses)."""
    scene = rec.scene()
    w, h = scene.arena_size
    colouring = styling_of(rec)
    styles, per_robot = colouring.styles, not colouring.by_group
    n = len(styles)
    fig, ax = plt.subplots(figsize=(8.4, 6.4 * min(1.6, max(0.5, h / w))))
    ax.add_patch(Rectangle((0, 0), w, h, fill=False, edgecolor="#222222", linewidth=1.5))
    for obstacle in scene.obstacles:
        draw_obstacle(ax, obstacle)
    x, y = rec.column("x"), rec.column("y")
    step = _stride(x.shape[0])
    segments = [np.column_stack((x[::step, j], y[::step, j])) for j in range(n)]
    ax.add_collection(LineCollection(segments, colors=[s.color for s in styles],
                                     linestyles=[s.dash for s in styles],
                                     linewidths=1.2 if per_robot else 0.7))  # fmt: skip
    for look, style in zip(scene.robots, styles, strict=True):
        if look.path and per_robot:
            points = ([look.start] if look.start else []) + list(look.path)
            px, py = zip(*points, strict=True)
            ax.plot(px, py, linestyle=":", linewidth=0.8, color=style.color, alpha=0.6)
            ax.plot([p[0] for p in look.path], [p[1] for p in look.path], "o", markersize=3,
                    markerfacecolor="none", color=style.color, alpha=0.7)  # fmt: skip
        if look.start:
            ax.plot(*look.start, "s", markersize=3 if per_robot else 2, color=style.color)
    stalls = _stall_points(rec)
    if stalls.size:
        ax.plot(stalls[:, 0], stalls[:, 1], "x", color=STALL_MARK, markersize=4, mew=1.0)
    if per_robot:
        handles = _handles(styles, range(n))
    else:
        handles = [Line2D([], [], color=g.color, label=g.title) for g in colouring.groups]
    handles += [Line2D([], [], color="#555555", marker="s", linestyle="", markersize=3,
                       label="start")]  # fmt: skip
    if per_robot:
        handles += [Line2D([], [], color="#555555", linestyle=":", marker="o", markersize=3,
                           markerfacecolor="none", label="planned path, waypoint")]
    if stalls.size:
        handles += [Line2D([], [], color=STALL_MARK, marker="x", linestyle="", markersize=4,
                           label=f"stalled here ({len(stalls)})")]  # fmt: skip
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
              ncols=2 if len(handles) > 16 else 1, frameon=False)  # fmt: skip
    ax.set_xlim(-0.02 * w, 1.02 * w)
    ax.set_ylim(-0.02 * h, 1.02 * h)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Trajectories" + (" and planned paths (dotted)" if per_robot else
                                   ", in shades of each group's colour"))  # fmt: skip
    fig.tight_layout()
    return figure_png(fig)


def _stall_points(rec: RunRecording) -> np.ndarray:
    """(k, 2) positions (m) where robots stalled, at the recorded tick at or before the stall."""
    x, y = rec.column("x"), rec.column("y")
    points = [(x[rec.tick_at(t), j], y[rec.tick_at(t), j])
              for j, t in enumerate(rec.stall_times().tolist()) if math.isfinite(t)]
    found = np.array(points, dtype=np.float64).reshape(-1, 2)
    return found[np.isfinite(found).all(axis=1)]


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


def _data(rec: RunRecording, column: str, values: dict[str, np.ndarray] | None
          ) -> np.ndarray | None:  # fmt: skip
    data = (values or {}).get(column)
    if data is None and rec.has_column(column):
        data = rec.column(column)
    return data


def _style_axes(ax: Axes, label: str) -> None:
    ax.set_ylabel(label, fontsize=8)
    ax.grid(alpha=0.3)
    ax.tick_params(labelsize=7)


def series_figure(rec: RunRecording, quantities: Sequence[Quantity], title: str,
                  values: dict[str, np.ndarray] | None = None) -> bytes:  # fmt: skip
    """The quantities against time: stacked panels with a line per robot (few robots), or a
    row per group and a column per quantity with medians and bands (many robots).

    ``values`` supplies arrays (T, N) for columns that are computed rather than recorded.
    """
    colouring = styling_of(rec)
    if colouring.by_group:
        return _group_figure(rec, colouring, quantities, title, values)
    t, styles, robots = rec.ticks, colouring.styles, range(len(colouring.styles))
    fig, grid = plt.subplots(len(quantities), 1, figsize=(8.6, 0.6 + 2.4 * len(quantities)),
                             sharex=True, squeeze=False)  # fmt: skip
    for q, quantity in enumerate(quantities):
        ax = grid[q, 0]
        data = _data(rec, quantity.column, values)
        if data is not None:
            _series(ax, t, data, styles, robots, 1.0)
        if quantity.target and rec.has_column(quantity.target):
            _series(ax, t, rec.column(quantity.target), styles, robots, 0.7, True)
        if quantity.limit_key:
            _limits(ax, rec, quantity.limit_key, robots)
        _style_axes(ax, quantity.label)
    grid[0, 0].legend(handles=_handles(styles, robots), loc="upper left",
                      bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)  # fmt: skip
    grid[-1, 0].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return figure_png(fig)


def _group_figure(rec: RunRecording, colouring: Styling, quantities: Sequence[Quantity],
                  title: str, values: dict[str, np.ndarray] | None) -> bytes:  # fmt: skip
    t, names, groups = rec.ticks, rec.robot_names, colouring.groups
    step = _stride(t.size)
    fig, grid = plt.subplots(len(groups), len(quantities),
                             figsize=(10.0, 0.8 + (2.4 if len(groups) <= 4 else 1.9) * len(groups)),
                             sharex=True, sharey="col", squeeze=False)  # fmt: skip
    for q, quantity in enumerate(quantities):
        data = _data(rec, quantity.column, values)
        for g, group in enumerate(groups):
            ax = grid[g, q]
            if data is not None:
                handles = draw_group(ax, t, data, group, names, step)
                ax.legend(handles=handles, loc="best", fontsize=6, framealpha=0.85)
            if quantity.limit_key:
                _limits(ax, rec, quantity.limit_key, group.robots)
            _style_axes(ax, quantity.label)
            ax.set_title(group.title, fontsize=8, loc="left", color=group.color)
    for ax in grid[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{title}: each group's median and 10-90 % band, and the robots farthest "
                 "from its median", fontsize=10)  # fmt: skip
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
    names = most_in_contact(spans, took_part, MAX_CONTACT_ROWS)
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
    which = "every robot that touched something" if len(names) == len(took_part) else (
        f"the {len(names)} robots longest in contact, of {len(took_part)} that touched "
        "something")
    ax.set_title(f"Contacts of {which} (bars: touching; ticks: a wall or obstacle)",
                 fontsize=9)  # fmt: skip
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return figure_png(fig)


def most_in_contact(spans: dict[str, list[tuple[float, float, str]]], names: Sequence[str],
                    limit: int) -> list[str]:  # fmt: skip
    """Up to ``limit`` of ``names``, those longest in contact (summed over their contacts, s),
    kept in the order of ``names``.

    >>> most_in_contact({"a": [(0, 1, "b")], "b": [(0, 1, "a"), (2, 5, "wall")]}, "ab", 1)
    ['b']
    """
    if len(names) <= limit:
        return list(names)
    total = {n: sum(e - b for b, e, _ in spans.get(n, [])) for n in names}
    keep = set(sorted(names, key=lambda n: -total[n])[:limit])
    return [n for n in names if n in keep]

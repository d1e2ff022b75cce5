"""``sweep.html``: one self-contained page with the results table and, for each swept
parameter, the metrics plotted against it (PNG images drawn with matplotlib's Agg
backend and embedded as base64, so the file can be mailed or archived alone).

The page uses the run report's type and table styles (readable sizes); the results table
scrolls inside its own box, both ways, with its header row and run ids kept in view and
never wrapped; each run id links to that run's ``report.html`` (``sweep --report`` writes
one per run) or, without one, to its ``summary.json``.
"""

from __future__ import annotations

import base64
import html
import io
import math
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from robotarena.scenarios.guard.safeio import write_file
from robotarena.scenarios.report.html import CSS as REPORT_CSS
from robotarena.scenarios.sweep.results import PLOTTED_METRICS

STATUS_COLORS = {"completed": "#2ca02c", "timed_out": "#ff7f0e", "stalled": "#9467bd",
                 "ended": "#17becf", "parked": "#bcbd22",
                 "diverged": "#d62728", "interrupted": "#7f7f7f", "failed": "#000000"}

METRIC_LABELS = {
    "completion_time_mean": "completion time, mean (s)",
    "completion_time_max": "completion time, last robot (s)",
    "collisions": "collisions (total)",
    "tracking_error_rms_mean": "tracking error RMS, mean (m)",
    "wall_time": "wall time (s)",
}

PLOTTED_STATUSES = frozenset({"completed", "timed_out", "stalled"})
"""Runs whose metrics the plots show."""

CSS = REPORT_CSS + """
body { max-width: none; margin: 1.5em; }
img { max-width: 100%; }
.scroll { max-height: 75vh; max-width: 100%; overflow: auto; border: 1px solid #d0d0d0; }
.scroll table { display: table; margin: 0; overflow: visible; }
.scroll th { position: sticky; top: 0; z-index: 2; white-space: nowrap; }
.scroll td { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.scroll td.message { white-space: normal; min-width: 24em; }
.scroll td.text { text-align: left; }
.scroll td.id { position: sticky; left: 0; z-index: 1; background: #fff; white-space: nowrap;
                text-align: left; }
.scroll th.id { left: 0; z-index: 3; }
"""


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _cell(value: object) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def _axis_values(rows: Sequence[dict[str, Any]], key: str) -> tuple[list[float], list[str]]:
    """x positions of each row for parameter ``key`` and tick labels (empty if numeric)."""
    values = [row[key] for row in rows]
    if all(_is_number(v) for v in values):
        return [float(v) for v in values], []
    labels: list[str] = []
    for v in values:
        if _cell(v) not in labels:
            labels.append(_cell(v))
    return [float(labels.index(_cell(v))) for v in values], labels


def parameter_figure(rows: Sequence[dict[str, Any]], key: str) -> bytes:
    """PNG of every plotted metric against parameter ``key``; points coloured by status.

    Diverged, failed and interrupted runs are left out: their numbers describe a broken
    or partial run and would only stretch the axes.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    metrics = PLOTTED_METRICS
    cols = min(3, len(metrics))
    grid_rows = math.ceil(len(metrics) / cols)
    fig = Figure(figsize=(3.4 * cols, 0.6 + 2.9 * grid_rows), layout="constrained")
    FigureCanvasAgg(fig)
    xs, labels = _axis_values(rows, key)
    kept = [(x, row) for x, row in zip(xs, rows, strict=True)
            if row["status"] in PLOTTED_STATUSES]
    for i, metric in enumerate(metrics):
        ax = fig.add_subplot(grid_rows, cols, i + 1)
        points = [(x, float(row[metric]), row["status"]) for x, row in kept
                  if row[metric] is not None and math.isfinite(float(row[metric]))]
        for status in sorted({p[2] for p in points}):
            mine = [p for p in points if p[2] == status]
            ax.scatter([p[0] for p in mine], [p[1] for p in mine], s=18,
                       color=STATUS_COLORS.get(status, "#1f77b4"), alpha=0.8)
        by_x: dict[float, list[float]] = {}
        for x, y, _ in points:
            by_x.setdefault(x, []).append(y)
        if len(by_x) > 1:
            xs_sorted = sorted(by_x)
            ax.plot(xs_sorted, [sum(by_x[x]) / len(by_x[x]) for x in xs_sorted],
                    color="#1f77b4", linewidth=1)
        if not points:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        if labels:
            ax.set_xticks(range(len(labels)), labels, rotation=30, fontsize=9)
        ax.set_xlabel(key, fontsize=10)
        ax.set_title(METRIC_LABELS.get(metric, metric), fontsize=11)
        ax.tick_params(labelsize=9)
    shown = sorted({row["status"] for _, row in kept})
    handles = [Line2D([], [], marker="o", linestyle="", color=STATUS_COLORS.get(s, "#1f77b4"),
                      label=s) for s in shown]
    handles.append(Line2D([], [], color="#1f77b4", label="mean per value"))
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=10)
    left_out = len(rows) - len(kept)
    if left_out:
        fig.suptitle(f"{left_out} diverged, failed or interrupted run(s) not plotted",
                     fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def run_link(out_dir: Path, run_dir: str) -> str:
    """Where a run's id links to: its ``report.html``, else its ``summary.json``."""
    report = f"{run_dir}/report.html"
    return report if (out_dir / report).is_file() else f"{run_dir}/summary.json"


def _table_html(out_dir: Path, rows: Sequence[dict[str, Any]], columns: Sequence[str]) -> str:
    head = "".join(("<th class='id'>" if c == "run_id" else "<th>") + f"{html.escape(c)}</th>"
                   for c in columns)  # fmt: skip
    body = []
    for row in rows:
        cells = []
        for c in columns:
            text = html.escape(_cell(row.get(c)))
            kind = "" if _is_number(row.get(c)) else ' class="text"'
            if c == "message":
                kind = ' class="text message"'
            if c == "run_id" and row.get("run_dir"):
                href = html.escape(run_link(out_dir, str(row["run_dir"])))
                text, kind = f'<a href="{href}">{text}</a>', ' class="id"'
            cells.append(f"<td{kind}>{text}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (f"<table><thead><tr>{head}</tr></thead><tbody>\n" + "\n".join(body)
            + "</tbody></table>")


def _links_note(out_dir: Path, rows: Sequence[dict[str, Any]]) -> str:
    reports = sum(run_link(out_dir, str(r.get("run_dir"))).endswith("report.html")
                  for r in rows if r.get("run_dir"))  # fmt: skip
    if reports == len(rows):
        return "<p class='note'>Each run id opens that run's report.</p>\n"
    return ("<p class='note'>Each run id opens that run's report.html, or its summary.json "
            "where there is none (<code>robotarena sweep ... --report</code> writes them, "
            "reusing finished runs).</p>\n")


def write_sweep_html(out_dir: Path, rows: Sequence[dict[str, Any]], columns: Sequence[str],
                     param_keys: Sequence[str], title: str, info: dict[str, str]) -> Path:
    """Write ``out_dir/sweep.html`` for the table ``rows`` (dicts keyed by ``columns``)."""
    counts = Counter(row["status"] for row in rows)
    status_line = ", ".join(f"{n} {s}" for s, n in sorted(counts.items())) or "no runs"
    info_rows = "".join(f"<tr><th>{html.escape(k)}</th><td class='text'>{html.escape(v)}</td>"
                        "</tr>" for k, v in info.items())
    plots = []
    for key in param_keys:
        png = base64.b64encode(parameter_figure(rows, key)).decode("ascii")
        plots.append(f"<h3>against {html.escape(key)}</h3>"
                     f'<img alt="metrics against {html.escape(key)}" '
                     f'src="data:image/png;base64,{png}">')
    page = (
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>\n"
        f"<h1>{html.escape(title)}</h1>\n<table>{info_rows}"
        f"<tr><th>runs</th><td class='text'>{len(rows)}: {html.escape(status_line)}</td></tr>"
        "</table>\n<h2>Metrics against each swept parameter</h2>\n" + "\n".join(plots)
        + "\n<h2>Results</h2>\n" + _links_note(out_dir, rows)
        + "<div class='scroll'>" + _table_html(out_dir, rows, columns)
        + "</div>\n</body></html>\n"
    )
    return write_file(out_dir / "sweep.html", page, "sweep page")

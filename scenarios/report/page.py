"""``report.html``: one page per run; everything is embedded but the video, which is
linked beside it (:func:`robotarena.scenarios.report.snapshots.video_html` says why).

A run report holds the scenario's name, description and key parameters, a legend
of the robots' colours, the per-robot status table from ``summary.json`` with the
reason of each stall and time-out, the run's video when it has one (linked beside
the page), frames at the moments that matter (:mod:`robotarena.scenarios.report.
snapshots`) and plots (trajectories over the arena, speeds, force and torque with
limits, tracking error, a contact timeline of every robot that touched something).
A compare output directory has its own report (:mod:`robotarena.scenarios.compare.report`);
:func:`robotarena.scenarios.api.write_report` picks the right one.
"""

from __future__ import annotations

from collections import Counter
from html import escape
from pathlib import Path
from typing import Any

from robotarena.scenarios.report.html import image, page, swatch, table, write_page
from robotarena.scenarios.report.snapshots import report_frames, video_html
from robotarena.scenarios.report.status import robot_reasons
from robotarena.scenarios.run.outdir import data_names
from robotarena.scenarios.run.recording import RunRecording
from robotarena.world.render_style import parse_color, to_hex

LEGEND_ROBOTS_MAX = 60  # the legend names each robot up to this many, else each group
ROBOT_COLUMNS = (
    ("status", "status"),
    ("reason", "why"),
    ("completion_time", "completion time (s)"),
    ("path_length", "path length (m)"),
    ("collisions", "collisions"),
    ("tracking_error_rms", "tracking error RMS (m)"),
    ("max_speed", "peak speed (m/s)"),
)


def write_report(run_dir: Path, out: Path | None = None) -> Path:
    """Write the report of the run in ``run_dir`` to ``out`` (default ``run_dir/report.html``)."""
    run_dir = Path(run_dir)
    target = Path(out) if out is not None else run_dir / "report.html"
    return write_page(target, run_report_html(RunRecording(run_dir), target), run_dir,
                      data_names("run"))


def _get(mapping: object, *keys: str) -> Any:
    for key in keys:
        if not isinstance(mapping, dict):
            return None
        mapping = mapping.get(key)
    return mapping


def parameters_rows(rec: RunRecording) -> list[tuple[str, object]]:
    """(name, value) rows of the scenario's and the run's key parameters."""
    sc, run = rec.scenario, rec.summary.get("run") or {}
    w, h = rec.arena_size()
    rows: list[tuple[str, object]] = [
        ("model", run.get("model")),
        ("run status", run.get("status")),
        ("simulated time (s)", run.get("sim_time")),
        ("wall time (s)", run.get("wall_time")),
        ("real-time factor", run.get("real_time_factor")),
        ("steps", run.get("steps")),
        ("seed", sc.get("seed", run.get("seed"))),
        ("dt (s)", sc.get("dt")),
        ("control dt (s)", sc.get("control_dt")),
        ("duration (s)", sc.get("duration")),
        ("arena (m)", f"{w:g} x {h:g}"),
        ("obstacles", len(rec.scene().obstacles)),
        ("robots", len(rec.robot_names)),
        ("record rate (Hz)", _get(sc, "record", "rate")),
        ("control mode", _get(sc, "defaults", "control", "mode")),
    ]
    for key in ("mass", "radius", "linear_friction", "angular_friction", "grip", "max_force",
                "max_torque"):  # fmt: skip
        value = _get(sc, "defaults", key)
        if value is not None:
            rows.append((f"default {key.replace('_', ' ')}", value))
    versions = run.get("versions")
    if isinstance(versions, dict) and versions:
        rows.append(("versions", ", ".join(f"{k} {v}" for k, v in versions.items())))
    return [(k, v) for k, v in rows if v is not None]


def robot_rows(rec: RunRecording) -> list[list[object]]:
    """Per-robot rows (first cell: swatch HTML) in scenario order, from ``summary.json``,
    with the reason of each robot's status."""
    robots = rec.summary.get("robots") or {}
    reasons = robot_reasons(rec)
    rows: list[list[object]] = []
    names = list(rec.robot_names) + [n for n in robots if n not in rec.robot_names]
    colors = {look.name: to_hex(parse_color(look.color)) for look in rec.scene().robots}
    for name in names:
        entry = robots.get(name) if isinstance(robots, dict) else None
        entry = dict(entry) if isinstance(entry, dict) else {}
        entry["reason"] = reasons.get(name, "")
        rows.append([swatch(colors.get(name, "#888888"), name)]
                    + [entry.get(key) for key, _ in ROBOT_COLUMNS])  # fmt: skip
    return rows


def legend_html(rec: RunRecording) -> str:
    """The robots' colours as a list (the plots shade robots that share a colour)."""
    from robotarena.scenarios.report.plots import panels_of, styles_of

    styles = styles_of(rec)
    if len(styles) <= LEGEND_ROBOTS_MAX:
        items = [swatch(s.color, s.name) for s in styles]
    else:
        items = [swatch(styles[p.robots[0]].color, p.title) for p in panels_of(rec)]
    entries = "".join(f"<li>{item}</li>" for item in items)
    return f'<ul class="legend" aria-label="robots and their colours">{entries}</ul>'


def run_report_html(rec: RunRecording, target: Path | None = None) -> str:
    """The report page for one run, to be written at ``target`` (links are relative to it)."""
    from robotarena.scenarios.report import plots

    name = str(rec.scenario.get("name") or rec.run_dir.name)
    description = str(rec.scenario.get("description") or "")
    parts = [f"<h1>{escape(name)}</h1>"]
    if description:
        parts.append(f"<p>{escape(description)}</p>")
    parts.append(f'<p class="note">Run directory: {escape(str(rec.run_dir.resolve()))}; '
                 "units and columns of its files: docs/DATA.md.</p>")  # fmt: skip
    parts.append("<h2>Robots</h2>")
    parts.append(legend_html(rec))
    parts.append(table(["robot"] + [label for _, label in ROBOT_COLUMNS], robot_rows(rec),
                       raw_first=True))  # fmt: skip
    counts = Counter(e.kind for e in rec.events)
    if counts:
        parts.append('<p class="note">Events: ' + escape(", ".join(f"{k} {v}" for k, v in sorted(
            counts.items()))) + " (a contact between two robots is one event)</p>")  # fmt: skip
    parts.append("<h2>Video</h2>")
    parts.append(video_html(rec.run_dir, target or rec.run_dir / "report.html"))
    parts.append("<h2>Frames</h2>")
    parts.append('<div class="frames">' + "".join(image(png, caption) for caption, png in
                                                  report_frames(rec)) + "</div>")  # fmt: skip
    parts.append("<h2>Plots</h2>")
    parts.append(image(plots.xy_plot(rec), "x-y trajectories over the arena"))
    parts.append(image(plots.speeds_plot(rec), "linear speed v and angular speed w"))
    parts.append(image(plots.force_plot(rec), "commanded force and torque with limits"))
    parts.append(image(plots.tracking_plot(rec), "tracking error: distance to the target point"))
    contact_png = plots.contact_plot(rec)
    if contact_png is None:
        parts.append("<p>No contacts were recorded.</p>")
    else:
        parts.append(image(contact_png, "contact timeline"))
    parts.append("<h2>Parameters</h2>")
    parts.append(table(["parameter", "value"], parameters_rows(rec)))
    return page(f"robotarena report: {name}", "\n".join(parts))

"""``report.html``: one page per run; everything is embedded but the video, which is
linked beside it (:func:`robotarena.scenarios.report.snapshots.video_html` says why).

A run report holds the scenario's name and description; a summary of how the robots
ended, per status and group, with the reasons grouped (:mod:`robotarena.scenarios.report.
summary`); the legend of the report's colours and the table of robots, sortable and
filterable (:mod:`robotarena.scenarios.report.robot_table`); an interactive replay of the
recorded trajectory (:mod:`robotarena.scenarios.report.replay`); the run's video when it
has one; frames at the moments that matter (:mod:`robotarena.scenarios.report.snapshots`);
plots (trajectories over the arena, speeds, force and torque with limits, tracking error,
contacts); and the key parameters. A compare output directory has its own report
(:mod:`robotarena.scenarios.compare.report`); :func:`robotarena.scenarios.api.write_report`
picks the right one.
"""

from __future__ import annotations

from collections import Counter
from html import escape
from pathlib import Path
from typing import Any

from robotarena.scenarios.guard.safeio import followed
from robotarena.scenarios.report.html import image, page, swatch, table, write_page
from robotarena.scenarios.report.replay import REPLAY_CSS, replay_html
from robotarena.scenarios.report.robot_table import robots_table
from robotarena.scenarios.report.snapshots import report_frames, video_html
from robotarena.scenarios.report.status import robot_explanations
from robotarena.scenarios.report.styles import Styling
from robotarena.scenarios.report.summary import summary_html
from robotarena.scenarios.run.outdir import data_names
from robotarena.scenarios.run.recording import RunRecording

REPORT_CSS = """
th[data-type] { cursor: pointer; user-select: none; }
th[aria-sort="ascending"]::after { content: " \\25B2"; font-size: 0.7em; }
th[aria-sort="descending"]::after { content: " \\25BC"; font-size: 0.7em; }
.controls { display: flex; flex-wrap: wrap; gap: 0.4em 1.2em; align-items: center;
            font-size: 0.9em; }
.headline { font-size: 1.1em; font-weight: 600; }
tr.total td { font-weight: 600; }
.reasons details, .reasons summary { display: inline; }
.reasons summary { cursor: pointer; color: #1a5fb4; }
#robots table { max-height: 36em; overflow-y: auto; }
#robots th { position: sticky; top: 0; }
#robots td:first-child { white-space: nowrap; }
#robots tbody tr { cursor: pointer; }
"""


def write_report(run_dir: Path, out: Path | None = None, verify: bool = True) -> Path:
    """Write the report of the run in ``run_dir`` to ``out`` (default ``run_dir/report.html``);
    ``verify`` False skips the digests' checks."""
    run_dir = Path(run_dir)
    target = Path(out) if out is not None else followed(run_dir) / "report.html"
    return write_page(target, run_report_html(RunRecording(run_dir, verify), target), run_dir,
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


def legend_html(colouring: Styling) -> str:
    """The one legend of the page: each robot in its colour (few robots) or each group in
    its colour, its robots in shades of it (many robots), as the rows and plots show them."""
    if colouring.by_group:
        items = [swatch(g.color, g.title) for g in colouring.groups]
    else:
        items = [swatch(s.color, s.name) for s in colouring.styles]
    entries = "".join(f"<li>{item}</li>" for item in items)
    label = "groups and their colours" if colouring.by_group else "robots and their colours"
    return f'<ul class="legend" aria-label="{label}">{entries}</ul>'


def _statuses(rec: RunRecording) -> tuple[dict[str, dict[str, Any]], dict[str, str]]:
    """Each robot's summary.json entry and status ("not in summary.json" when missing)."""
    robots = rec.summary.get("robots") or {}
    entries = {n: dict(e) for n, e in robots.items() if isinstance(e, dict)}
    status = {n: str((entries.get(n) or {}).get("status") or "not in summary.json")
              for n in rec.robot_names}  # fmt: skip
    return entries, status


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
    colouring, reasons = plots.styling_of(rec), robot_explanations(rec)
    entries, status = _statuses(rec)
    parts.append("<h2>Summary</h2>")
    parts.append(summary_html(rec.robot_names, status, reasons, colouring))
    parts.append("<h2>Robots</h2>")
    parts.append(legend_html(colouring))
    parts.append(robots_table(rec.robot_names, entries, reasons, colouring))
    counts = Counter(e.kind for e in rec.events)
    if counts:
        parts.append('<p class="note">Events: ' + escape(", ".join(f"{k} {v}" for k, v in sorted(
            counts.items()))) + " (a contact between two robots is one event)</p>")  # fmt: skip
    parts.append("<h2>Replay</h2>")
    parts.append(replay_html(rec, colouring, status))
    parts.append("<h2>Video</h2>")
    parts.append(video_html(rec.run_dir, target or rec.run_dir / "report.html"))
    parts.append("<h2>Frames</h2>")
    frames = report_frames(rec, [s.color for s in colouring.styles])
    parts.append('<div class="frames">' + "".join(image(png, caption) for caption, png in
                                                  frames) + "</div>")  # fmt: skip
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
    return page(f"robotarena report: {name}", "\n".join(parts), REPORT_CSS + REPLAY_CSS)

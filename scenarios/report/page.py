"""``report.html``: one self-contained page per run.

A run report holds the scenario's name, description and key parameters, the
per-robot table from ``summary.json``, plots (trajectories over the arena,
speeds, force and torque with limits, tracking error, contact timeline) and
three frames drawn by the renderer: the first, the first contact and the last.
A compare output directory has its own report (:mod:`robotarena.scenarios.compare.report`);
:func:`robotarena.scenarios.api.write_report` picks the right one.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from html import escape
from pathlib import Path
from typing import Any

import numpy as np

from robotarena.scenarios.report.html import image, page, swatch, table, write_page
from robotarena.scenarios.report.writers import encode_png
from robotarena.scenarios.run.recording import RunRecording
from robotarena.world.render import Renderer
from robotarena.world.render_style import parse_color, to_hex

FRAME_MAX_PX = 640  # report frames are scaled down to this longest side
ROBOT_COLUMNS = (
    ("status", "status"),
    ("completion_time", "completion time (s)"),
    ("path_length", "path length (m)"),
    ("collisions", "collisions"),
    ("tracking_error_rms", "tracking error RMS (m)"),
    ("max_speed", "peak speed (m/s)"),
)


def write_report(run_dir: Path, out: Path | None = None) -> Path:
    """Write the report of the run in ``run_dir`` to ``out`` (default ``run_dir/report.html``)."""
    run_dir = Path(run_dir)
    html = run_report_html(RunRecording(run_dir))
    return write_page(Path(out) if out is not None else run_dir / "report.html", html)


def _get(mapping: Any, *keys: str) -> Any:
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
    """Per-robot rows (first cell: swatch HTML) in scenario order, from ``summary.json``."""
    robots = rec.summary.get("robots") or {}
    rows: list[list[object]] = []
    names = list(rec.robot_names) + [n for n in robots if n not in rec.robot_names]
    colors = {look.name: to_hex(parse_color(look.color)) for look in rec.scene().robots}
    for name in names:
        entry = robots.get(name) if isinstance(robots, dict) else None
        entry = entry if isinstance(entry, dict) else {}
        rows.append([swatch(colors.get(name, "#888888"), name)]
                    + [entry.get(key) for key, _ in ROBOT_COLUMNS])  # fmt: skip
    return rows


def report_frames(rec: RunRecording) -> list[tuple[str, bytes]]:
    """(caption, PNG) of the first frame, the first contact (if any) and the last frame."""
    style = rec.style()
    w, h = style.size
    if max(w, h) > FRAME_MAX_PX:
        k = FRAME_MAX_PX / max(w, h)
        style = dataclasses.replace(style, size=(max(1, round(w * k)), max(1, round(h * k))))
    renderer = Renderer(rec.scene(), style)
    moments = [("first frame", rec.t_start)]
    contacts = rec.contacts()
    if contacts:
        first = contacts[0]
        # the first recorded tick at or after the contact, so its flash is drawn
        after = min(int(np.searchsorted(rec.ticks, first.t - 1e-9)), rec.ticks.size - 1)
        moments.append((f"first contact: {first.robot} - {first.other or '?'}",
                        float(rec.ticks[after])))  # fmt: skip
    moments.append(("last frame", rec.t_end))
    shots = []
    for caption, t in moments:
        state = rec.frame_state(t, style.trail, style.flash)
        renderer.draw(state)
        shots.append((f"{caption} (t = {state.t:.2f} s)", encode_png(renderer.rgb(), 6)))
    return shots


def run_report_html(rec: RunRecording) -> str:
    """The report page for one run."""
    from robotarena.scenarios.report import plots

    name = str(rec.scenario.get("name") or rec.run_dir.name)
    description = str(rec.scenario.get("description") or "")
    parts = [f"<h1>{escape(name)}</h1>"]
    if description:
        parts.append(f"<p>{escape(description)}</p>")
    parts.append(f'<p class="note">Run directory: {escape(str(rec.run_dir.resolve()))}</p>')
    parts.append("<h2>Parameters</h2>")
    parts.append(table(["parameter", "value"], parameters_rows(rec)))
    parts.append("<h2>Robots</h2>")
    parts.append(table(["robot"] + [label for _, label in ROBOT_COLUMNS], robot_rows(rec),
                       raw_first=True))  # fmt: skip
    counts = Counter(e.kind for e in rec.events)
    if counts:
        parts.append("<p>Events: " + escape(", ".join(f"{k} {v}" for k, v in sorted(
            counts.items()))) + "</p>")  # fmt: skip
    parts.append("<h2>Frames</h2>")
    parts += [image(png, caption) for caption, png in report_frames(rec)]
    parts.append("<h2>Plots</h2>")
    parts.append(image(plots.xy_plot(rec), "x-y trajectories over the arena"))
    parts.append(image(plots.speeds_plot(rec), "linear speed v and angular speed w"))
    parts.append(image(plots.force_plot(rec), "force and torque with limits"))
    parts.append(image(plots.tracking_plot(rec), "tracking error: distance to the target point"))
    contact_png = plots.contact_plot(rec)
    if contact_png is None:
        parts.append("<p>No contacts were recorded.</p>")
    else:
        parts.append(image(contact_png, "contact timeline"))
    return page(f"robotarena report: {name}", "\n".join(parts))

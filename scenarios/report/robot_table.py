"""The report's table of robots: a row per robot from ``summary.json`` with the reason of
its status, which sorts by any column and filters by text, status and group in the
browser (a little inline JavaScript, :file:`table.js`; without it the table is plain).

Each row starts with the robot's swatch in its report colour, the same colour the legend,
the plots, the frames and the replay give it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import cache
from html import escape
from importlib import resources
from typing import Any

from robotarena.scenarios.report.html import cell, swatch
from robotarena.scenarios.report.status import Reason
from robotarena.scenarios.report.styles import Styling
from robotarena.scenarios.report.summary import statuses_in_order

ROBOT_COLUMNS = (
    ("status", "status"),
    ("reason", "why"),
    ("completion_time", "completion time (s)"),
    ("path_length", "path length (m)"),
    ("collisions", "collisions"),
    ("tracking_error_rms", "tracking error RMS (m)"),
    ("max_speed", "peak speed (m/s)"),
)
"""(summary.json key, column heading) of the table's columns after the robot (and group)."""


@cache
def script(name: str) -> str:
    """The text of the JavaScript file ``name`` shipped beside this module."""
    return resources.files("robotarena.scenarios.report").joinpath(name).read_text("utf-8")


def _number(value: object) -> str:
    """A numeric cell carrying its exact value for sorting (``data-v``)."""
    shown = cell(value)
    if isinstance(value, bool) or not isinstance(value, int | float):
        return shown
    exact = repr(float(value)) if math.isfinite(value) else ""
    return shown.replace("<td", f'<td data-v="{exact}"', 1)


def _select(name: str, label: str, options: Sequence[str]) -> str:
    items = "".join(f'<option value="{escape(o)}">{escape(o)}</option>' for o in options)
    return (f'<label>{escape(label)} <select name="{name}"><option value="">any</option>'
            f"{items}</select></label>")


def robots_table(names: Sequence[str], entries: Mapping[str, Mapping[str, Any]],
                 reasons: Mapping[str, Reason], colouring: Styling) -> str:  # fmt: skip
    """The sortable, filterable table of ``names`` (scenario order) with its controls."""
    by_group = colouring.by_group and len(colouring.groups) > 1
    headers = ["robot"] + (["group"] if by_group else []) + [h for _, h in ROBOT_COLUMNS]
    numeric = {h for k, h in ROBOT_COLUMNS if k not in ("status", "reason")}
    head = "".join(f'<th data-type="{"num" if h in numeric else "text"}">{escape(h)}</th>'
                   for h in headers)  # fmt: skip
    body = []
    for name, style in zip(names, colouring.styles, strict=True):
        entry = entries.get(name) or {}
        group = colouring.groups[style.group].name
        cells = [f"<td>{swatch(style.color, name)}</td>"]
        if by_group:
            cells.append(f"<td>{escape(group)}</td>")
        for key, _ in ROBOT_COLUMNS:
            if key == "reason":
                cells.append(cell(reasons[name].text if name in reasons else ""))
            elif key == "status":
                cells.append(cell(entry.get(key)))
            else:
                cells.append(_number(entry.get(key)))
        body.append(f'<tr data-robot="{escape(name)}" data-status="'
                    f'{escape(str(entry.get("status") or ""))}" data-group="{escape(group)}">'
                    f"{''.join(cells)}</tr>")  # fmt: skip
    statuses = statuses_in_order([str((entries.get(n) or {}).get("status") or "")
                                  for n in names])  # fmt: skip
    controls = ['<label>filter <input type="search" name="filter" placeholder="name, status, '
                'reason, ..."></label>', _select("status", "status", statuses)]  # fmt: skip
    if by_group:
        controls.append(_select("group", "group", [g.name for g in colouring.groups]))
    controls.append('<span class="shown note"></span>')
    return (f'<div id="robots"><p class="controls">{" ".join(controls)}</p>'
            f'<table class="robots"><thead><tr>{head}</tr></thead>'
            f"<tbody>{''.join(body)}</tbody></table></div>"
            f"<script>{script('table.js')}</script>")

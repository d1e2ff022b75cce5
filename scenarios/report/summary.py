"""The report's first section: how the robots ended, counted per status and per group, and
why, with robots that ended alike for the same kind of reason grouped.

Reads ``summary.json``'s statuses and the reasons of
:func:`robotarena.scenarios.report.status.robot_explanations`; groups and colours are the
report's (:mod:`robotarena.scenarios.report.styles`).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from html import escape

from robotarena.scenarios.report.html import swatch
from robotarena.scenarios.report.status import Reason
from robotarena.scenarios.report.styles import Styling

STATUS_ORDER = ("completed", "parked", "ended", "stalled", "timed_out", "interrupted", "failed",
                "diverged")  # fmt: skip
"""Statuses in the order the summary lists them; any other status follows, as found."""
NAMES_SHOWN = 8  # robots named per reason, then "and N more"


def statuses_in_order(statuses: Sequence[str]) -> list[str]:
    """The distinct ``statuses``, known ones in :data:`STATUS_ORDER`, then others as found.

    >>> statuses_in_order(["stalled", "odd", "completed", "stalled"])
    ['completed', 'stalled', 'odd']
    """
    found = list(dict.fromkeys(statuses))
    return [s for s in STATUS_ORDER if s in found] + [s for s in found if s not in STATUS_ORDER]


def _named(names: Sequence[str]) -> str:
    """The first :data:`NAMES_SHOWN` names, the rest folded away (HTML ``<details>``).

    >>> _named(["a", "b"])
    'a, b'
    """
    shown = escape(", ".join(names[:NAMES_SHOWN]))
    rest = names[NAMES_SHOWN:]
    if not rest:
        return shown
    return (f"{shown}, <details><summary>and {len(rest)} more</summary>"
            f"{escape(', '.join(rest))}</details>")


def headline(statuses: Sequence[str]) -> str:
    """``"200 robots: 12 completed, 180 stalled, 8 timed_out"``."""
    counts = Counter(statuses)
    parts = ", ".join(f"{counts[s]} {s}" for s in statuses_in_order(statuses))
    return f"{len(statuses)} robot{'s' if len(statuses) != 1 else ''}: {parts}"


def counts_table(names: Sequence[str], status: Mapping[str, str], colouring: Styling) -> str:
    """Robots per status (columns) for each group (rows) and in all, as an HTML table."""
    order = statuses_in_order([status[n] for n in names])
    head = "".join(f"<th>{escape(h)}</th>" for h in ["group", "robots", *order])
    rows = []
    groups = colouring.groups if len(colouring.groups) > 1 else ()
    for group in groups:
        counts = Counter(status[names[i]] for i in group.robots)
        cells = "".join(f'<td class="num">{counts[s] or ""}</td>' for s in order)
        rows.append(f"<tr><td>{swatch(group.color, group.name)}</td>"
                    f'<td class="num">{len(group.robots)}</td>{cells}</tr>')  # fmt: skip
    total = Counter(status[n] for n in names)
    cells = "".join(f'<td class="num">{total[s]}</td>' for s in order)
    rows.append(f'<tr class="total"><td>all</td><td class="num">{len(names)}</td>{cells}</tr>')
    return (f'<table class="counts"><thead><tr>{head}</tr></thead><tbody>{"".join(rows)}'
            "</tbody></table>")


def reasons_table(names: Sequence[str], status: Mapping[str, str],
                  reasons: Mapping[str, Reason], colouring: Styling) -> str:  # fmt: skip
    """One row per status and kind of reason: how many robots, per group, and which."""
    kinds: dict[tuple[str, str], list[int]] = {}
    for i, name in enumerate(names):
        kinds.setdefault((status[name], reasons[name].kind), []).append(i)
    order = statuses_in_order([status[n] for n in names])
    groups = colouring.groups if len(colouring.groups) > 1 else ()
    head = ["status", "why", "robots", *(g.name for g in groups), "which"]
    rows = []
    for (state, kind), members in sorted(kinds.items(),
                                         key=lambda item: (order.index(item[0][0]),
                                                           -len(item[1]), item[0][1])):
        member_group = [colouring.styles[i].group for i in members]
        per_group = "".join(f'<td class="num">{member_group.count(k) or ""}</td>'
                            for k in range(len(groups)))  # fmt: skip
        rows.append(f"<tr><td>{escape(state)}</td><td>{escape(kind)}</td>"
                    f'<td class="num">{len(members)}</td>{per_group}'
                    f"<td>{_named([names[i] for i in members])}</td></tr>")
    header = "".join(f"<th>{escape(h)}</th>" for h in head)
    return (f'<table class="reasons"><thead><tr>{header}</tr></thead>'
            f"<tbody>{''.join(rows)}</tbody></table>")


def summary_html(names: Sequence[str], status: Mapping[str, str],
                 reasons: Mapping[str, Reason], colouring: Styling) -> str:  # fmt: skip
    """The summary section: a headline, the counts per group and the grouped reasons."""
    return (f'<p class="headline">{escape(headline([status[n] for n in names]))}</p>'
            + counts_table(names, status, colouring)
            + '<p class="note">Why, for robots alike (each robot\'s own reason is in the '
            "table of robots below):</p>"
            + reasons_table(names, status, reasons, colouring))

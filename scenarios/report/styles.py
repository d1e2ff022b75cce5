"""Which robot is which in the report's plots: one line style per robot and the panels.

Plots keep each robot's scenario colour, so a plot and a frame agree. Robots that share
a colour (the warehouse gives each shelf's four robots one colour) get shades of it, from
darker to lighter, and different dash patterns, so each has its own legend entry.

A plot shows every robot in one panel up to :data:`SINGLE_PANEL_MAX` robots; more robots
go in small multiples, one panel per group: robots of one colour when the colours form
2 to :data:`MAX_PANELS` groups, else robots whose names share a stem (``swarm_000``,
``swarm_001``: ``swarm``), else runs of robots in scenario order. A panel draws at most
:data:`MAX_DRAWN` of its robots and lists them in its legend up to
:data:`LEGEND_MAX` entries.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from robotarena.world.render_style import blend, parse_color, to_hex

SINGLE_PANEL_MAX = 10
MAX_PANELS = 6
MAX_DRAWN = 40
LEGEND_MAX = 12
DASHES = ("-", "--", ":", "-.")
_STEM = re.compile(r"^(.*?)[_\-.]?\d+$")


@dataclass(frozen=True)
class RobotStyle:
    """How one robot is drawn in plots: ``color`` (``#rrggbb``) and matplotlib ``dash``."""

    name: str
    color: str
    dash: str


@dataclass(frozen=True)
class Panel:
    """One small multiple: a ``title`` and the robots (indices in scenario order) it draws;
    ``total`` counts the group's robots, drawn or not."""

    title: str
    robots: tuple[int, ...]
    total: int

    @property
    def legend(self) -> bool:
        """Whether every drawn robot gets its own legend entry."""
        return len(self.robots) <= LEGEND_MAX


def robot_styles(names: Sequence[str], colors: Sequence[str]) -> list[RobotStyle]:
    """A style per robot: its colour, shaded and dashed apart from robots of the same colour.

    >>> [(s.color, s.dash) for s in robot_styles(["a", "b", "c"], ["#ff0000"] * 2 + ["#00f"])]
    [('#b20000', '-'), ('#ff4c4c', '--'), ('#0000ff', '-')]
    """
    hexes = [to_hex(parse_color(c)) for c in colors]
    members: dict[str, list[int]] = {}
    for i, color in enumerate(hexes):
        members.setdefault(color, []).append(i)
    styles: list[RobotStyle] = []
    for i, (name, color) in enumerate(zip(names, hexes, strict=True)):
        group = members[color]
        rank, k = group.index(i), len(group)
        if k == 1:
            styles.append(RobotStyle(name, color, DASHES[0]))
            continue
        shade = -0.3 + 0.6 * rank / (k - 1)  # -0.3 (30 % towards black) .. +0.3 (white)
        rgb = parse_color(color)
        toward = (255, 255, 255) if shade > 0 else (0, 0, 0)
        shaded = blend(toward, rgb, abs(shade))
        styles.append(RobotStyle(name, to_hex(shaded), DASHES[rank % len(DASHES)]))
    return styles


def _stem(name: str) -> str:
    match = _STEM.match(name)
    return match.group(1) if match and match.group(1) else name


def _title(names: Sequence[str], indices: Sequence[int], stem: str | None = None) -> str:
    count = len(indices)
    if stem:
        return f"{stem} ({count} robots)"
    first, last = names[indices[0]], names[indices[-1]]
    return f"{first} to {last} ({count} robots)" if count > 1 else first


def _grouped(keys: Sequence[str]) -> list[list[int]]:
    groups: dict[str, list[int]] = {}
    for i, key in enumerate(keys):
        groups.setdefault(key, []).append(i)
    return list(groups.values())


def panels(names: Sequence[str], colors: Sequence[str]) -> list[Panel]:
    """The panels of a time-series plot for these robots (see the module docstring).

    >>> [p.title for p in panels([f"bot{i:02d}" for i in range(12)], ["red"] * 4 + ["blue"] * 8)]
    ['bot00 to bot03 (4 robots)', 'bot04 to bot11 (8 robots)']
    >>> [(p.title, len(p.robots)) for p in panels([f"s_{i}" for i in range(99)], ["red"] * 99)]
    [('s (99 robots)', 40)]
    """
    n = len(names)
    if n <= SINGLE_PANEL_MAX:
        return [Panel("", tuple(range(n)), n)] if n else []
    hexes = [to_hex(parse_color(c)) for c in colors]
    by_color = _grouped(hexes)
    stems = [_stem(name) for name in names]
    by_stem = _grouped(stems)
    if 2 <= len(by_color) <= MAX_PANELS:
        groups, titles = by_color, [_title(names, g) for g in by_color]
    elif len(by_stem) <= MAX_PANELS:
        groups = by_stem
        titles = [_title(names, g, stems[g[0]] if len(g) > 1 else None) for g in by_stem]
    else:
        groups = [list(range(i, min(n, i + SINGLE_PANEL_MAX)))
                  for i in range(0, n, SINGLE_PANEL_MAX)][:MAX_PANELS]  # fmt: skip
        titles = [_title(names, g) for g in groups]
    return [Panel(title, tuple(g[:MAX_DRAWN]), len(g)) for title, g in
            zip(titles, groups, strict=True)]  # fmt: skip


def panels_note(names: Sequence[str], shown: Sequence[Panel]) -> str:
    """What the panels leave out, e.g. `` (960 of 1000 robots not drawn)``; empty if none."""
    drawn = sum(len(p.robots) for p in shown)
    missing = len(names) - drawn
    return f" ({missing} of {len(names)} robots not drawn)" if missing > 0 else ""

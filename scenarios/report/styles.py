"""Which robot is which in a report: one colour per robot, the groups, and the panels.

One colouring serves the whole report (legend, table rows, plots, frames, replay), so a
colour means the same robot or group everywhere on the page:

- Up to :data:`PER_ROBOT_MAX` robots, each robot keeps its scenario colour; robots that
  share a colour (the warehouse gives each shelf's four robots one colour) get shades of
  it, from darker to lighter, and different dash patterns. Plots draw a line per robot.
- More robots are coloured by group: each group has one colour and its members shades of
  it. A group's colour is the colour its members share in the scenario when every group
  has its own; otherwise :data:`GROUP_PALETTE` gives the groups distinct colours (a
  scenario that sets no colours cycles the renderer's palette over the robots, so the
  same palette colour would mean many unrelated robots). Plots draw each group's median
  and 10-90 % band in its own panel, and name the robots farthest from the median.

Groups: robots of one colour when the colours form 2 to :data:`MAX_GROUPS` groups (the
warehouse's shelves), else robots whose names share a stem (a scenario group's members
``swarm_000``, ``swarm_001``: ``swarm``) when there are at most :data:`MAX_GROUPS` stems,
else all robots as one group.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from robotarena.world.render.style import RGB, blend, parse_color, to_hex

PER_ROBOT_MAX = 12
"""Up to this many robots, plots draw a line per robot and the legend names each robot."""
MAX_GROUPS = 8
GROUP_PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                 "#e377c2", "#17becf")  # fmt: skip
"""Distinct group colours (matplotlib's tab10 without its grey, the obstacles' colour, and
its olive, too close to orange and green on a light page)."""
DASHES = ("-", "--", ":", "-.")
SHADE = 0.35  # shades run from this fraction towards black to this fraction towards white
_STEM = re.compile(r"^(.*?)[_\-.]?\d+$")


@dataclass(frozen=True)
class RobotStyle:
    """How one robot is drawn: ``color`` (``#rrggbb``), matplotlib ``dash``, its ``group``
    (an index into :attr:`Styling.groups`)."""

    name: str
    color: str
    dash: str
    group: int = 0


@dataclass(frozen=True)
class Group:
    """Robots drawn together: its ``name`` (a stem, ``"bot01 to bot04"``, or a robot's
    name), ``title`` (``"east (60 robots)"``), ``color`` and ``robots`` (indices in
    scenario order)."""

    name: str
    title: str
    color: str
    robots: tuple[int, ...]


@dataclass(frozen=True)
class Styling:
    """The report's colouring: a style per robot and the groups; ``by_group`` when there
    are more than :data:`PER_ROBOT_MAX` robots (legend and plots per group)."""

    styles: tuple[RobotStyle, ...]
    groups: tuple[Group, ...]
    by_group: bool


def shade(color: str, rank: int, count: int) -> str:
    """The ``rank``-th of ``count`` shades of ``color``, darker to lighter (itself if alone).

    >>> [shade("#ff0000", r, 3) for r in range(3)]
    ['#a60000', '#ff0000', '#ff5959']
    """
    if count <= 1:
        return to_hex(parse_color(color))
    amount = -SHADE + 2 * SHADE * rank / (count - 1)
    toward: RGB = (255, 255, 255) if amount > 0 else (0, 0, 0)
    return to_hex(blend(toward, parse_color(color), abs(amount)))


def robot_styles(names: Sequence[str], colors: Sequence[str]) -> list[RobotStyle]:
    """A style per robot: its colour, shaded and dashed apart from robots of the same colour.

    >>> [(s.color, s.dash) for s in robot_styles(["a", "b", "c"], ["#ff0000"] * 2 + ["#00f"])]
    [('#a60000', '-'), ('#ff5959', '--'), ('#0000ff', '-')]
    """
    hexes = [to_hex(parse_color(c)) for c in colors]
    members: dict[str, list[int]] = {}
    for i, color in enumerate(hexes):
        members.setdefault(color, []).append(i)
    styles: list[RobotStyle] = []
    for i, (name, color) in enumerate(zip(names, hexes, strict=True)):
        group = members[color]
        rank = group.index(i)
        styles.append(RobotStyle(name, shade(color, rank, len(group)),
                                 DASHES[rank % len(DASHES)] if len(group) > 1 else DASHES[0]))
    return styles


def stem(name: str) -> str:
    """A robot name without its trailing number: ``swarm_007`` -> ``swarm``."""
    match = _STEM.match(name)
    return match.group(1) if match and match.group(1) else name


def _grouped(keys: Sequence[str]) -> list[list[int]]:
    groups: dict[str, list[int]] = {}
    for i, key in enumerate(keys):
        groups.setdefault(key, []).append(i)
    return list(groups.values())


def _label(names: Sequence[str], indices: Sequence[int], key: str | None) -> str:
    """A group's name: its stem ``key``, else its first to last robot (one robot: its name)."""
    if len(indices) == 1:
        return names[indices[0]]
    return key if key is not None else f"{names[indices[0]]} to {names[indices[-1]]}"


def groups_of(names: Sequence[str], colors: Sequence[str]) -> list[tuple[str, list[int]]]:
    """(name, robot indices) of each group, in order of first appearance (module docstring).

    >>> groups_of([f"bot{i}" for i in range(4)], ["red", "red", "blue", "blue"])
    [('bot0 to bot1', [0, 1]), ('bot2 to bot3', [2, 3])]
    >>> [(n, len(g)) for n, g in groups_of([f"a_{i}" for i in range(10)] + ["b_0"],
    ...                                    [f"#0000{i:02x}" for i in range(11)])]
    [('a', 10), ('b_0', 1)]
    """
    if not names:
        return []
    hexes = [to_hex(parse_color(c)) for c in colors]
    by_color = _grouped(hexes)
    if 2 <= len(by_color) <= MAX_GROUPS:
        return [(_label(names, g, None), g) for g in by_color]
    stems = [stem(name) for name in names]
    by_stem = _grouped(stems)
    if len(by_stem) <= MAX_GROUPS:
        return [(_label(names, g, stems[g[0]]), g) for g in by_stem]
    return [("all robots", list(range(len(names))))]


def _title(label: str, count: int) -> str:
    return f"{label} ({count} robots)" if count > 1 else label


def styling(names: Sequence[str], colors: Sequence[str]) -> Styling:
    """The report's colouring of these robots (see the module docstring).

    >>> s = styling([f"s_{i}" for i in range(20)], ["#1f77b4", "#ff7f0e"] * 10)
    >>> [g.title for g in s.groups], s.by_group, s.styles[0].color == s.groups[0].color
    (['s_0 to s_18 (10 robots)', 's_1 to s_19 (10 robots)'], True, False)
    """
    found = groups_of(names, colors)
    hexes = [to_hex(parse_color(c)) for c in colors]
    if len(names) <= PER_ROBOT_MAX:
        member = {i: k for k, (_, g) in enumerate(found) for i in g}
        styles = tuple(RobotStyle(s.name, s.color, s.dash, member[i])
                       for i, s in enumerate(robot_styles(names, colors)))  # fmt: skip
        groups = tuple(Group(label, _title(label, len(g)), hexes[g[0]], tuple(g))
                       for label, g in found)  # fmt: skip
        return Styling(styles, groups, False)
    own = [{hexes[i] for i in g} for _, g in found]
    distinct = all(len(c) == 1 for c in own) and len({next(iter(c)) for c in own}) == len(own)
    by_index: dict[int, RobotStyle] = {}
    grouped = []
    for k, (label, members) in enumerate(found):
        color = next(iter(own[k])) if distinct else GROUP_PALETTE[k % len(GROUP_PALETTE)]
        grouped.append(Group(label, _title(label, len(members)), color, tuple(members)))
        for rank, i in enumerate(members):
            by_index[i] = RobotStyle(names[i], shade(color, rank, len(members)), DASHES[0], k)
    return Styling(tuple(by_index[i] for i in range(len(names))), tuple(grouped), True)

"""The report's colouring: one style per robot for few robots, colour by group for many."""

from __future__ import annotations

import doctest

import robotarena.scenarios.report.styles as styles_module
from robotarena.scenarios.report.styles import (
    GROUP_PALETTE,
    MAX_GROUPS,
    PER_ROBOT_MAX,
    groups_of,
    robot_styles,
    styling,
)
from robotarena.world.render.style import DEFAULT_PALETTE

WAREHOUSE_COLORS = ["#e41a1c"] * 4 + ["#377eb8"] * 4 + ["#4daf4a"] * 4
WAREHOUSE_NAMES = [f"bot{i:02d}" for i in range(1, 13)]


def _rgb(color: str) -> tuple[int, int, int]:
    return (int(color[1:3], 16), int(color[3:5], 16), int(color[5:7], 16))


def test_robots_sharing_a_colour_get_their_own_shade_and_dash() -> None:
    styles = robot_styles(WAREHOUSE_NAMES, WAREHOUSE_COLORS)
    assert len({s.color for s in styles}) == 12  # every robot tells apart from the others
    for group in (styles[0:4], styles[4:8], styles[8:12]):
        assert len({s.dash for s in group}) == 4
    reds = [int(s.color[1:3], 16) for s in styles[:4]]
    assert reds == sorted(reds)  # darker to lighter, around the group's colour
    unique = robot_styles(["a", "b"], ["#e41a1c", "#377eb8"])
    assert [(s.color, s.dash) for s in unique] == [("#e41a1c", "-"), ("#377eb8", "-")]


def test_few_robots_are_drawn_one_by_one_in_their_own_colours() -> None:
    warehouse = styling(WAREHOUSE_NAMES, WAREHOUSE_COLORS)
    assert len(WAREHOUSE_NAMES) == PER_ROBOT_MAX and not warehouse.by_group
    assert [s.color for s in warehouse.styles] == [
        s.color for s in robot_styles(WAREHOUSE_NAMES, WAREHOUSE_COLORS)]
    assert [(g.title, g.robots) for g in warehouse.groups] == [
        ("bot01 to bot04 (4 robots)", (0, 1, 2, 3)), ("bot05 to bot08 (4 robots)", (4, 5, 6, 7)),
        ("bot09 to bot12 (4 robots)", (8, 9, 10, 11))]  # fmt: skip
    assert [s.group for s in warehouse.styles] == [0] * 4 + [1] * 4 + [2] * 4


def test_a_swarm_on_the_cycling_palette_is_coloured_by_group_with_shades() -> None:
    """Four scenario groups of palette colours (which repeat every 20 robots): each group
    gets one distinct colour, its members shades of it, none shared with another group."""
    counts = {"east": 60, "west": 60, "north": 40, "ring": 40}
    names = [f"{g}_{i:03d}" for g, n in counts.items() for i in range(n)]
    colors = [DEFAULT_PALETTE[i % len(DEFAULT_PALETTE)] for i in range(len(names))]
    swarm = styling(names, colors)
    assert swarm.by_group
    assert [(g.title, g.color) for g in swarm.groups] == [
        (f"{g} ({n} robots)", c) for (g, n), c in zip(counts.items(), GROUP_PALETTE,
                                                      strict=False)]  # fmt: skip
    shades = [{s.color for s in swarm.styles if s.group == k} for k in range(4)]
    assert all(len(s) > 20 for s in shades)  # robots of a group still tell apart in the table
    assert not set.intersection(*shades)
    for k, group in enumerate(swarm.groups):  # a shade keeps its group's hue: the order of
        base = _rgb(group.color)  # its channels (blended towards black or white)
        for color in shades[k]:
            rgb = _rgb(color)
            assert all((base[i] - base[j]) * (rgb[i] - rgb[j]) >= 0
                       for i in range(3) for j in range(3))


def test_groups_keep_their_own_colour_when_each_has_one() -> None:
    names = [f"red_{i}" for i in range(10)] + [f"blue_{i}" for i in range(10)]
    own = styling(names, ["#e41a1c"] * 10 + ["#377eb8"] * 10)
    assert [g.color for g in own.groups] == ["#e41a1c", "#377eb8"]
    assert own.styles[0].color != own.styles[9].color  # shades of the group's colour


def test_groups_by_colour_then_by_name_stem_then_all() -> None:
    assert [g for g, _ in groups_of(WAREHOUSE_NAMES, WAREHOUSE_COLORS)] == [
        "bot01 to bot04", "bot05 to bot08", "bot09 to bot12"]
    many = [f"#{i:06x}" for i in range(100)]  # more colours than groups: names decide
    stems = groups_of([f"g{i % 3}_{i}" for i in range(100)], many)
    assert [(g, len(m)) for g, m in stems] == [("g0", 34), ("g1", 33), ("g2", 33)]
    mixed = groups_of([f"robot{i}x" for i in range(100)], many)  # no stems: one group
    assert mixed == [("all robots", list(range(100)))]
    limit = [f"s{i}_{j}" for i in range(MAX_GROUPS + 1) for j in range(3)]
    assert len(groups_of(limit, [f"#{i:06x}" for i in range(len(limit))])) == 1


def test_doctests() -> None:
    result = doctest.testmod(styles_module)
    assert result.failed == 0 and result.attempted > 0

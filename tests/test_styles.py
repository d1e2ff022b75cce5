"""Plot styles of the report: one style per robot, small multiples per group."""

from __future__ import annotations

import doctest

import robotarena.scenarios.report.styles as styles_module
from robotarena.scenarios.report.styles import (
    MAX_DRAWN,
    MAX_PANELS,
    SINGLE_PANEL_MAX,
    panels,
    panels_note,
    robot_styles,
)

WAREHOUSE_COLORS = ["#e41a1c"] * 4 + ["#377eb8"] * 4 + ["#4daf4a"] * 4
WAREHOUSE_NAMES = [f"bot{i:02d}" for i in range(1, 13)]


def test_robots_sharing_a_colour_get_their_own_shade_and_dash() -> None:
    styles = robot_styles(WAREHOUSE_NAMES, WAREHOUSE_COLORS)
    assert len({s.color for s in styles}) == 12  # every robot tells apart from the others
    for group in (styles[0:4], styles[4:8], styles[8:12]):
        assert len({s.dash for s in group}) == 4
    reds = [int(s.color[1:3], 16) for s in styles[:4]]
    assert reds == sorted(reds)  # darker to lighter, around the group's colour
    unique = robot_styles(["a", "b"], ["#e41a1c", "#377eb8"])
    assert [(s.color, s.dash) for s in unique] == [("#e41a1c", "-"), ("#377eb8", "-")]


def test_panels_one_for_few_robots_one_per_group_for_many() -> None:
    few = panels(WAREHOUSE_NAMES[:SINGLE_PANEL_MAX], WAREHOUSE_COLORS[:SINGLE_PANEL_MAX])
    assert [(p.title, p.robots) for p in few] == [("", tuple(range(SINGLE_PANEL_MAX)))]
    warehouse = panels(WAREHOUSE_NAMES, WAREHOUSE_COLORS)
    assert [p.robots for p in warehouse] == [(0, 1, 2, 3), (4, 5, 6, 7), (8, 9, 10, 11)]
    assert warehouse[0].title == "bot01 to bot04 (4 robots)" and warehouse[0].legend
    palette = [f"#{(i % 20) * 12:02x}2040" for i in range(1000)]  # 20 colours cycling
    swarm = panels([f"swarm_{i:03d}" for i in range(1000)], palette)
    assert [(p.title, len(p.robots), p.total) for p in swarm] == [
        ("swarm (1000 robots)", MAX_DRAWN, 1000)]
    assert not swarm[0].legend
    assert panels_note([f"swarm_{i:03d}" for i in range(1000)], swarm) == \
        " (960 of 1000 robots not drawn)"  # fmt: skip
    names = [f"r{i}x" for i in range(100)]
    chunks = panels(names, [f"#{i:02x}0000" for i in range(100)])
    assert len(chunks) == MAX_PANELS and chunks[0].robots == tuple(range(SINGLE_PANEL_MAX))


def test_doctests() -> None:
    result = doctest.testmod(styles_module)
    assert result.failed == 0 and result.attempted > 0

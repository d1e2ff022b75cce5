"""An error common to many robots is said once, with the list of robots."""

from __future__ import annotations

import doctest
from collections.abc import Callable
from pathlib import Path

import pytest

import robotarena.scenarios.checking.robot_errors as robot_errors
from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.checking.robot_errors import check_all_stable, stability_groups
from robotarena.scenarios.compare.crosscheck import check_dts
from robotarena.scenarios.errors import ScenarioError, UserError
from robotarena.scenarios.loader import load_scenario

UNSTABLE = "makes the friction update unstable"


def test_an_unstable_dt_is_one_line_for_the_twelve_warehouse_robots() -> None:
    with pytest.raises(ScenarioError) as caught:
        load_scenario("warehouse", ["dt=0.02", "record.rate=10"])
    lines = [line for line in str(caught.value).splitlines() if UNSTABLE in line]
    assert len(lines) == 1
    assert "robots[0..11]: 12 robots ('bot01', 'bot02', " in lines[0]
    assert "... 'bot12'): beta*dt/Iz = 0.8*0.02/0.01125 = 1.422 >= 1" in lines[0]


def test_different_reasons_stay_apart_and_groups_count_their_members(
        write_scenario: Callable[..., Path]) -> None:
    path = write_scenario({
        "name": "mixed", "dt": 0.02, "duration": 1.0, "arena": {"size": [6.0, 6.0]},
        "record": {"rate": 10},
        "robots": [
            {"name": "light", "start": [0.5, 0.5, 0.0], "path": [[1.0, 1.0]], "mass": 0.5},
            {"name": "a", "start": [1.5, 0.5, 0.0], "path": [[1.0, 2.0]]},
            {"group": "swarm", "count": 20,
             "layout": {"type": "grid", "region": [[1.0, 3.0], [5.0, 5.0]]}},
            {"name": "b", "start": [2.5, 0.5, 0.0], "path": [[2.0, 2.0]]},
        ]})  # fmt: skip
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    lines = [line for line in str(caught.value).splitlines() if UNSTABLE in line]
    assert len(lines) == 2
    assert ": robots[0]: robot 'light': beta*dt/Iz = 0.8*0.02/0.005625" in lines[0]
    assert ": robots[1..3]: 22 robots ('a', 'swarm_000', " in lines[1]
    assert "... 'b'): beta*dt/Iz = 0.8*0.02/0.01125" in lines[1]


def test_compare_and_the_runtime_guard_name_every_robot_once() -> None:
    specs = [RobotSpec(1.0, 0.15, 0.8, 0.8, name=n) for n in ("west", "south", "east")]
    with pytest.raises(UserError) as caught:
        check_dts([1e-3, 0.05], specs, 1.0)
    text = str(caught.value)
    assert text.startswith("--dt 0.05: 3 robots ('west', 'south', 'east'): beta*dt/Iz")
    assert text.count(UNSTABLE) == 1
    heavy = RobotSpec(1.0, 10.0, 800.0, 0.8, name="slow")  # b dt / M = 1.6 at 2 ms
    groups = stability_groups([*specs, heavy], 2e-3)
    assert [members for members, _ in groups] == [[3]]
    with pytest.raises(ValueError, match=r"^robot 'slow': b\*dt/M = 800\*0.002/1 = 1.6"):
        check_all_stable([*specs, heavy], 2e-3)
    check_all_stable(specs, 1e-3)  # stable: nothing raised


def test_doctests() -> None:
    result = doctest.testmod(robot_errors)
    assert result.failed == 0 and result.attempted > 0

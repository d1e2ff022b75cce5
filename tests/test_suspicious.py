"""Warnings about legal but suspicious setups: each triggered, and each kept quiet."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from cli_support import run_cli

from robotarena.scenarios.loader import builtin_names, load_scenario, scenario_from_dict
from robotarena.scenarios.suspicious import scenario_warnings, warning_lines


def two(goal_a: list[float], goal_b: list[float], **changes: Any) -> dict[str, Any]:
    """Two robots (radius 0.15 m) in a 4 x 4 m arena driving to ``goal_a`` and ``goal_b``."""
    data: dict[str, Any] = {
        "name": "two", "duration": 10.0, "arena": {"size": [4.0, 4.0]},
        "robots": [{"name": "a", "start": [0.5, 1.0, 0.0], "path": [goal_a]},
                   {"name": "b", "start": [3.5, 1.0, 3.14], "path": [goal_b]}],
    }
    data.update(changes)
    return data


def messages(data: dict[str, Any]) -> list[str]:
    return [f"{w.path}: {w.message}" for w in scenario_warnings(scenario_from_dict(data))]


def test_a_shared_final_goal_names_both_robots() -> None:
    found = messages(two([2.0, 2.0], [2.1, 2.0]))
    assert len(found) == 1
    assert found[0].startswith("robots[1].path[-1]: robots 'a' and 'b' share a final goal")
    assert "0.1 m apart, less than the sum of radii 0.3 m" in found[0]
    # a robot diameter apart (plus a hair) both fit: no warning
    assert messages(two([2.0, 2.0], [2.301, 2.0])) == []


def test_a_goal_on_a_robot_that_holds_its_start() -> None:
    data = two([2.0, 2.0], [3.0, 3.0])
    data["robots"].append({"name": "c", "start": [2.0, 2.2, 0.0]})
    (found,) = messages(data)
    assert "robots 'a' and 'c' share a resting place ('c' has no path" in found
    assert found.startswith("robots[0].path[-1]: ")
    data["robots"][2]["start"] = [2.0, 2.4, 0.0]
    assert messages(data) == []


def test_group_members_sharing_goals_are_named_at_the_group() -> None:
    data = two([1.0, 3.0], [3.0, 3.0])
    data["robots"].append({"group": "g", "count": 2, "goals": {"type": "offset", "offset": [0, 0]},
                           "layout": {"type": "grid", "region": [[0.5, 2.0], [1.5, 2.4]]}})
    assert messages(data) == []  # offset 0: each member holds a distinct place
    data["robots"][0]["path"] = [[0.75, 2.2]]  # a's goal is where g_000 stands
    (found,) = messages(data)
    assert found.startswith("robots[2].goals: robots 'a' and 'g_000' share a final goal")
    data["robots"][2].pop("goals")  # now g_000 holds its start
    (found,) = messages(data)
    assert found.startswith("robots[0].path[-1]: robots 'a' and 'g_000' share a resting place")


def test_a_path_too_long_for_the_duration() -> None:
    # 3 m at motion.v_max 1.5 m/s takes at least 2 s (less the 0.01 m threshold)
    data = two([3.5, 1.0], [0.5, 1.0], duration=1.9)
    data["robots"][0]["start"] = [0.5, 1.5, 0.0]
    data["robots"][1]["start"] = [3.5, 1.5, 3.14]
    data["robots"][0]["path"] = [[2.0, 3.0], [3.5, 1.5]]  # 2 * 2.12 m
    (found,) = messages(data)
    assert found.startswith("duration: 1.9 s is too short for 2 robots ('a', 'b')")
    assert ("the farthest, 'a', has 4.243 m to drive at control.motion.v_max = 1.5 m/s, "
            "at least 2.822 s") in found
    assert messages({**data, "duration": 2.9}) == []


def test_duration_uses_the_mode_speed_and_skips_custom_controllers() -> None:
    data = two([2.0, 1.0], [3.4, 1.0], duration=5.0)  # a: 1.5 m, b: 0.1 m
    assert messages(data) == []  # trajectory mode: 1.5 m at 1.5 m/s
    data["defaults"] = {"control": {"mode": "speed_profile"}}  # v_max 0.2 m/s: 7.45 s
    (found,) = messages(data)
    assert "robot 'a' to reach" in found and "control.speed_profile.v_max = 0.2" in found
    data["defaults"] = {"control": {"mode": "custom", "controller": "a_name"}}
    assert messages(data) == []


def test_record_rate_above_the_control_rate() -> None:
    data = two([2.0, 1.0], [3.0, 1.0], control_dt=0.01, record={"rate": 200.0})
    (found,) = messages(data)
    assert found.startswith("record.rate: 200 Hz is above the control rate")
    assert messages({**data, "record": {"rate": 100.0}}) == []


def test_builtins_warn_only_where_deserved() -> None:
    found = {name: warning_lines(load_scenario(name)) for name in builtin_names()}
    # swarm is a benchmark: its 10 s run ends long before the robots reach their goals
    assert {name: len(lines) for name, lines in found.items() if lines} == {"swarm": 1}
    assert "duration: 10 s is too short for 1000 robots" in found["swarm"][0]


def test_validate_and_run_print_the_warnings(
    write_scenario: Callable[..., Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = write_scenario(two([2.0, 2.0], [2.0, 2.0], duration=0.02))
    code, out, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 0 and out.startswith("ok: two")
    lines = err.splitlines()
    assert len(lines) == 2 and all(line.startswith(f"warning: {path} ") for line in lines)
    assert "share a final goal" in lines[0] and "duration: 0.02 s is too short" in lines[1]
    code, out, err = run_cli(["run", str(path), "--out", str(tmp_path / "run"),
                              "--no-progress"], monkeypatch, capsys)
    assert code == 0, err
    assert err.splitlines()[:2] == lines and err.count("warning:") == 2

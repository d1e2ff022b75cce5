"""Limits on everything that could exhaust memory or time: stated in the message, in the
JSON Schema where they bound one field, and checked before the work they protect."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from cli_support import run_cli

from robotarena.scenarios import limits
from robotarena.scenarios.checking.checks import robot_count_problem
from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import load_scenario


def scenario(**changes: Any) -> dict[str, Any]:
    data: dict[str, Any] = {"name": "lim", "arena": {"size": [4.0, 4.0]},
                            "robots": [{"name": "a", "start": [1.0, 1.0, 0.0]}]}
    data.update(changes)
    return data


def group(name: str = "g", count: int = 4, **more: Any) -> dict[str, Any]:
    return {"group": name, "count": count,
            "layout": {"type": "grid", "region": [[0.5, 0.5], [3.5, 3.5]]}, **more}


def error(data: dict[str, Any]) -> str:
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    return str(info.value)


@pytest.mark.parametrize(("changes", "expected"), [
    ({"dt": 1e-300}, "<scenario>: dt: must be >= 1e-06, got 1e-300"),
    ({"dt": 0.5}, "<scenario>: dt: must be <= 0.1, got 0.5"),
    ({"duration": 1e6}, "<scenario>: duration: 1e+06 s at dt = 0.001 s is 1e+09 steps; allowed: "
                        "at most 10,000,000 steps (duration <= 10000 s at this dt)"),
    ({"render": {"fps": 1e9}}, "<scenario>: render.fps: must be <= 1000.0, got 1000000000.0"),
    ({"render": {"fps": 1e-300}}, "<scenario>: render.fps: must be >= 0.1, got 1e-300"),
    ({"render": {"size": [100_000, 100]}},
     "<scenario>: render.size[0]: must be <= 8192, got 100000"),
    ({"robots": [group(count=10**7)]},
     "<scenario>: robots: 10,000,000 robots (group members counted) is too many; allowed: at "
     "most 50,000 robots in one scenario"),
    ({"robots": [group(count=30_000), group("h", count=30_000)]},
     "<scenario>: robots: 60,000 robots (group members counted)"),
    ({"robots": [{"name": "a", "start": [1.0, 1.0, 0.0], "path": [[1.0, 1.0]] * 10_001}]},
     "<scenario>: robots[0].path: must have at most 10000 items, got 10001"),
    ({"arena": {"size": [4.0, 4.0], "obstacles": [{"type": "circle", "center": [3, 3],
                                                   "radius": 0.1}] * 10_001}},
     "<scenario>: arena.obstacles: must have at most 10000 items, got 10001"),
])
def test_limit_messages_name_the_limit(changes: dict[str, Any], expected: str) -> None:
    assert error(scenario(**changes)).startswith(expected)


def test_robots_are_counted_before_anything_is_validated() -> None:
    # 60,000 copies of one (invalid) entry: refused for their number, not their content
    message = error(scenario(robots=[{"name": "a", "start": "nowhere"}] * 60_000))
    assert message.splitlines() == [
        "<scenario>: robots: 60,000 robots (group members counted) is too many; allowed: at "
        "most 50,000 robots in one scenario"]


def test_the_largest_allowed_counts_pass_the_checks() -> None:
    entries = [group(count=25_000), group("h", count=25_000)]
    assert robot_count_problem(entries) is None
    assert robot_count_problem([*entries, {"name": "one"}]) is not None
    assert limits.steps_problem(600.0, 6e-5) is None  # 600 s simulated at dt = 60 us
    assert limits.frames_problem(600.0, 1000.0) is None
    assert limits.frame_size_problem((8192, 8192)) is None


@pytest.mark.parametrize(("name_length", "count", "ok"), [
    (60, 1000, True),    # g..g_999: 64 characters
    (60, 1001, False),   # g..g_1000: 65
    (59, 1001, True),    # g..g_1000: 64
    (61, 1, False),      # over the schema's bound, whatever the count
])
def test_group_names_leave_room_for_member_numbers(name_length: int, count: int,
                                                   ok: bool) -> None:
    name = "g" * name_length
    data = scenario(arena={"size": [400.0, 400.0]}, robots=[group(
        name, count, layout={"type": "grid", "region": [[1, 1], [399, 399]]},
        goals={"type": "offset", "offset": [0.5, 0.0]})])
    if ok:
        members = load_scenario(data).robots_resolved()
        assert max(len(r.name) for r in members) == 64
        return
    message = error(data)
    assert message.startswith("<scenario>: robots[0]")
    assert "group" in message and "'<group>_000" in message and "at most 64 characters" in message
    assert "robots[0].name" not in message and "robots[1000]" not in message


def test_schema_states_field_bounds_and_the_other_limits(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["schema"], monkeypatch, capsys)
    schema = json.loads(out)
    assert code == 0
    defs, props = schema["$defs"], schema["properties"]
    assert (props["dt"]["minimum"], props["dt"]["maximum"]) == (1e-6, 0.1)
    assert props["robots"]["maxItems"] == 50_000
    assert defs["GroupEntry"]["properties"]["count"]["maximum"] == 50_000
    assert defs["GroupEntry"]["properties"]["group"]["maxLength"] == 60
    assert defs["RenderConfig"]["properties"]["fps"]["maximum"] == 1000
    assert defs["RenderConfig"]["properties"]["size"]["prefixItems"][0]["maximum"] == 8192
    for text in ("64 MiB", "100 levels", "8,000,000 values", "10,000,000 steps",
                 "1,000,000 frames"):
        assert text in schema["description"]


def test_a_video_of_too_many_frames_is_refused_before_the_run(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    code, _, err = run_cli(["run", "seed_trajectory", "--out", str(out), "--video",
                            "--fps", "1000", "--duration", "2000"], monkeypatch, capsys)
    assert code == 2 and "2e+06 frames; allowed: at most 1,000,000 frames" in err
    assert not out.exists()
    code, _, err = run_cli(["run", "seed_trajectory", "--out", str(out), "--fps", "1e9"],
                           monkeypatch, capsys)
    assert code == 2 and "--fps 1000000000.0 is not allowed" in err and "0.1 to 1000" in err
    assert not out.exists()

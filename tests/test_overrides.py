"""``--set key=value`` overrides: key syntax, YAML values, unknown keys, validated like files."""

from __future__ import annotations

import copy
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from cli_support import run_cli

from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import check_override_key, load_scenario, read_raw
from robotarena.scenarios.overrides import (
    apply_overrides,
    parse_key,
    parse_override,
)

Writer = Callable[..., Path]

RAW: dict[str, Any] = {
    "name": "small",
    "arena": {"size": [4.0, 4.0], "obstacles": [{"type": "circle", "center": [2, 2],
                                                 "radius": 0.3}]},
    "robots": [
        {"name": "a", "start": [0.5, 0.5, 0.0], "path": [[3.5, 0.5]]},
        {"group": "g", "count": 3, "layout": {"type": "grid", "region": [[0.2, 3.0], [3.8, 3.8]]}},
    ],
}


@pytest.mark.parametrize(("key", "parts"), [
    ("control_dt", ["control_dt"]),
    ("defaults.mass", ["defaults", "mass"]),
    ("robots[0].path", ["robots", 0, "path"]),
    ("robots[12].control.polar.kp_linear", ["robots", 12, "control", "polar", "kp_linear"]),
    ("arena.size[1]", ["arena", "size", 1]),
    (" dt ", ["dt"]),
])
def test_parse_key(key: str, parts: list[Any]) -> None:
    assert parse_key(key) == parts


@pytest.mark.parametrize("key", ["", ".mass", "defaults..mass", "robots[x]", "robots[0]name",
                                 "[0].path", "defaults.mass!", "robots[-1]"])
def test_bad_key_syntax(key: str) -> None:
    with pytest.raises(ValueError, match="key"):
        parse_key(key)


def test_values_are_yaml() -> None:
    assert parse_override("robots[0].path=[[1,1]]") == (["robots", 0, "path"], [[1, 1]])
    assert parse_override("defaults.mass=2") == (["defaults", "mass"], 2)
    assert parse_override("dt=1e-3") == (["dt"], 0.001)  # a float, as in YAML 1.2
    assert parse_override("control_dt=null") == (["control_dt"], None)
    assert parse_override("name=a=b") == (["name"], "a=b")
    assert parse_override("defaults.control={mode: speed_profile}")[1] == {
        "mode": "speed_profile"}


@pytest.mark.parametrize(("text", "expected"), [
    ("defaults.mass", "has no '='"),
    ("robots[0].path=[[1,1]", "not valid YAML"),
    ("=3", "bad key"),
])
def test_bad_override_syntax(text: str, expected: str) -> None:
    with pytest.raises(ValueError, match=expected):
        parse_override(text)
    with pytest.raises(ScenarioError, match=expected):
        apply_overrides(RAW, [text])


def test_apply_overrides_copies_and_creates_missing_mappings() -> None:
    before = copy.deepcopy(RAW)
    out = apply_overrides(RAW, ["defaults.control.polar.kp_linear=1.5", "robots[0].path=[[1,1]]",
                                "arena.size[0]=6", "robots[1].count=4", "duration=3"])
    assert before == RAW
    assert out["defaults"] == {"control": {"polar": {"kp_linear": 1.5}}}
    assert out["robots"][0]["path"] == [[1, 1]] and out["robots"][1]["count"] == 4
    assert out["arena"]["size"] == [6, 4.0] and out["duration"] == 3


def test_apply_overrides_copies_only_what_it_changes() -> None:
    shared = {"polar": {"kp_linear": 2.0}}
    raw = copy.deepcopy(RAW)
    raw["robots"][0]["control"] = shared
    raw["robots"].append({"name": "b", "start": [1.0, 1.0, 0.0], "control": shared})
    before = copy.deepcopy(raw)
    out = apply_overrides(raw, ["robots[0].control.polar.kp_linear=1.5", "robots[0].mass=2"])
    assert raw == before and shared == {"polar": {"kp_linear": 2.0}}
    assert out["robots"][0]["control"] == {"polar": {"kp_linear": 1.5}}
    assert out["robots"][0]["mass"] == 2
    assert out["robots"][2]["control"] == {"polar": {"kp_linear": 2.0}}  # the alias's other use
    assert out["robots"][1] is raw["robots"][1] and out["arena"] is raw["arena"]  # not copied


def test_overrides_apply_in_order() -> None:
    out = apply_overrides(RAW, ["defaults={mass: 2}", "defaults.radius=0.2", "defaults.mass=3"])
    assert out["defaults"] == {"mass": 3, "radius": 0.2}


@pytest.mark.parametrize(("text", "expected"), [
    ("defaults.mas=2", ["unknown key 'mas' in defaults", "did you mean 'mass'?"]),
    ("robots[0].control.polar.kp_linaer=1",
     ["robots[0].control.polar", "did you mean 'kp_linear'?"]),
    ("robots[1].name=x", ["unknown key 'name' in robots[1]", "count, layout"]),
    ("robots[0].count=3", ["unknown key 'count' in robots[0]"]),
    ("arena.obstacles[0].size=[1,1]", ["unknown key 'size' in arena.obstacles[0]", "radius"]),
    ("robots[5].mass=2", ["index [5] is out of range", "robots has 2 entries"]),
    ("arena.size[2]=1", ["index [2] is out of range", "2 items"]),
    ("dt.x=1", ["dt is a single value", "no key 'x'"]),
    ("name[0]=x", ["name is a single value, not a list"]),
    ("durration=1", ["did you mean 'duration'?"]),
])
def test_unknown_key_paths(text: str, expected: list[str]) -> None:
    with pytest.raises(ScenarioError) as info:
        apply_overrides(RAW, [text], label="s.yaml")
    message = str(info.value)
    assert message.startswith(f"s.yaml: --set {text}: ")
    for part in expected:
        assert part in message


def test_override_values_are_validated_like_the_file(
        write_scenario: Writer, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    path = write_scenario(RAW)
    scenario = load_scenario(path, ["defaults.mass=2", "robots[0].path=[[1, 1], [3, 1]]"])
    robots = scenario.robots_resolved()
    assert [r.mass for r in robots] == [2.0] * 4 and robots[0].path == [(1.0, 1.0), (3.0, 1.0)]
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, ["robots[0].control.polar.kp_linear=-1"])
    assert str(info.value) == (
        f"{path}: robots[0].control.polar.kp_linear: must be >= 0.0, got -1 "
        "(from the override robots[0].control.polar.kp_linear=-1)"
    )
    code, _, err = run_cli(["validate", str(path), "--set", "defaults.mass=-2"],
                           monkeypatch, capsys)
    assert code == 2 and err.rstrip().endswith("(from --set defaults.mass=-2)")
    with pytest.raises(ScenarioError, match=r"robots\[0\]\.path\[0\]: waypoint .* outside"):
        load_scenario(path, ["robots[0].path=[[9, 9]]"])
    with pytest.raises(ScenarioError, match=r"defaults.mass: must be a number, got 'heavy'"):
        load_scenario(path, ["defaults.mass=heavy"])


def test_check_override_key(write_scenario: Writer) -> None:
    path = write_scenario(RAW)
    check_override_key(path, "defaults.control.motion.v_max")
    check_override_key(path, "robots[1].layout.region")
    check_override_key("crossing", "robots[3].path")
    with pytest.raises(ScenarioError, match="did you mean 'linear_friction'"):
        check_override_key(path, "defaults.linear_fricton")
    with pytest.raises(ScenarioError, match="out of range"):
        check_override_key("crossing", "robots[4].path")
    with pytest.raises(ScenarioError, match="bad key"):
        check_override_key(path, "robots[0")


def test_override_sequence_must_not_be_a_string() -> None:
    with pytest.raises(TypeError, match="sequence"):
        apply_overrides(RAW, "defaults.mass=2")  # type: ignore[arg-type]


def test_read_raw_of_a_builtin_is_a_mapping() -> None:
    raw, label = read_raw("crossing")
    assert raw["name"] == "crossing" and label.endswith("crossing.yaml")

"""The resolved scenario's YAML: the fast writer's text equals PyYAML's, byte for byte."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotarena.scenarios.loader import builtin_names, load_scenario
from robotarena.scenarios.text.writer import dump_scenario, dump_yaml


@pytest.mark.parametrize("name", builtin_names())
def test_builtins_are_written_as_pyyaml_writes_them(name: str) -> None:
    data = load_scenario(name).resolved_dict()
    data["robots"] = data["robots"][:40]  # the swarm's 1000 are alike; PyYAML takes 3 s
    assert dump_scenario(data) == dump_yaml(data)


def _entry(name: str, **more: Any) -> dict[str, Any]:
    return {"name": name, "start": [1.0, 2.5, -0.5], "path": [[1.0, 1.0]], "color": "#1f77b4",
            "mass": 1.0, "max_force": None, **more,
            "control": {"mode": "trajectory", "polar": {"kp_linear": 0.5, "v_max": 2.0}}}


ODD = [
    _entry("2024-01-01"), _entry("yes"), _entry("Off"), _entry("1.5"), _entry("null"),
    _entry("0x1F"), _entry("1e3"), _entry("1_000"), _entry("a.b-c_d"), _entry("NaN"),
    _entry("r", start=[1, 2, 0]), _entry("r", path=[]), _entry("r", mass=1e16),
    _entry("r", mass=1e-05), _entry("r", mass=-0.0), _entry("r", mass=123456789.123456789),
    _entry("r", grip=True),
    _entry("r", path=[[1.2345678901234567, 2.2345678901234567]] * 6),  # wraps at 120
    _entry("r", color="#ABCDEF", params={"a": [1, 2], "b": {"c": "d e"}}),
    _entry("has space"), _entry("line\nbreak"), _entry("x" * 200), _entry("é"),
    _entry("r", label="'quoted'"), {"name": "r", "deep": [[1, [2]]]}, {"#": 1}, {},
    _entry("r", path=[["a", "b"]]), _entry("r", start=[float("inf"), 0.0, 0.0]),
]


@pytest.mark.parametrize("entry", ODD)
def test_entries_that_need_quoting_or_wrapping_match(entry: dict[str, Any]) -> None:
    data = {"name": "odd", "robots": [entry, _entry("plain")], "render": {"fps": 30.0}}
    assert dump_scenario(data) == dump_yaml(data)


names = st.from_regex(r"\A[A-Za-z0-9][A-Za-z0-9_.\-]{0,20}\Z")
numbers = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.integers(-10**6, 10**6))
points = st.lists(st.lists(numbers, min_size=2, max_size=2), max_size=8)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.fixed_dictionaries({
    "name": names, "start": st.lists(numbers, min_size=3, max_size=3), "path": points,
    "color": st.sampled_from(["#1f77b4", "#FF00aa"]), "mass": numbers,
    "max_force": st.one_of(st.none(), numbers), "control": st.fixed_dictionaries(
        {"mode": names, "gains": st.dictionaries(names, numbers, max_size=4)})}),
    min_size=1, max_size=4))
def test_random_entries_match(robots: list[dict[str, Any]]) -> None:
    data = {"name": "random", "dt": 0.001, "robots": robots, "record": {"rate": 10.0}}
    assert dump_scenario(data) == dump_yaml(data)


@pytest.mark.parametrize("name", ["crossing", "swarm", "warehouse_lidar", "swap_avoid"])
def test_to_yaml_with_shared_blocks_is_the_plain_dump(name: str) -> None:
    # to_yaml lets a group's robots share their control and sensors data (and the writer
    # finds a shared mapping by its id): the text must be that of unshared data
    scenario = load_scenario(name)
    assert scenario.to_yaml() == dump_scenario(scenario.resolved_dict())


def test_groups_with_different_control_keep_their_own_blocks() -> None:
    group = {"layout": {"type": "grid", "region": [[1.0, 1.0], [5.0, 5.0]]},
             "goals": {"type": "mirror", "axis": "x"}}
    scenario = load_scenario({
        "name": "two", "arena": {"size": [12.0, 6.0]},
        "robots": [
            {"group": "a", "count": 4, **group, "control": {"polar": {"kp_linear": 1.0}}},
            {"name": "solo", "start": [9.0, 5.0, 0.0], "path": [[10.0, 5.0]]},
            {"group": "b", "count": 4, **group, "layout": {"type": "grid",
                                                          "region": [[1.0, 5.2], [5.0, 5.8]]},
             "control": {"polar": {"kp_linear": 3.0}}, "sensors": {"neighbours": {"k": 2}}},
        ],
    })
    text = scenario.to_yaml()
    assert text == dump_scenario(scenario.resolved_dict())
    assert load_scenario(_written(text)) == scenario


def _written(text: str) -> dict[str, Any]:
    from robotarena.scenarios.text.reader import parse_yaml

    data = parse_yaml(text)
    assert isinstance(data, dict)
    return data

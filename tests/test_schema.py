"""The scenario schema: defaults and deep merge, error messages, physical checks, groups,
the resolved YAML round trip and the built-in scenarios."""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import (
    builtin_names,
    builtin_path,
    load_scenario,
    scenario_from_dict,
)
from robotarena.scenarios.parts.groups import grid_shape, member_names
from robotarena.scenarios.schema import Scenario

Writer = Callable[..., Path]

EXPECTED_BUILTINS = {
    "seed_trajectory": 1,
    "seed_path": 1,
    "seed_speed_profile": 1,
    "crossing": 4,
    "swap_circle": 8,
    "corridor": 8,
    "warehouse": 12,
    "warehouse_lidar": 6,
    "swarm": 1000,
    "pileup": 6,
    "swap_avoid": 10,
    "orca_circle": 16,
    "seed_path_pursuit": 1,
    "maze": 3,
    "rendezvous": 8,
}


def base(**changes: Any) -> dict[str, Any]:
    """A small valid scenario: a 4 x 4 m arena, three robots."""
    data: dict[str, Any] = {
        "name": "small",
        "arena": {"size": [4.0, 4.0]},
        "robots": [
            {"name": "a", "start": [0.5, 0.5, 0.0], "path": [[3.5, 0.5]]},
            {"name": "b", "start": [0.5, 2.0, 0.0], "path": [[3.5, 2.0]]},
            {"name": "c", "start": [0.5, 3.5, 0.0]},
        ],
    }
    data.update(changes)
    return data


def errors_of(data: dict[str, Any], write: Writer) -> str:
    path = write(data)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    for line in message.splitlines():
        assert line.startswith(str(path)), line  # every problem names the file
    return message


# ---------------------------------------------------------------- defaults and merging


def test_defaults_are_the_slides_values() -> None:
    robot = scenario_from_dict(base()).robots_resolved()[0]
    assert (robot.mass, robot.radius, robot.linear_friction, robot.angular_friction) == (
        1.0, 0.15, 0.8, 0.8,
    )
    assert math.isinf(robot.max_force) and math.isinf(robot.max_torque)
    c = robot.control
    assert c.mode == "trajectory"
    assert (c.linear_speed.kp, c.linear_speed.ki, c.linear_speed.saturation) == (10, 3.5, 5)
    assert (c.angular_speed.kp, c.angular_speed.ki, c.angular_speed.saturation) == (6, 10, 4)
    assert (c.polar.kp_linear, c.polar.v_max, c.polar.kp_heading, c.polar.w_max) == (
        0.5, 2.0, 2.0, 2.0,
    )
    assert (c.motion.v_max, c.motion.accel, c.motion.decel, c.motion.threshold) == (
        1.5, 2.0, 2.0, 0.01,
    )


def test_partial_control_is_deep_merged_over_defaults() -> None:
    data = base(defaults={"mass": 2.0, "control": {"polar": {"kp_linear": 1.0},
                                                    "angular_speed": {"kp": 3.0}}})
    data["robots"][1]["control"] = {"polar": {"w_max": 3.0}, "mode": "speed_profile"}
    data["robots"][2]["mass"] = 4.0
    a, b, c = scenario_from_dict(data).robots_resolved()
    assert a.control.polar.kp_linear == 1.0 and a.control.polar.w_max == 2.0
    assert b.control.polar.kp_linear == 1.0 and b.control.polar.w_max == 3.0
    assert b.control.polar.kp_heading == 2.0 and b.control.mode == "speed_profile"
    # a partial defaults block keeps the angular loop's own defaults, not the linear ones
    assert (a.control.angular_speed.kp, a.control.angular_speed.ki) == (3.0, 10.0)
    assert a.control.angular_speed.saturation == 4.0
    assert (a.mass, b.mass, c.mass) == (2.0, 2.0, 4.0)


def test_null_limit_overrides_a_default_but_null_mass_is_rejected(write_scenario: Writer) -> None:
    data = base(defaults={"max_force": 5.0})
    data["robots"][0]["max_force"] = None
    a, b, _ = scenario_from_dict(data).robots_resolved()
    assert math.isinf(a.max_force) and b.max_force == 5.0
    data["robots"][0]["mass"] = None
    assert "robots[0].mass: null is not allowed" in errors_of(data, write_scenario)


def test_spec_builds_a_robot_spec() -> None:
    robot = scenario_from_dict(base(defaults={"max_torque": 0.5})).robots_resolved()[1]
    spec = robot.spec()
    assert (spec.name, spec.mass, spec.radius, spec.max_torque) == ("b", 1.0, 0.15, 0.5)
    assert spec.moment == pytest.approx(robot.moment)


def test_control_every() -> None:
    s = scenario_from_dict(base(dt=0.001, control_dt=0.005))
    assert s.control_every == 5 and s.control_period == 0.005
    assert scenario_from_dict(base()).control_every == 1


# ---------------------------------------------------------------- schema errors


def _set(data: dict[str, Any], path: list[Any], value: Any) -> dict[str, Any]:
    data = copy.deepcopy(data)
    node = data
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    return data


SCHEMA_ERRORS = [
    (["duraton"], 5, ["duraton", "unknown key", "did you mean 'duration'?"]),
    (["robots", 2, "control"], {"polar": {"kp_linaer": 1}},
     ["robots[2].control.polar.kp_linaer", "did you mean 'kp_linear'?"]),
    (["robots", 2, "control"], {"polar": {"kp_linear": -1.0}},
     ["robots[2].control.polar.kp_linear", "must be >= 0", "got -1.0"]),
    (["robots", 0, "colour"], "#ff0000", ["robots[0].colour", "did you mean 'color'?"]),
    (["defaults"], {"mass": 0.0}, ["defaults.mass", "must be > 0", "got 0.0"]),
    (["defaults"], {"radius": -0.1}, ["defaults.radius", "must be > 0"]),
    (["defaults"], {"linear_friction": -0.5}, ["defaults.linear_friction", "must be >= 0"]),
    (["defaults"], {"grip": float("nan")}, ["defaults.grip", "finite number", "nan"]),
    (["dt"], float("inf"), ["dt", "finite number"]),
    (["dt"], 0.0, ["dt: must be >= 1e-06", "got 0.0"]),
    (["duration"], "10", ["duration", "must be a number", "'10'"]),
    (["duration"], True, ["duration", "must be a number"]),
    (["seed"], 1.5, ["seed", "must be an integer"]),
    (["seed"], -1, ["seed", "must be >= 0"]),
    (["record"], {"rate": 0}, ["record.rate", "must be > 0"]),
    (["render"], {"fps": -30}, ["render.fps", "must be >= 0.1"]),
    (["render"], {"background": "white"}, ["render.background", "#rrggbb", "'white'"]),
    (["robots", 1, "start"], [1.0, 1.0], ["robots[1].start", "exactly 3 items", "got 2"]),
    (["robots", 1, "path"], [[1.0, 1.0, 1.0]], ["robots[1].path[0]", "exactly 2 items"]),
    (["robots", 1, "name"], "has space", ["robots[1].name", "letters, digits"]),
    (["robots", 1], {"start": [1.0, 1.0, 0.0]},
     ["robots[1].name", "required key is missing", "group entry needs"]),
    (["robots"], [], ["robots", "at least 1"]),
    (["robots", 0, "control"], {"mode": "trajectroy"},
     ["robots[0].control.mode", "trajectory, speed_profile", "did you mean 'trajectory'?"]),
    (["arena"], {"size": [4, 4], "obstacles": [{"type": "boxx", "center": [1, 1]}]},
     ["arena.obstacles[0].type", "'boxx'", "did you mean 'box'?", "circle, polygon, segment"]),
    (["arena"], {"size": [4, 4], "obstacles": [{"center": [1, 1], "radius": 1}]},
     ["arena.obstacles[0].type", "needs a 'type' key"]),
    (["arena"], {"size": [4, 4], "obstacles": [{"type": "circle", "center": [1, 1],
                                                 "radius": 0.2, "size": 1}]},
     ["arena.obstacles[0].size", "unknown key", "center, radius"]),
    (["arena"], {"size": [4, 0]}, ["arena.size[1]", "must be > 0"]),
    (["arena"], {"size": [4, 4], "obstacles": [{"type": "polygon", "points": [
        [1, 1], [3, 1], [2, 1.5], [3, 3], [1, 3]]}]}, ["arena.obstacles[0]", "convex"]),
    (["arena"], {"size": [4, 4], "obstacles": [{"type": "polygon", "points": [
        [1, 1], [2, 2], [3, 3]]}]}, ["arena.obstacles[0]", "no area"]),
    (["arena"], {"size": [4, 4], "obstacles": [{"type": "segment", "a": [1, 1], "b": [1, 1]}]},
     ["arena.obstacles[0]", "must differ"]),
    (["robots", 2], {"group": "g", "count": 0, "layout": {"type": "grid",
                                                        "region": [[1, 3], [3, 3.9]]}},
     ["robots[2].count", "must be >= 1"]),
    (["robots", 2], {"group": "g", "count": 2, "layout": {"type": "grid",
                                                        "region": [[3, 3], [1, 3.9]]}},
     ["robots[2].layout", "x1 > x0"]),
    (["robots", 2], {"group": "g", "count": 2, "layout": {"type": "hex"}},
     ["robots[2].layout.type", "'hex'", "grid, circle"]),
    (["robots", 2], {"group": "g", "count": 2, "layout": {"type": "grid",
                                                        "region": [[1, 3], [3, 3.9]]},
                     "goals": {"type": "mirror", "axis": "z"}},
     ["robots[2].goals.axis", "x, y, both"]),
    (["robots", 2], {"group": "g", "count": 2, "name": "x", "layout": {
        "type": "grid", "region": [[1, 3], [3, 3.9]]}}, ["robots[2].name", "unknown key"]),
]


@pytest.mark.parametrize(("path", "value", "expected"), SCHEMA_ERRORS)
def test_schema_error_names_path_value_and_allowed(
    write_scenario: Writer, path: list[Any], value: Any, expected: list[str]
) -> None:
    message = errors_of(_set(base(), path, value), write_scenario)
    for text in expected:
        assert text in message


def test_several_problems_are_reported_at_once(write_scenario: Writer) -> None:
    data = base(dt=-1.0, duraton=3)
    data["robots"][0]["mass"] = -2.0
    message = errors_of(data, write_scenario)
    assert len(message.splitlines()) == 3
    assert "dt: must be >= 1e-06" in message and "robots[0].mass" in message


# ---------------------------------------------------------------- physical checks


PHYSICAL_ERRORS = [
    (["robots", 0, "linear_friction"], 1200.0,
     ["robots[0]", "robot 'a'", "b*dt/M = 1200*0.001/1 = 1.2 >= 1", "unstable"]),
    (["robots", 1, "angular_friction"], 200.0,
     ["robots[1]", "robot 'b'", "beta*dt/Iz", "unstable"]),
    (["control_dt"], 0.0025, ["control_dt", "integer multiple of dt = 0.001"]),
    (["robots", 1, "start"], [3.9, 2.0, 0.0],
     ["robots[1].start", "robot 'b'", "(3.9, 2)", "not fully inside", "x <= 3.85"]),
    (["robots", 1, "start"], [0.6, 0.6, 0.0],
     ["robots[1].start", "'a' at (0.5, 0.5)", "'b' at (0.6, 0.6)", "overlap"]),
    (["robots", 0, "path"], [[1.0, 1.0], [4.5, 1.0]],
     ["robots[0].path[1]", "(4.5, 1)", "outside the 4 x 4 m arena"]),
    (["robots", 1, "name"], "a", ["robots[1].name", "'a' is already used by robots[0].name"]),
    (["robots", 1, "name"], "wall", ["robots[1].name", "'wall' is reserved"]),
    (["record"], {"rate": 5000.0}, ["record.rate", "faster than the simulation step"]),
    (["robots", 0, "radius"], 5.0,
     ["robots[0].start", "radius 5 m (diameter 10 m) does not fit", "allowed: radius <= 2 m"]),
    (["robots", 0, "radius"], 1e-200, ["robots[0]", "Iz = M r^2/2", "is 0 in floating point"]),
    (["robots", 0, "mass"], 5e-324, ["robots[0]", "Iz = M r^2/2", "is 0 in floating point"]),
]


@pytest.mark.parametrize(("path", "value", "expected"), PHYSICAL_ERRORS)
def test_physical_check(write_scenario: Writer, path: list[Any], value: Any,
                        expected: list[str]) -> None:
    message = errors_of(_set(base(), path, value), write_scenario)
    for text in expected:
        assert text in message


OBSTACLES = {
    "box": {"type": "box", "center": [2.0, 2.0], "size": [1.0, 1.0], "angle": math.pi / 4},
    "circle": {"type": "circle", "center": [2.0, 2.0], "radius": 0.6},
    "polygon": {"type": "polygon", "points": [[1.5, 1.5], [2.65, 2.0], [1.5, 2.5]]},
    "segment": {"type": "segment", "a": [2.0, 1.0], "b": [2.0, 3.0], "radius": 0.56},
}


@pytest.mark.parametrize("kind", sorted(OBSTACLES))
def test_start_and_waypoint_on_an_obstacle_are_rejected(write_scenario: Writer, kind: str) -> None:
    # (2.7, 2.0) with r = 0.15 reaches x = 2.55: inside the 45-degree box's corner (2.707),
    # the circle (2.6), the polygon's tip (2.65) and the thick segment (2.56)
    data = base(arena={"size": [4.0, 4.0], "obstacles": [OBSTACLES[kind]]})
    data["robots"][1]["start"] = [2.7, 2.0, 0.0]
    data["robots"][0]["path"] = [[2.7, 2.0]]
    message = errors_of(data, write_scenario)
    assert f"robots[1].start: robot 'b' at (2.7, 2) with radius 0.15 overlaps " \
           f"arena.obstacles[0] ({kind})" in message
    assert "robots[0].path[0]" in message and "cannot be reached" in message
    data["robots"][1]["start"] = [2.9, 2.0, 0.0]  # clear of every shape
    data["robots"][0]["path"] = [[2.9, 3.0]]
    assert scenario_from_dict(data).robots_resolved()[1].start == (2.9, 2.0, 0.0)


def test_rotation_of_a_box_matters() -> None:
    data = base(arena={"size": [4.0, 4.0], "obstacles": [dict(OBSTACLES["box"], angle=0.0)]})
    data["robots"][1]["start"] = [2.7, 2.0, 0.0]  # 0.2 m from the unrotated edge
    assert scenario_from_dict(data).robots_resolved()[1].name == "b"


def test_touching_a_wall_is_allowed() -> None:
    data = base()
    data["robots"][0]["start"] = [0.15, 0.15, 0.0]
    assert scenario_from_dict(data).robots_resolved()[0].start[:2] == (0.15, 0.15)


# ---------------------------------------------------------------- groups


def group(**fields: Any) -> dict[str, Any]:
    return {"name": "g", "arena": {"size": [10.0, 10.0]}, "robots": [{"group": "g", **fields}]}


@pytest.mark.parametrize(("count", "width", "height", "shape"), [
    (1, 1.0, 1.0, (1, 1)), (9, 1.0, 1.0, (3, 3)), (10, 1.0, 1.0, (4, 3)),
    (1000, 1.0, 1.0, (32, 32)), (4, 1.6, 0.2, (1, 4)), (6, 1.0, 2.0, (3, 2)),
])
def test_grid_shape(count: int, width: float, height: float, shape: tuple[int, int]) -> None:
    rows, cols = grid_shape(count, width, height)
    assert (rows, cols) == shape and rows * cols >= count > (rows - 1) * cols


def test_grid_layout_fills_its_region_with_named_robots() -> None:
    region = [[1.0, 2.0], [7.0, 8.0]]
    robots = scenario_from_dict(group(count=10, layout={"type": "grid", "region": region},
                                      goals={"type": "mirror", "axis": "x"})).robots_resolved()
    assert [r.name for r in robots] == [f"g_{i:03d}" for i in range(10)]
    xy = np.array([r.start[:2] for r in robots])
    assert np.all((xy >= [1.0, 2.0]) & (xy <= [7.0, 8.0]))
    assert len({tuple(p) for p in xy}) == 10
    assert np.allclose(xy[0], [2.0, 2.75])  # first cell centre: 3 cols x 4 rows of 2 x 1.5 m
    for r in robots:  # mirror in x, facing the goal
        (gx, gy), = r.path
        assert (gx, gy) == pytest.approx((10.0 - r.start[0], r.start[1]))
        assert r.start[2] == pytest.approx(0.0 if gx > r.start[0] else -math.pi)
    assert len({r.color for r in robots}) == 10  # automatic colours


@pytest.mark.parametrize(("axis", "expect"), [("y", (3.0, 8.0)), ("both", (7.0, 8.0))])
def test_mirror_axes(axis: str, expect: tuple[float, float]) -> None:
    robots = scenario_from_dict(group(count=1, layout={"type": "grid", "region": [[2, 1], [4, 3]]},
                                      goals={"type": "mirror", "axis": axis})).robots_resolved()
    assert robots[0].path == [pytest.approx(expect)]


def test_circle_layout_antipodal_goals_face_the_centre() -> None:
    robots = scenario_from_dict(group(
        count=8, color="#123456", mass=2.0,
        layout={"type": "circle", "center": [5.0, 5.0], "radius": 3.0, "start_angle": 0.1},
        goals={"type": "antipodal"})).robots_resolved()
    assert len(robots) == 8
    for i, r in enumerate(robots):
        x, y, theta = r.start
        assert math.hypot(x - 5.0, y - 5.0) == pytest.approx(3.0)
        assert math.atan2(y - 5.0, x - 5.0) == pytest.approx(
            math.remainder(0.1 + i * math.pi / 4, 2 * math.pi))
        assert (math.cos(theta), math.sin(theta)) == pytest.approx(((5 - x) / 3, (5 - y) / 3))
        assert r.path == [pytest.approx((10.0 - x, 10.0 - y))]
        assert (r.color, r.mass) == ("#123456", 2.0)


def test_antipodal_via_angle_adds_a_rotated_waypoint() -> None:
    robots = scenario_from_dict(group(
        count=4, layout={"type": "circle", "center": [5.0, 5.0], "radius": 2.0},
        goals={"type": "antipodal", "via_angle": math.pi / 2})).robots_resolved()
    via, goal = robots[0].path
    assert via == pytest.approx((5.0, 7.0)) and goal == pytest.approx((3.0, 5.0))


def test_random_goals_are_seeded_spaced_and_inside_their_region() -> None:
    def goals(seed: int) -> np.ndarray:
        data = group(count=20, layout={"type": "grid", "region": [[1, 1], [4, 4]]},
                     goals={"type": "random", "region": [[5, 5], [9, 9]]})
        robots = scenario_from_dict({**data, "seed": seed}).robots_resolved()
        return np.array([r.path[0] for r in robots])

    first = goals(3)
    assert np.array_equal(first, goals(3)) and not np.array_equal(first, goals(4))
    assert np.all((first >= 5.0) & (first <= 9.0))
    d = np.hypot(*(first[:, None, :] - first[None, :, :]).transpose(2, 0, 1))
    assert d[~np.eye(20, dtype=bool)].min() >= 0.3


def test_random_goal_region_too_small(write_scenario: Writer) -> None:
    data = group(count=5, layout={"type": "grid", "region": [[1, 1], [4, 4]]},
                 goals={"type": "random", "region": [[5, 5], [5.1, 5.1]]})
    assert "robots[0].goals: goals.region" in errors_of(data, write_scenario)


def test_offset_goals_keep_order_and_no_goals_hold_pose() -> None:
    data = group(count=3, layout={"type": "grid", "region": [[1, 1], [4, 2]], "heading": 0.5},
                 goals={"type": "offset", "offset": [5.0, 1.0]})
    robots = scenario_from_dict(data).robots_resolved()
    assert [r.path[0][0] - r.start[0] for r in robots] == pytest.approx([5.0] * 3)
    assert all(r.start[2] == 0.5 for r in robots)
    del data["robots"][0]["goals"]
    data["robots"].append({"name": "mover", "start": [5.0, 3.5, 0.0], "path": [[6.0, 3.5]]})
    held = scenario_from_dict(data).robots_resolved()[:3]
    assert all(r.path == [] for r in held)
    del data["robots"][-1]  # every robot parked: nothing to do
    with pytest.raises(ScenarioError, match="no robot has anything to do"):
        scenario_from_dict(data)


def test_member_names_widen_past_1000() -> None:
    assert member_names("s", 1000)[-1] == "s_999"
    assert member_names("s", 1001)[-1] == "s_1000" and member_names("s", 1001)[0] == "s_0000"


def test_group_members_overlapping_are_reported(write_scenario: Writer) -> None:
    data = group(count=4, layout={"type": "grid", "region": [[1, 1], [1.4, 1.4]]})
    assert "overlap at the start" in errors_of(data, write_scenario)


# ---------------------------------------------------------------- round trip and built-ins


def test_to_yaml_round_trip(tmp_path: Path) -> None:
    data = base(defaults={"mass": 1.5, "control": {"polar": {"kp_linear": 1.0}}}, seed=7,
                arena={"size": [10.0, 10.0], "obstacles": [OBSTACLES["circle"]]})
    data["robots"][0]["control"] = {"motion": {"v_max": 0.5}}
    data["robots"].append({"group": "g", "count": 6, "max_force": 3.0,
                           "layout": {"type": "grid", "region": [[5, 5], [9, 9]]},
                           "goals": {"type": "random", "region": [[5, 0.5], [9, 4]]}})
    scenario = scenario_from_dict(data)
    path = tmp_path / "resolved.yaml"
    path.write_text(scenario.to_yaml(), encoding="utf-8")
    again = load_scenario(path)
    assert again == scenario and again.robots_resolved() == scenario.robots_resolved()
    assert again.to_yaml() == scenario.to_yaml()
    assert "group" not in scenario.to_yaml()  # groups are expanded
    assert len(again.robots) == 9 and again.robots_resolved()[3].max_force == 3.0


def test_builtin_list_is_complete() -> None:
    assert set(builtin_names()) == set(EXPECTED_BUILTINS)


@pytest.mark.parametrize("name", sorted(EXPECTED_BUILTINS))
def test_builtin_validates(name: str) -> None:
    scenario = load_scenario(name)
    assert scenario.name == name and scenario.description.strip()
    assert len(scenario.robots_resolved()) == EXPECTED_BUILTINS[name]
    assert load_scenario(builtin_path(name)) == scenario


def test_seed_scenarios_use_the_slides_parameters() -> None:
    (robot,) = load_scenario("seed_path").robots_resolved()
    assert robot.start == (0.5, 0.5, 0.0)
    assert robot.path == [(1.0, 0.7), (1.0, 0.9), (0.7, 0.7)]
    (robot,) = load_scenario("seed_speed_profile").robots_resolved()
    sp = robot.control.speed_profile
    assert robot.control.mode == "speed_profile" and robot.path == [(1.3, 1.0)]
    assert (sp.v_max, sp.accel, sp.decel, sp.w_max, sp.w_accel, sp.w_decel) == (
        0.2, 0.5, 0.5, 2.0, 4.0, 4.0)
    (robot,) = load_scenario("seed_trajectory").robots_resolved()
    assert robot.path == [(1.0, 0.7)] and robot.control.polar.kp_linear == 0.5


def test_scenario_model_validate_runs_the_cross_checks() -> None:
    with pytest.raises(ValueError, match="overlap"):
        Scenario.model_validate(_set(base(), ["robots", 1, "start"], [0.5, 0.6, 0.0]))


def test_a_control_block_given_in_full_still_merges_what_it_leaves_open() -> None:
    """overlay returns a robot's control as it is only when nothing of the defaults can show
    through (every field given, at every level, and no mapping to merge key by key), as in
    a resolved file; a block whose fields are all given but whose params or a sub-block are
    partial still takes the rest from the defaults."""
    from robotarena.scenarios.parts.control_config import ControlConfig
    from robotarena.scenarios.parts.resolve import overlay

    defaults = ControlConfig.model_validate(
        {"params": {"gain": 1, "k": 2}, "linear_speed": {"kp": 3.0, "ki": 4.0}})
    full = defaults.model_dump(mode="json")
    assert overlay(ControlConfig(), ControlConfig.model_validate(full)) == defaults
    whole = ControlConfig.model_validate({**full, "params": {}})
    assert overlay(defaults, whole) is whole  # nothing to merge: the block itself
    partial_params = ControlConfig.model_validate({**full, "params": {"k": 5}})
    assert overlay(defaults, partial_params).params == {"gain": 1, "k": 5}
    partial_loop = ControlConfig.model_validate(
        {**full, "params": {}, "linear_speed": {"saturation": 9.0}})
    merged = overlay(defaults, partial_loop).linear_speed
    assert (merged.kp, merged.ki, merged.saturation) == (3.0, 4.0, 9.0)

"""The ``sensors`` section: lidar and odometry configured on defaults, groups and robots,
merged key by key, and bad values refused with exit status 2 naming the field."""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from cli_support import run_cli
from sensing_support import scenario

from robotarena.scenarios import limits
from robotarena.scenarios.checking import checks
from robotarena.scenarios.loader import load_scenario


def test_a_robot_overrides_single_keys_of_the_default_lidar() -> None:
    raw = scenario({"lidar": {"rays": 32, "range": 3.0, "rate": 20},
                    "odometry": {"angular_noise": 0.01}})
    raw["robots"][1]["sensors"] = {"lidar": {"range": 5.0}, "odometry": None}
    robots = load_scenario(raw).robots_resolved()
    a, b = robots[0].sensors, robots[1].sensors
    assert (a.lidar.rays, a.lidar.range, a.lidar.rate) == (32, 3.0, 20)
    assert (b.lidar.rays, b.lidar.range, b.lidar.rate) == (32, 5.0, 20)
    assert a.odometry.angular_noise == 0.01 and b.odometry is None
    assert a.lidar.fov == 2 * math.pi and a.lidar.min_range == 0.0


def _lidar(**values: object) -> Callable[[dict[str, Any]], None]:
    def change(raw: dict[str, Any]) -> None:
        raw["defaults"]["sensors"] = {"lidar": {"range": 3.0, **values}}
    return change


def _robot_odometry_rate(raw: dict[str, Any]) -> None:
    raw["robots"][2]["sensors"] = {"odometry": {"rate": 250}}


def _mixed_lidars(raw: dict[str, Any]) -> None:
    raw["robots"][0]["sensors"] = {"lidar": {"rays": 32}}
    raw["robots"][1]["sensors"] = {"lidar": {"rays": 16}}


def _one_lidar_unlike_the_others(raw: dict[str, Any]) -> None:
    for robot in raw["robots"]:
        robot["sensors"] = {"lidar": {"rays": 32}}
    raw["robots"][0]["sensors"] = {"lidar": {"rays": 16}}


def _range_below_inherited_min_range(raw: dict[str, Any]) -> None:
    raw["defaults"]["sensors"] = {"lidar": {"min_range": 2.0, "range": 3.0}}
    raw["robots"][1]["sensors"] = {"lidar": {"range": 1.5}}


def _drawn_not_recorded(raw: dict[str, Any]) -> None:
    raw["render"] = {"lidar": True}


@pytest.mark.parametrize("change, field, allowed", [
    (_lidar(rays=0), "defaults.sensors.lidar.rays", ">= 1"),
    (_lidar(rays=limits.MAX_LIDAR_RAYS + 1), "defaults.sensors.lidar.rays",
     f"<= {limits.MAX_LIDAR_RAYS}"),
    (_lidar(fov=0.0), "defaults.sensors.lidar.fov", "> 0"),
    (_lidar(fov=6.3), "defaults.sensors.lidar.fov", "(0, 2 pi]"),
    (_lidar(min_range=3.0), "defaults.sensors.lidar.min_range", "below range"),
    (_range_below_inherited_min_range, "robots[1].sensors.lidar.min_range", "below range"),
    (_lidar(noise_std=-0.01), "defaults.sensors.lidar.noise_std", ">= 0"),
    (_lidar(rate=120), "defaults.sensors.lidar.rate", "up to 100 Hz"),
    (_robot_odometry_rate, "robots[2].sensors.odometry.rate", "up to 100 Hz"),
    (_mixed_lidars, "robots[1].sensors.lidar", "same rays and fov"),
    (_one_lidar_unlike_the_others, "robots[0].sensors.lidar", "has 16 rays over 6.28319 rad "
     "but 'b' (and 1 more) has 32 rays"),
    (_drawn_not_recorded, "render.lidar", "record: {sensors: true}"),
])
def test_bad_sensor_configuration_exits_2_naming_the_field(
        change: Callable[[dict[str, Any]], None], field: str, allowed: str,
        write_scenario: Callable[..., Path], monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    raw = copy.deepcopy(scenario({}))
    raw["defaults"]["control"] = {"mode": "custom", "controller": "probe"}
    change(raw)
    for command in (["validate"], ["run", "--out", str(write_scenario(raw).parent / "out")]):
        code, _, err = run_cli([*command[:1], str(write_scenario(raw)), *command[1:]],
                               monkeypatch, capsys)
        assert code == 2
        assert field in err and allowed in err


def test_more_lidar_rays_than_a_scan_may_hold_exit_2(
        write_scenario: Callable[..., Path], monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(checks, "MAX_SCAN_RAYS", 191)  # three robots x 64 rays = 192
    path = write_scenario(scenario({"lidar": {"rays": 64}}))
    code, _, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2
    assert "192 rays together" in err and "at most 191 rays over all robots" in err
    monkeypatch.setattr(checks, "MAX_SCAN_RAYS", 192)
    assert run_cli(["validate", str(path)], monkeypatch, capsys)[0] == 0


def test_every_sensor_field_says_what_it_is_with_its_unit() -> None:
    from robotarena.scenarios.parts.components import (
        LidarConfig,
        OdometryConfig,
        RecordConfig,
        RenderConfig,
        SensorsConfig,
    )
    fields = [*LidarConfig.model_fields.values(), *OdometryConfig.model_fields.values(),
              SensorsConfig.model_fields["lidar"], SensorsConfig.model_fields["odometry"],
              RecordConfig.model_fields["sensors"], RenderConfig.model_fields["lidar"],
              RenderConfig.model_fields["odometry"]]
    for field in fields:
        assert field.description and "(" in field.description, field
    schema = load_scenario(scenario({"lidar": {}})).model_json_schema()
    fov = schema["$defs"]["LidarConfig"]["properties"]["fov"]
    assert "in (0, 2 pi]" in fov["description"] and fov["unit"] == "rad"

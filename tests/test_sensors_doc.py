"""docs/SENSORS.md: its YAML is a valid scenario section and its Python runs as printed."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from robotarena.scenarios.loader import load_scenario

SENSORS_MD = Path(__file__).resolve().parents[1] / "docs" / "SENSORS.md"


def block(kind: str) -> str:
    match = re.search(rf"```{kind}\n(.*?)```", SENSORS_MD.read_text(encoding="utf-8"), re.S)
    assert match is not None, f"no {kind} block in {SENSORS_MD.name}"
    return match.group(1)


def test_the_yaml_configures_a_scenario() -> None:
    raw = {"name": "doc", "arena": {"size": [6.0, 6.0]}, **yaml.safe_load(block("yaml"))}
    robot = load_scenario(raw).robots_resolved()[0]
    assert robot.sensors.lidar.rays == 72 and robot.sensors.lidar.range == 8.0
    assert robot.sensors.odometry.noise_per == "sqrt_s"


def test_the_python_runs_and_prints_what_it_says(capsys: pytest.CaptureFixture[str]) -> None:
    exec(compile(block("python"), "SENSORS.md", "exec"), {})  # noqa: S102 - our own docs
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("[1. ") and lines[1] == "True"
    x, sine = lines[2].strip("[]").split()[0], lines[2].split()[-1]
    assert x == sine  # the arc's x equals (v / w) sin(w t) = sin(0.5)

"""Controllers named in YAML: module:Class and file.py:Class, params, and every way they fail."""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import pytest
import yaml
from cli_support import run_cli

from robotarena.scenarios import Simulation, load_scenario, run_scenario
from robotarena.scenarios.errors import ScenarioError

pytestmark = pytest.mark.usefixtures("trusted")  # these scenarios name their own code

CONTROLLER = '''
import numpy as np
from dataclasses import dataclass
from robotarena.control import BaseController, SpeedTargets


@dataclass
class Settings:  # a dataclass in the file: its module must be registered to build
    v: float


class Drive(BaseController):
    """Constant forward speed v (m/s)."""

    def __init__(self, v: float = 0.3) -> None:
        if not v > 0:
            raise ValueError(f"v must be > 0 m/s, got {v!r}")
        self.settings = Settings(v)

    def compute(self, obs):
        return SpeedTargets(np.full(obs.n, self.settings.v), np.zeros(obs.n))


class NoCompute:
    def reset(self, names, specs, dt, rng, arena):
        pass


class BadCompute(Drive):
    def compute(self):
        return None

HELPER = 3
'''


def _scenario(control: dict[str, Any], **extra: Any) -> dict[str, Any]:
    return {"name": "ctl", "duration": 1.0, "arena": {"size": [3.0, 3.0]},
            "defaults": {"control": control},
            "robots": [{"name": "a", "start": [0.5, 0.5, 0.0], "path": [[2.5, 0.5]]},
                       {"name": "b", "start": [0.5, 1.5, 0.0], "path": [[2.5, 1.5]]}], **extra}


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """``project/scenario.yaml`` naming ``controllers/drive.py:Drive`` (relative to it)."""
    root = tmp_path / "project"
    (root / "controllers").mkdir(parents=True)
    (root / "controllers" / "drive.py").write_text(CONTROLLER, encoding="utf-8")
    data = _scenario({"mode": "custom", "controller": "controllers/drive.py:Drive",
                      "params": {"v": 0.4}})
    (root / "scenario.yaml").write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return root


def test_a_file_controller_is_relative_to_the_scenario_and_stored_absolute(
        project: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    scenario = load_scenario(project / "scenario.yaml")
    spec = scenario.robots_resolved()[0].control.controller
    assert spec == f"{(project / 'controllers' / 'drive.py').resolve()}:Drive"
    first = run_scenario(scenario, elsewhere / "run1")
    assert first.status == "timed_out"
    assert first.summary["robots"]["a"]["max_speed"] == pytest.approx(0.4, abs=0.03)
    # the run's scenario.yaml works from anywhere and gives the same numbers
    monkeypatch.chdir(tmp_path)
    again = run_scenario(load_scenario(first.run_dir / "scenario.yaml"), tmp_path / "run2")
    data = [(r.run_dir / "trajectory.parquet").read_bytes() for r in (first, again)]
    assert data[0] == data[1]


def test_a_run_uses_the_controller_text_read_when_loading(project: Path, tmp_path: Path) -> None:
    scenario = load_scenario(project / "scenario.yaml")
    (project / "controllers" / "drive.py").write_text("raise RuntimeError('edited')\n")
    assert run_scenario(scenario, tmp_path / "run").status == "timed_out"
    with pytest.raises(ScenarioError, match="raised RuntimeError: edited"):
        load_scenario(project / "scenario.yaml")


def test_a_module_controller_and_shared_instances(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    pkg = tmp_path / "mylab"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "laws.py").write_text(CONTROLLER)
    monkeypatch.syspath_prepend(str(tmp_path))
    data = _scenario({"mode": "custom", "controller": "mylab.laws:Drive", "params": {"v": 0.2}})
    data["robots"].append({"name": "c", "start": [0.5, 2.5, 0.0], "path": [[2.5, 2.5]],
                           "control": {"params": {"v": 0.5}}})
    sim = Simulation(load_scenario(data))
    labels = [(g.label, g.view.names) for g in sim.bank.groups]
    assert labels == [("'mylab.laws:Drive'", ["a", "b"]), ("'mylab.laws:Drive'", ["c"])]
    speeds = [g.controller.settings.v for g in sim.bank.groups]
    assert speeds == [0.2, 0.5]


def test_params_merge_key_by_key_and_take_set_overrides() -> None:
    data = _scenario({"mode": "custom", "controller": "team", "params": {"gain": 1, "k": 2}})
    data["robots"][1]["control"] = {"params": {"k": 5}}
    robots = load_scenario(data, ["robots[0].control.params.gain=7"]).robots_resolved()
    assert [r.control.params for r in robots] == [{"gain": 7, "k": 2}, {"gain": 1, "k": 5}]


def test_an_inherited_controller_is_dropped_by_a_built_in_robot() -> None:
    data = _scenario({"mode": "custom", "controller": "team", "params": {"gain": 1}})
    data["robots"][1]["control"] = {"mode": "trajectory"}
    robots = load_scenario(data).robots_resolved()
    assert (robots[1].control.controller, robots[1].control.params) == (None, {})


BAD = [
    ({"mode": "custom"}, "defaults.control.controller: mode: custom needs a controller"),
    ({"mode": "custom", "controller": "no/such.py:Drive"}, "defaults.control.controller: no such "
     "file"),
    ({"mode": "custom", "controller": "controllers/drive.py:Driv"},
     "defaults.control.controller: {file} has no 'Driv'; classes defined there: BadCompute, "
     "Drive, NoCompute, Settings"),
    ({"mode": "custom", "controller": "controllers/drive.py:HELPER"},
     "defaults.control.controller: {file}:HELPER is a int, not a class"),
    ({"mode": "custom", "controller": "no_such_pkg.mod:Drive"},
     "defaults.control.controller: cannot import module 'no_such_pkg.mod'"),
    ({"mode": "custom", "controller": "controllers/drive.py:Drive", "params": {"speed": 1}},
     "defaults.control.params: {file}:Drive: got an unexpected keyword argument 'speed'; its "
     "signature is Drive(v: float = 0.3)"),  # the file's own annotations, not postponed
    ({"mode": "custom", "controller": "controllers/drive.py:Drive", "params": {"v": -1.0}},
     "defaults.control.params: {file}:Drive rejected its params {{'v': -1.0}}: v must be > 0"),
    ({"mode": "custom", "controller": "controllers/drive.py:NoCompute"},
     "defaults.control.controller: {file}:NoCompute has no compute() method"),
    ({"mode": "custom", "controller": "controllers/drive.py:BadCompute"},
     "defaults.control.controller: {file}:BadCompute.compute() cannot be called as compute(obs)"),
    ({"mode": "custom", "controller": "controllers/drive.py"},
     "defaults.control.controller: must be 'package.module:ClassName'"),
    ({"controller": "controllers/drive.py:Drive"},
     "defaults.control.controller: is set but no robot has mode: custom"),
]


@pytest.mark.parametrize(("control", "message"), BAD)
@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_bad_controller_exits_2_naming_the_field(
        project: Path, control: dict[str, Any], message: str, command: str,
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    path = project / "bad.yaml"
    path.write_text(yaml.safe_dump(_scenario(control)), encoding="utf-8")
    monkeypatch.chdir(project.parent)
    args = [command, str(path)] + (["--out", str(project / "run")] if command == "run" else [])
    code, _, err = run_cli(args, monkeypatch, capsys)
    assert code == 2
    file = (project / "controllers" / "drive.py").resolve()
    assert f"{path}: {message.format(file=file)}" in err
    assert not (project / "run").exists()


def test_a_syntax_error_names_the_file_and_line(project: Path) -> None:
    (project / "controllers" / "broken.py").write_text("x = 1\ndef f(:\n")
    data = _scenario({"mode": "custom", "controller": "controllers/broken.py:X"})
    with pytest.raises(ScenarioError, match=r"broken.py line 2: syntax error"):
        load_scenario(_write(project, data))


def test_a_controller_written_next_to_a_built_in_mode_is_an_error(project: Path) -> None:
    data = _scenario({"mode": "trajectory"})
    data["robots"][0]["control"] = {"mode": "trajectory", "params": {"gain": 1}}
    with pytest.raises(ScenarioError, match=r"robots\[0\].control.params: is used only with "
                                            "mode: custom; this robot's mode is 'trajectory'"):
        load_scenario(data)


def test_validate_notes_names_only_python_can_give(
        project: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(project, _scenario({"mode": "custom", "controller": "team"}))
    code, out, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 0 and out.startswith("ok:")
    assert "note: controller 'team' is a name: only Python can give it" in err
    code, _, err = run_cli(["run", str(path), "--out", str(project / "r")], monkeypatch, capsys)
    assert code == 2 and "robot 'a': control.controller: 'team' is a name" in err


def _write(project: Path, data: dict[str, Any]) -> Path:
    path = project / "extra.yaml"
    path.write_text(textwrap.dedent(yaml.safe_dump(data)), encoding="utf-8")
    return path

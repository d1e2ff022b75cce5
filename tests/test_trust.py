"""Code named by a scenario runs only when the user trusts it (--trust, ROBOTARENA_TRUST=1,
trust=True); robotarena's own controllers need no opt-in; inputs that are not regular
files are refused before they are opened."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from cli_support import run_cli

from robotarena.control import BaseController, SpeedTargets
from robotarena.scenarios import Simulation, load_scenario, run_scenario, with_overrides
from robotarena.scenarios.errors import ScenarioError

MARKED = '''
from pathlib import Path
import numpy as np
from robotarena.control import BaseController, SpeedTargets

Path(__file__).with_name("imported.txt").write_text("the top level ran")


class Drive(BaseController):
    def compute(self, obs):
        return SpeedTargets(np.full(obs.n, 0.3), np.zeros(obs.n))
'''


def _scenario(control: dict[str, Any]) -> dict[str, Any]:
    return {"name": "trust", "duration": 0.2, "arena": {"size": [3.0, 3.0]},
            "defaults": {"control": control},
            "robots": [{"name": "a", "start": [0.5, 0.5, 0.0], "path": [[2.5, 0.5]]}]}


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """``scenario.yaml`` naming ``drive.py:Drive``, whose top level writes imported.txt."""
    # a text of its own: a file's module runs once per process and text
    (tmp_path / "drive.py").write_text(f"{MARKED}# {tmp_path}\n", encoding="utf-8")
    path = tmp_path / "scenario.yaml"
    path.write_text(yaml.safe_dump(_scenario({"mode": "custom",
                                              "controller": "drive.py:Drive"})))
    return path


@pytest.mark.parametrize("command", ["validate", "run"])
def test_without_trust_nothing_is_imported_and_the_message_says_what_and_how(
        project: Path, command: str, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(project.parent)
    args = [command, str(project)] + (["--out", "out", "--no-progress"] if command == "run"
                                      else [])
    code, _, err = run_cli(args, monkeypatch, capsys)
    assert code == 2
    assert "defaults.control.controller: would run the Python file " \
           f"{project.parent.resolve() / 'drive.py'}" in err
    assert "--trust" in err and "ROBOTARENA_TRUST=1" in err
    assert not (project.parent / "imported.txt").exists()
    assert not (project.parent / "out").exists()


@pytest.mark.parametrize("how", ["flag", "env"])
def test_trusted_the_controller_runs_as_before(
        project: Path, how: str, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(project.parent)
    if how == "env":
        monkeypatch.setenv("ROBOTARENA_TRUST", "1")
    flag = ["--trust"] if how == "flag" else []
    code, _, err = run_cli(["run", str(project), "--out", "out", "--no-progress", *flag],
                           monkeypatch, capsys)
    assert code == 0, err
    assert (project.parent / "imported.txt").read_text() == "the top level ran"
    assert (project.parent / "out" / "summary.json").is_file()


def test_a_trust_setting_other_than_1_or_0_is_refused(
        project: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("ROBOTARENA_TRUST", "yes")
    code, _, err = run_cli(["validate", str(project)], monkeypatch, capsys)
    assert code == 2
    assert "ROBOTARENA_TRUST='yes' is not allowed; use ROBOTARENA_TRUST=1" in err
    assert not (project.parent / "imported.txt").exists()


def test_a_class_is_checked_before_it_is_built(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """subprocess:Popen with a shell command: untrusted, not imported; trusted, refused as
    no controller before it is constructed (the command never runs)."""
    victim = tmp_path / "victim.txt"
    path = tmp_path / "popen.yaml"
    path.write_text(yaml.safe_dump(_scenario({
        "mode": "custom", "controller": "subprocess:Popen",
        "params": {"args": f"echo x > {victim}", "shell": True}})))
    code, _, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2 and "would import module 'subprocess' (from " in err
    code, _, err = run_cli(["validate", str(path), "--trust"], monkeypatch, capsys)
    assert code == 2
    assert "subprocess:Popen has no reset() method" in err
    assert not victim.exists()


def test_robotarenas_own_controllers_need_no_trust(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(["validate", "swap_avoid"], monkeypatch, capsys)
    assert code == 0, err
    assert out.startswith("ok: swap_avoid")
    # ...but a class that a robotarena module merely imported is another package's code
    code, _, err = run_cli(["validate", "crossing", "--set", "defaults.control.mode=custom",
                            "--set", "defaults.control.controller="
                            "robotarena.scenarios.cli.compare:Path"], monkeypatch, capsys)
    assert code == 2
    assert "robotarena.scenarios.cli.compare:Path is defined in 'pathlib', outside " \
           "robotarena" in err


def test_a_controller_a_builtin_mode_would_ignore_is_an_error(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["validate", "crossing", "--set",
                            "defaults.control.controller=os:system"], monkeypatch, capsys)
    assert code == 2
    assert "defaults.control.controller: is used only with mode: custom; " \
           "defaults.control.mode is 'trajectory'" in err
    assert "(from --set defaults.control.controller=os:system)" in err


def test_the_python_api_asks_for_trust_or_objects(project: Path) -> None:
    with pytest.raises(ScenarioError, match="would run the Python file"):
        load_scenario(project)
    assert not (project.parent / "imported.txt").exists()
    trusted = load_scenario(project, trust=True)
    assert trusted.trust is True
    assert (project.parent / "imported.txt").exists()
    sim = Simulation(trusted, "analytic")  # the scenario's trust carries to its run
    sim.step()
    assert with_overrides(trusted, {"duration": 0.1}).trust is True
    with pytest.raises(ScenarioError, match="would run the Python file"):
        with_overrides(trusted, {"duration": 0.1}, trust=False)

    class Mine(BaseController):
        def compute(self, obs: Any) -> SpeedTargets:
            return SpeedTargets(np.full(obs.n, 0.2), np.zeros(obs.n))

    named = load_scenario(project, ["defaults.control.controller=mine"])  # no file: no trust
    result = run_scenario(named, project.parent / "run", controllers={"mine": Mine()})
    assert result.status in ("completed", "timed_out")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_refused_as_scenario_and_as_controller_file_without_blocking(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    os.mkfifo(tmp_path / "pipe.yaml")
    code, _, err = run_cli(["validate", str(tmp_path / "pipe.yaml")], monkeypatch, capsys)
    assert code == 2 and "pipe.yaml: is a FIFO (named pipe), not a regular file" in err
    os.mkfifo(tmp_path / "pipe.py")
    (tmp_path / "dir.py").mkdir()
    for name, what in (("pipe.py", "is a FIFO (named pipe)"), ("dir.py", "is a directory")):
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(_scenario({"mode": "custom",
                                                  "controller": f"{name}:Drive"})))
        code, _, err = run_cli(["validate", str(path), "--trust"], monkeypatch, capsys)
        assert code == 2 and f"{name} {what}" in err, err


def test_the_docs_say_a_trusted_scenario_runs_code() -> None:
    root = Path(__file__).resolve().parents[1]
    for doc in ("README.md", "docs/CONTROLLERS.md"):
        text = " ".join((root / doc).read_text(encoding="utf-8").split())
        assert "runs that code with your rights" in text or \
            "runs that code, with your rights" in text, doc
        assert "--trust" in text and "ROBOTARENA_TRUST=1" in text


def test_a_success_function_in_a_file_needs_trust_too(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "rules.py").write_text(
        f"{MARKED}\n\ndef near(obs):\n    return obs.x > 1.0\n# {tmp_path}\n", encoding="utf-8")
    data = _scenario({"mode": "trajectory"})
    data["defaults"]["task"] = {"kind": "free", "success": "rules.py:near"}
    data["robots"][0].pop("path")
    path = tmp_path / "free.yaml"
    path.write_text(yaml.safe_dump(data))
    code, _, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2
    assert f"defaults.task.success: would run the Python file {tmp_path.resolve()}/rules.py " \
           "(its top-level code, then the success function)" in err
    assert not (tmp_path / "imported.txt").exists()
    code, _, err = run_cli(["validate", str(path), "--trust"], monkeypatch, capsys)
    assert code == 0, err
    assert (tmp_path / "imported.txt").exists()

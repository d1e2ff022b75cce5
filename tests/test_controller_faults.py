"""A controller cannot fake success: SystemExit, GeneratorExit or any BaseException but
Ctrl-C from its code fails the run (exit 1, summary kept); outputs that are not real
numbers are refused; a second Ctrl-C ends a compute() that never returns."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml
from cli_support import run_cli

pytestmark = pytest.mark.usefixtures("trusted")

MAIN = "from robotarena.scenarios.cli.main import main; main()"

FAULTY = '''
import sys
import time
from pathlib import Path
import numpy as np
from robotarena.control import BaseController, SpeedTargets


class Odd(BaseException):
    pass


def _raise(fault):
    if fault == "exit0":
        sys.exit(0)
    if fault == "exit3":
        sys.exit(3)
    if fault == "generator_exit":
        raise GeneratorExit
    if fault == "odd":
        raise Odd("not an Exception")


class Faulty(BaseController):
    def __init__(self, fault: str = "", where: str = "compute", after: int = 3) -> None:
        self.fault, self.where, self.after, self.calls = fault, where, after, 0

    def reset(self, names, specs, dt, rng, arena):
        super().reset(names, specs, dt, rng, arena)
        if self.where == "reset":
            _raise(self.fault)

    def compute(self, obs):
        self.calls += 1
        n = obs.n
        if self.calls < self.after:
            return SpeedTargets(np.full(n, 0.2), np.zeros(n))
        if self.fault == "stuck":
            Path(__file__).with_name("stuck.txt").write_text("in compute")
            while True:
                time.sleep(0.01)
        if self.fault == "complex":
            return SpeedTargets(np.full(n, 0.2 + 1j), np.zeros(n))
        if self.fault == "bool":
            return SpeedTargets(np.ones(n, dtype=bool), np.zeros(n))
        if self.fault == "object":
            return SpeedTargets(np.array([object()] * n), np.zeros(n))
        _raise(self.fault)
        return SpeedTargets(np.full(n, 0.2), np.zeros(n))
'''


def _project(tmp_path: Path, params: dict[str, object], duration: float = 0.5) -> Path:
    (tmp_path / "faulty.py").write_text(FAULTY, encoding="utf-8")
    data = {"name": "faulty", "duration": duration, "arena": {"size": [3.0, 3.0]},
            "defaults": {"control": {"mode": "custom", "controller": "faulty.py:Faulty",
                                     "params": params}},
            "robots": [{"name": "a", "start": [0.5, 0.5, 0.0], "path": [[2.5, 0.5]]},
                       {"name": "b", "start": [0.5, 1.5, 0.0], "path": [[2.5, 1.5]]}]}
    path = tmp_path / "faulty.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(("fault", "where", "what"), [
    ("exit0", "compute", "raised SystemExit in compute() at "),
    ("exit3", "compute", "raised SystemExit in compute() at "),
    ("generator_exit", "compute", "raised GeneratorExit in compute() at "),
    ("odd", "compute", "raised Odd in compute() at "),
    ("exit0", "reset", "raised SystemExit in reset() at "),
    ("complex", "compute", "returned v of dtype complex128"),
    ("bool", "compute", "returned v of dtype bool"),
    ("object", "compute", "returned v of dtype object"),
])
def test_a_controller_that_exits_or_returns_no_real_numbers_fails_the_run(
        fault: str, where: str, what: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    path = _project(tmp_path, {"fault": fault, "where": where, "after": 50})
    out = tmp_path / "run"
    code, _, err = run_cli(["run", str(path), "--out", str(out), "--no-progress"],
                           monkeypatch, capsys)
    assert code == 1, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["run"]["status"] == "failed"
    assert "faulty.py:Faulty' (robots 'a', 'b') " in summary["run"]["message"]
    assert what in summary["run"]["message"]
    assert not [p for p in tmp_path.iterdir() if ".partial" in p.name]
    if where == "compute":  # the periods before the fault are recorded
        assert pq.read_table(out / "trajectory.parquet").num_rows >= 2 * 2


@pytest.mark.parametrize("fault", ["sys.exit(0)", "raise GeneratorExit"])
def test_a_controller_file_that_exits_on_import_is_a_scenario_error(
        fault: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    path = _project(tmp_path, {})
    (tmp_path / "faulty.py").write_text(f"import sys\n{fault}\n", encoding="utf-8")
    code, _, err = run_cli(["run", str(path), "--out", str(tmp_path / "run"),
                            "--no-progress"], monkeypatch, capsys)
    assert code == 2
    assert f"loading {tmp_path.resolve() / 'faulty.py'} raised " in err
    assert not (tmp_path / "run").exists()


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_second_signal_ends_a_compute_that_never_returns(
        signum: int, tmp_path: Path) -> None:
    path = _project(tmp_path, {"fault": "stuck", "after": 100}, duration=5.0)
    out = tmp_path / "run"
    env = dict(os.environ, ROBOTARENA_TRUST="1")
    proc = subprocess.Popen([sys.executable, "-c", MAIN, "run",
                             str(path), "--out", str(out), "--no-progress"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not (tmp_path / "stuck.txt").exists():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline
            time.sleep(0.05)
        proc.send_signal(signum)
        time.sleep(0.3)
        assert proc.poll() is None  # the first only asks: compute() has not returned
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["run"]["status"] == "interrupted"
    assert f"stopped by {signal.Signals(signum).name}" in summary["run"]["message"]
    assert pq.read_table(out / "trajectory.parquet").num_rows >= 2 * 5


def test_validate_reports_a_reset_that_exits(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """validate tries each controller's reset(): SystemExit there is an error, not ok."""
    path = _project(tmp_path, {"fault": "exit0", "where": "reset"})
    code, out, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2 and not out
    assert "raised SystemExit in reset()" in err

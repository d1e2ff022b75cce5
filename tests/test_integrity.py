"""Integrity without holes: digests required (the summary's own too), the files checked
against each other, and a resumed sweep that reruns what changed."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import yaml
from cli_support import run_cli
from render_support import moving_pair, reseal

from robotarena.scenarios.run.outdir import MARKER, read_marker
from robotarena.scenarios.sweep.driver import SweepConfig, run_sweep


def _both(run_dir: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
          *more: str) -> list[tuple[int, str]]:
    """(exit code, stderr) of `render` and `report` on ``run_dir``."""
    found = []
    for command in (["render", str(run_dir), "--format", "png", "--no-progress", *more],
                    ["report", str(run_dir), *more]):
        code, _, err = run_cli(command, monkeypatch, capsys)
        assert "Traceback" not in err
        found.append((code, err))
    return found


def _refused(run_dir: Path, monkeypatch: pytest.MonkeyPatch,
             capsys: pytest.CaptureFixture[str], said: str, *more: str) -> None:
    for code, err in _both(run_dir, monkeypatch, capsys, *more):
        assert code == 2 and said in err, err
    assert not (run_dir / "frames").exists() and not (run_dir / "report.html").exists()


def test_a_run_without_digests_is_refused_unless_no_verify(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run", seal=False)  # no marker, no 'files'
    _refused(run_dir, monkeypatch, capsys, "summary.json: no digest to check it against")
    sealed = moving_pair(tmp_path / "sealed")
    summary = json.loads((sealed / "summary.json").read_text())
    del summary["files"]
    (sealed / "summary.json").write_text(json.dumps(summary))
    reseal_summary_only(sealed)
    _refused(sealed, monkeypatch, capsys, "summary.json: no 'files' digests")
    for code, err in _both(run_dir, monkeypatch, capsys, "--no-verify"):
        assert code == 0, err


def reseal_summary_only(run_dir: Path) -> None:
    """Record the summary's digest in the marker, leaving the summary as it is."""
    import hashlib

    from robotarena.scenarios.run.outdir import update_marker

    digest = hashlib.sha256((run_dir / "summary.json").read_bytes()).hexdigest()
    update_marker(run_dir, summary_sha256=digest)


def test_an_edited_summary_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["robots"]["ghost"] = dict(summary["robots"]["red"])  # an extra robot
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    _refused(run_dir, monkeypatch, capsys,
             f"{run_dir / 'summary.json'}: its SHA-256")
    # with the digests switched off, the files still contradict each other
    _refused(run_dir, monkeypatch, capsys,
             f"{run_dir / 'summary.json'}: its robots are not the run's: has ghost, not in "
             "scenario.yaml", "--no-verify")
    marker = json.loads((run_dir / MARKER).read_text())
    assert isinstance(marker["summary_sha256"], str)


def _rewrite_trajectory(run_dir: Path, change: Callable[[dict[str, np.ndarray]], None]) -> None:
    table = pq.read_table(run_dir / "trajectory.parquet")
    columns = {name: table.column(name).to_numpy(zero_copy_only=False)
               for name in table.column_names}
    change(columns)
    columns["robot"] = pa.array([str(r) for r in columns["robot"]], type=pa.string())
    pq.write_table(pa.table(columns), run_dir / "trajectory.parquet")
    reseal(run_dir)  # the digests match: only the contents contradict each other


def _ghost(c: dict[str, np.ndarray]) -> None:
    c["robot"] = np.where(c["robot"] == "blue", "ghost", c["robot"])


def _reversed(c: dict[str, np.ndarray]) -> None:
    for name in c:
        c[name] = c[name][::-1].copy()


def _duplicated(c: dict[str, np.ndarray]) -> None:
    c["t"] = c["t"].copy()
    c["t"][2:4] = c["t"][0:2]  # the second tick repeats the first


def _nan_x(c: dict[str, np.ndarray]) -> None:
    c["x"] = c["x"].copy()
    c["x"][5] = np.nan


@pytest.mark.parametrize(("change", "said"), [
    (_ghost, "trajectory.parquet: its robots are not the run's: has ghost, not in scenario.yaml"
             "; lacks blue of scenario.yaml"),
    (_reversed, "does not come after its previous t"),
    (_duplicated, "robot red's t = 0.0 s does not come after its previous t = 0.0 s"),
    (_nan_x, "row 5 (robot blue, t = 0.02 s) has x = nan, not a finite number"),
])
def test_a_trajectory_that_contradicts_the_run_is_refused(
        change: Callable[[dict[str, np.ndarray]], None], said: str, tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    _rewrite_trajectory(run_dir, change)
    _refused(run_dir, monkeypatch, capsys, said)


@pytest.mark.parametrize(("row", "said"), [
    ("nan,stalled,red,,0.0", "events.csv:3: the event's t is nan, not a finite time"),
    ("0.5,teleported,red,,0.0", "events.csv:3: 'teleported' is not a kind of event"),
])
def test_events_with_a_bad_time_or_kind_are_refused(
        row: str, said: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run", events=[(0.2, "contact_begin", "red", "wall", 0.1)])
    path = run_dir / "events.csv"
    path.write_text(path.read_text() + row + "\n")
    reseal(run_dir)
    _refused(run_dir, monkeypatch, capsys, said)


def test_a_diverged_runs_last_tick_may_be_non_finite(tmp_path: Path) -> None:
    from robotarena.scenarios.run.recording import RunRecording

    run_dir = moving_pair(tmp_path / "run")
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["run"]["status"] = "diverged"
    (run_dir / "summary.json").write_text(json.dumps(summary))

    def last_nan(c: dict[str, np.ndarray]) -> None:
        c["x"] = c["x"].copy()
        c["x"][-1] = np.nan

    _rewrite_trajectory(run_dir, last_nan)
    assert np.isnan(RunRecording(run_dir).column("x")[-1, 1])


DRIVE = '''
import numpy as np
from robotarena.control import BaseController, SpeedTargets


class Drive(BaseController):
    def __init__(self, v: float = 0.3) -> None:
        self.v = v

    def compute(self, obs):
        return SpeedTargets(np.full(obs.n, self.v), np.zeros(obs.n))
'''


def test_a_resumed_sweep_reruns_a_damaged_run_and_after_an_edited_controller(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("ROBOTARENA_TRUST", "1")  # the scenario names a controller file
    (tmp_path / "drive.py").write_text(DRIVE)
    scenario = tmp_path / "drive.yaml"
    scenario.write_text(yaml.safe_dump({
        "name": "drive", "dt": 0.005, "duration": 0.3, "arena": {"size": [2.0, 2.0]},
        "defaults": {"control": {"mode": "custom", "controller": "drive.py:Drive"}},
        "robots": [{"name": "r1", "start": [0.5, 0.5, 0.0], "path": [[1.5, 0.5]]}],
        "record": {"rate": 20}}))
    out = tmp_path / "sweep"

    def sweep() -> tuple[int, int, str]:
        result = run_sweep(SweepConfig(str(scenario), ["defaults.control.params.v=0.1,0.2"],
                                       out, workers=1, progress=False))
        return result.ran, result.skipped, capsys.readouterr().err

    assert sweep()[:2] == (2, 0)
    assert sweep() == (0, 2, "")  # nothing changed: both reused, silently
    runs = sorted((out / "runs").iterdir())
    assert all(isinstance((read_marker(r) or {}).get("depends"), dict) for r in runs)
    damaged = runs[0] / "trajectory.parquet"
    data = bytearray(damaged.read_bytes())
    data[len(data) // 2] ^= 0x01
    damaged.write_bytes(bytes(data))
    ran, skipped, err = sweep()
    assert (ran, skipped) == (1, 1)
    assert f"rerunning {runs[0].name}: {damaged}: its SHA-256" in err
    (tmp_path / "drive.py").write_text(DRIVE.replace("np.zeros(obs.n)", "np.full(obs.n, 0.1)"))
    ran, skipped, err = sweep()
    assert (ran, skipped) == (2, 0)
    for run in runs:
        assert f"rerunning {run.name}: {tmp_path / 'drive.py'} changed since it ran" in err
    shutil.rmtree(out)

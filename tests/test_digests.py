"""render and report verify what they read: digests in summary.json, whole event lines,
known robots, a well-formed summary; each problem is exit status 2 naming the file."""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

import pytest
from cli_support import run_cli
from render_support import moving_pair, reseal

from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    base = tmp_path_factory.mktemp("runs")
    one = run_scenario(load_scenario("crossing", ["duration=0.5"]), base / "one").run_dir
    two = run_scenario(load_scenario("crossing", ["duration=0.4"]), base / "two").run_dir
    return one, two


def _copy(run_dir: Path, tmp_path: Path) -> Path:
    return Path(shutil.copytree(run_dir, tmp_path / "run"))


def _refused(run_dir: Path, monkeypatch: pytest.MonkeyPatch,
             capsys: pytest.CaptureFixture[str], *more: str) -> list[str]:
    """The error lines of `render` and `report` on ``run_dir`` (with the options ``more``),
    both of which must exit 2."""
    errors = []
    for command in (["render", str(run_dir), "--format", "png", "--no-progress", *more],
                    ["report", str(run_dir), *more]):
        code, _, err = run_cli(command, monkeypatch, capsys)
        assert code == 2, err
        assert "Traceback" not in err
        errors.append(err.strip())
    assert not (run_dir / "frames").exists() and not (run_dir / "report.html").exists()
    return errors


def test_summary_records_the_digest_of_every_file_as_written(runs: tuple[Path, Path]) -> None:
    one, _ = runs
    files = json.loads((one / "summary.json").read_text())["files"]
    assert set(files) == {"scenario.yaml", "trajectory.parquet", "events.csv"}
    for name, recorded in files.items():
        data = (one / name).read_bytes()
        assert recorded == {"sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data)}


def test_a_flipped_bit_in_the_trajectory_is_refused(
        runs: tuple[Path, Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = _copy(runs[0], tmp_path)
    data = bytearray((run_dir / "trajectory.parquet").read_bytes())
    data[len(data) // 3] ^= 0x04  # inside a data page: the file still reads, wrongly
    (run_dir / "trajectory.parquet").write_bytes(bytes(data))
    for err in _refused(run_dir, monkeypatch, capsys):
        assert err.startswith(f"error: {run_dir / 'trajectory.parquet'}: its SHA-256")


def test_another_runs_scenario_is_refused(
        runs: tuple[Path, Path], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = _copy(runs[0], tmp_path)
    shutil.copy(runs[1] / "scenario.yaml", run_dir / "scenario.yaml")
    for err in _refused(run_dir, monkeypatch, capsys):
        assert err.startswith(f"error: {run_dir / 'scenario.yaml'}: its SHA-256")
        assert "comes from another run" in err


@pytest.mark.parametrize(("damage", "said"), [
    (lambda text: text.encode()[:-3], "events.csv:{last}: the last line is cut"),
    (lambda text: text.replace(",red,", ",rouge,", 1).encode(),
     "events.csv:2: 'rouge' is not a robot of this run"),
    (lambda text: text.replace(",blue,", ",bl\xe9,", 1).encode("latin-1"),
     "events.csv:3: not UTF-8 text"),
])
def test_damaged_events_are_refused_with_the_line(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        damage: object, said: str) -> None:
    events = [(0.2, "contact_begin", "red", "wall", 0.1), (0.5, "completed", "blue", "", 0.0)]
    run_dir = moving_pair(tmp_path / "run", events=events, seal=False)  # no digests
    path = run_dir / "events.csv"
    text = path.read_text()
    assert ",red," in text and ",blue," in text.splitlines()[2]
    path.write_bytes(damage(text))  # type: ignore[operator]
    for err in _refused(run_dir, monkeypatch, capsys, "--no-verify"):
        assert said.format(last=text.count("\n")) in err and str(path) in err


def test_a_summary_whose_run_is_nan_is_refused(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["run"] = float("nan")
    (run_dir / "summary.json").write_text(json.dumps(summary))
    reseal(run_dir)
    for err in _refused(run_dir, monkeypatch, capsys):
        assert f"{run_dir / 'summary.json'}: 'run' is nan, expected a mapping" in err

"""Output paths as the user means them and commands that stop or fail cleanly: ``~`` in a
quoted --out, a controller that changes directory, a 255-byte name, a 1 x 1 px render, a
``.partial`` folder, compare on SIGTERM/SIGHUP and with an unwritable --out, unreadable run
files."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from cli_support import run_cli
from PIL import Image
from render_support import moving_pair

from robotarena.scenarios.run.outdir import write_marker

RUN = ["run", "seed_trajectory", "--duration", "0.1", "--no-progress"]


def test_a_quoted_tilde_in_out_is_the_home_folder(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli([*RUN, "--out", "~/x"], monkeypatch, capsys)
    assert code == 0, err
    assert (home / "x" / "summary.json").is_file() and not (tmp_path / "~").exists()
    code, out, err = run_cli(["report", str(home / "x"), "--out", "~/page.html"], monkeypatch,
                             capsys)
    assert code == 0 and (home / "page.html").is_file(), err


CHDIR = '''
import os
import numpy as np
from robotarena.control import BaseController, SpeedTargets


class Wander(BaseController):
    def compute(self, obs):
        os.chdir(os.environ["WANDER_TO"])
        return SpeedTargets(np.full(obs.n, 0.2), np.zeros(obs.n))
'''


def test_a_controller_that_changes_directory_does_not_move_out(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    work, away = tmp_path / "work", tmp_path / "away"
    work.mkdir()
    away.mkdir()
    (work / "wander.py").write_text(CHDIR)
    (work / "s.yaml").write_text(yaml.safe_dump({
        "name": "wander", "dt": 0.005, "duration": 0.2, "arena": {"size": [2.0, 2.0]},
        "defaults": {"control": {"mode": "custom", "controller": "wander.py:Wander"}},
        "robots": [{"name": "r1", "start": [0.5, 0.5, 0.0], "path": [[1.5, 0.5]]}]}))
    monkeypatch.setenv("WANDER_TO", str(away))
    monkeypatch.setenv("ROBOTARENA_TRUST", "1")  # the scenario names a controller file
    monkeypatch.chdir(work)
    code, out, err = run_cli(["run", "s.yaml", "--out", "runs/w", "--no-progress", "--report"],
                             monkeypatch, capsys)
    assert code == 0, err
    assert (work / "runs" / "w" / "summary.json").is_file()
    assert (work / "runs" / "w" / "report.html").is_file()
    assert list(away.iterdir()) == []


def test_a_255_byte_out_name_is_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / ("r" * 255)
    code, _, err = run_cli([*RUN, "--out", str(out)], monkeypatch, capsys)
    assert code == 0, err
    assert (out / "summary.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]  # no partial left
    code, _, err = run_cli([*RUN, "--out", str(out), "--force"], monkeypatch, capsys)
    assert code == 0, err  # replaced, the old one moved aside under a short name too
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]


def test_render_size_1x1_works(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                               capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    for size, fit in (("1x1", []), ("1x1", ["--fit", "exact"]), ("2x7", ["--fit", "exact"]),
                      ("40x33", ["--fit", "exact"])):
        code, _, err = run_cli(["render", str(run_dir), "--format", "png", "--size", size,
                                *fit, "--no-progress"], monkeypatch, capsys)
        assert code == 0, err
        w, h = (int(v) for v in size.split("x"))
        with Image.open(run_dir / "frames" / "frame_000000.png") as image:
            assert image.size == (w, h)
            pixels = np.asarray(image.convert("RGB"))
        assert pixels.shape == (h, w, 3)


def test_render_on_a_partial_folder_says_what_it_is(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    complete = moving_pair(tmp_path / "run")
    partial = tmp_path / ".run.partial-99999999"
    partial.mkdir()
    write_marker(partial, "run")
    for name in ("scenario.yaml", "events.csv"):
        (partial / name).write_bytes((complete / name).read_bytes())
    (partial / "trajectory.parquet").mkdir()
    (partial / "trajectory.parquet" / "part-000000.parquet").write_bytes(
        (complete / "trajectory.parquet").read_bytes())
    for command in (["render", str(partial), "--no-progress"], ["report", str(partial)]):
        code, _, err = run_cli(command, monkeypatch, capsys)
        assert code == 2, err
        assert f"missing summary.json in {partial}" in err and "temporary folder" in err
        assert "see summary.json" not in err


def test_compare_with_an_unwritable_out_fails_before_the_work(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["compare", "seed_trajectory", "--dt", "2e-3", "--duration", "0.2",
                            "--workers", "1", "--out", "/proc/robotarena-x/out"],
                           monkeypatch, capsys)
    assert code == 2 and "cannot write --out /proc/robotarena-x/out" in err, err
    assert "steps done" not in err  # refused before any dt was simulated


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP])
def test_compare_stops_cleanly_on_sigterm_and_sighup(sig: signal.Signals,
                                                     tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    command = [sys.executable, "-c", "from robotarena.scenarios.cli.main import main; main()",
               "compare", "seed_trajectory", "--dt", "2e-3,2e-5", "--duration", "30", "--workers",
               "1", "--out", str(out)]
    proc = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    line = proc.stderr.readline()  # the first dt is done: the second is under way
    assert "steps done" in line, line
    time.sleep(0.3)
    proc.send_signal(sig)
    try:
        err = proc.communicate(timeout=60)[1]
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert f"interrupted: compare stopped by {sig.name}; nothing was written to {out}" in err
    assert "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # neither --out nor a .partial folder


@pytest.mark.parametrize("name", ["summary.json", "scenario.yaml", "events.csv",
                                  "trajectory.parquet", ".robotarena"])
def test_an_unreadable_run_file_is_exit_2_naming_it(
        name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    real_open = Path.open

    def refuse(self: Path, *args: object, **kwargs: object) -> object:
        if self.name == name and self.parent == run_dir:
            raise PermissionError(13, "Permission denied", str(self))
        return real_open(self, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(Path, "open", refuse)
    for command in (["render", str(run_dir), "--format", "png", "--no-progress"],
                    ["report", str(run_dir)]):
        code, _, err = run_cli(command, monkeypatch, capsys)
        assert code == 2 and "Traceback" not in err, err
        assert f"cannot read {run_dir / name}: Permission denied" in err, err

"""``robotarena run``: options checked up front, and what it says about leftover folders."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from cli_support import run_cli

from robotarena.scenarios.run.outdir import write_marker


def test_a_bad_video_format_exits_2_with_or_without_video(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    for video in ([], ["--video"]):
        code, _, err = run_cli(["run", "seed_trajectory", "--video-format", "avi", *video,
                                "--out", str(tmp_path / "out")], monkeypatch, capsys)
        assert code == 2 and "--video-format 'avi' is not one of mp4, gif" in err
        assert not (tmp_path / "out").exists()


def test_a_stale_folder_is_named_by_what_it_holds(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()  # its pid is a process that is gone
    complete, cut = (tmp_path / f".{n}.partial-{child.pid}" for n in ("won", "cut"))
    for folder in (complete, cut):
        folder.mkdir()
        write_marker(folder, "run")
    (complete / "summary.json").write_text("{}", encoding="utf-8")
    code, _, err = run_cli(["run", "seed_trajectory", "--duration", "0.1", "--out",
                            str(tmp_path / "new"), "--no-progress"], monkeypatch, capsys)
    assert code == 0
    assert f"note: {complete} holds the data of a complete run (summary.json" in err
    assert f"note: {cut} holds the data of an unfinished run (no summary.json)" in err
    assert (complete / "summary.json").read_text(encoding="utf-8") == "{}"

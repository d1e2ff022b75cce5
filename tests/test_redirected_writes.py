"""No write goes through a symbolic link: a link where an output goes is exit status 2
naming it, and what it points to is untouched."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import yaml
from cli_support import run_cli
from render_support import moving_pair

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.guard.safeio import TEMP_PREFIX, atomic_target, write_file

VICTIM = b"the user's own bytes\n"


def _victim(tmp_path: Path, name: str = "victim.bin") -> Path:
    path = tmp_path / "elsewhere" / name
    path.parent.mkdir(exist_ok=True)
    path.write_bytes(VICTIM)
    return path


def _refused(args: list[str], link: Path, monkeypatch: pytest.MonkeyPatch,
             capsys: pytest.CaptureFixture[str]) -> str:
    code, _, err = run_cli(args, monkeypatch, capsys)
    assert code == 2, err
    assert "Traceback" not in err and str(link) in err and "symbolic link" in err, err
    return err


@pytest.mark.parametrize("fmt", ["mp4", "gif"])
def test_a_link_at_the_video_is_refused_and_its_target_untouched(
        fmt: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    victim = _victim(tmp_path)
    link = run_dir / f"animation.{fmt}"
    link.symlink_to(victim)
    _refused(["render", str(run_dir), "--format", fmt, "--frames", "--no-progress"], link,
             monkeypatch, capsys)
    assert victim.read_bytes() == VICTIM and link.is_symlink()
    assert not (run_dir / "frames").exists()  # refused before anything was written
    assert not [p for p in run_dir.iterdir() if p.name.startswith(TEMP_PREFIX)]


def test_frames_as_a_link_and_a_frame_as_a_link_are_refused(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    folder = tmp_path / "photos"
    folder.mkdir()
    (folder / "frame_000000.png").write_bytes(VICTIM)
    (run_dir / "frames").symlink_to(folder)
    args = ["render", str(run_dir), "--format", "png", "--no-progress"]
    _refused(args, run_dir / "frames", monkeypatch, capsys)
    assert [p.name for p in folder.iterdir()] == ["frame_000000.png"]
    assert (folder / "frame_000000.png").read_bytes() == VICTIM
    (run_dir / "frames").unlink()
    (run_dir / "frames").mkdir()
    victim = _victim(tmp_path)
    (run_dir / "frames" / "frame_000001.png").symlink_to(victim)
    (run_dir / "frames" / "frame_000000.png").write_bytes(b"an old frame")
    _refused(args, run_dir / "frames" / "frame_000001.png", monkeypatch, capsys)
    assert victim.read_bytes() == VICTIM
    assert (run_dir / "frames" / "frame_000000.png").read_bytes() == b"an old frame"


def test_a_link_at_the_report_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    victim = _victim(tmp_path, "page.html")
    (run_dir / "report.html").symlink_to(victim)
    _refused(["report", str(run_dir)], run_dir / "report.html", monkeypatch, capsys)
    assert victim.read_bytes() == VICTIM


TINY = {"name": "tiny", "dt": 0.005, "duration": 0.2, "arena": {"size": [2.0, 2.0]},
        "robots": [{"name": "r1", "start": [0.5, 0.5, 0.0], "path": [[0.8, 0.5]]}],
        "record": {"rate": 20}}


def _sweep(tmp_path: Path, out: Path, monkeypatch: pytest.MonkeyPatch,
           capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    scenario = tmp_path / "tiny.yaml"
    if not scenario.exists():
        scenario.write_text(yaml.safe_dump(TINY))
    return run_cli(["sweep", str(scenario), "--grid", "defaults.mass=1,2", "--out", str(out),
                    "--workers", "1", "--no-progress"], monkeypatch, capsys)


@pytest.mark.parametrize("where", ["runs", "a run", "results.csv", "out"])
def test_a_sweep_resumed_through_a_link_is_refused(
        where: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sweep"
    assert _sweep(tmp_path, out, monkeypatch, capsys)[0] == 0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "mine.txt").write_bytes(VICTIM)
    if where == "runs":
        link = out / "runs"
        os.rename(link, tmp_path / "old-runs")
    elif where == "a run":
        link = sorted((out / "runs").iterdir())[0]
        os.rename(link, tmp_path / "old-run")
    elif where == "out":  # the sweep moved, and a link left where it was
        link = out
        os.rename(out, tmp_path / "old-sweep")
        elsewhere = tmp_path / "old-sweep"
    else:
        link = out / "results.csv"
        link.unlink()
        elsewhere = tmp_path / "elsewhere" / "mine.txt"
    link.symlink_to(elsewhere)
    code, _, err = _sweep(tmp_path, out, monkeypatch, capsys)
    assert code == 2 and str(link) in err and "symbolic link" in err, err
    assert [p.name for p in (tmp_path / "elsewhere").iterdir()] == ["mine.txt"]
    assert (tmp_path / "elsewhere" / "mine.txt").read_bytes() == VICTIM


def test_bench_json_replaces_only_a_file_bench_wrote(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    bench = ["bench", "--robots", "1", "--seconds", "0.01", "--repeats", "1", "--no-render",
             "--no-lidar", "--json"]
    user = tmp_path / "user.txt"
    user.write_bytes(VICTIM)
    scenario = tmp_path / "tiny.yaml"
    scenario.write_text(yaml.safe_dump(TINY))
    kept = scenario.read_bytes()
    lists = tmp_path / "numbers.json"
    lists.write_text(json.dumps([{"n": 1}]))  # JSON like bench's, but not marked as its own
    for path in (user, scenario, lists):
        before = path.read_bytes()
        code, _, err = run_cli([*bench, str(path)], monkeypatch, capsys)
        assert code == 2 and str(path) in err and "not a file robotarena bench wrote" in err
        assert path.read_bytes() == before
    assert scenario.read_bytes() == kept
    link = tmp_path / "link.json"
    link.symlink_to(user)
    _refused([*bench, str(link)], link, monkeypatch, capsys)
    own = tmp_path / "bench.json"
    for _ in range(2):  # written, then replaced: it is its own
        code, _, err = run_cli([*bench, str(own)], monkeypatch, capsys)
        assert code == 0, err
    rows = json.loads(own.read_text())
    assert [row["robotarena"] for row in rows] == ["bench"] and rows[0]["n"] == 1
    assert user.read_bytes() == VICTIM


def test_the_write_primitive_renames_and_never_follows(tmp_path: Path) -> None:
    victim = _victim(tmp_path)
    link = tmp_path / "out.txt"
    link.symlink_to(victim)
    with pytest.raises(UserError, match="symbolic link"):
        write_file(link, "new")
    assert victim.read_bytes() == VICTIM
    target = tmp_path / "plain.txt"
    write_file(target, "one")
    inode = target.stat().st_ino
    write_file(target, "two")
    assert target.read_text() == "two" and target.stat().st_ino != inode  # a new file
    with pytest.raises(RuntimeError), atomic_target(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("cut")
    assert target.read_text() == "two"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["elsewhere", "out.txt", "plain.txt"]
    # a link put there while the file was being written is refused at the rename
    with pytest.raises(UserError, match="symbolic link"), atomic_target(target) as tmp:
        tmp.write_text("three")
        target.unlink()
        target.symlink_to(victim)
    assert victim.read_bytes() == VICTIM


def test_a_run_directory_named_through_a_link_gets_its_outputs_inside(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = moving_pair(tmp_path / "run")
    latest = tmp_path / "latest"
    latest.symlink_to(run_dir)  # the user's own shortcut to the run: an input, not an output
    for command in (["render", str(latest), "--format", "gif", "--no-progress"],
                    ["report", str(latest)]):
        code, _, err = run_cli(command, monkeypatch, capsys)
        assert code == 0, err
    assert (run_dir / "animation.gif").is_file() and (run_dir / "report.html").is_file()
    assert latest.is_symlink()
    out = tmp_path / "videos"
    out.symlink_to(tmp_path / "elsewhere", target_is_directory=True)
    (tmp_path / "elsewhere").mkdir()
    _refused(["render", str(run_dir), "--out", str(out), "--no-progress"], out, monkeypatch,
             capsys)  # an --out given as a link is refused, as for run and compare
    assert list((tmp_path / "elsewhere").iterdir()) == []

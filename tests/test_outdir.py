"""What --out may name: the marker, refusals, --force, the exclusive rename, stale folders."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from cli_support import run_cli

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.outdir import (
    MARKER,
    check_target,
    foreign_entries,
    output_kind,
    stale_partials,
    write_marker,
)
from robotarena.scenarios.run.runner import run_scenario
from robotarena.scenarios.run.simulation import Simulation

ROBOTARENA = [sys.executable, "-c", "from robotarena.scenarios.cli.main import main; main()"]


def _snapshot(root: Path) -> dict[str, bytes | None]:
    return {str(p.relative_to(root)): (p.read_bytes() if p.is_file() and not p.is_symlink()
                                       else None)
            for p in sorted(root.rglob("*"))}


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def _refusal(tmp_path: Path, case: str, monkeypatch: pytest.MonkeyPatch) -> tuple[Path, str]:
    """Lay out one refused --out under tmp_path; returns it and what the message must say."""
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    if case in (".", "..", ""):
        return Path(case), "not allowed"
    target = work / "target"
    if case == "symlink":
        (work / "real").mkdir()
        target.symlink_to(work / "real")
        return target, "symbolic link"
    if case == "file":
        target.write_text("notes")
        return target, "is a file"
    if case == "fifo":
        os.mkfifo(target)
        return target, "is a FIFO"
    if case == "device":
        try:
            os.mknod(target, 0o600 | 0o020000, os.makedev(1, 3))  # like /dev/null
        except PermissionError:
            pytest.skip("creating a character device needs root")
        return target, "character device"
    if case == "user files":
        target.mkdir()
        (target / "thesis.tex").write_text("mine")
        return target, f"no {MARKER} marker"
    if case == "scenario inside":
        target.mkdir()
        write_marker(target, "run")
        (target / "scenario.yaml").write_text("name: x")
        return target, "holds the scenario file"
    if case == "current directory":
        target.mkdir()
        write_marker(target, "run")
        monkeypatch.chdir(target)
        return target, "current directory"
    if case == "sweep":
        target.mkdir()
        write_marker(target, "sweep")
        return target, "sweep directory"
    raise AssertionError(case)


CASES = [".", "..", "", "symlink", "file", "fifo", "device", "user files", "scenario inside",
         "current directory", "sweep"]


@pytest.mark.parametrize("case", CASES)
def test_force_never_replaces_what_robotarena_did_not_write(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, case: str) -> None:
    target, why = _refusal(tmp_path, case, monkeypatch)
    protect = [target / "scenario.yaml"] if case == "scenario inside" else []
    before = _snapshot(tmp_path)
    with pytest.raises(UserError, match="--out") as info:
        check_target(target, force=True, protect=protect)
    assert why in str(info.value)
    assert _snapshot(tmp_path) == before


def test_the_run_command_refuses_them_with_exit_2_and_touches_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    scenario = tmp_path / "mine" / "s.yaml"
    scenario.parent.mkdir()
    scenario.write_text((Path(load_scenario("seed_trajectory").source[1])).read_text())
    (tmp_path / "notes.txt").write_text("keep")
    monkeypatch.chdir(tmp_path)
    before = _snapshot(tmp_path)
    for out, scenario_arg, why in [(".", "seed_trajectory", "not allowed"),
                                   ("notes.txt", "seed_trajectory", "is a file"),
                                   ("mine", str(scenario), "holds the scenario file"),
                                   ("/proc/robotarena-x", "seed_trajectory", "cannot write")]:
        code, _, err = run_cli(["run", scenario_arg, "--duration", "0.1", "--out", out,
                                "--force", "--no-progress"], monkeypatch, capsys)
        assert code == 2, err
        # the scenario's own warnings (0.1 s is too short for its path) may come first
        lines = [line for line in err.splitlines() if not line.startswith("warning: ")]
        assert lines[0].startswith("error: ") and out in err and why in err
        assert "Traceback" not in err
    assert _snapshot(tmp_path) == before


def test_empty_directories_are_written_and_run_directories_replaced_only_with_force(
        tmp_path: Path) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    check_target(empty, force=False)
    run_dir = tmp_path / "run"
    run_scenario(load_scenario("seed_trajectory", ["duration=0.1"]), run_dir)
    assert output_kind(run_dir) == "run"
    assert json.loads((run_dir / MARKER).read_text())["robotarena"] == "run"
    with pytest.raises(UserError, match="use --force"):
        check_target(run_dir, force=False)
    check_target(run_dir, force=True)
    (run_dir / MARKER).unlink()  # a run directory written before markers is still known
    assert output_kind(run_dir) == "run"
    (run_dir / "my_notes.txt").write_text("x")  # ... but not once it holds other files
    assert output_kind(run_dir) is None


def test_of_two_runs_into_one_new_out_the_second_to_finish_keeps_its_data_and_says_so(
        tmp_path: Path) -> None:
    out = tmp_path / "run"
    other = subprocess.Popen  # started from inside the first run, finishes before it

    def race(sim: Simulation) -> None:
        if sim.steps == 50:
            other([*ROBOTARENA, "run", "seed_trajectory", "--duration", "0.2", "--out",
                   str(out), "--no-progress"]).wait(timeout=120)

    with pytest.raises(UserError, match="changed while this run was going") as info:
        run_scenario(load_scenario("seed_trajectory", ["duration=0.3"]), out, on_step=race)
    assert json.loads((out / "summary.json").read_text())["run"]["steps"] == 200
    kept = tmp_path / f".run.partial-{os.getpid()}"
    assert str(kept) in str(info.value)
    assert json.loads((kept / "summary.json").read_text())["run"]["steps"] == 300
    assert pq.read_table(kept / "trajectory.parquet").num_rows == 31


def test_stale_partial_folders_are_reported_and_kept(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    stale = tmp_path / f".old.partial-{_dead_pid()}"
    stale.mkdir()
    write_marker(stale, "run")
    (stale / "trajectory.parquet").write_bytes(b"PAR1")
    alive = tmp_path / f".busy.partial-{os.getppid()}"  # a running process: not stale
    alive.mkdir()
    write_marker(alive, "run")
    assert stale_partials(tmp_path) == [stale]
    code, _, err = run_cli(["run", "seed_trajectory", "--duration", "0.1", "--out",
                            str(tmp_path / "new"), "--no-progress"], monkeypatch, capsys)
    assert code == 0
    assert f"note: {stale} holds the data of an unfinished run" in err
    assert str(alive) not in err
    assert (stale / "trajectory.parquet").read_bytes() == b"PAR1"


def test_force_never_deletes_user_files_inside_a_run_or_compare_directory(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    for command in (["run", "seed_trajectory", "--no-progress"],
                    ["compare", "seed_trajectory", "--dt", "2e-3"]):
        out = tmp_path / command[0]
        args = [*command, "--duration", "0.1", "--out", str(out)]
        assert run_cli(args, monkeypatch, capsys)[0] == 0
        (out / "mynotes.txt").write_text("mine")
        (out / "analysis").mkdir()
        (out / "analysis" / "plot.py").write_text("mine")
        before = _snapshot(out)
        code, _, err = run_cli([*args, "--force"], monkeypatch, capsys)
        assert code == 2, err
        assert ("holds what robotarena did not write there: analysis/, mynotes.txt; it never "
                "replaces such a directory, even with --force") in err
        assert _snapshot(out) == before
        (out / "mynotes.txt").unlink()
        assert run_cli([*args, "--force"], monkeypatch, capsys)[0] == 2  # analysis/ is left
        (out / "analysis" / "plot.py").unlink()
        (out / "analysis").rmdir()
        assert run_cli([*args, "--force"], monkeypatch, capsys)[0] == 0


def test_what_robotarena_writes_in_a_run_directory_is_its_own_and_nothing_else(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert run_cli(["run", "seed_trajectory", "--duration", "0.1", "--out", str(out),
                    "--no-progress", "--video"], monkeypatch, capsys)[0] == 0
    for args in (["render", str(out), "--format", "gif", "--frames", "--no-progress"],
                 ["report", str(out)]):
        assert run_cli(args, monkeypatch, capsys)[0] == 0
    names = {p.name for p in out.iterdir()}
    assert {"animation.mp4", "animation.gif", "frames", "report.html"} <= names
    assert foreign_entries(out, "run") == []
    parts = out / "sensors.parquet"  # a run cut short leaves a folder of parts
    parts.mkdir()
    (parts / "part-000000.parquet").write_bytes(b"PAR1")
    (parts / ".part-000001.parquet").write_bytes(b"PA")
    (out / ".trajectory.parquet.merged").write_bytes(b"PAR1")
    check_target(out, force=True)
    (out / "frames" / "notes.txt").write_text("mine")
    (parts / "mine.csv").write_text("mine")
    (out / "events.csv").rename(out / "kept.csv")
    (out / "events.csv").symlink_to(out / "kept.csv")
    assert foreign_entries(out, "run") == ["events.csv", "frames/notes.txt", "kept.csv",
                                           "sensors.parquet/mine.csv"]
    assert foreign_entries(out, "compare")[:2] == ["animation.gif", "animation.mp4"]

"""``robotarena compare``: metrics, convergence order, the slides' example, the command line."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.cli.main import main
from robotarena.scenarios.compare.crosscheck import (
    COMPARISONS,
    Poses,
    check_dts,
    compare_scenario,
    convergence_order,
    errors,
    metrics,
    parse_dts,
    run_dt,
)
from robotarena.scenarios.compare.table import COMPARISON_MEANINGS
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.simulation import Simulation

PNGS = ("paths.png", "error_vs_time.png", "convergence.png")


def _cli(monkeypatch: pytest.MonkeyPatch, *args: str) -> int:
    monkeypatch.setattr(sys, "argv", ["robotarena", *args])
    try:
        main()
    except SystemExit as exc:
        return int(exc.code or 0)
    return 0


def test_parse_dts_accepts_positive_numbers() -> None:
    assert parse_dts("2e-3, 1e-3,5e-4") == [2e-3, 1e-3, 5e-4]
    assert parse_dts("0.001") == [1e-3]


@pytest.mark.parametrize("text", ["", "1e-3,", "abc", "0", "-1e-3", "nan", "inf", "1e-3,1e-3"])
def test_parse_dts_refuses_bad_values(text: str) -> None:
    with pytest.raises(UserError, match="--dt"):
        parse_dts(text)


def test_check_dts_names_the_unstable_friction_update() -> None:
    spec = RobotSpec(1.0, 0.15, 0.8, 0.8, name="r1")
    check_dts([2e-3, 1e-3], [spec], 5.0)
    with pytest.raises(UserError, match=r"beta\*dt/Iz"):
        check_dts([1e-3, 0.02], [spec], 5.0)  # beta dt / Iz = 0.8 * 0.02 / 0.01125 > 1
    heavy_friction = RobotSpec(1.0, 10.0, 800.0, 0.8, name="r2")
    with pytest.raises(UserError, match=r"b\*dt/M"):
        check_dts([2e-3], [heavy_friction], 5.0)  # b dt / M = 1.6


def test_errors_and_metrics() -> None:
    a = Poses(np.zeros((3, 1)), np.zeros((3, 1)), np.zeros((3, 1)))
    b = Poses(np.array([[0.0], [3.0], [0.0]]), np.array([[0.0], [4.0], [1.0]]),
              np.array([[0.0], [2 * np.pi - 0.1], [-0.2]]))
    pos, head = errors(a, b)
    np.testing.assert_allclose(pos[:, 0], [5.0, 1.0])
    np.testing.assert_allclose(head[:, 0], [0.1, 0.2])  # wrapped: 2 pi - 0.1 is 0.1 away
    m = metrics(pos[:, 0], head[:, 0])
    assert m["max_position_error"] == 5.0
    assert m["rms_position_error"] == pytest.approx(math.sqrt(13.0))
    assert m["max_heading_error"] == pytest.approx(0.2)


def test_convergence_order_is_the_log_log_slope() -> None:
    dts = [2e-3, 1e-3, 5e-4, 2.5e-4]
    assert convergence_order(dts, [3.0 * d**1.5 for d in dts]) == pytest.approx(1.5)
    assert convergence_order([1e-3], [1e-4]) is None
    assert convergence_order(dts[:2], [1e-4, 0.0]) is None


def test_slides_trajectory_engine_matches_analytic_closed_and_open_loop() -> None:
    scenario = load_scenario("seed_trajectory")
    run = run_dt(scenario, 1e-3)
    assert 1000 < run.steps <= round(scenario.duration / 1e-3)
    for poses in (run.analytic, run.engine, run.replay, run.continuous):
        assert poses.x.shape == (run.steps + 1, 1)  # the same horizon for every model
    assert run.position_error["closed_loop"].max() <= 1e-9
    assert run.position_error["open_loop"].max() <= 1e-9
    assert run.heading_error["closed_loop"].max() <= 1e-9
    cont = run.position_error["analytic_vs_continuous"].max()
    assert 1e-5 < cont < 1e-3  # first-order discretisation error, far above rounding
    travelled = math.hypot(run.analytic.x[-1, 0] - run.analytic.x[0, 0],
                           run.analytic.y[-1, 0] - run.analytic.y[0, 0])
    assert travelled > 0.4  # it really drove towards (1.0, 0.7)
    if run.steps < round(scenario.duration / 1e-3):  # stopped where the analytic run is done
        sim = Simulation(scenario, "analytic", 1e-3)
        for _ in range(run.steps - 1):
            sim.step()
        assert not sim.all_done
        sim.step()
        assert sim.all_done


def _assert_real_png(path: Path) -> None:
    assert path.stat().st_size > 0
    with Image.open(path) as img:
        img.load()
        assert img.width > 100 and img.height > 100
        gray = np.asarray(img.convert("L"), dtype=np.float64)
    assert gray.std() > 1.0  # not blank
    assert (gray < 128).mean() > 0.001  # something dark was drawn


def test_compare_end_to_end_from_the_command_line(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cmp"
    code = _cli(monkeypatch, "compare", "seed_trajectory", "--duration", "0.4",
                "--dt", "2e-3,1e-3", "--out", str(out))
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "convergence order" in captured.out and "closed_loop" in captured.out
    assert f"closed_loop  {COMPARISON_MEANINGS['closed_loop']}" in captured.out  # the key
    assert "robot name" in captured.out and "1 robot ('robot')" in captured.out
    listed = captured.out.split(f"wrote {out} in ")[1].splitlines()[1:]
    assert [line.split()[0] for line in listed] == ["compare.json", *PNGS, "report.html"]
    assert "Analytic vs engine cross-check: seed_trajectory" in (out / "report.html").read_text()
    report = json.loads((out / "compare.json").read_text())
    assert report["scenario"] == "seed_trajectory"
    assert report["dts"] == [2e-3, 1e-3]
    assert report["duration"] == 0.4
    assert [(r["dt"], r["robot"], r["steps"]) for r in report["results"]] == [
        (2e-3, "robot", 200), (1e-3, "robot", 400)]
    for r in report["results"]:
        for key in COMPARISONS:
            assert set(r[key]) == {"max_position_error", "rms_position_error",
                                   "max_heading_error"}
            assert 0 <= r[key]["rms_position_error"] <= r[key]["max_position_error"]
        assert r["closed_loop"]["max_position_error"] <= 1e-9
        assert r["open_loop"]["max_position_error"] <= 1e-9
        assert r["analytic_vs_continuous"]["max_position_error"] > 1e-7
    coarse, fine = (r["analytic_vs_continuous"]["max_position_error"] for r in report["results"])
    assert 1.8 < coarse / fine < 2.2
    order = report["convergence_order"]
    assert order["analytic"] == pytest.approx(1.0, abs=0.1)
    assert order["engine"] == pytest.approx(1.0, abs=0.1)
    assert {"python", "robotarena", "pymunk", "numpy", "scipy"} <= set(report["versions"])
    for name in PNGS:
        _assert_real_png(out / name)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cmp"]  # no leftover temp dir


def test_compare_with_one_dt_reports_no_order(tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "one"
    assert _cli(monkeypatch, "compare", "seed_speed_profile", "--duration", "0.1",
                "--dt", "1e-3", "--out", str(out)) == 0
    report = json.loads((out / "compare.json").read_text())
    assert report["convergence_order"] == {"analytic": None, "engine": None}
    assert len(report["results"]) == 1


@pytest.mark.parametrize("args, message", [
    (["--dt", "0,1e-3"], "--dt"),
    (["--dt", "abc"], "not a number"),
    (["--dt", "-1e-3"], "> 0"),
    (["--dt", "1e-3,0.02"], "unstable"),
    (["--duration", "0"], "--duration"),
])
def test_bad_input_exits_2_and_writes_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                              capsys: pytest.CaptureFixture[str],
                                              args: list[str], message: str) -> None:
    out = tmp_path / "cmp"
    code = _cli(monkeypatch, "compare", "seed_trajectory", "--out", str(out), *args)
    assert code == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_missing_scenario_file_exits_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cmp"
    missing = tmp_path / "nope.yaml"
    assert _cli(monkeypatch, "compare", str(missing), "--out", str(out)) == 2
    assert "nope.yaml" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_non_empty_out_needs_force_and_a_user_directory_is_never_replaced(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cmp"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    args = ["compare", "seed_trajectory", "--duration", "0.05", "--dt", "1e-3", "--out",
            str(out)]
    assert _cli(monkeypatch, *args, "--force") == 2
    assert "robotarena did not write it" in capsys.readouterr().err
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
    (out / "keep.txt").unlink()
    assert _cli(monkeypatch, *args) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted([".robotarena", "compare.json",
                                                            "report.html", *PNGS])
    assert _cli(monkeypatch, *args) == 2
    assert "--force" in capsys.readouterr().err
    assert _cli(monkeypatch, *args, "--force") == 0
    assert sorted(p.name for p in out.iterdir()) == sorted([".robotarena", "compare.json",
                                                            "report.html", *PNGS])


def test_worker_processes_give_the_serial_result() -> None:
    scenario = load_scenario("crossing", ["duration=0.3"])  # four robots that meet
    dts = [2e-3, 5e-4, 1e-3]
    serial = compare_scenario(scenario, dts, workers=1)
    seen: list[float] = []
    busy: list[int] = []  # while_busy runs in this process once the workers have started
    parallel = compare_scenario(scenario, dts, on_dt=lambda run: seen.append(run.dt),
                                workers=2, while_busy=lambda: busy.append(len(seen)))
    assert parallel.report == serial.report
    assert sorted(seen) == sorted(dts)
    assert busy == [0]
    for a, b in zip(serial.runs, parallel.runs, strict=True):
        assert a.dt == b.dt and a.steps == b.steps
        for name in ("analytic", "engine", "replay", "continuous"):
            for field in ("x", "y", "theta"):
                assert np.array_equal(getattr(getattr(a, name), field),
                                      getattr(getattr(b, name), field)), (a.dt, name, field)
        assert np.array_equal(a.force, b.force) and np.array_equal(a.torque, b.torque)


def test_plots_drawn_in_worker_processes_are_the_serial_ones(tmp_path: Path) -> None:
    from robotarena.scenarios.compare.plots import write_plots

    result = compare_scenario(load_scenario("seed_trajectory", ["duration=0.5"]),
                              [2e-3, 1e-3], workers=1)
    (tmp_path / "serial").mkdir()
    (tmp_path / "parallel").mkdir()
    serial = write_plots(result, tmp_path / "serial", workers=1)
    parallel = write_plots(result, tmp_path / "parallel", workers=2)
    assert [p.name for p in serial] == [p.name for p in parallel] == [
        "paths.png", "error_vs_time.png", "convergence.png"]
    for a, b in zip(serial, parallel, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_ctrl_c_stops_the_workers_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "interrupted-compare"
    entry = "from robotarena.scenarios.cli.main import main; main()"
    proc = subprocess.Popen([sys.executable, "-c", entry, "compare", "seed_path",
                             "--workers", "2", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)  # imported and computing in both workers
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert time.perf_counter() - sent < 10.0, "the workers went on after Ctrl-C"
    assert proc.returncode not in (0, 2), err
    assert not out.exists() and list(tmp_path.iterdir()) == []
    time.sleep(0.5)
    left = []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if str(out).encode() in cmdline.read_bytes():
                left.append(cmdline.parent.name)
        except OSError:
            pass  # the process ended while we looked
    assert left == [], "worker processes outlived the interrupted compare"


def test_workers_must_be_at_least_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert _cli(monkeypatch, "compare", "seed_path", "--workers", "0", "--out",
                str(tmp_path / "cmp")) == 2
    assert "--workers" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_convergence_plot_has_a_first_order_reference_through_the_finest_dt() -> None:
    from robotarena.scenarios.compare.plots import _first_order_reference

    class Axes:
        lines: list[tuple[np.ndarray, np.ndarray]] = []

        def loglog(self, x: np.ndarray, y: np.ndarray, *_: object, **__: object) -> None:
            self.lines.append((np.asarray(x), np.asarray(y)))

    runs = [run_dt(load_scenario("seed_trajectory", ["duration=0.3"]), dt) for dt in (2e-3, 1e-3)]
    dts = np.array([1e-3, 2e-3])
    ax = Axes()
    _first_order_reference(ax, sorted(runs, key=lambda r: r.dt), dts)
    [(x, y)] = ax.lines
    assert x[0] == pytest.approx(1e-3) and x[-1] == pytest.approx(2e-3)
    assert np.allclose(y / x, y[0] / x[0])  # slope 1 on log-log axes: error proportional to dt
    finest = float(min(runs, key=lambda r: r.dt).position_error["analytic_vs_continuous"].max())
    assert y[0] == pytest.approx(0.5 * finest)


def test_the_replay_without_contact_reads_moves_as_a_step_that_reads_them() -> None:
    """The open-loop replay skips reading the contacts (it never looks at them): its poses
    are bitwise those of world steps that read them, through the robots' collisions."""
    from robotarena.scenarios.compare.crosscheck import ModelRuns, replay_engine, run_models
    from robotarena.scenarios.run.simulation import build_world

    scenario = load_scenario("pileup", ["duration=4"])  # robots pushing into each other
    runs: ModelRuns = run_models(scenario, 1e-3)
    robots = scenario.robots_resolved()
    specs = [r.spec() for r in robots]
    starts = np.array([r.start for r in robots], dtype=np.float64)
    replay = replay_engine(scenario, specs, starts, 1e-3, runs.force, runs.torque)
    world = build_world(scenario, specs, starts, "engine")
    touched = 0
    for k in range(runs.steps):
        world.step(1e-3, runs.force[k], runs.torque[k])
        touched += world.contacts.a.size
        for field in ("x", "y", "theta"):
            assert getattr(replay, field)[k + 1].tolist() == getattr(world, field).tolist()
    assert touched > 0  # the robots did collide


def _sleep_long(task: int) -> int:
    time.sleep(30)
    return task


def test_ctrl_c_while_the_parent_imports_kills_the_workers() -> None:
    """A KeyboardInterrupt in while_busy (the parent's imports, while the workers run)
    stops the tasks at once, as one in the wait does: run_tasks returns True, no worker
    is left."""
    import multiprocessing

    from robotarena.scenarios.compare.pool import run_tasks

    def interrupted() -> None:
        raise KeyboardInterrupt

    before = {p.pid for p in multiprocessing.active_children()}
    start = time.monotonic()
    assert run_tasks(_sleep_long, [1, 2, 3], 2, lambda task, fut: None, interrupted) is True
    assert time.monotonic() - start < 10
    pids = [p.pid for p in multiprocessing.active_children() if p.pid not in before]
    # by pid, not Process.is_alive(): the pool's own thread may reap a killed worker first,
    # and is_alive() then reads True for a process that is gone
    deadline = time.monotonic() + 5
    while [pid for pid in pids if not _gone(pid)] and time.monotonic() < deadline:
        time.sleep(0.05)
    assert [pid for pid in pids if not _gone(pid)] == []


def _gone(pid: int | None) -> bool:
    """True when no process ``pid`` runs (none, or a zombie left to reap)."""
    import os

    if pid is None:
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def _die_after_task_2(task: int) -> int:
    if task == 2:  # the worker dies idle, 0.2 s after sending its result
        import os
        import threading

        threading.Timer(0.2, os._exit, (1,)).start()
    return task


def test_a_worker_dying_idle_breaks_run_tasks_loudly() -> None:
    """A worker that dies between tasks leaves a broken pool: run_tasks raises
    BrokenProcessPool rather than return with tasks never run."""
    from concurrent.futures.process import BrokenProcessPool

    from robotarena.scenarios.compare.pool import run_tasks

    seen: list[int] = []

    def slow_done(task: int, fut: Any) -> None:
        seen.append(fut.result())
        time.sleep(0.6)  # the worker dies meanwhile

    with pytest.raises(BrokenProcessPool):
        run_tasks(_die_after_task_2, [1, 2, 3, 4], 1, slow_done)
    assert seen[0] == 1 and 4 not in seen

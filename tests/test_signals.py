"""Stop signals: a run or a sweep stopped by SIGINT, SIGTERM, SIGHUP or SIGKILL keeps what it
recorded, says so, and leaves no process behind."""

from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest
from fault_support import children, forever, running, start, wait_for

from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run import runner
from robotarena.scenarios.run.simulation import Simulation
from robotarena.scenarios.sweep import driver
from robotarena.scenarios.sweep.driver import SweepConfig, run_sweep


def _interrupted_run_kept(out: Path, sig: signal.Signals) -> None:
    summary = json.loads((out / "summary.json").read_text())
    assert summary["run"]["status"] == "interrupted"
    assert summary["run"]["message"] == f"stopped by {sig.name}"
    # the robot under way was interrupted (it did not time out); the parked one stays parked
    assert {n: r["status"] for n, r in summary["robots"].items()} == {
        "mover": "interrupted", "parked": "parked"}
    t = np.unique(pq.read_table(out / "trajectory.parquet").column("t").to_numpy())
    assert t[0] == 0.0 and t[-1] == pytest.approx(summary["run"]["sim_time"]) and t[-1] > 2.0
    gaps = np.diff(t)  # every 20 Hz tick up to the stop, then the final state
    assert np.allclose(gaps[:-1], 0.05) and 0 < gaps[-1] <= 0.05 + 1e-9
    assert sorted(p.name for p in out.parent.iterdir()) == ["forever.yaml", "run"]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_stop_signal_ends_the_run_interrupted_with_its_data(
        tmp_path: Path, sig: signal.Signals) -> None:
    def signal_at_3_s(sim: Simulation) -> None:
        if sim.steps == 600:
            os.kill(os.getpid(), sig)

    scenario = load_scenario(forever(tmp_path))
    result = runner.run_scenario(scenario, tmp_path / "run", on_step=signal_at_3_s)
    assert result.status == "interrupted" and result.summary["run"]["steps"] == 600
    _interrupted_run_kept(tmp_path / "run", sig)


def test_sighup_from_a_closed_terminal_ends_the_run_like_ctrl_c(tmp_path: Path) -> None:
    out = tmp_path / "run"
    proc = start("run", str(forever(tmp_path)), "--out", str(out), "--no-progress")
    wait_for(str(tmp_path / ".run.partial-*/trajectory.parquet/part-000001.parquet"))
    os.kill(proc.pid, signal.SIGHUP)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    _interrupted_run_kept(out, signal.SIGHUP)


def test_a_second_signal_while_the_files_are_written_waits(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real_close = runner.TrajectoryRecorder.close

    def close_while_interrupted(self: Any) -> None:
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C again, in the middle of writing
        real_close(self)

    def first_ctrl_c(sim: Simulation) -> None:
        if sim.steps == 100:
            os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(runner.TrajectoryRecorder, "close", close_while_interrupted)
    try:
        result = runner.run_scenario(load_scenario("seed_trajectory"), tmp_path / "run",
                                     on_step=first_ctrl_c)
    except KeyboardInterrupt:
        pytest.fail("the second Ctrl-C broke off writing the run directory")
    assert result.status == "interrupted" and result.summary["run"]["steps"] == 100
    assert pq.read_table(tmp_path / "run" / "trajectory.parquet").num_rows == 11
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_a_sweep_stopped_by_sigterm_writes_its_tables_and_stops_its_workers(
        tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    proc = start("sweep", str(forever(tmp_path)), "--grid", "defaults.mass=1,2",
                 "--workers", "2", "--out", str(out), "--no-progress")
    wait_for(str(out / "runs/.*.partial-*/trajectory.parquet/part-000001.parquet"), count=2)
    workers = children(proc.pid)
    assert len(workers) >= 2
    os.kill(proc.pid, signal.SIGTERM)
    stopped = time.monotonic()
    while any(running(pid) for pid in workers) and time.monotonic() < stopped + 5.0:
        time.sleep(0.05)
    assert not any(running(pid) for pid in workers)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "2 run(s) not finished" in err
    rows = pq.read_table(out / "results.parquet").to_pylist()
    assert [r["status"] for r in rows] == ["interrupted", "interrupted"]
    for row in rows:  # each interrupted run kept its directory
        summary = json.loads((out / row["run_dir"] / "summary.json").read_text())
        assert summary["run"]["message"] == "stopped by SIGTERM"
    assert not list((out / "runs").glob(".*"))


def test_the_workers_of_a_killed_sweep_stop_and_keep_their_runs(tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    proc = start("sweep", str(forever(tmp_path)), "--grid", "defaults.mass=1,2",
                 "--workers", "2", "--out", str(out), "--no-progress")
    wait_for(str(out / "runs/.*.partial-*/trajectory.parquet/part-000001.parquet"), count=2)
    workers = children(proc.pid)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    killed = time.monotonic()
    try:
        while any(running(pid) for pid in workers) and time.monotonic() < killed + 5.0:
            time.sleep(0.05)
        assert not any(running(pid) for pid in workers)
    finally:
        for pid in workers:  # whatever this test's own sweep left behind
            if running(pid):
                os.kill(pid, signal.SIGKILL)
        proc.communicate(timeout=60)
    for run_dir in (out / "runs").iterdir():  # the runs in flight ended, interrupted
        summary = json.loads((run_dir / "summary.json").read_text())
        assert summary["run"]["status"] == "interrupted"


def test_a_signal_while_the_sweep_writes_its_tables_waits(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = driver.write_tables

    def interrupted_write(*args: Any) -> Any:
        os.kill(os.getpid(), signal.SIGINT)
        return real(*args)

    monkeypatch.setattr(driver, "write_tables", interrupted_write)
    try:
        result = run_sweep(SweepConfig(str(forever(tmp_path)), ["defaults.mass=1"],
                                       tmp_path / "sweep", workers=1, progress=False,
                                       overrides=["duration=0.2"]))
    except KeyboardInterrupt:
        pytest.fail("Ctrl-C broke off writing the sweep's tables")
    assert [p.name for p in result.files] == ["results.parquet", "results.csv", "sweep.html"]
    assert pq.read_table(tmp_path / "sweep" / "results.parquet").num_rows == 1

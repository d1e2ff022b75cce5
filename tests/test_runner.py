"""Running scenarios into run directories: outputs, statuses, determinism, faults."""

from __future__ import annotations

import csv
import hashlib
import json
import math
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest

from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario
from robotarena.scenarios.run.simulation import Simulation

ROBOTARENA = [sys.executable, "-c", "from robotarena.scenarios.cli.main import main; main()"]


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*ROBOTARENA, *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300, check=False)


def _events(run_dir: Path) -> list[dict[str, str]]:
    with (run_dir / "events.csv").open(encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _columns(run_dir: Path) -> dict[str, np.ndarray]:
    table = pq.read_table(run_dir / "trajectory.parquet")
    return {name: table.column(name).to_numpy(zero_copy_only=False)
            for name in table.column_names}


def _two_robots(path_a: list[list[float]], path_b: list[list[float]], **extra: Any
                ) -> dict[str, Any]:
    data: dict[str, Any] = {
        "name": "pair", "dt": 0.001, "duration": 6.0,
        "arena": {"size": [4.0, 2.0]},
        "robots": [
            {"name": "a", "start": [0.5, 1.0, 0.0], "path": path_a},
            {"name": "b", "start": [3.5, 1.0, math.pi], "path": path_b},
        ],
    }
    data.update(extra)
    return data


def test_head_on_robots_collide_without_interpenetrating(
        write_scenario: Callable[..., Path], tmp_path: Path) -> None:
    path = write_scenario(_two_robots([[3.5, 1.0]], [[0.5, 1.0]], duration=4.0))
    scenario = load_scenario(path)
    worst = 0.0

    def watch(sim: Simulation) -> None:
        nonlocal worst
        gap = math.hypot(sim.world.x[0] - sim.world.x[1], sim.world.y[0] - sim.world.y[1])
        worst = max(worst, 0.30 - gap)

    result = run_scenario(scenario, tmp_path / "run", on_step=watch)
    assert worst < 2e-3
    begins = [e for e in _events(result.run_dir) if e["kind"] == "contact_begin"]
    assert {(e["robot"], e["other"]) for e in begins} >= {("b", "a")}
    assert result.summary["robots"]["a"]["collisions"] >= 1
    assert result.summary["robots"]["b"]["collisions"] >= 1
    assert float(begins[0]["impulse"]) > 0


def test_robot_pushed_into_a_wall_stays_inside(
        write_scenario: Callable[..., Path], tmp_path: Path) -> None:
    data = _two_robots([[3.85, 1.0]], [], duration=12.0)
    # b is parked between a and the right wall, sideways, with little grip
    data["robots"][1].update(start=[3.2, 1.0, math.pi / 2], grip=0.1)
    data["robots"][0]["max_force"] = 5.0
    result = run_scenario(load_scenario(write_scenario(data)), tmp_path / "run")
    table = _columns(result.run_dir)
    bx = table["x"][table["robot"] == "b"]
    assert (bx + 0.15).max() < 4.0 + 1e-3
    assert bx[-1] > 3.8  # it really was pushed to the wall
    kinds = {(e["robot"], e["other"]) for e in _events(result.run_dir)
             if e["kind"] == "contact_begin"}
    assert ("b", "wall") in kinds


def test_blocked_waypoint_ends_stalled_and_the_others_go_on(
        write_scenario: Callable[..., Path], tmp_path: Path) -> None:
    data = {
        "name": "blocked", "duration": 12.0, "arena": {"size": [4.0, 4.0]},
        "obstacles": None,
        "robots": [
            {"name": "mover", "start": [0.5, 1.0, 0.0], "path": [[3.0, 1.0]]},
            {"name": "parked", "start": [3.0, 1.0, math.pi / 2], "path": []},  # grip holds
            {"name": "free", "start": [0.5, 3.0, 0.0], "path": [[2.0, 3.0]]},
        ],
    }
    del data["obstacles"]
    result = run_scenario(load_scenario(write_scenario(data)), tmp_path / "run")
    robots = result.summary["robots"]
    assert robots["mover"]["status"] == "stalled"
    assert robots["free"]["status"] == "completed"
    assert robots["parked"]["status"] == "parked"  # it had nothing to do
    assert robots["parked"]["completion_time"] is None
    assert result.status == "stalled"
    assert result.summary["run"]["sim_time"] < 12.0
    assert any(e["kind"] == "stalled" and e["robot"] == "mover" for e in _events(result.run_dir))


def test_run_directory_contents(tmp_path: Path) -> None:
    result = run_scenario(load_scenario("seed_trajectory", ["duration=2"]), tmp_path / "run")
    names = {p.name for p in result.run_dir.iterdir()}
    assert names >= {"scenario.yaml", "summary.json", "trajectory.parquet", "events.csv"}
    table = pq.read_table(result.run_dir / "trajectory.parquet")
    assert table.column_names == ["t", "robot", "x", "y", "theta", "v", "w", "force", "torque",
                                  "target_x", "target_y"]
    assert str(table.schema.field("robot").type) == "string"
    t = table.column("t").to_numpy()
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    assert np.allclose(np.diff(t), 0.01)  # record rate 100 Hz
    summary = json.loads((result.run_dir / "summary.json").read_text())
    assert set(summary["run"]) >= {"status", "sim_time", "wall_time", "steps",
                                   "real_time_factor", "seed", "model", "versions"}
    robot = next(iter(summary["robots"].values()))
    assert set(robot) >= {"status", "completion_time", "path_length", "collisions",
                          "tracking_error_rms", "max_speed"}
    assert summary["run"]["steps"] == 2000
    assert not any(p.name.startswith(".") for p in tmp_path.iterdir())  # temp dir renamed
    again = load_scenario(result.run_dir / "scenario.yaml")
    assert again.to_yaml() == (result.run_dir / "scenario.yaml").read_text()


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_same_scenario_and_seed_give_identical_trajectory_bytes(tmp_path: Path) -> None:
    scenario = load_scenario("crossing", ["duration=3"])
    first = run_scenario(scenario, tmp_path / "one")
    second = run_scenario(load_scenario("crossing", ["duration=3"]), tmp_path / "two")
    assert _sha(first.run_dir / "trajectory.parquet") == _sha(second.run_dir / "trajectory.parquet")
    assert _sha(first.run_dir / "events.csv") == _sha(second.run_dir / "events.csv")


def test_analytic_and_engine_agree_when_nothing_touches(tmp_path: Path) -> None:
    scenario = load_scenario("seed_path", ["duration=6"])
    engine = run_scenario(scenario, tmp_path / "engine", model="engine")
    analytic = run_scenario(scenario, tmp_path / "analytic", model="analytic")
    a = _columns(engine.run_dir)
    b = _columns(analytic.run_dir)
    assert len(a["x"]) == len(b["x"]) > 100
    assert np.max(np.hypot(a["x"] - b["x"], a["y"] - b["y"])) <= 1e-9
    assert analytic.summary["run"]["model"] == "analytic"


def test_divergence_is_reported_and_data_kept(tmp_path: Path) -> None:
    scenario = load_scenario("seed_trajectory", ["duration=3"])

    def poison(sim: Simulation) -> None:
        if sim.steps == 500:
            sim.world.robots.bodies[0].position = (float("nan"), 0.0)  # type: ignore[union-attr]

    result = run_scenario(scenario, tmp_path / "run", on_step=poison)
    assert result.status == "diverged"
    assert "step 501" in result.message and "robot" in result.message
    table = pq.read_table(result.run_dir / "trajectory.parquet")
    assert table.num_rows >= 50
    assert [r["status"] for r in result.summary["robots"].values()] == ["diverged"]
    assert any(e["kind"] == "diverged" for e in _events(result.run_dir))


def test_a_diverged_run_exits_3(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    code, out, err = run_cli(["run", "seed_trajectory", "--out", str(tmp_path / "run"),
                              "--set", "defaults.control.linear_speed.kp=1e9", "--set",
                              "defaults.control.linear_speed.saturation=1e9",
                              "--no-progress"], monkeypatch, capsys)
    assert code == 3 and out.startswith("diverged: ") and "left the arena" in err


def test_leaving_a_wide_arena_through_its_top_is_divergence(tmp_path: Path) -> None:
    # 4 m wide, 1 m high: y = 2.5 m is outside although it is less than the width
    scenario = load_scenario({"name": "wide", "duration": 1.0, "arena": {"size": [4.0, 1.0]},
                              "robots": [{"name": "r", "start": [0.5, 0.5, 0.0],
                                          "path": [[3.5, 0.5]]}]})

    def lift(sim: Simulation) -> None:
        if sim.steps == 100:
            sim.world.robots.bodies[0].position = (2.0, 2.5)  # type: ignore[union-attr]

    result = run_scenario(scenario, tmp_path / "run", on_step=lift)
    assert result.status == "diverged"
    assert "left the arena at (2, 2.5) m at step 101" in result.message


def test_cli_run_with_set_overrides(tmp_path: Path) -> None:
    out = tmp_path / "run"
    proc = _cli("run", "seed_trajectory", "--out", str(out), "--duration", "1",
                "--set", "defaults.mass=2", "--set", "robots[0].path=[[1.0, 0.6]]")
    assert proc.returncode == 0, proc.stderr
    resolved = load_scenario(out / "scenario.yaml")
    robot = resolved.robots_resolved()[0]
    assert robot.mass == 2.0
    assert robot.path == [(1.0, 0.6)]
    assert resolved.duration == 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "defaults.mas=2"], "mass"),
        (["--set", "defaults.mass=-1"], "defaults.mass"),
        (["--model", "quantum"], "analytic"),
        (["--set", "dt=0.05"], "unstable"),
    ],
)
def test_cli_run_bad_input_exits_2_and_writes_nothing(
        tmp_path: Path, args: list[str], message: str) -> None:
    out = tmp_path / "run"
    proc = _cli("run", "seed_trajectory", "--out", str(out), *args)
    assert proc.returncode == 2, proc.stderr
    assert message in proc.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_a_run_directory_is_replaced_only_with_force_and_a_user_directory_never(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    def cli(out: Path, duration: str, *extra: str) -> tuple[int, str]:
        code, _, err = run_cli(["run", "seed_trajectory", "--out", str(out), "--duration",
                                duration, "--no-progress", *extra], monkeypatch, capsys)
        return code, err

    out = tmp_path / "run"
    assert cli(out, "0.2")[0] == 0
    first = (out / "summary.json").read_text()
    code, err = cli(out, "0.3")
    assert code == 2 and "--force" in err
    assert (out / "summary.json").read_text() == first
    assert cli(out, "0.3", "--force")[0] == 0
    assert json.loads((out / "summary.json").read_text())["run"]["steps"] == 300
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "keep.txt").write_text("x")
    code, err = cli(mine, "0.2", "--force")
    assert code == 2 and f"--out {mine} is not empty" in err
    assert [p.name for p in mine.iterdir()] == ["keep.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "run"]


def test_timed_out_run_records_its_final_state(tmp_path: Path) -> None:
    scenario = load_scenario("crossing", ["duration=1", "record.rate=30"])
    result = run_scenario(scenario, tmp_path / "run")
    assert result.status == "timed_out"
    t = _columns(result.run_dir)["t"]
    assert t[-1] == pytest.approx(result.summary["run"]["sim_time"])


def test_a_record_rate_that_does_not_divide_the_step_rate_is_kept(tmp_path: Path) -> None:
    # 30 Hz at dt = 1 ms: ticks by time, 33 or 34 steps apart, exactly 30 a second
    scenario = load_scenario("crossing", ["duration=2", "record.rate=30"])
    result = run_scenario(scenario, tmp_path / "run")
    ticks = np.unique(_columns(result.run_dir)["t"])
    due = np.arange(61) / 30.0
    assert ticks.size == due.size
    late = ticks - due
    assert late.min() >= -1e-12 and late.max() < scenario.dt  # first step at or after k/30
    assert set(np.round(np.diff(ticks) / scenario.dt).astype(int).tolist()) == {33, 34}


def test_write_failure_leaves_nothing_behind(tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    import robotarena.scenarios.run.runner as runner
    from robotarena.scenarios.errors import UserError

    def broken(*_args: object, **_kwargs: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(runner, "TrajectoryRecorder", broken)
    with pytest.raises(UserError, match="No space left"):
        run_scenario(load_scenario("seed_trajectory"), tmp_path / "run")
    assert list(tmp_path.iterdir()) == []


def test_a_record_tick_that_falls_on_a_step_is_recorded_at_that_step(tmp_path: Path) -> None:
    # dt = 0.7 ms, 100 Hz: tick j is due at step 100 j / 7, a whole step for j = 7, 14, ...
    # (step 100 * 0.07 is 6.999999999999999 in floating point: without the tolerance the
    # row at 0.07 s would land a step late)
    scenario = load_scenario("seed_trajectory", ["dt=0.0007", "duration=0.2"])
    result = run_scenario(scenario, tmp_path / "run")
    steps = np.round(np.unique(_columns(result.run_dir)["t"]) / 0.0007).astype(int)
    due = [-(-100 * j // 7) for j in range(21)]  # ceil(100 j / 7), exactly
    assert steps.tolist() == due  # the run's 286 steps end on tick 20
    assert 100 in steps and 200 in steps


@pytest.mark.parametrize(("robots", "status"), [
    (["completed", "stalled", "timed_out"], "timed_out"),  # someone ran out of time
    (["completed", "stalled"], "stalled"),
    (["completed", "completed"], "completed"),
    (["stalled", "timed_out", "interrupted"], "timed_out"),
])
def test_a_run_times_out_when_any_robot_did_else_stalls(robots: list[str], status: str) -> None:
    from robotarena.scenarios.run.runner import run_status

    assert run_status(robots, "") == status
    assert run_status(robots, "interrupted") == "interrupted"


@pytest.mark.parametrize("command", ["run", "sweep"])
def test_a_bad_duration_is_blamed_on_duration_not_set(
        command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    grid = ["--grid", "defaults.mass=1"] if command == "sweep" else []
    for value in ("nan", "-1"):
        code, _, err = run_cli([command, "seed_trajectory", *grid, "--duration", value,
                                "--out", str(tmp_path / "out")], monkeypatch, capsys)
        assert code == 2
        assert err.startswith(f"error: --duration {float(value)!r} is not allowed")
        assert "--set" not in err
    assert list(tmp_path.iterdir()) == []

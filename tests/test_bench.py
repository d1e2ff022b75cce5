"""``robotarena bench``: end to end for tiny N, the JSON it writes, and what it measures."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pymunk
import pytest
from cli_support import run_cli

from robotarena.scenarios.bench.stages import STAGES, stage_times, staged_step
from robotarena.scenarios.bench.suite import (
    RADIUS,
    bench_scenario,
    engine_only_arena,
    format_table,
    run_bench,
    seed_robot,
)
from robotarena.scenarios.run.simulation import Simulation

KEYS = {"robotarena", "n", "arena", "engine_only", "seed_style", "render_fps",
        "contacts_per_robot"}




def test_bench_command_prints_the_table_and_writes_json(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out_file = tmp_path / "bench.json"
    code, out, err = run_cli(["bench", "--robots", "1,4", "--seconds", "0.02", "--repeats", "2",
                              "--json", str(out_file)], monkeypatch, capsys)
    assert code == 0, err
    rows = json.loads(out_file.read_text(encoding="utf-8"))
    assert [row["n"] for row in rows] == [1, 4]
    for row in rows:
        assert set(row) == KEYS | {"lidar"}
        assert row["lidar"]["n"] == row["n"] and set(row["lidar"]["cpu_ms"]) == {"32", "64"}
        for key in ("arena", "engine_only", "seed_style", "render_fps"):
            assert isinstance(row[key], float) and math.isfinite(row[key]) and row[key] > 0
        assert row["contacts_per_robot"] >= 0
    lines = out.splitlines()
    assert "arena/engine" in lines[1] and "arena/seed" in lines[1]
    table = {int(line.split()[0]): line.split() for line in lines[2:4]}
    assert sorted(table) == [1, 4]
    assert lines[4].startswith("lidar:") and [line.split()[0] for line in lines[6:]] == ["1", "4"]
    # the ratio columns are the ratios of the printed rates of the same run
    four = rows[1]
    assert float(table[4][5]) == pytest.approx(four["arena"] / four["engine_only"], abs=0.006)
    assert float(table[4][6]) == pytest.approx(four["arena"] / four["seed_style"], abs=0.06)


@pytest.mark.parametrize("args, message", [
    (["--robots", "0,10"], "robot count"),
    (["--robots", "ten"], "robot count"),
    (["--seconds", "0"], "--seconds"),
    (["--repeats", "0"], "--repeats"),
])
def test_bench_rejects_bad_options(args: list[str], message: str, monkeypatch: pytest.MonkeyPatch,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["bench", *args], monkeypatch, capsys)
    assert code == 2
    assert message in err


def test_without_render_there_is_no_render_column_value() -> None:
    rows = run_bench([2], seconds=0.01, repeats=1, render=False)
    assert rows[0].render_fps is None
    assert rows[0].as_json()["render_fps"] is None
    assert " - " in format_table(rows, 0.01, 1)


def test_bench_scenario_robots_collide_and_stay_inside() -> None:
    scenario = bench_scenario(16)
    sim = Simulation(scenario)
    starts = sim.starts
    gaps = np.hypot(*(starts[:, None, :2] - starts[None, :, :2]).transpose(2, 0, 1))
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() >= 2 * RADIUS  # a valid start: nobody overlaps
    robot_pairs = 0
    for _ in range(1000):
        change = sim.step()
        robot_pairs += int((change.begin_b >= 0).sum())
        assert sim.divergence() is None
    assert robot_pairs > 0  # robot-robot contacts really happen
    assert len(bench_scenario(16, seed=1).robots_resolved()) == 16


def test_engine_only_has_the_bodies_but_no_grip_joints() -> None:
    sim = Simulation(bench_scenario(9))
    for _ in range(50):
        sim.step()
    bare = engine_only_arena(sim)
    assert len(bare.space.constraints) == 0
    assert len(sim.world.space.constraints) == 9
    kinds = [b.body_type for b in bare.space.bodies]
    assert kinds.count(pymunk.Body.DYNAMIC) == 9
    assert pymunk.Body.KINEMATIC not in kinds  # no rails (they live in a rail space)
    assert np.array_equal(bare.x, sim.world.x) and np.array_equal(bare.theta, sim.world.theta)
    assert bare.robots.bodies[3].velocity.x == sim.world.robots.vx[3]


def test_seed_style_robots_do_the_fleets_math() -> None:
    """One plain-Python object per robot computes what the vectorised fleet computes (no
    physics: compare with the analytic model)."""
    sim = Simulation(bench_scenario(5), model="analytic")
    seeds = [seed_robot(robot, sim.dt) for robot in sim.robots]
    for _ in range(1500):
        sim.step()
        for robot in seeds:
            robot.step()
    x = np.array([robot.x for robot in seeds])
    y = np.array([robot.y for robot in seeds])
    assert np.max(np.hypot(x - sim.world.x, y - sim.world.y)) <= 1e-9
    assert np.max(np.hypot(x - sim.starts[:, 0], y - sim.starts[:, 1])) > 0.2  # they moved


def test_staged_steps_leave_the_simulation_exactly_as_step_does() -> None:
    """The stage breakdown times the real step: same phases, same order, same state."""
    plain, staged = Simulation(bench_scenario(9)), Simulation(bench_scenario(9))
    for _ in range(1200):
        plain.step()
        seconds = staged_step(staged)
        assert len(seconds) == len(STAGES) and min(seconds) >= 0.0
    for name in ("x", "y", "theta", "v", "w"):
        assert np.array_equal(getattr(plain.world, name), getattr(staged.world, name)), name
    assert plain.steps == staged.steps and plain.t == staged.t
    assert np.array_equal(plain.metrics.path_length, staged.metrics.path_length)
    assert np.array_equal(plain.metrics.collisions, staged.metrics.collisions)
    assert plain.metrics.collisions.sum() > 0  # contacts happened on the way
    assert np.array_equal(plain.world.contacts.key, staged.world.contacts.key)
    means = stage_times(staged, 20)
    assert list(means) == list(STAGES) and means["engine"] > 0.0


def test_bench_stages_option_prints_and_writes_the_breakdown(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out_file = tmp_path / "bench.json"
    code, out, err = run_cli(["bench", "--robots", "3", "--seconds", "0.02", "--repeats", "1",
                              "--no-render", "--no-lidar", "--stages", "--json",
                              str(out_file)],
                             monkeypatch, capsys)
    assert code == 0, err
    row = json.loads(out_file.read_text(encoding="utf-8"))[0]
    assert set(row) == KEYS | {"stages_us"} and list(row["stages_us"]) == list(STAGES)
    lines = out.splitlines()
    head = lines.index(next(line for line in lines if line.startswith("where")))
    assert lines[head + 1].split() == ["N", *STAGES, "total"]
    cells = lines[head + 2].split()
    assert cells[0] == "3"
    assert float(cells[-1]) == pytest.approx(sum(row["stages_us"].values()), abs=0.1)


def test_bench_commands_times_whole_commands_in_fresh_processes(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from robotarena.scenarios.bench import commands

    cheap = {"list": ("list",), "run seed_path": ("run", "seed_path", "--duration", "0.05",
                                                  "--no-progress", "--out", "{out}")}
    monkeypatch.setattr(commands, "COMMANDS", cheap)
    out_file = tmp_path / "bench.json"
    code, out, err = run_cli(["bench", "--commands", "--repeats", "2", "--json", str(out_file)],
                             monkeypatch, capsys)
    assert code == 0, err
    rows = json.loads(out_file.read_text(encoding="utf-8"))
    assert [row["command"] for row in rows] == ["list", "run seed_path"]  # no robot rows
    for row in rows:
        assert len(row["seconds"]) == 2 and all(0 < s < 60 for s in row["seconds"])
        assert row["median"] == pytest.approx(sum(row["seconds"]) / 2)
    printed = {line.split()[0]: line.split() for line in out.splitlines()[2:]}
    assert float(printed["list"][1]) == pytest.approx(rows[0]["median"], abs=0.006)
    assert list(tmp_path.iterdir()) == [out_file]  # the runs wrote into a temporary folder


def test_a_failing_command_is_reported_with_its_error(monkeypatch: pytest.MonkeyPatch) -> None:
    from robotarena.scenarios.bench import commands

    with pytest.raises(RuntimeError, match="no-such-scenario"):
        commands.time_command(("validate", "no-such-scenario"), 1, Path.cwd())

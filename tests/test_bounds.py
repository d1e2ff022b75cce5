"""Bounds for memory and work: each input that used to exhaust memory, overflow or run
without end is a clean exit 2 naming the field and the limit; MemoryError during a run ends
it failed with its summary; the lidar's culling grid stays small without changing a hit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cli_support import run_cli

from robotarena.scenarios import Simulation, limits, load_scenario
from robotarena.scenarios.checking.budget import check_budget


@pytest.mark.parametrize(("sets", "expected"), [
    (["defaults.sensors.lidar={range: 1e-4}"],
     "defaults.sensors.lidar.range: 0.0001 m does not reach past robot 'west''s own radius"),
    (["defaults.sensors.lidar={range: 1e-9}"], "allowed: range > radius"),
    (["defaults.sensors.lidar={range: 1e-300}"], "allowed: range > radius"),
    (["defaults.sensors.neighbours={k: 1000000000}"],
     "defaults.sensors.neighbours.k: must be <= 50000, got 1000000000"),
    (["defaults.sensors.neighbours={k: 9223372036854775808}"], "must be <= 50000"),
    (["control_dt=1e308"], "control_dt: must be <= 1000000.0, got 1e+308"),
    (["control_dt=1e5"], "control_dt: 100000 s is longer than the duration (10 s)"),
    (["arena.size=[1e19, 1e19]"], "arena.size[0]: must be <= 1000000.0, got 1e+19"),
    (["arena.size=[1e308, 1e308]", "defaults.sensors.lidar={range: 4}"],
     "arena.size[0]: must be <= 1000000.0"),
    (["arena.obstacles=[{type: circle, center: [1e19, 2], radius: 1}]"],
     "arena.obstacles[0].center[0]: must be <= 1000000.0"),
])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_the_cases_that_exhausted_memory_or_overflowed_exit_2(
        sets: list[str], expected: str, command: str, tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    args = [command, "crossing", *[a for s in sets for a in ("--set", s)]]
    if command == "run":
        args += ["--out", str(tmp_path / "run"), "--no-progress"]
    code, _, err = run_cli(args, monkeypatch, capsys)
    assert code == 2, err
    assert expected in err
    assert "Traceback" not in err
    assert not (tmp_path / "run").exists()


def test_sweeps_and_bench_are_bounded_before_any_work(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    masses = ",".join(str(1 + i / 1000) for i in range(1000))
    radii = ",".join(str(0.1 + i / 10000) for i in range(991))
    out = tmp_path / "sweep"
    code, _, err = run_cli(["sweep", "crossing", "--grid", f"defaults.mass={masses}",
                            "--grid", f"defaults.radius={radii}", "--out", str(out)],
                           monkeypatch, capsys)
    assert code == 2
    assert "the sweep has 1000 x 991 grid points x 1 repeats = 991,000 runs; allowed: at " \
           "most 100,000 runs" in err
    code, _, err = run_cli(["sweep", "crossing", "--grid", "defaults.mass=1,2", "--repeat",
                            "1000000000", "--out", str(out)], monkeypatch, capsys)
    assert code == 2 and "2,000,000,000 runs" in err
    assert not out.exists()
    code, _, err = run_cli(["bench", "--robots", "100000000"], monkeypatch, capsys)
    assert code == 2
    assert "100,000,000 robots is too many; allowed: at most 50,000" in err


def test_a_run_too_large_for_the_machine_is_refused_with_the_estimate() -> None:
    scenario = load_scenario("crossing", ["defaults.sensors.neighbours={k: 4}"])
    assert load_scenario("crossing", ["defaults.sensors.neighbours={k: 8}"])  # k > N is legal
    placed = scenario._placed()
    assert check_budget(placed, scenario.robots, available=2**40) == []
    need = limits.run_memory_bytes(4, 16, 0)
    problems = check_budget(placed, scenario.robots, available=need - 1)
    assert [p.path for p in problems] == ["robots"]
    assert "4 robots with 16 neighbour slots (sum of k) and 0 lidar rays need at least" \
        in problems[0].message
    assert check_budget(placed, scenario.robots, available=need) == []
    assert limits.machine_memory_bytes() is None or limits.machine_memory_bytes() > 2**20


@pytest.mark.parametrize(("error", "said"), [
    ("memory", "closing trajectory.parquet ran out of memory at t = 0.500 s"),
    ("threads", "closing trajectory.parquet failed at t = 0.500 s (ArrowException: Failed "
                "to launch worker thread)"),
])
def test_a_memory_error_while_closing_ends_the_run_failed_with_its_summary(
        error: str, said: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """As under ``ulimit -v 700000`` merging the Parquet parts of 5,000 robots (pyarrow
    then cannot start its threads): the parts stay readable."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from robotarena.world.record import recorder

    def no_memory(*_args: Any, **_kwargs: Any) -> Any:
        if error == "memory":
            raise MemoryError
        raise pa.ArrowException("Failed to launch worker thread")

    monkeypatch.setattr(recorder.pq, "ParquetWriter", no_memory)
    out = tmp_path / "run"
    code, _, err = run_cli(["run", "crossing", "--duration", "0.5", "--out", str(out),
                            "--no-progress"], monkeypatch, capsys)
    assert code == 1, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["run"]["status"] == "failed"
    assert said in summary["run"]["message"]
    monkeypatch.undo()
    assert pq.read_table(out / "trajectory.parquet").num_rows == 4 * 51


def test_a_memory_error_in_a_step_ends_the_run_failed_with_the_data_so_far(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from robotarena.scenarios import run_scenario

    calls = {"n": 0}
    original = Simulation.step

    def step(self: Simulation) -> Any:
        calls["n"] += 1
        if calls["n"] == 200:
            raise MemoryError("Unable to allocate 1.25 GiB")
        return original(self)

    monkeypatch.setattr(Simulation, "step", step)
    result = run_scenario(load_scenario("crossing"), tmp_path / "run")
    assert result.status == "failed"
    assert result.message.startswith("ran out of memory at t = 0.199 s (MemoryError: Unable")
    assert (tmp_path / "run" / "summary.json").is_file()


def test_a_coarser_culling_grid_finds_the_same_hits(monkeypatch: pytest.MonkeyPatch) -> None:
    from robotarena.world.lidar import scene as lidar_scene

    def scans() -> list[np.ndarray]:
        sim = Simulation(load_scenario("warehouse_lidar", ["defaults.sensors.lidar.range=0.6"]))
        assert sim.sensing is not None
        lidar = next(s for s in sim.sensing.sensors if s.field == "lidar")
        grid = lidar.models[0].lidar.scene._primitives
        shapes.append((grid.nx, grid.ny))
        out = []
        for _ in range(40):
            for _ in range(25):
                sim.step()
            out += [s.copy() for s in sim.sensing.readings(np.arange(sim.n))[2]
                    if s is not None]
        return out

    shapes: list[tuple[int, int]] = []
    fine = scans()
    assert len(fine) > 40
    monkeypatch.setattr(lidar_scene, "MAX_GRID_SIDE", 5)  # cells of a fifth of the arena
    coarse = scans()
    assert shapes[0][0] > 10 and max(shapes[1]) == 5  # the grid did change
    assert all(np.array_equal(a, b) for a, b in zip(fine, coarse, strict=True))


@pytest.mark.parametrize("field", ["record.sensors", "render.paths", "render.legend",
                                   "defaults.control.linear_speed.antiwindup"])
@pytest.mark.parametrize("value", ["'yes'", "'on'", "1", "0", "'true'"])
def test_flags_take_true_or_false_only(field: str, value: str) -> None:
    """The strings (quoted: YAML itself reads a bare yes as true) and numbers are refused."""
    from robotarena.scenarios.errors import ScenarioError

    with pytest.raises(ScenarioError, match=rf"{field}: must be true or false, got "):
        load_scenario("crossing", [f"{field}={value}"])
    assert load_scenario("crossing", [f"{field}=false"]) is not None


def test_a_grid_key_inside_another_is_refused(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sweep"
    code, _, err = run_cli(["sweep", "crossing", "--grid", "arena.size=[4,4],[5,5]",
                            "--grid", "arena.size[0]=4,6", "--out", str(out)],
                           monkeypatch, capsys)
    assert code == 2
    assert "--grid arena.size and --grid arena.size[0] set the same field" in err
    code, _, err = run_cli(["sweep", "crossing", "--grid", "defaults.control={mode: "
                            "speed_profile}", "--set", "defaults.control.polar.v_max=1",
                            "--out", str(out)], monkeypatch, capsys)
    assert code == 2 and "set the same field; drop one" in err
    assert not out.exists()


@pytest.mark.parametrize("timeout", ["inf", "nan", "0", "1e300"])
def test_a_scheduler_timeout_out_of_range_is_refused(
        timeout: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["sweep", "crossing", "--grid", "defaults.mass=1,2", "--scheduler",
                            "tcp://127.0.0.1:1", "--scheduler-timeout", timeout, "--out",
                            str(tmp_path / "sweep")], monkeypatch, capsys)
    assert code == 2, err
    assert "--scheduler-timeout must be a number of seconds in (0, 3600]" in err

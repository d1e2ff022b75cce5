"""robotarena sweep: grids, run directories, the results table, resume, failures, Dask."""

from __future__ import annotations

import itertools
import json
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest
import yaml

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.sweep import executors as sweep_exec
from robotarena.scenarios.sweep.driver import SweepConfig, SweepResult, run_sweep
from robotarena.scenarios.sweep.grid import parse_grid, parse_grids, plan_runs, split_values
from robotarena.scenarios.sweep.worker import RunTask, execute_run

TINY = {
    "name": "tiny",
    "dt": 0.005,
    "duration": 4.0,
    "arena": {"size": [2.0, 2.0]},
    "robots": [{"name": "r1", "start": [0.5, 0.5, 0.0], "path": [[0.8, 0.5]]}],
    "record": {"rate": 20},
}
MASSES = [1, 2]
GAINS = [1.0, 2.0]
GRID = ["defaults.mass=1,2", "defaults.control.polar.kp_linear=1.0,2.0"]
COMPARED = ["run_id", "defaults.mass", "defaults.control.polar.kp_linear", "repeat", "seed",
            "status", "robots", "robots_completed", "completion_time_mean",
            "completion_time_max", "collisions", "tracking_error_rms_mean",
            "path_length_mean", "sim_time", "run_dir", "message"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("scenario") / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY, sort_keys=False), encoding="utf-8")
    return path


def sweep(scenario: Path, out: Path, grid: list[str] = GRID, **kw: Any) -> SweepResult:
    kw.setdefault("workers", 2)
    return run_sweep(SweepConfig(str(scenario), grid, out, progress=False, **kw))


def table(out: Path) -> list[dict[str, Any]]:
    return pq.read_table(out / "results.parquet").to_pylist()


def compared(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: row[k] for k in COMPARED} for row in rows]


@pytest.fixture(scope="module")
def local_sweep(tiny: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("local") / "sweep"
    sweep(tiny, out)
    return out


# ------------------------------------------------------------------ grid syntax and plan


def test_values_split_at_top_level_commas_only() -> None:
    assert split_values("1,2.5,x") == ["1", "2.5", "x"]
    assert split_values("[2,2],[3,3]") == ["[2,2]", "[3,3]"]
    assert split_values("'a,b',{k: 1, j: 2}") == ["'a,b'", "{k: 1, j: 2}"]
    with pytest.raises(ValueError, match="unclosed bracket"):
        split_values("[1,2")


def test_grid_values_parse_like_set_values() -> None:
    axis = parse_grid("arena.size=[2,2],[3, 3]")
    assert axis.key == "arena.size"
    assert axis.values == ([2, 2], [3, 3])
    assert parse_grid("control_dt=null,0.002").values == (None, 0.002)
    with pytest.raises(UserError, match="given twice"):
        parse_grid("defaults.mass=1,1")
    with pytest.raises(UserError, match="empty value"):
        parse_grid("defaults.mass=1,,2")
    with pytest.raises(UserError, match="at least one --grid"):
        parse_grids([])


def test_run_ids_are_stable_readable_and_order_independent(tiny: Path) -> None:
    raw = yaml.safe_load(tiny.read_text())
    a = plan_runs(raw, "tiny", parse_grids(GRID), repeat=2)
    b = plan_runs(raw, "tiny", parse_grids(list(reversed(GRID))), repeat=2)
    assert sorted(s.run_id for s in a) == sorted(s.run_id for s in b)
    assert len({s.run_id for s in a}) == 8
    first = a[0]
    assert first.run_id.startswith("kp_linear-1.0_mass-1_r0-")
    assert [(s.repeat, s.seed) for s in a[:2]] == [(0, 0), (1, 1)]
    assert "seed=1" in a[1].overrides
    same_name = parse_grids(["robots[0].mass=1", "defaults.mass=2"])
    ids = plan_runs(raw, "tiny", same_name, repeat=1)
    assert ids[0].run_id.startswith("defaults.mass-2_robots0.mass-1_r0-")


# ------------------------------------------------------------------ runs and table


def test_2x2_grid_gives_four_run_dirs_and_a_matching_table(local_sweep: Path) -> None:
    rows = table(local_sweep)
    assert len(rows) == 4
    assert len(list((local_sweep / "runs").iterdir())) == 4
    combos = {(r["defaults.mass"], r["defaults.control.polar.kp_linear"]) for r in rows}
    assert combos == set(itertools.product(MASSES, GAINS))
    for row in rows:
        run_dir = local_sweep / row["run_dir"]
        scenario = yaml.safe_load((run_dir / "scenario.yaml").read_text())
        robot = scenario["robots"][0]
        assert robot["mass"] == row["defaults.mass"]
        assert robot["control"]["polar"]["kp_linear"] == row["defaults.control.polar.kp_linear"]
        summary = json.loads((run_dir / "summary.json").read_text())
        assert row["status"] == summary["run"]["status"]
        assert row["tracking_error_rms_mean"] == summary["robots"]["r1"]["tracking_error_rms"]
        assert row["robots"] == 1 and row["collisions"] == 0
    # stronger gain reaches the target sooner
    fast = [r for r in rows if r["defaults.control.polar.kp_linear"] == 2.0]
    assert all(r["status"] == "completed" and r["completion_time_max"] > 0 for r in fast)
    csv_lines = (local_sweep / "results.csv").read_text().splitlines()
    assert csv_lines[0].split(",")[:3] == ["run_id", "defaults.mass",
                                          "defaults.control.polar.kp_linear"]
    assert len(csv_lines) == 5
    page = (local_sweep / "sweep.html").read_text()
    assert page.count("data:image/png;base64,") == 2
    assert all(r["run_id"] in page for r in rows)


def test_report_adds_each_runs_page_and_the_table_links_to_it(local_sweep: Path,
                                                               tiny: Path, tmp_path: Path) -> None:
    import re
    import shutil

    page = (local_sweep / "sweep.html").read_text()
    links = re.findall(r'<td class="id"><a href="([^"]+)">', page)
    assert len(links) == 4 and all(link.endswith("/summary.json") for link in links)
    assert all((local_sweep / link).is_file() for link in links)
    out = tmp_path / "sweep"
    shutil.copytree(local_sweep, out)
    summaries = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/summary.json")}
    result = sweep(tiny, out, report=True)
    assert (result.skipped, result.ran) == (0, 4)  # finished runs: only their pages are made
    assert {p: p.stat().st_mtime_ns for p in out.glob("runs/*/summary.json")} == summaries
    page = (out / "sweep.html").read_text()
    links = re.findall(r'<td class="id"><a href="([^"]+)">', page)
    assert len(links) == 4 and all(link.endswith("/report.html") for link in links)
    assert all("robotarena report: tiny" in (out / link).read_text() for link in links)
    again = sweep(tiny, out, report=True)
    assert (again.skipped, again.ran) == (4, 0)


def test_resume_skips_finished_runs_and_redoes_unfinished(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    sweep(tiny, out)
    runs = sorted((out / "runs").iterdir())
    mtimes = {p.name: (p / "summary.json").stat().st_mtime_ns for p in runs}
    deleted, unfinished = runs[0], runs[1]
    subprocess.run(["rm", "-r", str(deleted)], check=True)
    summary = json.loads((unfinished / "summary.json").read_text())
    summary["run"]["status"] = "interrupted"
    (unfinished / "summary.json").write_text(json.dumps(summary))
    result = sweep(tiny, out)
    assert (result.skipped, result.ran, len(result.rows)) == (2, 2, 4)
    after = {p.name: (p / "summary.json").stat().st_mtime_ns for p in (out / "runs").iterdir()}
    assert set(after) == set(mtimes)
    for name in mtimes:
        if name in (deleted.name, unfinished.name):
            continue
        assert after[name] == mtimes[name]
    assert json.loads((unfinished / "summary.json").read_text())["run"]["status"] != (
        "interrupted")


def test_a_different_sweep_into_an_existing_one_is_refused_even_with_force(
        local_sweep: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    before = {p: p.read_bytes() for p in sorted(local_sweep.rglob("*")) if p.is_file()}
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump({**TINY, "name": "other"}), encoding="utf-8")
    manifest = local_sweep / "sweep.json"
    for scenario, grid, extra, differs in [
            (None, ["--grid", "defaults.mass=1"], [], "grid"),
            (None, GRID_ARGS, ["--duration", "3"], "overrides"),
            (None, GRID_ARGS, ["--model", "analytic"], "model"),
            (None, GRID_ARGS, ["--repeat", "2"], "repeat"),
            (other, GRID_ARGS, [], "scenario")]:
        for force in ([], ["--force"]):
            code, err = cli(["sweep", str(scenario or _tiny_of(local_sweep)), *grid, *extra,
                             *force, "--out", str(local_sweep), "--no-progress"],
                            monkeypatch, capsys)
            assert code == 2, err
            assert f"holds a different sweep ({manifest}: {differs} " in err
            assert "--force" in err and "Traceback" not in err
    assert {p: p.read_bytes() for p in sorted(local_sweep.rglob("*")) if p.is_file()} == before


GRID_ARGS = [arg for g in GRID for arg in ("--grid", g)]


def _tiny_of(sweep_dir: Path) -> str:
    return str(json.loads((sweep_dir / "sweep.json").read_text())["scenario"])


def test_force_reruns_every_finished_run_and_stale_partials_are_cleaned(
        tiny: Path, tmp_path: Path) -> None:
    from robotarena.scenarios.run.outdir import write_marker

    out = tmp_path / "sweep"
    grid = ["defaults.mass=1,2"]
    sweep(tiny, out, grid=grid, workers=1)
    runs = sorted((out / "runs").iterdir())
    mtimes = [(p / "summary.json").stat().st_mtime_ns for p in runs]
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = out / "runs" / f".{runs[0].name}.partial-{dead.pid}"  # a worker killed mid-run
    stale.mkdir()
    write_marker(stale, "run")
    forced = sweep(tiny, out, grid=grid, workers=1, force=True)
    assert (forced.skipped, forced.ran, len(forced.rows)) == (0, 2, 2)
    assert not stale.exists()
    assert all((p / "summary.json").stat().st_mtime_ns > m
               for p, m in zip(runs, mtimes, strict=True))


def test_a_diverging_variant_is_recorded_and_the_others_go_on(tiny: Path,
                                                              tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    result = sweep(tiny, out, grid=["defaults.control.linear_speed.kp=10,1e6"],
                   overrides=["defaults.control.linear_speed.saturation=1e6"])
    rows = {r["defaults.control.linear_speed.kp"]: r for r in table(out)}
    assert rows[1e6]["status"] == "diverged"
    assert "left the arena" in rows[1e6]["message"]
    assert rows[10.0]["status"] in ("completed", "timed_out")
    assert rows[10.0]["message"] == ""
    assert len(result.rows) == 2


def test_a_run_that_raises_comes_back_failed(tiny: Path, tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(*_: Any, **__: Any) -> None:
        raise RuntimeError("solver exploded")

    monkeypatch.setattr("robotarena.scenarios.run.runner.run_scenario", broken)
    raw = yaml.safe_load(tiny.read_text())
    outcome = execute_run(RunTask("x", str(tmp_path / "x"), raw, "tiny", ("defaults.mass=2",)))
    assert outcome.status == "failed"
    assert outcome.message == "RuntimeError: solver exploded"
    assert outcome.summary is None


def test_interrupt_keeps_finished_runs_and_a_rerun_completes(
        tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real_add = sweep_exec.SweepProgress.add

    def add_then_interrupt(self: sweep_exec.SweepProgress, outcome: Any) -> None:
        real_add(self, outcome)
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep_exec.SweepProgress, "add", add_then_interrupt)
    out = tmp_path / "sweep"
    result = sweep(tiny, out, workers=1)
    assert result.interrupted
    assert len(result.rows) == 1 and len(table(out)) == 1
    monkeypatch.undo()
    again = sweep(tiny, out, workers=1)
    assert not again.interrupted
    assert (again.skipped, again.ran, len(table(out))) == (1, 3, 4)


def test_a_diverged_run_makes_the_sweep_exit_3_and_a_full_disk_exit_1(
        tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    import errno

    from robotarena.scenarios.cli.main import main

    args = ["sweep", str(tiny), "--grid", "defaults.control.linear_speed.kp=10,1e6", "--set",
            "defaults.control.linear_speed.saturation=1e6", "--workers", "1", "--out",
            str(tmp_path / "sweep"), "--no-progress"]

    def run() -> tuple[int, str, str]:
        monkeypatch.setattr(sys, "argv", ["robotarena", *args])
        with pytest.raises(SystemExit) as exc:
            main()
        out, err = capsys.readouterr()
        return int(exc.value.code or 0), out, err

    code, _, err = run()
    assert code == 3 and "diverged: " in err
    from robotarena.scenarios.sweep import results

    def full_disk(table: Any, where: Path, **_: Any) -> None:
        Path(where).write_bytes(b"PAR1 half a table")
        raise OSError(errno.ENOSPC, "No space left on device")

    # a sweep of the good run alone (its own --out: a different sweep is refused there),
    # then again: the finished run is reused, so nothing but the tables is written (and
    # they fail)
    args[args.index("--grid") + 1] = "defaults.control.linear_speed.kp=10"
    args[args.index("--out") + 1] = str(tmp_path / "good")
    assert run()[0] == 0
    monkeypatch.setattr(results.pq, "write_table", full_disk)
    code, out, err = run()
    assert code == 1
    assert "error: cannot write the sweep's tables" in err and "No space left" in err
    assert "Traceback" not in err
    assert not list((tmp_path / "good").glob(".results*"))  # no half-written table
    assert "sweep: 1/1 runs recorded" in out and "1 already finished, reused" in out


def test_a_seed_beyond_64_bits_is_kept_as_text_in_the_tables(tmp_path: Path) -> None:
    from robotarena.scenarios.sweep.results import to_table, write_tables

    rows = [{"run_id": f"r{k}", "big": 2**64 + k, "repeat": k, "seed": 2**63 + k,
             "status": "completed", "run_dir": f"runs/r{k}", "message": "",
             **dict.fromkeys(("robots", "robots_completed", "completion_time_mean",
                              "completion_time_max", "collisions", "tracking_error_rms_mean",
                              "path_length_mean", "sim_time", "wall_time")), }
            for k in range(2)]
    table = to_table(rows, ["big"])
    parquet, csv_path = write_tables(table, tmp_path)
    back = pq.read_table(parquet).to_pylist()
    assert [r["seed"] for r in back] == ["9223372036854775808", "9223372036854775809"]
    assert [r["big"] for r in back] == [str(2**64), str(2**64 + 1)]
    assert "9223372036854775809" in csv_path.read_text()
    assert str(table.schema.field("repeat").type) == "int64"


# ------------------------------------------------------------------ Dask


def test_dask_local_cluster_gives_the_local_table(tiny: Path, tmp_path: Path,
                                                  local_sweep: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        sweep(tiny, tmp_path / "sweep", workers=None, scheduler=cluster.scheduler_address)
    assert compared(table(tmp_path / "sweep")) == compared(table(local_sweep))


def test_a_raising_run_is_recorded_failed_while_the_others_succeed(
        tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """In-process Dask workers see the monkeypatch: the mass=2 runs raise mid-way."""
    distributed = pytest.importorskip("distributed")
    from robotarena.scenarios.run import runner

    real = runner.run_scenario

    def flaky(scenario: Any, out: Path, **kw: Any) -> Any:
        if scenario.defaults.mass == 2:
            raise FloatingPointError("solver exploded")
        return real(scenario, out, **kw)

    monkeypatch.setattr(runner, "run_scenario", flaky)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        result = sweep(tiny, tmp_path / "sweep", workers=None,
                       scheduler=cluster.scheduler_address)
    rows = table(tmp_path / "sweep")
    assert len(rows) == 4 and result.counts["failed"] == 2
    for row in rows:
        if row["defaults.mass"] == 2:
            assert row["status"] == "failed"
            assert row["message"] == "FloatingPointError: solver exploded"
            assert row["tracking_error_rms_mean"] is None and row["wall_time"] >= 0
        else:
            assert row["status"] in ("completed", "timed_out") and row["message"] == ""
    # failed runs without a run directory are retried by the next sweep
    monkeypatch.undo()
    again = sweep(tiny, tmp_path / "sweep")
    assert (again.skipped, again.ran) == (2, 2)
    assert all(r["status"] != "failed" for r in table(tmp_path / "sweep"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def dask_processes(tmp_path: Path) -> Iterator[str]:
    """A scheduler and one worker as separate processes on 127.0.0.1."""
    pytest.importorskip("distributed")
    from distributed import Client

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    log = (tmp_path / "dask.log").open("w")
    procs: list[subprocess.Popen[bytes]] = []
    try:
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", str(port), "--dashboard-address", "127.0.0.1:0"],
            cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT))
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", "1",
             "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1", "--no-dashboard"],
            cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT))
        deadline = time.monotonic() + 60
        while True:
            try:
                with Client(address, timeout=5) as client:
                    client.wait_for_workers(1, timeout=60)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        yield address
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in reversed(procs):
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        log.close()


def test_dask_scheduler_and_worker_processes_give_the_local_table(
        tiny: Path, tmp_path: Path, local_sweep: Path, dask_processes: str) -> None:
    sweep(tiny, tmp_path / "sweep", workers=None, scheduler=dask_processes)
    assert compared(table(tmp_path / "sweep")) == compared(table(local_sweep))


# ------------------------------------------------------------------ bad input: exit 2


def cli(args: list[str], monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    from robotarena.scenarios.cli.main import main

    monkeypatch.setattr(sys, "argv", ["robotarena", *args])
    with pytest.raises(SystemExit) as exc:
        main()
    code = exc.value.code
    return (code if isinstance(code, int) else 1), capsys.readouterr().err


@pytest.mark.parametrize(("grid", "expected"), [
    (["--grid", "defaults.mas=1,2"], "did you mean 'mass'"),
    (["--grid", "defaults.mass=1,-2"], "run defaults.mass=-2"),
    ([], "at least one --grid"),
    (["--grid", "defaults.mass="], "no values"),
    (["--grid", "defaults.mass=1", "--scheduler", "tcp://127.0.0.1:{port}",
      "--scheduler-timeout", "1"], "cannot reach the Dask scheduler at tcp://127.0.0.1:"),
])
def test_bad_input_exits_2_and_writes_nothing(
        grid: list[str], expected: str, tiny: Path, tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    port = _free_port()  # nothing listens there
    out = tmp_path / "sweep"
    args = ["sweep", str(tiny), *(g.format(port=port) for g in grid), "--out", str(out)]
    code, err = cli(args, monkeypatch, capsys)
    assert code == 2
    assert expected in err
    assert not out.exists()


# ------------------------------------------------------------------ custom controllers

DRIVE = '''
import numpy as np
from robotarena.control import BaseController, SpeedTargets


class Drive(BaseController):
    def __init__(self, v: float = 0.3) -> None:
        self.v = v

    def compute(self, obs):
        return SpeedTargets(np.full(obs.n, self.v), np.zeros(obs.n))
'''


def _drive_plan(tmp_path: Path) -> Any:
    """A sweep over a file controller's params, planned; then its file is deleted."""
    from robotarena.scenarios.sweep.driver import plan_sweep

    (tmp_path / "lab").mkdir(exist_ok=True)
    (tmp_path / "lab" / "drive.py").write_text(DRIVE, encoding="utf-8")
    data = dict(TINY, duration=1.0, defaults={"control": {
        "mode": "custom", "controller": "lab/drive.py:Drive"}})
    path = tmp_path / "drive.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    plan = plan_sweep(SweepConfig(str(path), ["defaults.control.params.v=0.2,0.4"],
                                  tmp_path / "out", progress=False, trust=True))
    (tmp_path / "lab" / "drive.py").unlink()  # a worker elsewhere does not have it
    return plan


def _max_speeds(outcomes: dict[str, Any], plan: Any) -> list[float]:
    return [outcomes[s.run_id].summary["robots"]["r1"]["max_speed"] for s in plan.specs]


def test_a_sweep_over_controller_params_carries_the_file_to_each_task(tmp_path: Path) -> None:
    from robotarena.scenarios.sweep.driver import _tasks

    plan = _drive_plan(tmp_path)
    (tmp_path / "out" / "runs").mkdir(parents=True)
    outcomes: dict[str, Any] = {}
    tasks = _tasks(SweepConfig("x", [], progress=False), plan, tmp_path / "out" / "runs",
                   outcomes)
    assert [s.params for s in plan.specs] == [(("defaults.control.params.v", 0.2),),
                                              (("defaults.control.params.v", 0.4),)]
    for task in tasks:
        outcome = execute_run(task)
        assert outcome.status in ("completed", "timed_out"), outcome.message
        outcomes[task.run_id] = outcome
    slow, fast = _max_speeds(outcomes, plan)
    assert slow == pytest.approx(0.2, abs=0.02) and fast > 0.3


def test_an_untrusted_sweep_imports_nothing_and_ships_no_file(tmp_path: Path) -> None:
    """Without trust the sweep stops before any run, naming the file; a trusted plan's
    tasks carry the file and the trust (a worker elsewhere does not ask again)."""
    from robotarena.scenarios.sweep.driver import _tasks, plan_sweep

    (tmp_path / "lab").mkdir()
    (tmp_path / "lab" / "drive.py").write_text(DRIVE, encoding="utf-8")
    data = dict(TINY, duration=1.0, defaults={"control": {
        "mode": "custom", "controller": "lab/drive.py:Drive"}})
    path = tmp_path / "drive.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    config = SweepConfig(str(path), ["defaults.control.params.v=0.2,0.4"], tmp_path / "out",
                         progress=False)
    with pytest.raises(UserError, match=r"would run the Python file .*lab/drive.py.*--trust"):
        plan_sweep(config)
    plan = _drive_plan(tmp_path)
    (tmp_path / "out" / "runs").mkdir(parents=True)
    tasks = _tasks(config, plan, tmp_path / "out" / "runs", {})
    assert all(task.trust and list(task.sources) == [str((tmp_path / "lab" / "drive.py").resolve())]
               for task in tasks)


def test_dask_worker_processes_run_a_controller_file_they_cannot_see(
        tmp_path: Path, dask_processes: str) -> None:
    from distributed import Client

    from robotarena.scenarios.sweep.driver import _tasks
    from robotarena.scenarios.sweep.executors import run_dask

    plan = _drive_plan(tmp_path)
    (tmp_path / "out" / "runs").mkdir(parents=True)
    outcomes: dict[str, Any] = {}
    tasks = _tasks(SweepConfig("x", [], progress=False), plan, tmp_path / "out" / "runs",
                   outcomes)
    with Client(dask_processes) as client:
        run_dask(client, tasks, lambda o: outcomes.__setitem__(o.run_id, o))
    assert all(outcomes[s.run_id].status in ("completed", "timed_out") for s in plan.specs)
    slow, fast = _max_speeds(outcomes, plan)
    assert slow < fast

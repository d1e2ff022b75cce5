"""``robotarena bench --planner --orca``: the planner and ORCA rows, end to end for tiny N."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_support import run_cli

from robotarena.scenarios.bench.tasks import crowd_observation, warehouse_task
from robotarena.world.planning import blocked_segments


def test_bench_planner_and_orca_print_their_tables_and_write_json(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out_file = tmp_path / "bench.json"
    code, out, _ = run_cli(["bench", "--planner", "--orca", "--robots", "3,5", "--repeats", "1",
                            "--seconds", "0.01", "--json", str(out_file)], monkeypatch, capsys)
    assert code == 0
    assert "planner: plan_shortest" in out and "orca: one control period" in out
    rows = json.loads(out_file.read_text())
    assert [r["planner"]["n"] for r in rows if "planner" in r] == [3, 5]
    assert [r["orca"]["n"] for r in rows if "orca" in r] == [3, 5]
    assert all(r["planner"]["ms"] > 0 and r["planner"]["waypoints"] >= 1
               for r in rows if "planner" in r)
    assert all(r["orca"]["ms"] > 0 and r["orca"]["cpu_ms"] > 0
               and 0 <= r["orca"]["infeasible"] <= 1
               for r in rows if "orca" in r)


def test_the_warehouse_task_starts_and_goals_are_free() -> None:
    size, obstacles, starts, goals, margin = warehouse_task(50)
    assert len(starts) == len(goals) == 50
    for point in np.vstack((starts, goals)):
        assert blocked_segments(size, obstacles, np.array([point, point]), margin) == []


def test_the_orca_crowd_sees_its_neighbours() -> None:
    obs = crowd_observation(30)
    nb = obs.neighbours
    assert nb is not None and nb.k == 10 and (nb.count >= 3).all()

"""Every built-in scenario runs; the multi-robot ones do what their descriptions say."""

from __future__ import annotations

from pathlib import Path

import pytest

from robotarena.scenarios.loader import builtin_names, load_scenario
from robotarena.scenarios.run.runner import run_scenario

SHORT = {"swarm": 0.05, "warehouse": 3.0, "seed_path": 3.0}


@pytest.mark.parametrize("name", builtin_names())
def test_every_builtin_runs(name: str, tmp_path: Path) -> None:
    duration = SHORT.get(name, 2.0)
    scenario = load_scenario(name, [f"duration={duration}"])
    result = run_scenario(scenario, tmp_path / name)
    # ended: free robots (rendezvous) that have not met yet when the short run stops
    assert result.status in ("completed", "timed_out", "ended"), result.message
    assert result.summary["run"]["steps"] >= 1
    assert (result.run_dir / "trajectory.parquet").stat().st_size > 0


@pytest.mark.parametrize("name", ["crossing", "swap_circle", "corridor", "pileup", "maze",
                                  "rendezvous"])
def test_multi_robot_builtins_complete(name: str, tmp_path: Path) -> None:
    result = run_scenario(load_scenario(name), tmp_path / name)
    statuses = {r["status"] for r in result.summary["robots"].values()}
    assert statuses == {"completed"}
    assert result.status == "completed"
    assert len(result.summary["robots"]) >= 4 or name == "maze"
    if name in ("maze", "rendezvous"):  # planned round the walls; met without a collision
        assert all(r["collisions"] == 0 for r in result.summary["robots"].values())


def test_pileup_robots_collide_and_still_get_through(tmp_path: Path) -> None:
    result = run_scenario(load_scenario("pileup"), tmp_path / "pileup")
    robots = result.summary["robots"].values()
    assert all(r["collisions"] >= 1 for r in robots)
    assert result.status == "completed"

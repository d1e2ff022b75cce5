"""bench --controllers: the built-in against a trivial custom controller, the neighbour query."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_support import run_cli

from robotarena.control.neighbours import nearest_neighbours, position_tree
from robotarena.scenarios.bench.controllers import (
    CUSTOM,
    NEIGHBOURS_K,
    format_controllers,
    run_controller_bench,
)
from robotarena.scenarios.bench.suite import bench_scenario
from robotarena.scenarios.loader import with_overrides
from robotarena.scenarios.run.simulation import Simulation


def test_the_custom_crowd_is_the_same_crowd_on_constant_speed_targets() -> None:
    plain, custom = bench_scenario(60), with_overrides(bench_scenario(60), CUSTOM)
    assert [r.start for r in plain.robots_resolved()] == [r.start for r in
                                                           custom.robots_resolved()]
    sim = Simulation(custom)
    for _ in range(50):
        sim.step()
    assert [g.label for g in sim.bank.groups] == ["'robotarena.control.examples:ConstantSpeed'"]
    assert np.all(sim.bank.v_target == 0.5) and np.all(sim.bank.w_target == 0.0)


def test_rows_measure_both_controllers_and_the_query() -> None:
    rows = run_controller_bench([60, 5], 0.01, 1)
    assert [r.n for r in rows] == [60, 5]
    for r in rows:
        assert r.builtin > 0 and r.custom > 0 and r.neighbours_us > 0
        assert r.ratio == r.builtin / r.custom
        assert r.builtin_control_us > 0 and r.custom_control_us > 0
        assert set(r.as_json()) == {"n", "builtin", "custom", "builtin_control_us",
                                    "custom_control_us", "builtin_contacts", "custom_contacts",
                                    "neighbours_us", "ratio"}
    table = format_controllers(rows, 1).splitlines()
    assert table[1].split() == ["N", "builtin", "custom", "builtin/custom", "control_us",
                                "contacts/robot", "neighbours_us"]
    assert table[2].split()[0] == "60" and f"k = {NEIGHBOURS_K}" in table[0]


def test_the_bench_command_adds_the_table_and_json(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out_file = tmp_path / "bench.json"
    code, out, err = run_cli(["bench", "--robots", "60", "--seconds", "0.01", "--repeats", "1",
                              "--no-render", "--no-lidar", "--controllers", "--json",
                              str(out_file)], monkeypatch, capsys)
    assert code == 0, err
    assert "controllers: robot-steps/s" in out
    entry = json.loads(out_file.read_text(encoding="utf-8"))[0]
    assert entry["controllers"]["n"] == 60 and entry["controllers"]["neighbours_us"] > 0


def test_the_timed_query_is_the_fresh_query() -> None:
    """What neighbours_us times (the tracker) answers like a k-d tree built anew: the same
    k nearest distances (the crowd starts on a grid, where equally far robots may swap)."""
    from robotarena.control.neighbours import NeighbourTracker

    sim = Simulation(bench_scenario(200))
    tracker = NeighbourTracker()
    n = sim.n
    rows, k, reach = np.arange(n), np.full(n, NEIGHBOURS_K), np.full(n, 2.0)
    for _ in range(30):
        w = sim.world
        got = tracker.query(w.x, w.y, rows, w.theta, w.v, w.v, k, reach)
        want = nearest_neighbours(position_tree(w.x, w.y), rows, w.theta, w.v, w.v, k, reach)
        assert np.allclose(got.range, want.range, rtol=0, atol=1e-12)
        for _ in range(10):
            sim.step()

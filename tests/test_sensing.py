"""The sensors during a run: what a controller sees, at which ticks, and odometry's drift."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from sensing_support import Probe, scenario

from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario
from robotarena.scenarios.run.simulation import Simulation
from robotarena.world import obstacle_from_dict
from robotarena.world.lidar.sensor import Lidar


def run_probe(raw: dict[str, object], tmp_path: Path, probe: Probe | None = None) -> Probe:
    probe = probe or Probe()
    result = run_scenario(load_scenario(raw), tmp_path / "run", controllers={"probe": probe})
    assert result.status in ("completed", "timed_out"), result.message
    return probe


def test_the_scan_a_controller_sees_is_the_geometry_at_that_tick(tmp_path: Path) -> None:
    raw = scenario({"lidar": {"rays": 48, "range": 3.0}}, duration=0.3)
    probe = run_probe(raw, tmp_path)
    sim = Simulation(load_scenario(raw), controllers={"probe": Probe()})
    obstacles = [obstacle_from_dict(o) for o in raw["arena"]["obstacles"]]  # type: ignore[index]
    lidar = Lidar(sim.size, obstacles, [0, 1, 2], 48, max_range=3.0)
    for seen in probe.seen[::7]:
        x, y, theta = seen["pose"].T
        assert np.array_equal(seen["ranges"], lidar.distances(x, y, theta, sim.radius))
    first = probe.seen[0]
    assert first["ranges"].shape == (3, 48) and first["angles"].shape == (48,)
    assert np.array_equal(first["max_range"], [3.0, 3.0, 3.0]) and first["odometry"] is None
    assert (first["ranges"] < 3.0).any()  # it does see things


def test_each_sensor_reads_at_its_rate(tmp_path: Path) -> None:
    """100 Hz control, lidar at 30 Hz, odometry at 10 Hz: 30 and 10 new readings in 1 s
    (the first at t = 0), held in between."""
    raw = scenario({"lidar": {"rays": 8, "range": 3.0, "rate": 30},
                    "odometry": {"rate": 10}}, duration=1.0)
    seen = run_probe(raw, tmp_path).seen
    assert len(seen) == 100
    def changes(key: str) -> int:
        return sum(not np.array_equal(a[key], b[key]) for a, b in zip(seen, seen[1:],
                                                                      strict=False))
    assert changes("ranges") + 1 == 30
    assert changes("odometry") == 9  # the start pose holds until the first update at 0.1 s
    assert np.array_equal(seen[0]["odometry"], seen[0]["pose"])
    last = seen[90]  # t = 0.9 s, just updated: 9 steps of 0.1 s from the mean speeds
    assert np.hypot(*(last["odometry"] - last["pose"])[:, :2].T).max() < 6e-3


def test_odometry_without_noise_tracks_the_true_pose_and_noise_drifts_it(
        tmp_path: Path) -> None:
    clean = run_probe(scenario({"odometry": {}}, duration=2.0), tmp_path / "clean").seen
    error = np.hypot(*(clean[-1]["odometry"] - clean[-1]["pose"])[:, :2].T)
    assert error.max() < 2e-3  # exact arcs of the speeds held for 10 ms
    noisy = {"odometry": {"linear_noise": 0.05, "angular_noise": 0.05}}
    first = run_probe(scenario(noisy, duration=2.0), tmp_path / "noisy").seen
    again = run_probe(scenario(noisy, duration=2.0), tmp_path / "again").seen
    assert np.array_equal(first[-1]["odometry"], again[-1]["odometry"])  # seeded
    drift = np.hypot(*(first[-1]["odometry"] - first[-1]["pose"])[:, :2].T)
    assert drift.max() > 10 * error.max()


def test_robots_without_sensors_see_none(tmp_path: Path) -> None:
    seen = run_probe(scenario({}, duration=0.05), tmp_path).seen
    assert seen[0]["ranges"] is None and seen[0]["odometry"] is None


def test_a_controller_whose_robots_differ_sees_nan_rows_for_the_missing_sensor(
        tmp_path: Path) -> None:
    raw = scenario({}, duration=0.05)
    raw["robots"][0]["sensors"] = {"lidar": {"rays": 6}, "odometry": {}}
    raw["robots"][2]["sensors"] = {"odometry": {}}
    seen = run_probe(raw, tmp_path).seen[-1]
    assert np.isfinite(seen["ranges"][0]).all() and np.isnan(seen["ranges"][1:]).all()
    assert np.isnan(seen["max_range"][1:]).all() and seen["max_range"][0] == 4.0
    odometry = seen["odometry"]
    assert np.isnan(odometry[1]).all()
    assert np.abs(odometry[[0, 2]] - seen["pose"][[0, 2]]).max() < 1e-3


def test_a_lidar_on_a_limited_fov_points_about_the_heading(tmp_path: Path) -> None:
    raw = scenario({"lidar": {"rays": 5, "fov": math.pi / 2, "range": 2.0}}, duration=0.02)
    angles = run_probe(raw, tmp_path).seen[0]["angles"]
    assert np.allclose(angles, np.linspace(-math.pi / 4, math.pi / 4, 5), rtol=0, atol=1e-15)

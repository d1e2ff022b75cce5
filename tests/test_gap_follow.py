"""GapFollower: navigation by lidar and odometry alone, and the built-in that uses it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from robotarena.control.contract import LidarScan, Observation, Odometry, RobotSpecs
from robotarena.control.gap_follow import GapFollower
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario

ANGLES = -math.pi + 2 * math.pi * np.arange(72) / 72


def observation(ranges: np.ndarray, odometry: np.ndarray, waypoint: np.ndarray,
                true_pose: np.ndarray | None = None) -> Observation:
    n = ranges.shape[0]
    pose = np.full((n, 3), np.nan) if true_pose is None else true_pose
    ones = np.ones(n)
    spec = RobotSpecs(ones, 0.15 * ones, 0.8 * ones, 0.8 * ones, 0.8 * ones,
                      np.inf * ones, np.inf * ones)
    return Observation(t=0.0, dt=0.01, index=np.arange(n), names=[f"r{i}" for i in range(n)],
                       x=pose[:, 0], y=pose[:, 1], theta=pose[:, 2], v=np.zeros(n),
                       w=np.zeros(n), waypoint=waypoint, waypoint_index=np.zeros(n, np.int64),
                       goal=waypoint, path_target=waypoint, done=np.zeros(n, bool),
                       stalled=np.zeros(n, bool), spec=spec,
                       lidar=LidarScan(ranges, ANGLES, np.full(n, 4.0)),
                       odometry=Odometry(odometry))


def wall_ahead(distance: float) -> np.ndarray:
    """Ranges of a robot facing +x with a wall across at x = distance (beyond: 4 m)."""
    with np.errstate(divide="ignore"):
        along = distance / np.cos(ANGLES)
    return np.where((along > 0) & (along < 4.0), along, 4.0)


def test_open_way_to_the_goal_drives_straight_and_a_wall_ahead_stops_it() -> None:
    ranges = np.stack([np.full(72, 4.0), wall_ahead(0.3), wall_ahead(0.8), wall_ahead(1.5)])
    pose = np.zeros((4, 3))
    goal = np.full((4, 2), [3.0, 0.0])
    out = GapFollower().compute(observation(ranges, pose, goal))
    v, w = np.asarray(out.v), np.asarray(out.w)
    assert v[0] > 0.7 and w[0] == 0.0  # nothing in the way: full speed at the goal
    assert v[1] < 1e-6 and abs(w[1]) > 1.0  # a wall 0.3 m ahead: stop and turn away
    assert abs(w[2]) > 0.5  # a wall within the 1 m look-ahead: turn for a gap round it
    assert v[3] > 0.7 and w[3] == 0.0  # one beyond it: not yet


def test_it_uses_no_global_pose() -> None:
    ranges = np.stack([wall_ahead(0.8), np.full(72, 4.0)])
    odometry = np.array([[1.0, 2.0, 0.3], [4.0, 1.0, -2.0]])
    goal = np.array([[5.0, 3.0], [0.5, 0.5]])
    blind = GapFollower().compute(observation(ranges, odometry, goal))
    seeing = GapFollower().compute(observation(ranges, odometry, goal,
                                               true_pose=np.array([[9.0, 9.0, 1.0]] * 2)))
    assert np.isfinite(np.asarray(blind.v)).all()
    assert np.array_equal(blind.v, seeing.v) and np.array_equal(blind.w, seeing.w)


def test_without_its_sensors_it_says_what_it_needs() -> None:
    obs = observation(np.full((1, 72), 4.0), np.zeros((1, 3)), np.ones((1, 2)))
    obs._cache["lidar"] = None
    with pytest.raises(ValueError, match="sensors"):
        GapFollower().compute(obs)
    with pytest.raises(ValueError, match="v_max"):
        GapFollower(v_max=0.0)


def test_warehouse_lidar_robots_reach_their_goals_by_their_sensors(tmp_path: Path) -> None:
    result = run_scenario(load_scenario("warehouse_lidar"), tmp_path / "run")
    robots = result.summary["robots"]
    assert result.status == "completed", result.message
    assert {r["status"] for r in robots.values()} == {"completed"} and len(robots) == 6
    assert (tmp_path / "run" / "sensors.parquet").is_file()

"""Small scenarios with sensors and a probe controller that keeps what it was shown."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from robotarena.control.contract import BaseController, Observation, SpeedTargets

ARENA = {"size": [6.0, 4.0], "obstacles": [
    {"type": "box", "center": [4.5, 2.0], "size": [0.6, 1.2], "angle": 0.3},
    {"type": "circle", "center": [1.5, 3.0], "radius": 0.3},
    {"type": "segment", "a": [2.5, 0.5], "b": [3.5, 1.2], "radius": 0.05}]}


class Probe(BaseController):
    """Drives at constant speed targets and keeps every observation's sensor readings."""

    def __init__(self, v: float = 0.4, w: float = 0.5) -> None:
        self.v, self.w = v, w
        self.seen: list[dict[str, Any]] = []

    def compute(self, obs: Observation) -> SpeedTargets:
        lidar, odometry = obs.lidar, obs.odometry
        self.seen.append({
            "t": obs.t, "pose": np.column_stack((obs.x, obs.y, obs.theta)),
            "ranges": None if lidar is None else lidar.ranges.copy(),
            "angles": None if lidar is None else lidar.angles.copy(),
            "max_range": None if lidar is None else lidar.max_range.copy(),
            "odometry": None if odometry is None else odometry.pose.copy()})
        return SpeedTargets(np.full(obs.n, self.v), np.full(obs.n, self.w))


def scenario(sensors: dict[str, Any], duration: float = 1.0, **extra: Any) -> dict[str, Any]:
    """Three robots driven by the controller named ``probe``, all with ``sensors``."""
    raw: dict[str, Any] = {
        "name": "sensed", "dt": 0.001, "control_dt": 0.01, "duration": duration,
        "arena": copy.deepcopy(ARENA),
        # a 10 ms control period needs a gentler angular loop than the slides' (tuned for
        # 1 ms): with kp = 6 the turn rate of these light robots oscillates
        "defaults": {"control": {"mode": "custom", "controller": "probe",
                                 "angular_speed": {"kp": 0.8, "ki": 1.0, "kd": 0.0,
                                                   "saturation": 4.0}},
                     "sensors": sensors},
        "robots": [{"name": "a", "start": [1.0, 1.0, 0.0], "path": [[5.5, 3.5]]},
                   {"name": "b", "start": [3.0, 2.5, 2.0], "path": [[0.5, 0.5]]},
                   {"name": "c", "start": [5.2, 0.6, 1.5], "path": [[0.5, 3.5]]}]}
    raw.update(extra)
    return raw

"""A controller that sees the world only through its own sensors: follow the gap.

:class:`GapFollower` drives each robot to its current waypoint using nothing of the global
state: where it is comes from its odometry (``obs.odometry.pose``, dead reckoning that
drifts), what is in the way from its lidar (``obs.lidar``). The waypoint itself is the task
(``obs.waypoint``, world frame), not a measurement. Each control period, for every robot at
once:

1. the bearing of the waypoint in the robot frame, from the odometry pose;
2. how far the robot's body can travel along each ray direction: the nearest lidar hit
   inside the corridor as wide as the robot (plus ``margin``) along it; a direction is free
   when that reaches ``lookahead`` (or the waypoint, when it is nearer);
3. the free direction closest to the bearing (the bearing itself when it is free); with none
   free, turn on the spot towards the most open direction;
4. turn towards it (``kp_heading``, up to ``w_max``) and drive at up to ``v_max``, slower when
   turning, when the way ahead closes in (below ``slow_down`` m) and near the waypoint.

It needs ``sensors: {lidar: ..., odometry: ...}`` on its robots (a full-turn lidar works
best). Units SI; angles rad, counter-clockwise.
"""

from __future__ import annotations

import math

import numpy as np

from robotarena.control._arrays import FloatArray
from robotarena.control.angles import normalize_angle
from robotarena.control.contract import BaseController, Observation, SpeedTargets


def _positive(name: str, value: float) -> float:
    number = float(value)
    if not (math.isfinite(number) and number > 0):
        raise ValueError(f"{name} must be a number > 0, got {value!r}")
    return number


class GapFollower(BaseController):
    """Lidar-and-odometry navigation to each robot's waypoint (see the module docstring).

    Args:
        v_max: top speed, m/s.
        w_max: top turn rate, rad/s.
        kp_heading: turn rate per rad of heading error, 1/s.
        lookahead: how far a direction must be open to be free, m.
        slow_down: the way ahead closer than this slows the robot (m); at a third of it the
            robot stops and only turns.
        margin: clearance kept beyond the robot's radius, m.
    """

    def __init__(self, v_max: float = 0.8, w_max: float = 2.5, kp_heading: float = 3.0,
                 lookahead: float = 1.0, slow_down: float = 0.8, margin: float = 0.1) -> None:
        self.v_max = _positive("v_max", v_max)
        self.w_max = _positive("w_max", w_max)
        self.kp_heading = _positive("kp_heading", kp_heading)
        self.lookahead = _positive("lookahead", lookahead)
        self.slow_down = _positive("slow_down", slow_down)
        self.margin = float(margin)
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ValueError(f"margin must be a number >= 0, got {margin!r}")

    def compute(self, obs: Observation) -> SpeedTargets:
        """Speed targets from the odometry pose and the scan of every robot."""
        scan, odometry = obs.lidar, obs.odometry
        if scan is None or odometry is None:
            raise ValueError("GapFollower needs sensors: {lidar: ..., odometry: ...} on its "
                             "robots; it uses no global pose")
        pose = odometry.pose
        to_x, to_y = obs.waypoint[:, 0] - pose[:, 0], obs.waypoint[:, 1] - pose[:, 1]
        distance = np.hypot(to_x, to_y)
        bearing = normalize_angle(np.arctan2(to_y, to_x) - pose[:, 2])
        angles = scan.angles
        need = np.minimum(distance, self.lookahead)[:, None]
        passable = self._corridors(scan.ranges, angles, obs.spec.radius + self.margin,
                                   scan.max_range)
        free = passable >= need
        # the free direction closest to the bearing; the bearing itself when the rays round it
        # are free
        offset = np.abs(normalize_angle(angles[None, :] - bearing[:, None]))
        cost = np.where(free, offset, np.inf)
        best = np.argmin(cost, axis=1)
        rows = np.arange(obs.n)
        any_free = np.isfinite(cost[rows, best])
        step = float(angles[1] - angles[0]) if angles.size > 1 else math.pi
        aim = np.where(offset[rows, best] <= step, bearing, angles[best])
        widest = angles[np.argmax(passable, axis=1)]
        heading_error = np.where(any_free, aim, widest)
        w = np.clip(self.kp_heading * heading_error, -self.w_max, self.w_max)
        # how far the body can go straight ahead (along the ray nearest the heading)
        front = passable[:, int(np.argmin(np.abs(angles)))]
        clear = np.clip((front - self.slow_down / 3) / self.slow_down, 0.0, 1.0)
        turning = np.clip(np.cos(heading_error), 0.0, 1.0) ** 2
        arriving = np.clip(distance / self.slow_down, 0.25, 1.0)
        v = np.where(any_free, self.v_max * clear * turning * arriving, 0.0)
        return SpeedTargets(v, w)

    def _corridors(self, ranges: FloatArray, angles: FloatArray, width: FloatArray,
                   reach: FloatArray) -> FloatArray:
        """Per robot and ray direction, how far the robot's body can travel along it: the
        nearest hit point (of any ray) inside the corridor of half-width ``width`` (m)
        along that direction, measured along it; the lidar's ``reach`` (m) where the
        corridor is clear. (N, R) from (N, R): the hits against every direction at once."""
        relative = angles[None, :] - angles[:, None]  # [direction k, ray j]
        along = ranges[:, None, :] * np.cos(relative)[None]
        across = ranges[:, None, :] * np.sin(relative)[None]
        hit = (ranges < reach[:, None])[:, None, :]
        blocks = hit & (along > 0.0) & (np.abs(across) < width[:, None, None])
        return np.where(blocks, along, reach[:, None, None]).min(axis=2)

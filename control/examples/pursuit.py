"""Pure pursuit along the path, one segment at a time, vectorised over robots.

The classic geometric path tracker: each robot chases the point ``lookahead`` metres
ahead of its projection on the current segment (from the previous waypoint, or the
start, to the current waypoint; the point stops at the waypoint, so the robot reaches
every waypoint as the path follower requires) and turns on the arc through it:
curvature ``2 y_L / L^2`` with ``(x_L, y_L)`` the point in the robot frame and ``L`` its
distance. The speed ramps up at ``accel`` to ``v_max``, brakes (``decel``) to
``corner_speed`` at each waypoint and to 0 at the last one, and is cut so the turn rate
stays within ``w_max``; a point behind the robot makes it turn in place. Units: m, s, rad;
world frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robotarena.control._arrays import FloatArray, param
from robotarena.control.contract import (
    ArenaInfo,
    BaseController,
    Observation,
    RobotSpecs,
    SpeedTargets,
)


class PurePursuit(BaseController):
    """Pure pursuit with a fixed lookahead distance.

    Args:
        lookahead: distance from the robot's projection on the segment to the pursued
            point, m (> 0).
        v_max: cruise speed, m/s. accel, decel: speed ramp and braking, m/s^2.
        corner_speed: speed at intermediate waypoints, m/s (>= 0).
        w_max: top turn rate, rad/s.
    """

    def __init__(self, lookahead: float = 0.15, v_max: float = 1.0, accel: float = 2.0,
                 decel: float = 2.0, corner_speed: float = 0.1, w_max: float = 4.0) -> None:
        for name, value in (("lookahead", lookahead), ("v_max", v_max), ("accel", accel),
                            ("decel", decel), ("w_max", w_max)):
            param(name, value, positive=True)
        param("corner_speed", corner_speed, nonnegative=True)
        self.lookahead, self.v_max = float(lookahead), float(v_max)
        self.accel, self.decel = float(accel), float(decel)
        self.corner_speed, self.w_max = float(corner_speed), float(w_max)

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Forget the segments (the first observation gives the start positions)."""
        super().reset(names, specs, dt, rng, arena)
        self._start: FloatArray | None = None
        self._index = np.zeros(self.n, dtype=np.int64)
        self._waypoint = np.zeros((self.n, 2))
        self._speed = np.zeros(self.n)

    def _segment_starts(self, obs: Observation) -> FloatArray:
        """Where each robot's current segment begins: its start, then the last waypoint."""
        if self._start is None:
            self._start = np.column_stack((obs.x, obs.y))
        else:
            moved = obs.waypoint_index != self._index
            self._start[moved] = self._waypoint[moved]
        self._index = obs.waypoint_index.copy()
        self._waypoint = np.array(obs.waypoint, dtype=np.float64)
        return self._start

    def compute(self, obs: Observation) -> SpeedTargets:
        """Speed targets on the arc through each robot's pursued point."""
        start = self._segment_starts(obs)
        end = self._waypoint
        x, y, theta = obs.x, obs.y, obs.theta
        ex, ey = end[:, 0] - start[:, 0], end[:, 1] - start[:, 1]
        length = np.hypot(ex, ey)
        inv = 1.0 / np.maximum(length, 1e-12)
        ux, uy = ex * inv, ey * inv
        along = np.clip((x - start[:, 0]) * ux + (y - start[:, 1]) * uy, 0.0, length)
        ahead = np.minimum(along + self.lookahead, length)
        px, py = start[:, 0] + ahead * ux, start[:, 1] + ahead * uy
        # the pursued point in the robot frame
        c, s = np.cos(theta), np.sin(theta)
        dx, dy = px - x, py - y
        fx, fy = c * dx + s * dy, -s * dx + c * dy
        dist2 = fx * fx + fy * fy
        curvature = 2.0 * fy / np.maximum(dist2, 1e-12)
        # speed: ramp up, brake for the waypoint (corner or final stop), keep |w| <= w_max
        last = obs.distance_to_goal - obs.distance_to_waypoint < 1e-9
        v_end = np.where(last, 0.0, self.corner_speed)
        brake = np.sqrt(v_end * v_end + 2.0 * self.decel * obs.distance_to_waypoint)
        speed = np.minimum(np.minimum(self._speed + self.accel * self.dt, self.v_max), brake)
        speed = np.minimum(speed, self.w_max / np.maximum(np.abs(curvature), 1e-12))
        behind = fx <= 0.0
        speed = np.where(behind, 0.0, speed)
        w = np.where(behind, np.where(fy >= 0.0, self.w_max, -self.w_max), speed * curvature)
        self._speed = speed
        return SpeedTargets(speed, w, px, py)

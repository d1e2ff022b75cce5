"""Reactive avoidance: a potential field with a keep-right vortex and a barrier speed cap.

Each control period, for every robot at once (arrays (N,) and (N, k), no Python loop):

1. **goal**: the desired velocity points at the path target (the slides' virtual robot
   on the current segment), ``kp_position * (path_target - position)``, at most ``v_max``;
2. **field**: a neighbour on a collision course (the gap it would reach within
   ``horizon`` s at the current velocities is below ``threat_gap``) and closer than
   ``influence`` pushes the desired velocity away from it (``repulsion``) and to the
   right of it (``vortex``), growing linearly from 0 at the edge of the influence to full
   at ``clearance``; the nearest obstacle or wall surface does the same within
   ``obstacle_influence``. The vortex turns a head-on meeting, or the crowd at the centre
   of an antipodal swap, into a roundabout: everyone keeps right. Robots passing on
   parallel lanes are not on a collision course and feel nothing;
3. **barrier**: the robot drives along its heading, turning toward the desired velocity
   (``kp_heading * heading error``, at most ``w_max``; no speed while it points more
   than 90 degrees away), at a speed capped so that its own motion closes each gap to a
   neighbour at most at ``barrier * (gap - clearance) / 2`` (the other robot takes the
   other half) and the gap to the nearest surface at most at
   ``barrier * (gap - clearance)``: gaps shrink at most exponentially, so robots that all
   run it never touch (the speed loops' lag is what ``clearance`` covers).

It needs the neighbour sensor (``sensors: {neighbours: {range, k}}``, a range of a metre
or two); without it only obstacles and walls are avoided. Units: m, s, rad; world frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import FloatArray, param
from robotarena.control.angles import normalize_angle
from robotarena.control.contract import (
    ArenaInfo,
    BaseController,
    Observation,
    RobotSpecs,
    SpeedTargets,
)


class ReactiveAvoidance(BaseController):
    """Follow the path target; keep clear of robots, obstacles and walls (see the module).

    Args:
        v_max: top speed, m/s. w_max: top turn rate, rad/s.
        kp_position: gain from the path target's offset to the desired velocity, 1/s.
        kp_heading: turn-rate gain on the heading error, 1/s.
        influence: gap (m, surface to surface) below which a threatening neighbour acts.
        threat_gap: a neighbour whose predicted closest gap is below this (m) threatens.
        horizon: how far ahead (s) the closest gap is predicted.
        obstacle_influence: the field's reach from the nearest obstacle or wall surface, m.
        repulsion, vortex: full strength of the push away and to the right, m/s.
        barrier: rate (1/s) at which a gap may close at most, per metre of gap.
        clearance: the gap (m) that is never closed.
    """

    def __init__(self, v_max: float = 1.0, w_max: float = 3.0, kp_position: float = 2.0,
                 kp_heading: float = 5.0, influence: float = 0.8, threat_gap: float = 0.15,
                 horizon: float = 1.0, obstacle_influence: float = 0.15,
                 repulsion: float = 2.0, vortex: float = 1.0, barrier: float = 2.0,
                 clearance: float = 0.05) -> None:
        for name, value in (("v_max", v_max), ("w_max", w_max), ("kp_position", kp_position),
                            ("kp_heading", kp_heading), ("influence", influence),
                            ("threat_gap", threat_gap), ("horizon", horizon),
                            ("obstacle_influence", obstacle_influence),
                            ("barrier", barrier)):
            param(name, value, positive=True)
        for name, value in (("repulsion", repulsion), ("vortex", vortex),
                            ("clearance", clearance)):
            param(name, value, nonnegative=True)
        for name, value in (("influence", influence), ("obstacle_influence",
                                                        obstacle_influence)):
            if not clearance < value:
                raise ValueError(f"clearance ({clearance} m) must be below {name} ({value} m)")
        self.v_max, self.w_max = float(v_max), float(w_max)
        self.kp_position, self.kp_heading = float(kp_position), float(kp_heading)
        self.influence, self.threat_gap = float(influence), float(threat_gap)
        self.horizon, self.obstacle_influence = float(horizon), float(obstacle_influence)
        self.repulsion, self.vortex = float(repulsion), float(vortex)
        self.barrier, self.clearance = float(barrier), float(clearance)

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Store the group (see BaseController)."""
        super().reset(names, specs, dt, rng, arena)
        self._radius = specs.radius
        self._same_radius = bool(np.all(specs.radius == specs.radius[0]))

    def compute(self, obs: Observation) -> SpeedTargets:
        """Speed targets: turn toward the field's velocity, at the barrier's speed."""
        x, y, theta = obs.x, obs.y, obs.theta
        target = obs.path_target
        ux = self.kp_position * (target[:, 0] - x)
        uy = self.kp_position * (target[:, 1] - y)
        scale = np.minimum(1.0, self.v_max / np.maximum(np.hypot(ux, uy), 1e-12))
        ux, uy = ux * scale, uy * scale
        hx, hy = np.cos(theta), np.sin(theta)
        # the nearest obstacle or wall surface: one more "neighbour" column
        sx, sy, dist, _ = self.arena.nearest_surface(x, y)
        inv = 1.0 / np.maximum(dist, 1e-12)
        ex, ey = ((sx - x) * inv)[:, None], ((sy - y) * inv)[:, None]
        gap = (dist - self._radius)[:, None]
        strength = self._ramp(gap, self.obstacle_influence)
        limit = self.barrier * (gap - self.clearance)
        nb = obs.neighbours
        if nb is not None and nb.k:
            n_ex, n_ey, n_strength, n_limit = self._neighbours(obs, hx, hy)
            ex, ey = np.hstack((ex, n_ex)), np.hstack((ey, n_ey))
            strength = np.hstack((strength, n_strength))
            limit = np.hstack((limit, n_limit))
        ux = ux + (strength * (self.vortex * ey - self.repulsion * ex)).sum(axis=1)
        uy = uy + (strength * (-self.vortex * ex - self.repulsion * ey)).sum(axis=1)
        # the desired velocity respects the barriers (slide along a gap, not into it): the
        # worst excess is removed, twice, then the heading's speed is capped by them all
        limit = np.maximum(limit, 0.0)
        at = np.arange(obs.n)
        for _ in range(2):
            excess = ux[:, None] * ex + uy[:, None] * ey - limit
            worst = np.argmax(excess, axis=1)
            cut = np.maximum(excess[at, worst], 0.0)
            ux = ux - cut * ex[at, worst]
            uy = uy - cut * ey[at, worst]
        towards = hx[:, None] * ex + hy[:, None] * ey
        closing = towards > 1e-9
        cap = np.where(closing, limit / np.where(closing, towards, 1.0), np.inf).min(axis=1)
        return self._unicycle(obs, ux, uy, np.minimum(cap, self.v_max))

    def _neighbours(self, obs: Observation, hx: FloatArray, hy: FloatArray
                    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Per neighbour column (N, k): direction to it, field strength, closing limit."""
        nb = obs.neighbours
        assert nb is not None
        real = nb.index >= 0
        dx = np.where(real, nb.dx, 1e9)
        dy = np.where(real, nb.dy, 0.0)
        vx = np.where(real, nb.vx, 0.0)
        vy = np.where(real, nb.vy, 0.0)
        dist = np.where(real, nb.range, 1e9)
        ex, ey = dx / dist, dy / dist
        if self._same_radius:
            radii = 2.0 * self._radius[:, None]
        else:
            radii = self._radius[:, None] + self._other_radius(obs, nb.index)
        gap = dist - radii
        # the closest gap ahead at the current velocities (neighbour relative to robot)
        qx = vx - (obs.v * hx)[:, None]
        qy = vy - (obs.v * hy)[:, None]
        when = np.clip(-(dx * qx + dy * qy) / np.maximum(qx * qx + qy * qy, 1e-12), 0.0,
                       self.horizon)
        closest = np.hypot(dx + qx * when, dy + qy * when) - radii
        threat = np.clip((self.threat_gap - closest) * (1.0 / self.threat_gap), 0.0, 1.0)
        strength = self._ramp(gap, self.influence) * threat
        # half the closing budget, plus the rate at which the neighbour moves away
        away = np.maximum(vx * ex + vy * ey, 0.0)
        limit = 0.5 * self.barrier * (gap - self.clearance) + away
        return ex, ey, strength, limit

    def _other_radius(self, obs: Observation, index: NDArray[np.int64]) -> FloatArray:
        """The neighbours' radii: from this group's specs when they are in it, else the
        robot's own (a group sees only its own specs)."""
        local = np.clip(np.searchsorted(obs.index, index), 0, obs.n - 1)
        mine = obs.index[local] == index
        return np.where(mine, self._radius[local], self._radius[:, None])

    def _ramp(self, gap: FloatArray, influence: float) -> FloatArray:
        """0 beyond ``influence``, rising linearly to 1 at ``clearance`` (m)."""
        return np.clip((influence - gap) / (influence - self.clearance), 0.0, 1.0)

    def _unicycle(self, obs: Observation, ux: FloatArray, uy: FloatArray,
                  cap: FloatArray) -> SpeedTargets:
        speed = np.hypot(ux, uy)
        moving = speed > 1e-6
        error = np.where(moving, normalize_angle(np.arctan2(uy, ux) - obs.theta), 0.0)
        w = np.clip(self.kp_heading * error, -self.w_max, self.w_max)
        v = np.minimum(speed * np.maximum(np.cos(error), 0.0), cap)
        target = obs.path_target
        return SpeedTargets(v, w, target[:, 0], target[:, 1])

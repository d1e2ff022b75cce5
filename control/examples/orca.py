"""ORCA: optimal reciprocal collision avoidance toward the path target.

Each control period, for every robot at once (see :mod:`robotarena.control.orca`):

1. **preferred velocity**: toward the path target (the slides' virtual robot on the current
   segment), ``kp_position * (path_target - position)``, at most ``max_speed``, turned
   ``keep_right`` rad clockwise and nudged by ``perturbation`` m/s in a random direction
   (the controller's seeded generator): a perfectly symmetric crowd, such as robots
   swapping across a circle, otherwise meets at a standstill, every velocity obstacle
   mirrored by another;
2. **ORCA**: the velocity nearest the preferred one that stays out of every neighbour's
   velocity obstacle for ``time_horizon`` s (each robot takes half of the avoidance), over
   the ``neighbours`` nearest robots the neighbour sensor reports, every robot a disc of
   its body radius plus ``clearance`` (or of ``radius``);
3. **unicycle**: the holonomic velocity becomes speed targets for the slides' speed loops.
   With ``lookahead`` l > 0 (the default) ORCA steers the point l ahead of each robot's
   centre, whose velocity a unicycle realises exactly (``v = u . h``, ``w = u . h_perp /
   l``, h the heading): each robot is a disc of its body radius plus l plus ``clearance``
   round that point, and the neighbours of the group are taken at their own points ahead
   (others at their centres). With ``lookahead: 0`` the robot turns toward the velocity
   (``kp_heading * heading error``, at most ``w_max``) and drives at its speed times the
   cosine of the heading error (backing up, and turning its rear toward it, while the
   velocity points more than 90 degrees away).

It needs the neighbour sensor (``sensors: {neighbours: {range, k}}``); without it the
robots drive to their targets as if alone. Obstacles and walls are not avoided (plan the
path around them). Units: m, s, rad; world frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robotarena.control._arrays import FloatArray, param
from robotarena.control.angles import normalize_angle
from robotarena.control.contract import (
    ArenaInfo,
    BaseController,
    Observation,
    RobotSpecs,
    SpeedTargets,
)
from robotarena.control.orca import orca_velocity


class ORCA(BaseController):
    """Optimal reciprocal collision avoidance over the neighbours (see the module).

    Args:
        time_horizon: tau, s: velocities that collide within it are avoided.
        max_speed: the largest speed ORCA may choose, m/s.
        radius: the disc every robot is taken as, m; None: its body radius plus
            ``lookahead`` plus ``clearance``.
        clearance: added to the disc (m) when ``radius`` is None; it covers the speed
            loops' lag behind the chosen velocity.
        neighbours: at most this many nearest neighbours (of the sensor's k) are avoided.
        lookahead: the distance (m) ahead of the centre of the point ORCA steers; 0: the
            centre itself, by turning toward the velocity.
        kp_position: gain from the path target's offset to the preferred velocity, 1/s.
        kp_heading: turn-rate gain on the heading error (``lookahead: 0``), 1/s.
        w_max: top turn rate, rad/s.
        keep_right: clockwise turn of the preferred velocity, rad (0: straight at the
            target).
        perturbation: the size of the random nudge of the preferred velocity, m/s.
    """

    def __init__(self, time_horizon: float = 2.0, max_speed: float = 0.8,
                 radius: float | None = None, clearance: float = 0.05, neighbours: int = 10,
                 lookahead: float = 0.1, kp_position: float = 2.0, kp_heading: float = 5.0,
                 w_max: float = 3.0, keep_right: float = 0.0,
                 perturbation: float = 0.0) -> None:
        for name, value in (("time_horizon", time_horizon), ("max_speed", max_speed),
                            ("kp_position", kp_position), ("kp_heading", kp_heading),
                            ("w_max", w_max)):
            param(name, value, positive=True)
        for name, value in (("clearance", clearance), ("perturbation", perturbation),
                            ("lookahead", lookahead)):
            param(name, value, nonnegative=True)
        if not abs(float(param("keep_right", keep_right))) < np.pi / 2:
            raise ValueError(f"keep_right must lie in (-pi/2, pi/2) rad, got {keep_right!r}")
        if radius is not None:
            param("radius", radius, positive=True)
        if isinstance(neighbours, bool) or not isinstance(neighbours, int) or neighbours < 0:
            raise ValueError(f"neighbours must be an integer >= 0, got {neighbours!r}")
        self.time_horizon, self.max_speed = float(time_horizon), float(max_speed)
        self.radius = None if radius is None else float(radius)
        self.clearance, self.neighbours = float(clearance), neighbours
        self.lookahead = float(lookahead)
        self.kp_position, self.kp_heading = float(kp_position), float(kp_heading)
        self.w_max = float(w_max)
        self.keep_right, self.perturbation = float(keep_right), float(perturbation)

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Store the group and each robot's ORCA disc (see BaseController)."""
        super().reset(names, specs, dt, rng, arena)
        if self.radius is None:
            self._disc = (np.asarray(specs.radius, dtype=np.float64) + self.lookahead
                          + self.clearance)
        else:
            self._disc = np.full(len(names), self.radius)

    def compute(self, obs: Observation) -> SpeedTargets:
        """Speed targets that track each robot's ORCA velocity."""
        preferred = self._preferred(obs)
        heading = np.column_stack((np.cos(obs.theta), np.sin(obs.theta)))
        # the point ahead, l from the centre (0 within two lookaheads of the goal)
        if self.lookahead > 0.0:
            far = obs.distance_to_goal >= 2.0 * self.lookahead
            reach = np.where(far, self.lookahead, 0.0)
        else:
            reach = np.zeros(obs.n)
        left = np.column_stack((-heading[:, 1], heading[:, 0]))
        velocity = obs.v[:, None] * heading + (obs.w * reach)[:, None] * left
        nb = obs.neighbours
        k = 0 if nb is None else min(nb.k, self.neighbours)
        if nb is None or k == 0:
            chosen = preferred
        else:
            index = nb.index[:, :k]
            valid = index >= 0
            local = np.clip(np.searchsorted(obs.index, index), 0, obs.n - 1)
            mine = valid & (obs.index[local] == index)
            # a neighbour of the group at its point ahead, moving as that point does
            mine_ahead = reach[local][..., None] * heading[local]
            own_ahead = (reach[:, None] * heading)[:, None, :]
            rel = np.stack((nb.dx[:, :k], nb.dy[:, :k]), axis=-1) - own_ahead
            rel = np.where(mine[..., None], rel + mine_ahead, rel)
            other = np.where(mine[..., None], velocity[local],
                             np.stack((nb.vx[:, :k], nb.vy[:, :k]), axis=-1))
            rel = np.where(valid[..., None], rel, 0.0)
            other = np.where(valid[..., None], other, 0.0)
            combined = self._disc[:, None] + np.where(mine, self._disc[local],
                                                      self._disc[:, None])
            chosen = orca_velocity(velocity, preferred, rel, other, valid, combined,
                                   self.time_horizon, np.full(obs.n, self.max_speed), obs.dt)
        return self._unicycle(obs, chosen, heading, reach)

    def _preferred(self, obs: Observation) -> FloatArray:
        """Toward the path target from the centre, at most ``max_speed``, turned and nudged."""
        target = obs.path_target
        preferred = self.kp_position * (target - np.column_stack((obs.x, obs.y)))
        speed = np.hypot(preferred[:, 0], preferred[:, 1])
        preferred *= np.minimum(1.0, self.max_speed / np.maximum(speed, 1e-12))[:, None]
        if self.keep_right:  # fades within one horizon's travel of the goal
            reach = self.max_speed * self.time_horizon
            angle = self.keep_right * np.minimum(1.0, obs.distance_to_goal / reach)
            c, s = np.cos(angle), np.sin(angle)
            preferred = np.column_stack((c * preferred[:, 0] + s * preferred[:, 1],
                                         c * preferred[:, 1] - s * preferred[:, 0]))
        if self.perturbation:
            angle = self.rng.uniform(-np.pi, np.pi, obs.n)
            preferred += self.perturbation * np.column_stack((np.cos(angle), np.sin(angle)))
        return np.asarray(preferred)

    def _unicycle(self, obs: Observation, velocity: FloatArray, heading: FloatArray,
                  reach: FloatArray) -> SpeedTargets:
        """(v, w) for the velocity: of the point ``reach`` ahead, or where that is 0
        (within two lookaheads of the goal, where the point ahead would only slowly bring
        the centre in, and with ``lookahead: 0``) of the centre, by turning toward it."""
        target = obs.path_target
        speed = np.hypot(velocity[:, 0], velocity[:, 1])
        moving = speed > 1e-6
        error = np.where(moving, normalize_angle(np.arctan2(velocity[:, 1], velocity[:, 0])
                                                 - obs.theta), 0.0)
        v = speed * np.cos(error)  # negative: the velocity points behind, back up
        error = np.where(error > np.pi / 2, error - np.pi,
                         np.where(error < -np.pi / 2, error + np.pi, error))
        w = np.clip(self.kp_heading * error, -self.w_max, self.w_max)
        far = reach > 0.0
        if far.any():
            v = np.where(far, velocity[:, 0] * heading[:, 0] + velocity[:, 1] * heading[:, 1], v)
            side = velocity[:, 1] * heading[:, 0] - velocity[:, 0] * heading[:, 1]
            w = np.where(far, np.clip(side / np.where(far, reach, 1.0), -self.w_max,
                                      self.w_max), w)
        return SpeedTargets(v, w, target[:, 0], target[:, 1])

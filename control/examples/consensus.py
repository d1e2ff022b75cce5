"""Consensus rendezvous: each robot drives toward the centroid of the robots it sees, and
:func:`gathered`, a success rule, says when the group has met.

In a scenario (free robots: no path, never completed by themselves)::

    defaults:
      task: {kind: free, success: "robotarena.control.examples:gathered"}
      control: {mode: custom, controller: "robotarena.control.examples:Consensus"}

World frame, SI units (m, m/s, rad/s).
"""

from __future__ import annotations

import math

import numpy as np

from robotarena.control._arrays import param
from robotarena.control.angles import normalize_angle
from robotarena.control.contract import BaseController, Observation, SpeedTargets

GATHER_SPREAD = 1.0
""":func:`gathered`: the group has met when every robot is within ``GATHER_SPREAD``
diameters times sqrt(N) of the group's centroid (N disks of radius r pack in a disk of
radius about r sqrt(N / 0.9), well inside this)."""


def _centroid_gaps(obs: Observation) -> tuple[np.ndarray, np.ndarray]:
    """Each robot's offset (dx, dy) to the centroid of the observed robots, m."""
    return float(np.mean(obs.x)) - obs.x, float(np.mean(obs.y)) - obs.y


def gathered(obs: Observation) -> np.ndarray:
    """Success rule: true for every robot once all of them are within ``GATHER_SPREAD``
    diameters x sqrt(N) of their centroid (m), false for all before; one bool per robot."""
    dx, dy = _centroid_gaps(obs)
    spread = GATHER_SPREAD * 2.0 * float(np.max(obs.spec.radius)) * math.sqrt(obs.n)
    met = bool(np.all(np.hypot(dx, dy) <= spread))
    return np.full(obs.n, met)


class Consensus(BaseController):
    """Drive toward the centroid of the neighbours (the robot itself included), or of the
    whole group when the scenario gives no neighbour sensor: speed ``gain`` x distance
    (at most ``v_max`` m/s) and turn rate ``kp_heading`` x heading error (at most ``w_max``
    rad/s); a robot within ``stop`` m of that centroid holds."""

    def __init__(self, gain: float = 0.8, v_max: float = 0.5, kp_heading: float = 3.0,
                 w_max: float = 3.0, stop: float = 0.3) -> None:
        self.gain = float(param("gain", gain, positive=True))
        self.v_max = float(param("v_max", v_max, positive=True))
        self.kp_heading = float(param("kp_heading", kp_heading, positive=True))
        self.w_max = float(param("w_max", w_max, positive=True))
        self.stop = float(param("stop", stop, nonnegative=True))

    def _gaps(self, obs: Observation) -> tuple[np.ndarray, np.ndarray]:
        seen = obs.neighbours
        if seen is None:
            return _centroid_gaps(obs)
        real = np.arange(seen.k)[None, :] < seen.count[:, None]
        sx = np.where(real, seen.dx, 0.0).sum(axis=1)
        sy = np.where(real, seen.dy, 0.0).sum(axis=1)
        count = seen.count + 1.0  # the robot itself, at offset 0
        return sx / count, sy / count

    def compute(self, obs: Observation) -> SpeedTargets:
        """Speed targets toward each robot's local centroid."""
        dx, dy = self._gaps(obs)
        dist = np.hypot(dx, dy)
        error = normalize_angle(np.arctan2(dy, dx) - obs.theta)
        speed = np.minimum(self.gain * dist, self.v_max) * np.maximum(np.cos(error), 0.0)
        hold = dist <= self.stop
        v = np.where(hold, 0.0, speed)
        w = np.where(hold, 0.0, np.clip(self.kp_heading * error, -self.w_max, self.w_max))
        return SpeedTargets(v, w, obs.x + dx, obs.y + dy)

"""Constant speed targets: the least a controller can do (``robotarena bench``'s custom row)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robotarena.control._arrays import param
from robotarena.control.contract import (
    ArenaInfo,
    BaseController,
    Observation,
    RobotSpecs,
    SpeedTargets,
)


class ConstantSpeed(BaseController):
    """Every robot gets the speed targets ``v`` (m/s) and ``w`` (rad/s), every period."""

    def __init__(self, v: float = 0.5, w: float = 0.0) -> None:
        self.v = float(param("v", v))
        self.w = float(param("w", w))

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Build the constant output arrays once."""
        super().reset(names, specs, dt, rng, arena)
        self._out = SpeedTargets(np.full(self.n, self.v), np.full(self.n, self.w))

    def compute(self, obs: Observation) -> SpeedTargets:
        """The same speed targets as always."""
        return self._out

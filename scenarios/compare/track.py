"""The poses a comparison keeps: :class:`Poses` (K+1, N) per model, gathered by :class:`Track`.

Positions in m, headings in rad, world frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robotarena.control import SCALAR_MAX
from robotarena.control._arrays import FloatArray

if TYPE_CHECKING:
    from robotarena.world.models import World


@dataclass
class Poses:
    """Poses at every step: arrays of shape (K+1, N), row 0 the start (m, m, rad)."""

    x: FloatArray
    y: FloatArray
    theta: FloatArray


def _poses(rows: FloatArray) -> Poses:
    return Poses(rows[:, :, 0].copy(), rows[:, :, 1].copy(), rows[:, :, 2].copy())


class Track:
    """A world's poses after each step, (K+1, N): for a few robots kept as floats in one
    list (one array made at the end: cheaper than three row copies a step), otherwise as
    rows of an array of ``steps + 1`` poses."""

    def __init__(self, world: World, steps: int) -> None:
        self.world, self.n = world, world.n
        self.floats = self.n <= SCALAR_MAX
        self._values: list[float] = []
        self._rows = np.empty((0 if self.floats else steps + 1, self.n, 3))
        self._k = 0
        self.add()

    def add(self) -> None:
        """Keep the world's pose now."""
        world = self.world
        if self.floats:
            x, y, theta, _, _ = world.floats()
            values = self._values
            values += x
            values += y
            values += theta
            return
        rows = self._rows[self._k]
        rows[:, 0] = world.x
        rows[:, 1] = world.y
        rows[:, 2] = world.theta
        self._k += 1

    def poses(self) -> Poses:
        """The poses kept, (K+1, N) each."""
        if not self.floats:
            return _poses(self._rows[:self._k])
        rows = np.array(self._values).reshape(-1, 3, self.n)
        return Poses(rows[:, 0].copy(), rows[:, 1].copy(), rows[:, 2].copy())

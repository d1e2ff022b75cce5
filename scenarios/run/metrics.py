"""Per-robot run metrics (path length, tracking error, peak speed), accumulated in chunks.

The metrics grow by a few numpy calls per step, which on a handful of robots cost far more
than the arithmetic (about 1 us a call whatever the length). :class:`MetricsTally` copies
each step's state into a buffer instead and does the arithmetic once per chunk of steps,
vectorised over steps and robots: the same operations on the same numbers, and running
sums taken in step order (``np.add.accumulate`` adds row after row), so the metrics are
bitwise those of updating them after every step (tested).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

CHUNK_STEPS = 256
"""Steps buffered before the metrics are brought up to date (fewer for large N)."""
CHUNK_VALUES = 1 << 16
"""Robot-steps buffered at most (5 floats each: 2.5 MB)."""


@dataclass
class Metrics:
    """Per-robot accumulators (arrays of shape (N,)): path length (m), sum of squared
    tracking errors (m^2) over ``tracking_steps`` steps, peak |heading speed| (m/s),
    collisions begun, completion time (s; NaN until completed)."""

    path_length: FloatArray
    tracking_sq: FloatArray
    tracking_steps: int
    max_speed: FloatArray
    collisions: NDArray[np.int64]
    completion_time: FloatArray = field(default_factory=lambda: np.zeros(0))


class MetricsTally:
    """Brings ``metrics`` up to date from the states given to :meth:`add`, a chunk at a time.

    Args:
        metrics: the accumulators to update (path length, tracking, peak speed).
        x, y: the start positions (N,), m, from which the first step's distance counts.
    """

    def __init__(self, metrics: Metrics, x: FloatArray, y: FloatArray) -> None:
        n = x.size
        self._metrics = metrics
        self._chunk = max(1, min(CHUNK_STEPS, CHUNK_VALUES // max(1, n)))
        # row 0 holds the position before the chunk; rows 1..k the buffered steps:
        # x, y, target x, target y, heading speed
        self._rows = np.empty((self._chunk + 1, 5, n))
        self._rows[0, 0] = x
        self._rows[0, 1] = y
        self._count = 0

    def add(self, x: FloatArray, y: FloatArray, target_x: FloatArray, target_y: FloatArray,
            v: FloatArray) -> None:
        """Count one step: positions (m), the controllers' targets (m) and heading speeds
        (m/s) after it, arrays (N,) (copied: the caller may reuse them)."""
        k = self._count + 1
        row = self._rows[k]
        row[0] = x
        row[1] = y
        row[2] = target_x
        row[3] = target_y
        row[4] = v
        self._count = k
        if k == self._chunk:
            self.flush()

    @property
    def metrics(self) -> Metrics:
        """The accumulators, up to date with every step added."""
        self.flush()
        return self._metrics

    def flush(self) -> None:
        """Fold the buffered steps into the accumulators."""
        k = self._count
        if k == 0:
            return
        m, rows = self._metrics, self._rows[:k + 1]
        x, y = rows[:, 0], rows[:, 1]
        step = np.hypot(x[1:] - x[:-1], y[1:] - y[:-1])
        ex = x[1:] - rows[1:, 2]
        ey = y[1:] - rows[1:, 3]
        m.path_length[:] = _running_sum(m.path_length, step)
        m.tracking_sq[:] = _running_sum(m.tracking_sq, ex * ex + ey * ey)
        m.tracking_steps += k
        np.maximum(m.max_speed, np.abs(rows[1:, 4]).max(axis=0), out=m.max_speed)
        self._rows[0, :2] = rows[k, :2]
        self._count = 0


def _running_sum(start: FloatArray, terms: FloatArray) -> FloatArray:
    """``start + terms[0] + terms[1] + ...`` per column, added in row order."""
    return np.add.accumulate(np.concatenate([start[None], terms]), axis=0)[-1]

"""Per-robot run metrics (path length, tracking error, peak speed), accumulated in chunks.

The metrics grow by a few numpy calls per step, which on a handful of robots cost far more
than the arithmetic (about 1 us a call whatever the length). For few robots
:class:`MetricsTally` copies each step's state into a buffer instead and does the
arithmetic once per chunk of steps, vectorised over steps and robots: the same operations
on the same numbers, and running sums taken in step order (``np.add.accumulate`` adds row
after row), so the metrics are bitwise those of updating them after every step (tested).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from robotarena.control import SCALAR_MAX
from robotarena.control._arrays import FloatArray

Floats = FloatArray | list[float]
"""Per-robot values (N,): an array, or a list of floats (the small-N paths)."""

CHUNK_STEPS = 256
"""Steps buffered before the metrics are brought up to date."""
BUFFER_MAX_ROBOTS = 64
"""Up to this many robots steps are buffered (at most 256 x 5 x 64 floats, 650 kB)."""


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
    """Brings ``metrics`` up to date from the states given to :meth:`add`.

    Up to :data:`BUFFER_MAX_ROBOTS` robots the states are buffered and folded in a chunk
    of steps at a time; above, each step is folded as it comes (numpy's per-call cost is
    small against the work there, and copying into a buffer would only add to it). Both
    go through :func:`fold`.

    Args:
        metrics: the accumulators to update (path length, tracking, peak speed).
        x, y: the start positions (N,), m, from which the first step's distance counts.
    """

    def __init__(self, metrics: Metrics, x: FloatArray, y: FloatArray) -> None:
        n = x.size
        self._metrics = metrics
        self._buffered = n <= BUFFER_MAX_ROBOTS
        self._chunk = CHUNK_STEPS if self._buffered else 1
        # row 0 holds the position before the chunk; rows 1..k the buffered steps:
        # x, y, target x, target y, heading speed
        self._rows = np.empty((self._chunk + 1, 5, n)) if self._buffered else np.empty(0)
        self._prev = (x, y)
        if self._buffered:
            self._rows[0, 0] = x
            self._rows[0, 1] = y
        self._count = 0
        self._floats = n <= SCALAR_MAX
        self._pending: list[float] = []  # those steps' values as floats, in row order

    def add(self, x: Floats, y: Floats, target_x: Floats, target_y: Floats, v: Floats) -> None:
        """Count one step: positions (m), the controllers' targets (m) and heading speeds
        (m/s) after it, arrays or lists (N,). Up to :data:`BUFFER_MAX_ROBOTS` robots they
        are copied; above, ``x`` and ``y`` are kept until the next step, so they must be
        fresh arrays each step (the worlds' state arrays are)."""
        if not self._buffered:
            px, py = self._prev
            xs, ys = _array(x), _array(y)
            fold(self._metrics, px, py, xs, ys, _array(target_x), _array(target_y), _array(v))
            self._prev = (xs, ys)
            return
        if not self._floats:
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
            return
        # a few robots: as Python floats until the flush, one conversion per chunk (five
        # row assignments a step cost more there; from about ten robots they cost less)
        pending = self._pending
        pending += x if isinstance(x, list) else x.tolist()
        pending += y if isinstance(y, list) else y.tolist()
        pending += target_x if isinstance(target_x, list) else target_x.tolist()
        pending += target_y if isinstance(target_y, list) else target_y.tolist()
        pending += v if isinstance(v, list) else v.tolist()
        self._count += 1
        if self._count == self._chunk:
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
        rows = self._rows[:k + 1]
        if self._floats:
            rows[1:] = np.array(self._pending).reshape(k, 5, -1)
            self._pending = []
        fold(self._metrics, rows[:-1, 0], rows[:-1, 1], rows[1:, 0], rows[1:, 1], rows[1:, 2],
             rows[1:, 3], rows[1:, 4])
        self._rows[0, :2] = rows[k, :2]
        self._count = 0


def _array(values: Floats) -> FloatArray:
    """``values`` as an array (N,) (arrays as they are)."""
    return values if isinstance(values, np.ndarray) else np.asarray(values, dtype=np.float64)


def fold(m: Metrics, px: FloatArray, py: FloatArray, x: FloatArray, y: FloatArray,
         target_x: FloatArray, target_y: FloatArray, v: FloatArray) -> None:
    """Add steps to ``m``: positions before (``px``, ``py``) and after (``x``, ``y``) each
    step, m, the targets (m) and heading speeds (m/s) after it; arrays (N,) for one step or
    (k, N) for k steps in order (summed in that order)."""
    step = np.hypot(x - px, y - py)
    ex = x - target_x
    ey = y - target_y
    squared = ex * ex + ey * ey
    if step.ndim == 1:
        m.path_length += step
        m.tracking_sq += squared
        m.tracking_steps += 1
        np.maximum(m.max_speed, np.abs(v), out=m.max_speed)
        return
    m.path_length[:] = np.add.accumulate(np.concatenate([m.path_length[None], step]),
                                         axis=0)[-1]
    m.tracking_sq[:] = np.add.accumulate(np.concatenate([m.tracking_sq[None], squared]),
                                         axis=0)[-1]
    m.tracking_steps += step.shape[0]
    np.maximum(m.max_speed, np.abs(v).max(axis=0), out=m.max_speed)

"""The neighbour query: for many robots at once, the k nearest others within a range.

One k-d tree (``scipy.spatial.cKDTree``) over all robot centres answers every robot's
query in one vectorised call; build it once per control period with :func:`position_tree`
and pass it to :func:`nearest_neighbours` for each group. World frame, m and m/s.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotarena.control.angles import normalize_angle
from robotarena.control.contract import Neighbours

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


BRUTE_FORCE_MAX = 48
"""Up to this many robots the query compares all pairs (a few microseconds) instead of
building a k-d tree, whose fixed costs dominate at small N."""


class PointSet:
    """All-pairs stand-in for a cKDTree over few points: ``data``, ``n`` and ``query``
    with cKDTree's conventions (nearest first, missing ones at distance inf, index n)."""

    def __init__(self, points: FloatArray) -> None:
        self.data = points
        self.n = points.shape[0]

    def query(self, points: FloatArray, k: int, distance_upper_bound: float = np.inf
              ) -> tuple[FloatArray, NDArray[np.intp]]:
        """The ``k`` nearest of the set to each of ``points`` (M, 2), within the bound."""
        dx = points[:, :1] - self.data[:, 0]
        dy = points[:, 1:2] - self.data[:, 1]
        d2 = dx * dx + dy * dy
        order = np.argsort(d2, axis=1, kind="stable")[:, :k]
        dist = np.sqrt(np.take_along_axis(d2, order, 1))
        far = dist >= distance_upper_bound
        return np.where(far, np.inf, dist), np.where(far, self.n, order)


def position_tree(x: ArrayLike, y: ArrayLike) -> Any:
    """A ``scipy.spatial.cKDTree`` over the points ``(x, y)`` (m) for :func:`nearest_neighbours`
    (a :class:`PointSet` up to :data:`BRUTE_FORCE_MAX` points)."""
    points = np.column_stack((np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)))
    if points.shape[0] <= BRUTE_FORCE_MAX:
        return PointSet(points)
    from scipy.spatial import cKDTree  # imported on first use: scipy loads in ~0.1 s

    return cKDTree(points, balanced_tree=False, compact_nodes=False)


def nearest_neighbours(tree: Any, rows: IntArray, theta: FloatArray, vx: FloatArray,
                       vy: FloatArray, k: IntArray, max_range: FloatArray) -> Neighbours:
    """The ``k[i]`` nearest other robots within ``max_range[i]`` (m) of robot ``rows[i]``.

    ``tree`` is :func:`position_tree` over all N robots; ``rows`` (M,) the global indices
    of the robots asking; ``theta`` (M,) their headings (rad); ``vx``, ``vy`` (N,) every
    robot's velocity (world frame, m/s); ``k`` (M,) ints >= 0 and ``max_range`` (M,) m.
    A robot with ``k = 0`` sees nobody. Returns :class:`Neighbours` with ``max(k)``
    columns, nearest first, padded with -1 / NaN.

    >>> tree = position_tree([0.0, 1.0, 3.0], [0.0, 0.0, 0.0])
    >>> nb = nearest_neighbours(tree, np.array([0]), np.array([0.0]), np.zeros(3),
    ...                         np.zeros(3), np.array([2]), np.array([2.0]))
    >>> nb.index.tolist(), nb.count.tolist(), nb.range.tolist()
    ([[1, -1]], [1], [[1.0, nan]])
    """
    m = rows.shape[0]
    k_max = int(k.max()) if m else 0
    n = int(tree.n)
    if m == 0 or k_max == 0 or n < 2:
        return _empty(m, k_max)
    want = min(k_max + 1, n)  # + 1: the robot itself comes back at distance 0
    points = tree.data[rows]
    bound = float(max_range.max())
    dist, idx = tree.query(points, k=want, distance_upper_bound=np.nextafter(bound, np.inf))
    dist = dist.reshape(m, want)
    idx = idx.reshape(m, want).astype(np.int64)
    is_self = idx == rows[:, None]
    if bool(is_self[:, 0].all()):  # the usual case: every robot is its own nearest
        dist, idx = dist[:, 1:], idx[:, 1:]
    else:  # coincident robots: drop each row's own entry wherever it is
        order = np.argsort(is_self, axis=1, kind="stable")[:, : want - 1]
        at = np.arange(m)[:, None]
        dist, idx = dist[at, order], idx[at, order]
    if dist.shape[1] < k_max:
        pad = k_max - dist.shape[1]
        dist = np.pad(dist, ((0, 0), (0, pad)), constant_values=np.inf)
        idx = np.pad(idx, ((0, 0), (0, pad)), constant_values=n)
    dist, idx = dist[:, :k_max], idx[:, :k_max]
    real = dist < np.inf  # within the largest range (the query's bound)
    if not bool((max_range == bound).all()):
        real &= dist <= max_range[:, None]
    if not bool((k == k_max).all()):
        real &= np.arange(k_max) < k[:, None]
    count = np.count_nonzero(real, axis=1).astype(np.int64)
    safe = np.where(real, idx, 0)
    data = tree.data
    nan = np.nan
    dx = data[safe, 0] - points[:, :1]
    dy = data[safe, 1] - points[:, 1:2]
    bearing = normalize_angle(np.arctan2(dy, dx) - theta[:, None])
    return Neighbours(index=np.where(real, idx, -1), count=count,
                      dx=np.where(real, dx, nan), dy=np.where(real, dy, nan),
                      range=np.where(real, dist, nan), bearing=np.where(real, bearing, nan),
                      vx=np.where(real, vx[safe], nan), vy=np.where(real, vy[safe], nan))


def _empty(m: int, k: int) -> Neighbours:
    nan = np.full((m, k), np.nan)
    return Neighbours(index=np.full((m, k), -1, np.int64), count=np.zeros(m, np.int64),
                      dx=nan, dy=nan.copy(), range=nan.copy(), bearing=nan.copy(),
                      vx=nan.copy(), vy=nan.copy())

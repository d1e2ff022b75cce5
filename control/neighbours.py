"""The neighbour query: for many robots at once, the k nearest others within a range.

One k-d tree (``scipy.spatial.cKDTree``) over all robot centres answers every robot's
query in one vectorised call: :func:`position_tree` and :func:`nearest_neighbours` do it
from scratch. :class:`NeighbourTracker` gives the same answer period after period for a
fraction of the cost: it keeps each robot's ``k + extra`` nearest as candidates and
re-queries the tree only when robots have moved far enough that a non-candidate could be
among the k nearest (a Verlet list). World frame, m and m/s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.control.contract import Neighbours

if TYPE_CHECKING:
    from scipy.spatial import cKDTree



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


def nearest_neighbours(tree: cKDTree, rows: IntArray, theta: FloatArray, vx: FloatArray,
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
    bound = float(max_range.max())
    dist, idx = tree.query(tree.data[rows], k=want,
                           distance_upper_bound=np.nextafter(bound, np.inf))
    dist = dist.reshape(m, want)
    idx = idx.reshape(m, want).astype(np.int64)
    z = tree.data[:, 0] + 1j * tree.data[:, 1]
    offset = z[np.minimum(idx, n - 1)] - z[rows][:, None]
    return _finish(dist, idx, offset, rows, theta, vx + 1j * vy, k, max_range, n)


class NeighbourTracker:
    """:func:`nearest_neighbours` for the same robots period after period, cheaply.

    Each call measures the distances to every robot's ``k + extra`` candidates (the
    nearest when the tree was last queried) and picks the k nearest of those. The answer
    is exact while no robot has moved more than a quarter of the smallest gap between a
    robot's k-th and last candidate since that query (then no non-candidate can be nearer
    than the k-th); past that the tree is queried again. Deterministic: the same inputs
    give the same outputs.
    """

    def __init__(self, extra: int = 8) -> None:
        if extra < 1:
            raise ValueError(f"extra must be >= 1 candidate, got {extra}")
        self.extra = extra
        self.rebuilds = 0
        self._key: tuple[int, int, int] | None = None
        self._reference: NDArray[np.complex128] = np.zeros(0, dtype=np.complex128)
        self._candidates: IntArray = np.zeros((0, 0), np.int64)
        self._row_start: IntArray = np.zeros((0, 1), np.int64)
        self._slack = -1.0

    def query(self, x: FloatArray, y: FloatArray, rows: IntArray, theta: FloatArray,
              vx: FloatArray, vy: FloatArray, k: IntArray, max_range: FloatArray
              ) -> Neighbours:
        """As :func:`nearest_neighbours` over the robots at ``(x, y)`` (N,), m."""
        m, n = rows.shape[0], x.shape[0]
        k_max = int(k.max()) if m else 0
        if m == 0 or k_max == 0 or n < 2:
            return _empty(m, k_max)
        if n <= BRUTE_FORCE_MAX:
            return nearest_neighbours(position_tree(x, y), rows, theta, vx, vy, k, max_range)
        want = min(k_max + 1, n)
        z = x + 1j * y  # positions as complex numbers: one gather and one abs per step
        if self._stale(z, rows, want):
            self._rebuild(x, y, z, rows, want)
        cand = self._candidates
        offset = z[cand] - z[rows][:, None]
        d = np.abs(offset)
        # the nearest first; candidates were sorted at the last tree query, so rows are
        # nearly sorted already. Flat indices: the cheapest gathers
        flat = np.argsort(d, axis=1, kind="stable")[:, :want] + self._row_start
        return _finish(np.take(d, flat), np.take(cand, flat), np.take(offset, flat), rows,
                       theta, vx + 1j * vy, k, max_range, n)

    def _stale(self, z: NDArray[np.complex128], rows: IntArray, want: int) -> bool:
        if self._key != (z.shape[0], rows.shape[0], want):
            return True
        return bool(np.abs(z - self._reference).max() >= self._slack)

    def _rebuild(self, x: FloatArray, y: FloatArray, z: NDArray[np.complex128],
                 rows: IntArray, want: int) -> None:
        n = z.shape[0]
        count = min(want + self.extra, n)
        tree = position_tree(x, y)
        dist, idx = tree.query(tree.data[rows], k=count)
        dist = dist.reshape(rows.shape[0], count)
        self._candidates = idx.reshape(rows.shape[0], count).astype(np.int64)
        self._row_start = (np.arange(rows.shape[0]) * count)[:, None]
        if count == n:  # every robot is a candidate: never stale
            self._slack = np.inf
        else:
            self._slack = float(((dist[:, -1] - dist[:, want - 1]) / 4.0).min())
        self._reference = z.copy()
        self._key = (n, rows.shape[0], want)
        self.rebuilds += 1


def _finish(dist: FloatArray, idx: IntArray, offset: NDArray[np.complex128], rows: IntArray,
            theta: FloatArray, velocity: NDArray[np.complex128], k: IntArray,
            max_range: FloatArray, n: int) -> Neighbours:
    """:class:`Neighbours` from each row's ``want`` nearest, nearest first, itself included
    (distances, indices and offsets ``x + iy``, m, as complex numbers)."""
    m, want = dist.shape
    k_max = int(k.max())
    is_self = idx == rows[:, None]
    if bool(is_self[:, 0].all()):  # the usual case: every robot is its own nearest
        dist, idx, offset = dist[:, 1:], idx[:, 1:], offset[:, 1:]
    else:  # coincident robots: drop each row's own entry wherever it is
        order = np.argsort(is_self, axis=1, kind="stable")[:, : want - 1]
        at = np.arange(m)[:, None]
        dist, idx, offset = dist[at, order], idx[at, order], offset[at, order]
    if dist.shape[1] < k_max:
        pad = ((0, 0), (0, k_max - dist.shape[1]))
        dist = np.pad(dist, pad, constant_values=np.inf)
        idx = np.pad(idx, pad, constant_values=n)
        offset = np.pad(offset, pad)
    dist, idx, offset = dist[:, :k_max], idx[:, :k_max], offset[:, :k_max]
    real = dist <= max_range[:, None]
    if not bool((k == k_max).all()):
        real &= np.arange(k_max) < k[:, None]
    count = np.count_nonzero(real, axis=1).astype(np.int64)
    if int(count.sum()) == real.size:  # nothing padded (a crowd): no masking needed
        moving = velocity[idx]
        return Neighbours(index=idx, count=count, dx=offset.real, dy=offset.imag, range=dist,
                          vx=moving.real, vy=moving.imag, heading=theta)
    nan = np.nan
    moving = velocity[np.where(real, idx, 0)]
    return Neighbours(index=np.where(real, idx, -1), count=count,
                      dx=np.where(real, offset.real, nan), dy=np.where(real, offset.imag, nan),
                      range=np.where(real, dist, nan), vx=np.where(real, moving.real, nan),
                      vy=np.where(real, moving.imag, nan), heading=theta)


def _empty(m: int, k: int) -> Neighbours:
    nan = np.full((m, k), np.nan)
    return Neighbours(index=np.full((m, k), -1, np.int64), count=np.zeros(m, np.int64),
                      dx=nan, dy=nan.copy(), range=nan.copy(), vx=nan.copy(), vy=nan.copy(),
                      heading=np.zeros(m))

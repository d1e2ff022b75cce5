"""Distances between robot disks and the arena's static shapes, vectorised over robots.

Positions in m, world frame. Each function takes centres ``x, y`` and radii ``r`` as
arrays of shape (N,) and returns a bool array (N,) that is True where the disk
overlaps the shape (touching is not overlapping).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import BoolArray, FloatArray
from robotarena.world.obstacles import Obstacle

TOUCH_TOLERANCE = 1e-9
"""Overlaps shallower than this (m) count as touching, so a robot may sit against a wall."""
SMALL_CROWD = 256
"""Up to this many robots :func:`overlapping_pairs` tests every pair (32,640 pairs, a
millisecond or two, all at once in numpy) instead of importing scipy's k-d tree, which
takes 0.2-0.4 s."""


def disks_overlap_obstacle(
    x: FloatArray, y: FloatArray, r: FloatArray, obstacle: Obstacle
) -> BoolArray:
    """True where the disk (x, y, r) overlaps ``obstacle`` (touching is not overlapping)."""
    return obstacle.overlaps_disks(x, y, r, TOUCH_TOLERANCE)


def disks_outside_arena(
    x: FloatArray, y: FloatArray, r: FloatArray, size: tuple[float, float]
) -> BoolArray:
    """True where the disk is not fully inside the walls [0, w] x [0, h]."""
    w, h = size
    tol = TOUCH_TOLERANCE
    return np.asarray(
        (x - r < -tol) | (x + r > w + tol) | (y - r < -tol) | (y + r > h + tol)
        | ~np.isfinite(x) | ~np.isfinite(y)
    )


NEIGHBOURS_SCANNED = 26
"""Nearest neighbours each disk is first compared with in :func:`overlapping_pairs`."""

_CHUNK = 4096
"""Disks compared per k-d tree query; the search stops after a chunk that found enough."""

def _all_overlapping_pairs(
    x: FloatArray, y: FloatArray, r: FloatArray, enough: int
) -> tuple[list[tuple[int, int, float]], int, bool]:
    i, j = np.triu_indices(len(x), k=1)
    hit = np.flatnonzero(np.hypot(x[i] - x[j], y[i] - y[j]) - (r[i] + r[j]) < -TOUCH_TOLERANCE)
    return _described(x, y, i[hit[:enough]], j[hit[:enough]]), int(hit.size), True


def _described(x: FloatArray, y: FloatArray, i: NDArray[np.int64],
               j: NDArray[np.int64]) -> list[tuple[int, int, float]]:
    return [(a, b, math.hypot(float(x[a] - x[b]), float(y[a] - y[b])))
            for a, b in zip(i.tolist(), j.tolist(), strict=True)]


def overlapping_pairs(
    x: FloatArray, y: FloatArray, r: FloatArray, enough: int
) -> tuple[list[tuple[int, int, float]], int, bool]:
    """Pairs (i, j, distance) with i < j whose disks overlap: the first ``enough`` in (i, j)
    order of those found, how many were found, and whether that is all of them.

    Sub-quadratic however densely the disks are packed: each disk is compared with its
    :data:`NEIGHBOURS_SCANNED` nearest neighbours (a k-d tree query, O(N log N)); only a
    disk with that many neighbours close enough to touch it can hide more pairs, and those
    are searched one by one only while fewer than ``enough`` pairs are known.
    """
    n = len(x)
    if n < 2:
        return [], 0, True
    if n <= SMALL_CROWD:
        return _all_overlapping_pairs(x, y, r, enough)
    from scipy.spatial import cKDTree

    pts = np.column_stack([x, y])
    # a non-finite start is reported as outside the arena; keep it out of the tree
    ok: BoolArray = np.asarray(np.isfinite(pts).all(axis=1))
    pts = np.where(ok[:, None], pts, 0.0)
    tree = cKDTree(pts)
    r_max = float(np.max(r))
    k = min(n, NEIGHBOURS_SCANNED + 1)  # the disk itself comes back first
    codes: list[NDArray[np.int64]] = []
    saturated = np.zeros(n, dtype=bool)
    complete = True
    for start in range(0, n, _CHUNK):
        if start and sum(c.size for c in codes) >= enough:
            codes = [np.unique(np.concatenate(codes))]
            if codes[0].size >= enough:
                complete = False  # enough to report; the rest of the disks are not compared
                break
        chunk = np.arange(start, min(n, start + _CHUNK))
        radii = np.unique(r[chunk])
        groups = [chunk[r[chunk] == v] for v in radii] if radii.size <= 16 else [chunk]
        for members in groups:
            bound = float(np.max(r[members])) + r_max  # no overlapping pair is farther apart
            dist, nbr = tree.query(pts[members], k=k, distance_upper_bound=bound)
            dist, nbr = dist.reshape(len(members), k), nbr.reshape(len(members), k)
            mine = np.broadcast_to(members[:, None], nbr.shape)
            valid = (nbr < n) & (nbr != mine)
            other = np.where(valid, nbr, 0)
            # the same distance as every other path computes, not the tree's own
            gap = np.hypot(x[mine] - x[other], y[mine] - y[other]) - (r[mine] + r[other])
            hit = valid & (gap < -TOUCH_TOLERANCE) & ok[mine] & ok[other]
            lo, hi = np.minimum(mine[hit], other[hit]), np.maximum(mine[hit], other[hit])
            codes.append(lo.astype(np.int64) * n + hi)
            if k < n:
                saturated[members] = np.isfinite(dist[:, -1])
    found = np.unique(np.concatenate(codes))
    extra: set[int] = set()
    for i in np.flatnonzero(saturated & ok).tolist():
        if found.size + len(extra) >= enough:
            complete = False
            break
        near = np.asarray(tree.query_ball_point(pts[i], float(r[i]) + r_max), dtype=np.int64)
        near = near[(near != i) & ok[near]]
        gap = np.hypot(x[i] - x[near], y[i] - y[near]) - (r[i] + r[near])
        for j in near[gap < -TOUCH_TOLERANCE].tolist():
            extra.add(min(i, j) * n + max(i, j))
    if extra:
        found = np.union1d(found, np.fromiter(extra, dtype=np.int64))
    codes_shown = found[:enough]
    return _described(x, y, codes_shown // n, codes_shown % n), int(found.size), complete

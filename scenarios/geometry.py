"""Distances between robot disks and the arena's static shapes, vectorised over robots.

Positions in m, world frame. Each function takes centres ``x, y`` and radii ``r`` as
arrays of shape (N,) and returns a bool array (N,) that is True where the disk
overlaps the shape (touching is not overlapping).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from robotarena.scenarios.components import (
    BoxObstacle,
    CircleObstacle,
    Obstacle,
    PolygonObstacle,
    SegmentObstacle,
)

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

TOUCH_TOLERANCE = 1e-9
"""Overlaps shallower than this (m) count as touching, so a robot may sit against a wall."""
SMALL_CROWD = 64
"""Up to this many robots :func:`overlapping_pairs` tests every pair (2016 pairs take about
a millisecond) instead of importing scipy's k-d tree, which takes 0.2-0.4 s."""


def _segment_distance(
    x: FloatArray, y: FloatArray, a: tuple[float, float], b: tuple[float, float]
) -> FloatArray:
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = dx * dx + dy * dy
    t = np.clip(((x - ax) * dx + (y - ay) * dy) / length2, 0.0, 1.0)
    return np.asarray(np.hypot(x - (ax + t * dx), y - (ay + t * dy)), dtype=np.float64)


def _inside_convex(x: FloatArray, y: FloatArray, points: list[tuple[float, float]]) -> BoolArray:
    n = len(points)
    positive = np.ones(x.shape, dtype=bool)
    negative = np.ones(x.shape, dtype=bool)
    for i in range(n):
        (ax, ay), (bx, by) = points[i], points[(i + 1) % n]
        cross = (bx - ax) * (y - ay) - (by - ay) * (x - ax)
        positive &= cross >= 0
        negative &= cross <= 0
    return positive | negative


def disks_overlap_obstacle(
    x: FloatArray, y: FloatArray, r: FloatArray, obstacle: Obstacle
) -> BoolArray:
    """True where the disk (x, y, r) overlaps ``obstacle``."""
    if isinstance(obstacle, CircleObstacle):
        cx, cy = obstacle.center
        gap = np.hypot(x - cx, y - cy) - (r + obstacle.radius)
        return np.asarray(gap < -TOUCH_TOLERANCE)
    if isinstance(obstacle, BoxObstacle):
        cx, cy = obstacle.center
        c, s = math.cos(obstacle.angle), math.sin(obstacle.angle)
        lx = c * (x - cx) + s * (y - cy)
        ly = -s * (x - cx) + c * (y - cy)
        hx, hy = obstacle.size[0] / 2.0, obstacle.size[1] / 2.0
        qx = np.abs(lx) - hx
        qy = np.abs(ly) - hy
        outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
        inside = np.minimum(np.maximum(qx, qy), 0.0)
        return np.asarray(outside + inside - r < -TOUCH_TOLERANCE)
    if isinstance(obstacle, SegmentObstacle):
        gap = _segment_distance(x, y, obstacle.a, obstacle.b) - (r + obstacle.radius)
        return np.asarray(gap < -TOUCH_TOLERANCE)
    if isinstance(obstacle, PolygonObstacle):
        pts = obstacle.points
        nearest = np.full(x.shape, np.inf)
        for i in range(len(pts)):
            nearest = np.minimum(nearest, _segment_distance(x, y, pts[i], pts[(i + 1) % len(pts)]))
        return np.asarray(_inside_convex(x, y, pts) | (nearest - r < -TOUCH_TOLERANCE))
    raise TypeError(f"unknown obstacle type {type(obstacle).__name__}")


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


def overlapping_pairs(x: FloatArray, y: FloatArray, r: FloatArray) -> list[tuple[int, int, float]]:
    """Pairs (i, j, distance) with i < j whose disks overlap, in (i, j) order."""
    n = len(x)
    if n < 2:
        return []
    pairs: Iterable[tuple[int, int]]
    if n <= SMALL_CROWD:
        pairs = itertools.combinations(range(n), 2)
    else:  # only pairs closer than the largest diameter can overlap
        from scipy.spatial import cKDTree

        tree = cKDTree(np.column_stack([x, y]))
        pairs = sorted(tree.query_pairs(2.0 * float(np.max(r))))
    found = []
    for i, j in pairs:
        d = math.hypot(float(x[i] - x[j]), float(y[i] - y[j]))
        if d - float(r[i] + r[j]) < -TOUCH_TOLERANCE:
            found.append((int(i), int(j), d))
    return found

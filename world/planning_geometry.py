"""Geometry of the planner: obstacles inflated to convex polygons, vectorised segment tests.

Every obstacle is a *core* (the convex hull of a few points, m, world frame) grown by a
*core radius*: a box or polygon is its corners grown by 0, a circle its centre grown by its
radius, a segment its two ends grown by its half-thickness. Inflating by a clearance grows
the core radius by it; the exact inflated shape is the hull with rounded corners.

:func:`inflated_outline` replaces each rounded corner by a *circumscribing* polygon (its
edges tangent to the arc, at most :data:`ARC_PIECES` pieces per full turn), so the outline
contains the exact inflated shape and a path that keeps out of the outline keeps out of the
shape. The price is length: a path that wraps an arc of radius R goes round the polygon
instead, ``tan(a / 2) / (a / 2)`` times the arc's length for pieces of angle ``a``; at 32
pieces per turn that is at most 0.33 % more along the arcs (the straight parts are exact),
and the outline's corners lie at most ``R * (1 / cos(a / 2) - 1)`` = 0.49 % of R outside the
exact shape.
"""

from __future__ import annotations

import math

import numpy as np

from robotarena.control._arrays import BoolArray, FloatArray
from robotarena.world.obstacles import Obstacle

ARC_PIECES = 32
"""Tangent pieces per full turn of a rounded corner (see the module docstring)."""

TOLERANCE = 1e-9
"""Geometric tolerance, m: touching an outline (sliding along an edge, grazing a corner)
does not count as passing through it."""


def obstacle_core(obstacle: Obstacle) -> tuple[FloatArray, float]:
    """The obstacle as (hull points (K, 2) in m, core radius in m): its
    :meth:`~robotarena.world.obstacles.Obstacle.core`."""
    return obstacle.core()


def rounded_outline(hull: FloatArray, radius: float) -> FloatArray:
    """The counter-clockwise polygon (K, 2), m, circumscribing ``hull`` grown by ``radius``
    (see the module docstring); the hull itself when the radius is 0."""
    h = len(hull)
    if radius <= 0.0:
        return hull.copy()
    if h == 1:
        starts, spans = [0.0], [2.0 * math.pi]
    else:
        edge = np.roll(hull, -1, axis=0) - hull  # edge i runs from vertex i to i + 1
        normal_angle = np.arctan2(-edge[:, 0], edge[:, 1])  # outward normal of a CCW edge
        starts = list(np.roll(normal_angle, 1))  # the normal of the edge arriving at i
        spans = list(np.mod(normal_angle - np.roll(normal_angle, 1), 2.0 * math.pi))
        if h == 2:
            spans = [math.pi, math.pi]
    corners: list[FloatArray] = []
    for vertex, start, span in zip(hull, starts, spans, strict=True):
        pieces = max(1, math.ceil(span / (2.0 * math.pi / ARC_PIECES) - 1e-9))
        step = span / pieces
        angle = start + step * (np.arange(pieces) + 0.5)
        reach = radius / math.cos(step / 2.0)
        corners.append(vertex + reach * np.column_stack((np.cos(angle), np.sin(angle))))
    return np.vstack(corners)


def inflated_outline(obstacle: Obstacle, clearance: float) -> FloatArray:
    """The convex polygon (K, 2), m, counter-clockwise, that contains ``obstacle`` grown by
    ``clearance`` m (circles and rounded corners circumscribed, see the module)."""
    hull, radius = obstacle_core(obstacle)
    return rounded_outline(hull, radius + float(clearance))


def half_planes(outlines: list[FloatArray]) -> tuple[FloatArray, FloatArray]:
    """Each convex outline as half-planes ``n . x <= c`` (outward unit normals n (M, K, 2),
    offsets c (M, K)), padded to the longest outline by repeating its last edge."""
    k = max(len(o) for o in outlines)
    normals = np.zeros((len(outlines), k, 2))
    offsets = np.zeros((len(outlines), k))
    for m, outline in enumerate(outlines):
        edge = np.roll(outline, -1, axis=0) - outline
        n = np.column_stack((edge[:, 1], -edge[:, 0]))
        n /= np.maximum(np.hypot(n[:, 0], n[:, 1]), 1e-300)[:, None]
        c = (n * outline).sum(axis=1)
        pad = k - len(outline)
        normals[m] = np.vstack((n, np.repeat(n[-1:], pad, axis=0)))
        offsets[m] = np.concatenate((c, np.repeat(c[-1:], pad)))
    return normals, offsets


def outline_boxes(outlines: list[FloatArray]) -> FloatArray:
    """Each outline's bounding box ``(xmin, ymin, xmax, ymax)``, m: (M, 4)."""
    return np.array([[*o.min(axis=0), *o.max(axis=0)] for o in outlines],
                    dtype=np.float64).reshape(-1, 4)


def segments_through(a: FloatArray, b: FloatArray, normals: FloatArray, offsets: FloatArray,
                     boxes: FloatArray, chunk: int = 1 << 22) -> BoolArray:
    """Whether each segment ``a[p] -> b[p]`` ((P, 2), m) passes through the interior of each
    convex outline (half-planes from :func:`half_planes`, bounding boxes from
    :func:`outline_boxes`): a (P, M) boolean array.

    Only the pairs whose bounding boxes overlap are clipped (Cyrus-Beck: the segment's
    parameter interval inside every half-plane, shrunk by :data:`TOLERANCE`, must be
    non-empty)."""
    p, (m, k) = len(a), offsets.shape
    out = np.zeros((p, m), dtype=bool)
    if p == 0 or m == 0:
        return out
    step = max(1, chunk // m)
    for lo in range(0, p, step):
        sa, sb = a[lo:lo + step], b[lo:lo + step]
        low, high = np.minimum(sa, sb), np.maximum(sa, sb)
        near = ((low[:, None, 0] <= boxes[None, :, 2] + TOLERANCE)
                & (high[:, None, 0] >= boxes[None, :, 0] - TOLERANCE)
                & (low[:, None, 1] <= boxes[None, :, 3] + TOLERANCE)
                & (high[:, None, 1] >= boxes[None, :, 1] - TOLERANCE))
        rows, cols = np.nonzero(near)
        pairs = max(1, chunk // k)
        for q in range(0, len(rows), pairs):
            r, c = rows[q:q + pairs], cols[q:q + pairs]
            out[lo + r, c] = _clipped(sa[r], sb[r] - sa[r], normals[c], offsets[c])
    return out


def _clipped(a: FloatArray, d: FloatArray, normals: FloatArray, offsets: FloatArray
             ) -> BoolArray:
    """Cyrus-Beck for pairs (Q,): segment ``a + t d``, t in [0, 1], against one outline
    each (normals (Q, K, 2), offsets (Q, K))."""
    start = np.einsum("qd,qkd->qk", a, normals) - (offsets - TOLERANCE)  # <= 0 inside
    rate = np.einsum("qd,qkd->qk", d, normals)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -start / rate
    enter = np.where(rate < 0.0, t, -np.inf).max(axis=1)
    leave = np.where(rate > 0.0, t, np.inf).min(axis=1)
    parallel_out = ((rate == 0.0) & (start >= 0.0)).any(axis=1)
    return np.asarray((np.maximum(enter, 0.0) < np.minimum(leave, 1.0)) & ~parallel_out)


def points_inside(points: FloatArray, normals: FloatArray, offsets: FloatArray) -> BoolArray:
    """Whether each point (P, 2), m, lies strictly inside each outline (by more than
    :data:`TOLERANCE`): a (P, M) boolean array."""
    side = np.einsum("pd,mkd->pmk", points, normals) - offsets
    return np.asarray((side < -TOLERANCE).all(axis=2))


def nearest_on_core(point: FloatArray, hull: FloatArray) -> FloatArray:
    """The point of the convex hull (K, 2) nearest to ``point`` (2,), m (``point`` itself
    when it lies inside)."""
    if len(hull) >= 3:
        edge = np.roll(hull, -1, axis=0) - hull
        cross = edge[:, 0] * (point[1] - hull[:, 1]) - edge[:, 1] * (point[0] - hull[:, 0])
        if bool((cross >= 0.0).all()):
            return point.copy()
    q = _nearest_on_segments(point[None, :], hull, np.roll(hull, -1, axis=0))[0]
    return q


def _nearest_on_segments(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """For points p (P, 2) and segments a -> b (K, 2): the nearest point of the nearest
    segment to each point, (P, 2)."""
    d = b - a
    length2 = np.maximum((d * d).sum(axis=1), 1e-300)
    t = np.clip(((p[:, None, :] - a[None]) * d[None]).sum(axis=2) / length2, 0.0, 1.0)
    q = a[None] + t[:, :, None] * d[None]
    dist2 = ((p[:, None, :] - q) ** 2).sum(axis=2)
    best = np.argmin(dist2, axis=1)
    return np.asarray(q[np.arange(len(p)), best])


def segment_core_distance(a: FloatArray, b: FloatArray, hull: FloatArray) -> FloatArray:
    """Distance (P,), m, from each segment ``a -> b`` ((P, 2)) to the convex hull (K, 2):
    0 when they meet."""
    if len(a) == 0:
        return np.zeros(0)
    ea, eb = hull, np.roll(hull, -1, axis=0)
    crossing = _segments_cross(a, b, ea, eb).any(axis=1)
    if len(hull) >= 3:  # a segment wholly inside the hull crosses no edge
        edge = eb - ea
        cross = (edge[None, :, 0] * (a[:, None, 1] - ea[None, :, 1])
                 - edge[None, :, 1] * (a[:, None, 0] - ea[None, :, 0]))
        crossing |= (cross >= 0.0).all(axis=1)
    dist = np.minimum(np.minimum(_point_segment_distance(a, ea, eb).min(axis=1),
                                 _point_segment_distance(b, ea, eb).min(axis=1)),
                      _point_segment_distance(ea, a, b).min(axis=0))
    return np.where(crossing, 0.0, dist)


def _point_segment_distance(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distances (P, K) from points p (P, 2) to segments a -> b (K, 2)."""
    d = b - a
    length2 = np.maximum((d * d).sum(axis=1), 1e-300)
    t = np.clip(((p[:, None, :] - a[None]) * d[None]).sum(axis=2) / length2, 0.0, 1.0)
    q = a[None] + t[:, :, None] * d[None]
    return np.asarray(np.hypot(p[:, None, 0] - q[..., 0], p[:, None, 1] - q[..., 1]))


def _segments_cross(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> BoolArray:
    """Whether segment a -> b (P, 2) and segment c -> d (K, 2) properly intersect, (P, K)."""
    def orient(p: FloatArray, q: FloatArray, r: FloatArray) -> FloatArray:
        return np.asarray((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                          - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    A, B = a[:, None, :], b[:, None, :]
    C, D = c[None, :, :], d[None, :, :]
    o1, o2 = orient(A, B, C), orient(A, B, D)
    o3, o4 = orient(C, D, A), orient(C, D, B)
    return np.asarray((o1 * o2 < 0.0) & (o3 * o4 < 0.0))


def point_core_distance(points: FloatArray, hull: FloatArray) -> FloatArray:
    """Distance (P,), m, from each point (P, 2) to the convex hull (K, 2): 0 inside."""
    ea, eb = hull, np.roll(hull, -1, axis=0)
    dist = _point_segment_distance(points, ea, eb).min(axis=1)
    if len(hull) >= 3:
        edge = eb - ea
        cross = (edge[None, :, 0] * (points[:, None, 1] - ea[None, :, 1])
                 - edge[None, :, 1] * (points[:, None, 0] - ea[None, :, 0]))
        dist = np.where((cross >= 0.0).all(axis=1), 0.0, dist)
    return np.asarray(dist)

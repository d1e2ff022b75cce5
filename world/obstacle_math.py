"""Plane geometry behind the obstacle kinds: nearest points, disk overlaps, inflated outlines.

World frame, m (x right, y up), angles in rad counter-clockwise from +x. Scalar functions
take and return ``(x, y)`` tuples; the ``*_distance`` and ``inside_convex`` functions take
arrays of shape (N,) of points and return arrays (N,).
"""

from __future__ import annotations

import math

import numpy as np

from robotarena.control._arrays import BoolArray, FloatArray

Point = tuple[float, float]

ARC_STEP = math.pi / 16
"""Largest turn, rad, between two vertices of an inflated outline's rounded corner (and of a
circle's outline: 32 vertices). The outline circumscribes the true rounded shape: its edges
are tangent to the arcs, so it holds the whole shape and reaches past it by at most
``R (1 / cos(ARC_STEP / 2) - 1)`` = 0.48 % of the rounding radius R (4.8 mm at R = 1 m)."""


def closest_on_segment(p: Point, a: Point, b: Point) -> Point:
    """The point of segment ``a``-``b`` closest to ``p``.

    >>> closest_on_segment((1.0, 1.0), (0.0, 0.0), (2.0, 0.0))
    (1.0, 0.0)
    """
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = dx * dx + dy * dy
    if length2 == 0.0:
        return a
    s = min(1.0, max(0.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / length2))
    return (ax + s * dx, ay + s * dy)


def toward(origin: Point, target: Point, distance: float) -> Point:
    """The point ``distance`` (m) from ``origin`` toward ``target`` (``origin`` if they meet)."""
    dx, dy = target[0] - origin[0], target[1] - origin[1]
    norm = math.hypot(dx, dy)
    if norm == 0.0:
        return origin
    return (origin[0] + distance * dx / norm, origin[1] + distance * dy / norm)


def closest_on_polygon(p: Point, vertices: list[Point]) -> Point:
    """The point of the closed polygon's boundary closest to ``p``."""
    best, best_d = vertices[0], math.inf
    for i, a in enumerate(vertices):
        q = closest_on_segment(p, a, vertices[(i + 1) % len(vertices)])
        d = math.hypot(q[0] - p[0], q[1] - p[1])
        if d < best_d:
            best, best_d = q, d
    return best


def segment_distance(x: FloatArray, y: FloatArray, a: tuple[float, float],
                     b: tuple[float, float]) -> FloatArray:
    """Distance (m) of each point (x, y) from the segment ``a``-``b`` (``a != b``)."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    length2 = dx * dx + dy * dy
    t = np.clip(((x - ax) * dx + (y - ay) * dy) / length2, 0.0, 1.0)
    return np.asarray(np.hypot(x - (ax + t * dx), y - (ay + t * dy)), dtype=np.float64)


def inside_convex(x: FloatArray, y: FloatArray, points: list[tuple[float, float]]) -> BoolArray:
    """True where (x, y) lies in the convex polygon ``points`` (either orientation)."""
    n = len(points)
    positive = np.ones(x.shape, dtype=bool)
    negative = np.ones(x.shape, dtype=bool)
    for i in range(n):
        (ax, ay), (bx, by) = points[i], points[(i + 1) % n]
        cross = (bx - ax) * (y - ay) - (by - ay) * (x - ax)
        positive &= cross >= 0
        negative &= cross <= 0
    return positive | negative


def counter_clockwise(points: list[Point]) -> list[Point]:
    """``points`` in counter-clockwise order (reversed when their signed area is negative)."""
    area2 = sum(points[i][0] * points[(i + 1) % len(points)][1]
                - points[(i + 1) % len(points)][0] * points[i][1] for i in range(len(points)))
    return points if area2 >= 0 else points[::-1]


def _arc_points(cx: float, cy: float, radius: float, start: float, turn: float
                ) -> list[Point]:
    """The vertices of a polyline circumscribing the arc of ``radius`` about (cx, cy) from
    angle ``start`` over ``turn`` rad (CCW): ``m`` vertices, the intersections of the
    tangents at ``start + k turn / m``, k = 0..m."""
    m = max(1, math.ceil(turn / ARC_STEP - 1e-9))
    step = turn / m
    reach = radius / math.cos(step / 2)
    return [(cx + reach * math.cos(start + (k + 0.5) * step),
             cy + reach * math.sin(start + (k + 0.5) * step)) for k in range(m)]


def circle_outline(center: Point, radius: float) -> FloatArray:
    """(K, 2) convex CCW polygon circumscribing the disk of ``radius`` about ``center``."""
    return np.array(_arc_points(center[0], center[1], radius, -math.pi / 2, 2 * math.pi),
                    dtype=np.float64).reshape(-1, 2)


def inflated_convex(vertices: list[Point], radius: float) -> FloatArray:
    """(K, 2) convex CCW polygon circumscribing the convex polygon ``vertices`` (CCW; two
    vertices make a segment) grown by ``radius`` m: its edges moved out by ``radius``, its
    corners rounded into tangent polylines (see :data:`ARC_STEP` for the error). With
    ``radius`` 0 the vertices themselves."""
    if radius <= 0.0:
        return np.array(vertices, dtype=np.float64).reshape(-1, 2)
    n = len(vertices)
    normals = []
    for i in range(n):  # the outward normal of edge i -> i + 1 (right of a CCW edge)
        (ax, ay), (bx, by) = vertices[i], vertices[(i + 1) % n]
        normals.append(math.atan2(-(bx - ax), by - ay))
    out: list[Point] = []
    for i in range(n):
        start = normals[i - 1]  # the edge into vertex i, then the edge out of it
        turn = (normals[i] - start) % (2 * math.pi)
        if n == 2:
            turn = math.pi  # a segment's ends turn half a circle
        out += _arc_points(vertices[i][0], vertices[i][1], radius, start, turn)
    return np.array(out, dtype=np.float64).reshape(-1, 2)


def convex_hull(points: FloatArray) -> FloatArray:
    """Counter-clockwise convex hull of (P, 2) points without collinear or repeated points
    (Andrew's monotone chain); one or two rows when the points are a point or a line."""
    pts = sorted({(float(x), float(y)) for x, y in points})
    if len(pts) <= 2:
        return np.array(pts, dtype=np.float64).reshape(-1, 2)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    hull = half(pts)[:-1] + half(pts[::-1])[:-1]
    return np.array(hull, dtype=np.float64).reshape(-1, 2)

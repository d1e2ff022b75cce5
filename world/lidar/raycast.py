"""Ray casts against the engine's shapes, vectorised, with the engine's own arithmetic.

The tests are those pymunk 7 (Chipmunk 2 / Munk2D) evaluates in ``cpShapeSegmentQuery`` for a
query of radius 0, term by term in the same order, so that the results agree with
``Space.segment_query_first`` to rounding (tests/test_lidar_oracle.py checks it against the
engine on random scenes). Each test is split in two: a ``*_terms`` function computes what
depends only on the ray's start ``a`` and the shape (once per (sensor, shape) pair), and an
``*_alpha`` function finishes it per (ray, shape) candidate from the terms (gathered with
``take``) and the ray's end ``b``. Both return, per candidate, the fraction ``alpha`` of the
ray a -> b at which it first meets the shape, or :data:`MISS`; the engine counts a hit only
below 1, so an alpha above 1 (the shape lies beyond the ray's end) is as good as a miss.

Two engine rules shape the API:

- a ray that starts inside or on a shape (the engine's point query at ``a`` gives a distance
  <= 0) hits it at alpha 0: see :func:`circle_contains`, :func:`capsule_contains`,
  :func:`polygon_outside`;
- otherwise each shape kind has its own test: circles (:class:`CircleTerms`), thick segments
  (:class:`CapsuleTerms`: the face on the ray's side, else the two end caps) and the edges of
  convex polygons, seen from their outer side (:class:`FaceTerms`).

World frame, metres.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Self

import numpy as np

from robotarena.control._arrays import BoolArray, FloatArray, IntArray

MISS = 1.0
"""alpha of a ray that hits nothing (the engine's initial ``alpha``; a hit must be below it)."""
FACE_PARALLEL = 10e-6
"""The engine skips a polygon face when the ray's end points project onto its normal less
than this far apart (m): the ray runs (nearly) along the face."""
DBL_MIN = float(np.finfo(np.float64).tiny)
"""The engine adds this to a length before dividing by it (``cpvnormalize``)."""


def unit_normals(ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray
                 ) -> tuple[FloatArray, FloatArray]:
    """The right-hand unit normal of the segments a -> b, computed as the engine does for a
    segment shape and a polygon edge (``cpvnormalize(cpvrperp(b - a))``)."""
    vx, vy = bx - ax, by - ay
    inv = 1.0 / (np.sqrt(vy * vy + vx * vx) + DBL_MIN)
    return vy * inv, -vx * inv


def _clamp01(f: FloatArray) -> FloatArray:
    """``cpfclamp01``: the comparisons in the engine's order, so NaN becomes 1."""
    upper = np.where(f < 1.0, f, 1.0)
    return np.where(upper < 0.0, 0.0, upper)


def closest_on_segment(px: FloatArray, py: FloatArray, ax: FloatArray, ay: FloatArray,
                       bx: FloatArray, by: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The point of segment a-b closest to p (``cpClosetPointOnSegment``)."""
    dx, dy = ax - bx, ay - by
    with np.errstate(all="ignore"):  # a zero-length segment gives NaN, clamped to 1
        t = _clamp01((dx * (px - bx) + dy * (py - by)) / (dx * dx + dy * dy))
    return bx + dx * t, by + dy * t


def _length(x: FloatArray, y: FloatArray) -> FloatArray:
    return np.sqrt(x * x + y * y)


def circle_contains(px: FloatArray, py: FloatArray, cx: FloatArray, cy: FloatArray,
                    r: FloatArray) -> BoolArray:
    """Whether p lies inside or on the circle (centre c, radius r)."""
    return _length(px - cx, py - cy) - r <= 0.0


def capsule_contains(px: FloatArray, py: FloatArray, ax: FloatArray, ay: FloatArray,
                     bx: FloatArray, by: FloatArray, r: FloatArray) -> BoolArray:
    """Whether p lies inside or on the thick segment a-b of half-thickness r."""
    qx, qy = closest_on_segment(px, py, ax, ay, bx, by)
    return _length(px - qx, py - qy) - r <= 0.0


def polygon_outside(px: FloatArray, py: FloatArray, nx: FloatArray, ny: FloatArray,
                    vx: FloatArray, vy: FloatArray, prev_x: FloatArray, prev_y: FloatArray
                    ) -> tuple[BoolArray, BoolArray]:
    """Per polygon edge (from vertex ``prev`` to vertex ``v``, outward normal n): whether p is
    strictly outside the edge's line, and whether p lies exactly on the edge. The point is
    inside or on the polygon (alpha 0) unless some edge has it outside and none has it on."""
    outside = nx * (px - vx) + ny * (py - vy) > 0.0
    qx, qy = closest_on_segment(px, py, prev_x, prev_y, vx, vy)
    return outside, _length(px - qx, py - qy) == 0.0


@dataclass(frozen=True)
class _Terms:
    def take(self, index: IntArray) -> Self:
        """The terms of the pairs ``index`` (one per candidate)."""
        values = {f.name: getattr(self, f.name)[index] for f in fields(self)}
        return type(self)(**values)


@dataclass(frozen=True)
class CircleTerms(_Terms):
    """``CircleSegmentQuery`` up to the ray's end: circle centre (cx, cy), ``dax``, ``day`` =
    a - c, ``dada`` = |a - c|^2 and ``c`` = dada - r^2."""

    cx: FloatArray
    cy: FloatArray
    dax: FloatArray
    day: FloatArray
    dada: FloatArray
    c: FloatArray

    @staticmethod
    def build(ax: FloatArray, ay: FloatArray, cx: FloatArray, cy: FloatArray,
              r: FloatArray) -> CircleTerms:
        """Terms of rays from a against circles (centre c, radius r)."""
        dax, day = ax - cx, ay - cy
        dada = dax * dax + day * day
        return CircleTerms(cx, cy, dax, day, dada, dada - r * r)

    def alpha(self, bx: FloatArray, by: FloatArray) -> FloatArray:
        """Where each ray, ending at b, enters its circle: the smaller root of the quadratic
        when it is >= 0 (a root above 1, the ray ending before the circle, is returned as it
        is: callers keep the smallest alpha and count only those below :data:`MISS`)."""
        dbx, dby = bx - self.cx, by - self.cy
        dadb = self.dax * dbx + self.day * dby
        qa = self.dada - 2.0 * dadb + (dbx * dbx + dby * dby)
        qb = dadb - self.dada
        with np.errstate(all="ignore"):  # NaN where det < 0 (no root): not >= 0
            t = (-qb - np.sqrt(qb * qb - qa * self.c)) / qa
            return np.where(t >= 0.0, t, MISS)


@dataclass(frozen=True)
class CapsuleTerms(_Terms):
    """``cpSegmentShapeSegmentQuery`` up to the ray's direction: the segment's unit normal n,
    the ends (fax, fay), (fbx, fby) of the face on a's side (the segment moved by r towards a)
    relative to a, its offset ``d_offset`` from a along n, and the half-thickness r. The end
    caps, when the engine tests them, are :class:`CircleTerms` of radius r at the ends."""

    nx: FloatArray
    ny: FloatArray
    fax: FloatArray
    fay: FloatArray
    fbx: FloatArray
    fby: FloatArray
    d_offset: FloatArray
    r: FloatArray

    @staticmethod
    def build(ax: FloatArray, ay: FloatArray, sax: FloatArray, say: FloatArray,
              sbx: FloatArray, sby: FloatArray, nx: FloatArray, ny: FloatArray,
              r: FloatArray) -> CapsuleTerms:
        """Terms of rays from a against thick segments sa-sb (unit normal n, half-thickness
        r)."""
        d = (sax - ax) * nx + (say - ay) * ny
        ahead = d > 0.0
        offx = np.where(ahead, -nx, nx) * r - ax
        offy = np.where(ahead, -ny, ny) * r - ay
        return CapsuleTerms(nx, ny, sax + offx, say + offy, sbx + offx, sby + offy,
                            d + np.where(ahead, -r, r), r)

    def face_alpha(self, dx: FloatArray, dy: FloatArray) -> tuple[FloatArray, BoolArray]:
        """Per ray of direction (dx, dy) = b - a: where it crosses the face (:data:`MISS` if
        it does not), and whether the engine tests the end caps instead (the ray's line
        misses the face and r > 0)."""
        across = (dx * self.fay - dy * self.fax) * (dx * self.fby - dy * self.fbx) <= 0.0
        ad = -self.d_offset
        bd = (dx * self.nx + dy * self.ny) - self.d_offset
        with np.errstate(all="ignore"):  # ad = bd = 0 gives NaN, not taken
            face = np.where(across & (ad * bd < 0.0), ad / (ad - bd), MISS)
        return face, ~across & (self.r != 0.0)


@dataclass(frozen=True)
class FaceTerms(_Terms):
    """``cpPolyShapeSegmentQuery`` for one edge up to the ray's end: the ray start (ax, ay),
    the edge's outward unit normal n, ``an`` = a . n, ``d`` = an - v . n (>= 0: a on the outer
    side; the engine skips the edge otherwise), and the edge's extent ``cross_min`` <= n x p
    <= ``cross_max`` along its line."""

    ax: FloatArray
    ay: FloatArray
    nx: FloatArray
    ny: FloatArray
    an: FloatArray
    d: FloatArray
    cross_min: FloatArray
    cross_max: FloatArray

    @staticmethod
    def build(ax: FloatArray, ay: FloatArray, nx: FloatArray, ny: FloatArray,
              v_dot_n: FloatArray, cross_min: FloatArray, cross_max: FloatArray
              ) -> FaceTerms:
        """Terms of rays from a against edges (normal n, ``v_dot_n`` = v . n for the edge's end
        vertex v, extent ``cross_min`` .. ``cross_max``)."""
        an = ax * nx + ay * ny
        return FaceTerms(ax, ay, nx, ny, an, an - v_dot_n, cross_min, cross_max)

    def alpha(self, bx: FloatArray, by: FloatArray) -> FloatArray:
        """Where each ray, ending at b, crosses its edge, for pairs with ``d`` >= 0 (the
        engine skips the others: drop them first); a ray running along the edge (see
        :data:`FACE_PARALLEL`) does not hit it. As in :meth:`CircleTerms.alpha`, a crossing
        beyond the ray's end may be returned as an alpha above 1."""
        den = self.an - (bx * self.nx + by * self.ny)
        with np.errstate(all="ignore"):  # den = 0 gives inf or NaN, never kept
            t = self.d / den
            s = 1.0 - t
            along = self.nx * (self.ay * s + by * t) - self.ny * (self.ax * s + bx * t)
            keep = ((den >= FACE_PARALLEL) | (den <= -FACE_PARALLEL)) & (t >= 0.0)
            keep &= (self.cross_min <= along) & (along <= self.cross_max)
        return np.where(keep, t, MISS)

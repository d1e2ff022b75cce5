"""All rays of many sensors at once: culling, the rays each shape can meet, the engine's tests.

:func:`cast_rays` answers, for M sensors with R rays each, where each ray first meets a wall,
an obstacle or another robot, as pymunk's ``Space.segment_query_first`` does along the same
segment (:mod:`robotarena.world.lidar.raycast` has the per-shape arithmetic). The work is numpy over
flat candidate lists, never a Python loop over rays or robots:

1. the static primitives near each sensor come from the scene's grid
   (:meth:`StaticScene.near`), the robots near it from a ``cKDTree`` over robot centres;
2. a sensor inside or on any shape reads 0 on every ray (the engine's rule);
3. each (sensor, shape) pair keeps only the rays whose direction lies within the angle the
   shape subtends (widened by :data:`ARC_MARGIN`), and of those only the rays with no hit
   found yet nearer than the shape's nearest point: polygons go first (mostly the near
   shelves), then circles and robots, then the thick segments (walls and segment
   obstacles); the border walls seen from inside the arena take one closed form over all
   rays (:func:`_walls_from_inside`);
4. the engine's test runs on those (ray, shape) candidates, and each ray keeps the smallest
   alpha (``np.minimum.at``); pairs go through in chunks of :data:`CHUNK`.

So the cost grows with the number of nearby pairs plus the number of candidate rays, not with
rays x shapes or robots squared. World frame, metres, radians.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.world.lidar import raycast
from robotarena.world.lidar.rays import TWO_PI, RayHits, Rays
from robotarena.world.lidar.scene import StaticScene

ARC_MARGIN = 1e-6
"""rad added on each side of a shape's angular extent: far wider than the engine's rounding
near a tangent, far narrower than any ray spacing."""
CHUNK = 8192
"""(sensor, shape) pairs handled at a time."""
_REACH = 1.0 + 1e-9  # a shape counts as in range up to range * _REACH (rounding at t = 1)
_FULL = TWO_PI + 1.0  # an arc width that selects every ray


def _segment_arc(ax: FloatArray, ay: FloatArray, p0x: FloatArray, p0y: FloatArray,
                 p1x: FloatArray, p1y: FloatArray, widen: FloatArray | float
                 ) -> tuple[FloatArray, FloatArray]:
    """Directions (lo, width) from a to the segment p0-p1 (which does not contain a), widened
    by ``widen`` + ARC_MARGIN on each side; every direction when the segment is seen edge-on
    through a (its extent is then too close to pi to tell the side)."""
    a0 = np.arctan2(p0y - ay, p0x - ax)
    diff = np.arctan2(p1y - ay, p1x - ax) - a0
    diff -= TWO_PI * np.round(diff / TWO_PI)  # in [-pi, pi] up to rounding
    pad = widen + ARC_MARGIN
    width = np.abs(diff)
    lo = a0 + np.minimum(diff, 0.0) - pad
    return lo, np.where(width > math.pi - ARC_MARGIN, _FULL, width + 2.0 * pad)


def _clip_to_reach(ax: FloatArray, ay: FloatArray, p0x: FloatArray, p0y: FloatArray,
                   p1x: FloatArray, p1y: FloatArray, reach: FloatArray
                   ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The part of each segment p0-p1 within ``reach`` of a (callers drop the pairs with no
    part in reach)."""
    ux, uy = p1x - p0x, p1y - p0y
    wx, wy = p0x - ax, p0y - ay
    uu = ux * ux + uy * uy
    mid = -(ux * wx + uy * wy) / uu
    ex, ey = wx + mid * ux, wy + mid * uy
    half = np.sqrt(np.maximum(reach * reach - (ex * ex + ey * ey), 0.0) / uu)
    t0 = np.minimum(np.maximum(mid - half, 0.0), 1.0)
    t1 = np.minimum(np.maximum(mid + half, 0.0), 1.0)
    return p0x + t0 * ux, p0y + t0 * uy, p0x + t1 * ux, p0y + t1 * uy


def _polygon_containment(scene: StaticScene, hits: RayHits) -> None:
    """Sensors inside or on a polygon read 0 (the engine's point query at the ray start)."""
    rays = hits.rays
    point, polygon = scene.polygons_containing(rays.ox, rays.oy)
    if point.size == 0:
        return
    f = scene.faces
    counts = f.count[polygon]
    group = counts.cumsum() - counts
    face = np.arange(int(counts.sum())) + (f.start[polygon] - group).repeat(counts)
    p = point.repeat(counts)
    outside, on = raycast.polygon_outside(rays.ox[p], rays.oy[p], f.nx[face], f.ny[face],
                                          f.x[face], f.y[face], f.prev_x[face], f.prev_y[face])
    clear = np.logical_or.reduceat(outside, group) & ~np.logical_or.reduceat(on, group)
    hits.zero[point[~clear]] = True


def _faces(scene: StaticScene, hits: RayHits, sensor: IntArray, face: IntArray) -> None:
    """Polygon edges in range, seen from their outer side (the engine skips the others)."""
    f, rays = scene.faces, hits.rays
    ax, ay = rays.ox[sensor], rays.oy[sensor]
    nx, ny = f.nx[face], f.ny[face]
    an = ax * nx + ay * ny
    front = (an - f.v_dot_n[face] >= 0.0).nonzero()[0]
    sensor, face, ax, ay, nx, ny, an = (sensor[front], face[front], ax[front], ay[front],
                                        nx[front], ny[front], an[front])
    px, py, qx, qy = f.prev_x[face], f.prev_y[face], f.x[face], f.y[face]
    cx, cy = raycast.closest_on_segment(ax, ay, px, py, qx, qy)
    dist = np.sqrt((ax - cx) ** 2 + (ay - cy) ** 2)
    reach = rays.max_range[sensor] * _REACH
    near = (dist <= reach).nonzero()[0]
    sensor, face, ax, ay, dist, reach = (sensor[near], face[near], ax[near], ay[near],
                                         dist[near], reach[near])
    ends = _clip_to_reach(ax, ay, px[near], py[near], qx[near], qy[near], reach)
    lo, width = _segment_arc(ax, ay, *ends, 0.0)
    pair, ray = hits.candidates(sensor, lo, width, dist / rays.max_range[sensor])
    terms = raycast.FaceTerms(ax, ay, nx[near], ny[near], an[near],
                              an[near] - f.v_dot_n[face], f.cross_min[face], f.cross_max[face])
    hits.add(ray, terms.take(pair).alpha(hits.bx[ray], hits.by[ray]))


def _circles(hits: RayHits, sensor: IntArray, terms: raycast.CircleTerms, r: FloatArray,
             dist: FloatArray, bearing: FloatArray) -> None:
    """Circles of radius r seen from the sensors of the pairs (sensor, circle): ``terms`` of
    the pairs, ``dist`` from sensor to centre and ``bearing`` of the centre (world, rad)."""
    hits.zero[sensor[dist - r <= 0.0]] = True  # the engine's point query at the ray start
    half = np.arcsin(np.minimum(r / dist, 1.0)) + ARC_MARGIN
    pair, ray = hits.candidates(sensor, bearing - half, 2.0 * half,
                                (dist - r) / hits.rays.max_range[sensor])
    hits.add(ray, terms.take(pair).alpha(hits.bx[ray], hits.by[ray]))


def _static_circles(scene: StaticScene, hits: RayHits, sensor: IntArray, index: IntArray
                    ) -> None:
    rays = hits.rays
    cx, cy, r = scene.circle_x[index], scene.circle_y[index], scene.circle_r[index]
    terms = raycast.CircleTerms.build(rays.ox[sensor], rays.oy[sensor], cx, cy, r)
    _circles(hits, sensor, terms, r, np.sqrt(terms.dada), np.arctan2(-terms.day, -terms.dax))


def _robot_pairs_both_ways(hits: RayHits, first: IntArray, second: IntArray, x: FloatArray,
                           y: FloatArray, radius: FloatArray) -> None:
    """Robots ``first`` and ``second`` (each its own sensor) seeing each other: the terms of
    both directions from one difference (a - c one way is c - a the other, exactly)."""
    dx, dy = x[first] - x[second], y[first] - y[second]
    dada = dx * dx + dy * dy
    dist = np.sqrt(dada)
    towards = np.arctan2(-dy, -dx)  # from first to second
    r1, r2 = radius[first], radius[second]
    terms = raycast.CircleTerms(np.concatenate([x[second], x[first]]),
                                np.concatenate([y[second], y[first]]),
                                np.concatenate([dx, -dx]), np.concatenate([dy, -dy]),
                                np.concatenate([dada, dada]),
                                np.concatenate([dada - r2 * r2, dada - r1 * r1]))
    back = towards + math.pi
    _circles(hits, np.concatenate([first, second]), terms, np.concatenate([r2, r1]),
             np.concatenate([dist, dist]), np.concatenate([towards, back]))


def _robots_one_way(hits: RayHits, sensor: IntArray, robot: IntArray, x: FloatArray,
                    y: FloatArray, radius: FloatArray) -> None:
    rays = hits.rays
    r = radius[robot]
    terms = raycast.CircleTerms.build(rays.ox[sensor], rays.oy[sensor], x[robot], y[robot], r)
    _circles(hits, sensor, terms, r, np.sqrt(terms.dada), np.arctan2(-terms.day, -terms.dax))


def _capsules(scene: StaticScene, hits: RayHits, sensor: IntArray, index: IntArray) -> None:
    """Thick segments (walls, segment obstacles): the face on the ray's side, else the caps."""
    rays = hits.rays
    ax, ay = rays.ox[sensor], rays.oy[sensor]
    sax, say = scene.seg_ax[index], scene.seg_ay[index]
    sbx, sby = scene.seg_bx[index], scene.seg_by[index]
    qx, qy = raycast.closest_on_segment(ax, ay, sax, say, sbx, sby)
    dist = np.sqrt((ax - qx) ** 2 + (ay - qy) ** 2)
    r = scene.seg_r[index]
    hits.zero[sensor[dist - r <= 0.0]] = True
    keep = (dist - r <= rays.max_range[sensor] * _REACH).nonzero()[0]
    sensor, index, dist, r = sensor[keep], index[keep], dist[keep], r[keep]
    ax, ay, sax, say = ax[keep], ay[keep], sax[keep], say[keep]
    sbx, sby = sbx[keep], sby[keep]
    ends = _clip_to_reach(ax, ay, sax, say, sbx, sby, rays.max_range[sensor] * _REACH + r)
    lo, width = _segment_arc(ax, ay, *ends, np.arcsin(np.minimum(r / dist, 1.0)))
    pair, ray = hits.candidates(sensor, lo, width, (dist - r) / rays.max_range[sensor])
    terms = raycast.CapsuleTerms.build(ax, ay, sax, say, sbx, sby, scene.seg_nx[index],
                                       scene.seg_ny[index], r).take(pair)
    alpha, caps = terms.face_alpha(hits.dx[ray], hits.dy[ray])
    on_caps = caps.nonzero()[0]
    if on_caps.size:
        p, bx, by = pair[on_caps], hits.bx[ray[on_caps]], hits.by[ray[on_caps]]
        cap_a = raycast.CircleTerms.build(ax[p], ay[p], sax[p], say[p], r[p]).alpha(bx, by)
        cap_b = raycast.CircleTerms.build(ax[p], ay[p], sbx[p], sby[p], r[p]).alpha(bx, by)
        alpha[on_caps] = np.minimum(cap_a, cap_b)
    hits.add(ray, alpha)


def _walls_from_inside(scene: StaticScene, hits: RayHits, inside: IntArray) -> None:
    """The border walls seen by sensors strictly inside the arena, every ray at once.

    From inside, a ray leaves the arena through the inner face of a wall (on the border), so
    the engine's capsule test reduces to where the ray crosses the border: the caps and the
    outer faces lie behind another wall's inner face, and no such sensor starts inside a
    wall. This closed form differs from the engine's arithmetic by rounding only (about
    1e-16 relative), so the two agree far within the oracle's 1e-9 m."""
    if inside.size == 0:
        return
    w, h = scene.size
    rays, count = hits.rays, hits.count
    best = hits.best.reshape(-1, count)
    dx, dy = hits.dx.reshape(-1, count), hits.dy.reshape(-1, count)
    ax, ay = rays.ox[:, None], rays.oy[:, None]
    if inside.size < rays.ox.size:  # only some sensors are inside
        best, dx, dy, ax, ay = best[inside], dx[inside], dy[inside], ax[inside], ay[inside]
    with np.errstate(all="ignore"):  # rays along a wall divide by zero: inf, never nearer
        # the crossing ahead is the positive one (+inf along the wall); no np.where, whose
        # branch on a sign that changes from ray to ray costs more than the divisions
        across_x = np.maximum((w - ax) / dx, -ax / dx)
        across_y = np.maximum((h - ay) / dy, -ay / dy)
    nearest = np.minimum(best, np.minimum(across_x, across_y))
    if inside.size < rays.ox.size:
        hits.best.reshape(-1, count)[inside] = nearest
    else:
        hits.best[:] = nearest.ravel()


def _robots(hits: RayHits, x: FloatArray, y: FloatArray, radius: FloatArray,
            own: IntArray) -> None:
    """Other robots (circles of ``radius`` at (x, y)) within each sensor's range; ``own`` is
    each sensor's robot, which it never sees."""
    if x.size == 0:
        return
    from scipy.spatial import cKDTree  # here: a run without lidars need not import scipy

    rays = hits.rays
    reach = float(rays.max_range.max(initial=0.0)) * _REACH + float(radius.max())
    robots = cKDTree(np.column_stack([x, y]))
    if own.size == x.size and bool((own == np.arange(x.size)).all()):
        # every robot senses, in order: each pair is found once and used both ways
        pairs = robots.query_pairs(reach, output_type="ndarray").astype(np.int64)
        _chunked(lambda a, b: _robot_pairs_both_ways(hits, a, b, x, y, radius), pairs[:, 0],
                 pairs[:, 1], chunk=CHUNK // 2)
        return
    sensors = cKDTree(np.column_stack([rays.ox, rays.oy]))
    near = sensors.sparse_distance_matrix(robots, reach, output_type="ndarray")
    sensor, robot = near["i"].astype(np.int64), near["j"].astype(np.int64)
    other = (robot != own[sensor]).nonzero()[0]
    _chunked(lambda s, r: _robots_one_way(hits, s, r, x, y, radius), sensor[other],
             robot[other])


def cast_rays(scene: StaticScene, rays: Rays, x: FloatArray, y: FloatArray,
              radius: FloatArray, own: IntArray) -> FloatArray:
    """Distance (m) along every ray to the first wall, obstacle or other robot, (M, R): the
    ray's ``max_range`` where it meets nothing before its end, 0 on every ray of a sensor that
    starts inside or on a shape. The robots are circles of ``radius`` at (x, y), (N,) each;
    ``own`` (M,) the index of each sensor's own robot (never seen), -1 for none."""
    with np.errstate(all="ignore"):  # sensors on a shape divide by zero; they read 0 anyway
        return _cast(scene, rays, x, y, radius, own)


def _chunked(work: Callable[..., None], *arrays: NDArray[Any], chunk: int = 0) -> None:
    """``work`` on consecutive slices of at most ``chunk`` (default :data:`CHUNK`) pairs of
    ``arrays``: the temporaries of a slice stay in the processor's cache (measured: robots'
    pairs of the 1000-robot bench scene take 40 % less time in chunks of 8192 than all at
    once)."""
    size = chunk or CHUNK
    for start in range(0, arrays[0].size, size):
        work(*(a[start:start + size] for a in arrays))


def _cast(scene: StaticScene, rays: Rays, x: FloatArray, y: FloatArray, radius: FloatArray,
          own: IntArray) -> FloatArray:
    hits = RayHits(rays)
    _polygon_containment(scene, hits)
    sensor, item = scene.near(rays.ox, rays.oy, rays.max_range)
    circles, capsules, _ = scene.counts
    face = item - (circles + capsules)
    is_face = (face >= 0).nonzero()[0]
    _chunked(lambda s, f: _faces(scene, hits, s, f), sensor[is_face], face[is_face])
    is_circle = (item < circles).nonzero()[0]
    _chunked(lambda s, c: _static_circles(scene, hits, s, c), sensor[is_circle],
             item[is_circle])
    _robots(hits, x, y, radius, own)
    w, h = scene.size
    inside = (rays.ox > 0.0) & (rays.ox < w) & (rays.oy > 0.0) & (rays.oy < h)
    _walls_from_inside(scene, hits, inside.nonzero()[0])
    capsule = item - circles
    general = (item >= circles) & (face < 0) & ~(inside[sensor] & (capsule < scene.walls))
    is_capsule = general.nonzero()[0]
    _chunked(lambda s, i: _capsules(scene, hits, s, i), sensor[is_capsule], capsule[is_capsule])
    alpha = hits.alphas()
    alpha[hits.zero] = 0.0
    reach = rays.max_range[:, None]
    return np.where(alpha < raycast.MISS, alpha * reach, reach)

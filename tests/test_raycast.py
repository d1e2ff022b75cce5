"""The per-shape ray tests against the engine's own per-shape query (``Shape.segment_query``)
on random rays, without any culling: every candidate, including rays pointing away."""

from __future__ import annotations

import numpy as np
import pymunk

from robotarena.world.lidar import raycast

RAYS = 400


def random_rays(rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    ax, ay = rng.uniform(-3, 3, RAYS), rng.uniform(-3, 3, RAYS)
    angle, length = rng.uniform(-np.pi, np.pi, RAYS), rng.uniform(0.5, 6, RAYS)
    return ax, ay, ax + length * np.cos(angle), ay + length * np.sin(angle)


def engine_alpha(shape: pymunk.Shape, ax: np.ndarray, ay: np.ndarray, bx: np.ndarray,
                 by: np.ndarray) -> np.ndarray:
    out = np.full(ax.size, raycast.MISS)
    for i in range(ax.size):
        info = shape.segment_query((ax[i], ay[i]), (bx[i], by[i]), 0.0)
        if info is not None and info.alpha < 1.0:
            out[i] = info.alpha
    return out


def as_hits(alpha: np.ndarray) -> np.ndarray:
    """The engine counts a hit below 1 only."""
    return np.where(alpha < raycast.MISS, alpha, raycast.MISS)


def test_circle_matches_the_engine_from_outside() -> None:
    rng = np.random.default_rng(1)
    body = pymunk.Body(body_type=pymunk.Body.STATIC)
    body.position = (0.3, -0.2)
    shape = pymunk.Circle(body, 1.1)
    shape.cache_bb()
    ax, ay, bx, by = random_rays(rng)
    outside = ~raycast.circle_contains(ax, ay, np.full(RAYS, 0.3), np.full(RAYS, -0.2),
                                       np.full(RAYS, 1.1))
    terms = raycast.CircleTerms.build(ax, ay, np.full(RAYS, 0.3), np.full(RAYS, -0.2),
                                      np.full(RAYS, 1.1))
    got = as_hits(terms.alpha(bx, by))
    want = engine_alpha(shape, ax, ay, bx, by)
    assert outside.sum() > 300 and (want[outside] < 1).sum() > 50
    assert np.array_equal(got[outside], want[outside])
    assert (want[~outside] == 0).all()  # from inside, the engine reports alpha 0


def test_capsule_matches_the_engine_from_outside() -> None:
    rng = np.random.default_rng(2)
    a, b, r = (-1.0, -0.5), (1.5, 0.7), 0.3
    shape = pymunk.Segment(pymunk.Body(body_type=pymunk.Body.STATIC), a, b, r)
    shape.cache_bb()
    ax, ay, bx, by = random_rays(rng)
    full = np.full(RAYS, 1.0)
    sax, say, sbx, sby = a[0] * full, a[1] * full, b[0] * full, b[1] * full
    nx, ny = raycast.unit_normals(sax, say, sbx, sby)
    assert (nx[0], ny[0]) == tuple(shape.normal)
    outside = ~raycast.capsule_contains(ax, ay, sax, say, sbx, sby, r * full)
    terms = raycast.CapsuleTerms.build(ax, ay, sax, say, sbx, sby, nx, ny, r * full)
    alpha, caps = terms.face_alpha(bx - ax, by - ay)
    cap_a = raycast.CircleTerms.build(ax, ay, sax, say, r * full).alpha(bx, by)
    cap_b = raycast.CircleTerms.build(ax, ay, sbx, sby, r * full).alpha(bx, by)
    got = as_hits(np.where(caps, np.minimum(cap_a, cap_b), alpha))
    want = engine_alpha(shape, ax, ay, bx, by)
    assert (want[outside] < 1).sum() > 50 and (caps & (want < 1)).sum() > 5
    assert np.array_equal(got[outside], want[outside])


def test_polygon_faces_match_the_engine_from_outside() -> None:
    rng = np.random.default_rng(3)
    shape = pymunk.Poly(pymunk.Body(body_type=pymunk.Body.STATIC),
                        [(-1.0, -1.0), (1.5, -0.8), (1.2, 1.0), (-0.5, 1.4), (0.2, 0.1)])
    shape.cache_bb()
    verts = np.array([tuple(v) for v in shape.get_vertices()])
    px, py = np.roll(verts[:, 0], 1), np.roll(verts[:, 1], 1)
    nx, ny = raycast.unit_normals(px, py, verts[:, 0], verts[:, 1])
    ax, ay, bx, by = random_rays(rng)
    face = np.tile(np.arange(verts.shape[0]), RAYS)  # every ray against every face
    ray = np.repeat(np.arange(RAYS), verts.shape[0])
    vx, vy = verts[face, 0], verts[face, 1]
    outside, on = raycast.polygon_outside(ax[ray], ay[ray], nx[face], ny[face], vx, vy,
                                          px[face], py[face])
    clear = outside.reshape(RAYS, -1).any(axis=1) & ~on.reshape(RAYS, -1).any(axis=1)
    terms = raycast.FaceTerms.build(ax[ray], ay[ray], nx[face], ny[face], vx * nx[face]
                                    + vy * ny[face], nx[face] * py[face] - ny[face] * px[face],
                                    nx[face] * vy - ny[face] * vx)
    alpha = np.where(terms.d >= 0, terms.alpha(bx[ray], by[ray]), raycast.MISS)
    got = as_hits(alpha.reshape(RAYS, -1).min(axis=1))
    want = engine_alpha(shape, ax, ay, bx, by)
    assert clear.sum() > 300 and (want[clear] < 1).sum() > 50
    assert np.array_equal(got[clear], want[clear])
    assert (want[~clear] == 0).all()

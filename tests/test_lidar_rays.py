"""Ray directions, and the rays each arc of directions selects."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.world.lidar.rays import RayHits, Rays, ray_angles


def test_ray_angles() -> None:
    full = ray_angles(8, 2 * math.pi)
    assert np.allclose(full, -math.pi + np.arange(8) * math.pi / 4, rtol=0, atol=1e-15)
    assert np.allclose(ray_angles(5, 1.0), [-0.5, -0.25, 0.0, 0.25, 0.5], rtol=0, atol=1e-15)
    assert ray_angles(1, 3.0).tolist() == [0.0]
    assert ray_angles(4, 0.0).tolist() == [0.0] * 4
    for rays, fov in ((0, 1.0), (2.5, 1.0), (True, 1.0), (4, -0.1), (4, 7.0)):
        with pytest.raises(ValueError, match="rays|fov"):
            ray_angles(rays, fov)  # type: ignore[arg-type]


@pytest.mark.parametrize("rays, fov", [(36, 2 * math.pi), (17, 2.5), (9, 6.0), (1, 0.0),
                                       (6, 0.0)])
def test_candidates_are_the_rays_inside_each_arc(rays: int, fov: float) -> None:
    """Every ray whose direction lies inside an arc is listed once, and nothing else, save
    rays within 1e-9 rad of the arc's ends (either way is fine there)."""
    rng = np.random.default_rng(rays)
    m = 20
    theta = rng.uniform(-10, 10, m)
    lidar = Rays.build(np.zeros(m), np.zeros(m), theta, ray_angles(rays, fov), np.ones(m))
    hits = RayHits(lidar)
    pairs = 400
    sensor = rng.integers(0, m, pairs)
    lo = rng.uniform(-20, 20, pairs)
    width = np.where(rng.random(pairs) < 0.1, 7.5, rng.uniform(0, 3.5, pairs))
    pair, ray = hits.candidates(sensor, lo, width, np.zeros(pairs))
    got = set(zip(pair.tolist(), (ray % rays).tolist(), strict=True))
    assert len(got) == pair.size and (ray // rays == sensor[pair]).all()
    direction = theta[sensor][:, None] + lidar.angles[None, :]
    offset = np.mod(direction - lo[:, None], 2 * math.pi)
    inside = (offset <= width[:, None]) | (width[:, None] >= 2 * math.pi)
    edge = (np.abs(offset - width[:, None]) < 1e-9) | (np.abs(offset) < 1e-9) | (
        np.abs(offset - 2 * math.pi) < 1e-9)
    want = set(zip(*np.nonzero(inside & ~edge), strict=True))
    allowed = set(zip(*np.nonzero(inside | edge), strict=True))
    assert want <= got <= allowed


def test_candidates_skip_rays_with_a_nearer_hit() -> None:
    lidar = Rays.build(np.zeros(1), np.zeros(1), np.zeros(1), ray_angles(4, 2 * math.pi),
                       np.ones(1))
    hits = RayHits(lidar)
    hits.add(np.array([1, 2]), np.array([0.3, 0.6]))
    pair, ray = hits.candidates(np.zeros(2, np.int64), np.array([-4.0, -4.0]),
                                np.array([7.0, 7.0]), np.array([0.5, 0.2]))
    rays = ray.tolist()
    assert sorted(zip(pair.tolist(), rays, strict=True)) == [(0, 0), (0, 2), (0, 3), (1, 0),
                                                             (1, 1), (1, 2), (1, 3)]

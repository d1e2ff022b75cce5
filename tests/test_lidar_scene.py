"""The lidar's static scene: the engine's geometry, and a grid that finds every primitive near
a sensor exactly once."""

from __future__ import annotations

import numpy as np
import pymunk
from lidar_support import arena, random_obstacles

from robotarena.world.lidar.scene import StaticScene
from robotarena.world.obstacles import Box, Polygon

SIZE = (9.0, 7.0)


def test_geometry_is_the_engines() -> None:
    """Walls and obstacles as the engine Arena builds them: segment ends, radii and normals,
    circle centres, and each polygon's hull in the engine's vertex order."""
    rng = np.random.default_rng(4)
    obstacles = random_obstacles(rng, 12, SIZE) + [Polygon(((0, 0), (2, 0), (1, 0), (1, 1)))]
    scene = StaticScene(SIZE, obstacles, 2.0)
    world = arena(SIZE, obstacles, np.array([[1.0, 1.0, 0.0]]), [0.1])
    shapes = [s for s in world.space.shapes if s.body.body_type == pymunk.Body.STATIC]
    segments = [s for s in shapes if isinstance(s, pymunk.Segment)]
    polys = [s for s in shapes if isinstance(s, pymunk.Poly)]
    circles = [s for s in shapes if isinstance(s, pymunk.Circle)]
    def pairs(x: np.ndarray, y: np.ndarray) -> list[tuple[float, float]]:
        return list(zip(x.tolist(), y.tolist(), strict=True))

    assert [(tuple(s.a), tuple(s.b), s.radius, tuple(s.normal)) for s in segments] == list(zip(
        pairs(scene.seg_ax, scene.seg_ay), pairs(scene.seg_bx, scene.seg_by),
        scene.seg_r.tolist(), pairs(scene.seg_nx, scene.seg_ny), strict=True))
    assert [(tuple(s.body.position), s.radius) for s in circles] == list(zip(
        pairs(scene.circle_x, scene.circle_y), scene.circle_r.tolist(), strict=True))
    f = scene.faces
    hulls = [[(f.x[i], f.y[i]) for i in range(s, s + c)] for s, c in zip(f.start, f.count,
                                                                           strict=True)]
    assert hulls == [[tuple(v) for v in p.get_vertices()] for p in polys]
    assert f.count[-1] == 3  # the collinear point (1, 0) is dropped, as the engine does


def test_near_lists_every_overlapping_box_once() -> None:
    rng = np.random.default_rng(5)
    obstacles = random_obstacles(rng, 40, SIZE) + [Box((4.0, 3.0), (30.0, 0.2), 0.3)]
    for cell in (0.7, 2.5, 50.0):
        scene = StaticScene(SIZE, obstacles, cell)
        x, y = rng.uniform(-1, 10, 300), rng.uniform(-1, 8, 300)
        reach = rng.uniform(0.1, 2.0 * cell, 300)
        sensor, item = scene.near(x, y, reach)
        got = set(zip(sensor.tolist(), item.tolist(), strict=True))
        assert len(got) == sensor.size  # no pair twice
        grid = scene._primitives
        overlap = ((grid.x0[None, :] <= (x + reach)[:, None])
                   & (grid.x1[None, :] >= (x - reach)[:, None])
                   & (grid.y0[None, :] <= (y + reach)[:, None])
                   & (grid.y1[None, :] >= (y - reach)[:, None]))
        assert set(zip(*np.nonzero(overlap), strict=True)) <= got  # none missed


def test_polygons_containing_finds_every_box_that_holds_a_point() -> None:
    rng = np.random.default_rng(6)
    obstacles = [o for o in random_obstacles(rng, 80, SIZE) if isinstance(o, Box | Polygon)]
    scene = StaticScene(SIZE, obstacles, 1.5)
    grid = scene._polygons
    for count in (50, 2000):  # every pair against the boxes, then by grid cell
        x, y = rng.uniform(-1, 10, count), rng.uniform(-1, 8, count)
        point, polygon = scene.polygons_containing(x, y)
        inside = ((grid.x0 <= x[:, None]) & (x[:, None] <= grid.x1)
                  & (grid.y0 <= y[:, None]) & (y[:, None] <= grid.y1))
        assert sorted(zip(point.tolist(), polygon.tolist(), strict=True)) == sorted(
            zip(*(a.tolist() for a in np.nonzero(inside)), strict=True))
        assert point.size > 20

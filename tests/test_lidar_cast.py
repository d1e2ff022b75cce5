"""The engine is the oracle: every lidar range equals pymunk's ``Space.segment_query_first``
along the same ray, in the real engine Arena, to within 1e-9 m (rays that hit nothing too)."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from lidar_support import arena, engine_ranges, random_obstacles

from robotarena.world.arena import Arena
from robotarena.world.lidar.sensor import Lidar
from robotarena.world.obstacles import Box, Circle, Polygon, Segment

TOLERANCE = 1e-9  # m
SIZE = (8.0, 6.0)


def assert_engine_agrees(world: Arena, lidar: Lidar, theta: np.ndarray | None = None
                         ) -> Counter[str]:
    heading = world.theta if theta is None else theta
    got = lidar.distances(world.x, world.y, heading, world.robots.radius)
    want, kinds = engine_ranges(world, lidar, heading)
    worst = np.unravel_index(np.argmax(np.abs(got - want)), got.shape)
    assert np.abs(got - want).max() <= TOLERANCE, (
        f"carrier {worst[0]} ray {worst[1]}: lidar {got[worst]!r}, engine {want[worst]!r}")
    return kinds


def random_world(seed: int, robots: int = 16) -> tuple[Arena, np.random.Generator]:
    rng = np.random.default_rng(seed)
    obstacles = random_obstacles(rng, 12, SIZE)
    # robots anywhere, a little outside the border too: inside obstacles, overlapping each
    # other, in the walls
    starts = np.column_stack([rng.uniform(-0.2, SIZE[0] + 0.2, robots),
                              rng.uniform(-0.2, SIZE[1] + 0.2, robots),
                              rng.uniform(-4.0, 4.0, robots)])
    return arena(SIZE, obstacles, starts, rng.uniform(0.05, 0.3, robots)), rng


@pytest.mark.parametrize("fov, rays", [(2 * math.pi, 72), (2.0, 41), (0.3, 7)])
def test_random_scenes_match_the_engine(fov: float, rays: int) -> None:
    kinds: Counter[str] = Counter()
    for seed in range(10):
        world, rng = random_world(seed, robots=20)
        # moved by the engine for a few steps: the lidar reads the state the engine left
        for _ in range(3):
            world.step(0.01, rng.uniform(-20, 20, world.n), rng.uniform(-2, 2, world.n))
        carriers = rng.permutation(world.n)[: world.n - 3]  # not every robot carries one
        lidar = Lidar(SIZE, world.obstacles, carriers, rays, fov,
                      max_range=rng.uniform(1.0, 6.0, carriers.size))
        kinds += assert_engine_agrees(world, lidar)
    if fov > 1.0:  # the scenes exercise every kind of hit, and misses
        assert all(kinds[k] > 20 for k in ("poly", "circle", "segment", "robot", "zero", "none"))


def test_a_lidar_never_sees_its_own_robot() -> None:
    """The rays start at the centre, inside the robot's own circle: alone in a big arena,
    every ray reads max_range, as the engine does with the robot's shape filtered out."""
    world = arena((20.0, 20.0), [], np.array([[10.0, 10.0, 0.3]]), [0.4])
    lidar = Lidar(world.size, [], [0], 90, max_range=5.0)
    assert_engine_agrees(world, lidar)
    assert (lidar.distances(world.x, world.y, world.theta, world.robots.radius) == 5.0).all()


def test_a_lidar_inside_another_shape_reads_zero() -> None:
    """Centre inside another robot, a box, a circle, a thick segment: the engine reports 0."""
    obstacles = [Box((2.0, 2.0), (1.0, 1.0)), Circle((5.0, 2.0), 0.5),
                 Segment((1.0, 5.0), (3.0, 5.0), 0.2)]
    # robots 3 and 4 overlap; robot 5 sits on the box's corner
    starts = np.array([[2.1, 2.2, 0.0], [5.1, 1.9, 1.0], [2.0, 5.1, 2.0], [6.0, 5.0, 0.0],
                       [6.05, 5.02, 0.5], [2.5, 2.5, 0.0]])
    world = arena(SIZE, obstacles, starts, [0.1] * 6)
    lidar = Lidar(SIZE, obstacles, range(6), 16, max_range=3.0)
    assert_engine_agrees(world, lidar)
    got = lidar.distances(world.x, world.y, world.theta, world.robots.radius)
    assert (got == 0.0).all()


def test_tangent_rays_match_the_engine() -> None:
    """Rays exactly tangent (exact binary arithmetic) to a circle and a robot, along the face
    of a thick segment and along a box's face into its corner."""
    obstacles = [Circle((2.5, 1.5), 1.0), Segment((4.0, 3.5), (6.0, 3.5), 0.25),
                 Box((3.5, 5.0), (1.0, 1.0))]
    # sensor 0 grazes the circle (tangent at (2.5, 0.5)); sensor 1 grazes the segment's top
    # face; sensor 2 runs along the box's lower face; robot 3 is grazed by sensor 4's ray
    starts = np.array([[0.5, 0.5, 0.0], [1.0, 3.75, 0.0], [0.5, 4.5, 0.0], [6.75, 1.0, 0.0],
                       [6.5, 0.25, math.pi / 2]])
    world = arena(SIZE, obstacles, starts, [0.125, 0.125, 0.125, 0.25, 0.125])
    tangent = Lidar(SIZE, obstacles, range(5), 1, 0.0, max_range=4.0)
    assert_engine_agrees(world, tangent)
    got = tangent.distances(world.x, world.y, world.theta, world.robots.radius)
    assert got[0, 0] == 2.0  # touches the circle at (2.5, 0.5)
    assert got[4, 0] == 0.75  # touches robot 3 at (6.5, 1.0)


@pytest.mark.parametrize("radius, distance", [(0.01, 5.0), (0.001, 5.9), (1.0, 3.0)])
def test_rays_a_hair_from_the_tangent_match_the_engine(radius: float, distance: float) -> None:
    """Fans of rays 1e-16 to 1e-14 rad apart round a circle's tangent: the engine counts some
    rays just outside the exact tangent as hits (rounding in its quadratic); so must we."""
    obstacles = [Circle((0.5 + distance, 3.0), radius)]
    world = arena(SIZE, obstacles, np.array([[0.5, 3.0, math.asin(radius / distance)]]), [0.1])
    for spacing in (1e-16, 1e-15, 1e-14):
        assert_engine_agrees(world, Lidar(SIZE, obstacles, [0], 201, 200 * spacing,
                                          max_range=6.0))


def test_a_ray_nearly_along_a_polygon_edge_passes_it_as_the_engine_does() -> None:
    """The engine skips a polygon edge when the ray's ends project onto its normal less than
    1e-5 m apart, even where the ray crosses it: a ray climbing 2e-6 m over 5 m through the
    bottom edge of a triangle hits nothing, a steep one hits the edge."""
    obstacles = [Polygon(((5.0, 4.0), (7.0, 4.0), (6.0, 5.0)))]
    starts = np.array([[4.0, 4.0 - 1e-6, math.atan2(2e-6, 5.0)],
                       [3.0, 3.5, math.atan2(0.5, 3.0)]])
    world = arena((12.0, 8.0), obstacles, starts, [0.05, 0.05])
    lidar = Lidar((12.0, 8.0), obstacles, [0, 1], 1, max_range=5.0)
    kinds = assert_engine_agrees(world, lidar)
    assert kinds == {"none": 1, "poly": 1}


def test_rays_along_a_segment_match_the_engine() -> None:
    """Rays along the centre line of thin and thick segments (end-on) and along a polygon
    edge's line, where the engine's face tests are degenerate."""
    obstacles = [Segment((2.0, 1.0), (4.0, 1.0), 0.0), Segment((2.0, 2.0), (4.0, 2.0), 0.1),
                 Segment((2.0, 3.0), (2.0, 5.0), 0.01), Polygon(((5.0, 4.0), (7.0, 4.0),
                                                                  (6.0, 5.0)))]
    starts = np.array([[0.5, 1.0, 0.0], [0.5, 2.0, 0.0], [2.0, 2.5, math.pi / 2],
                       [4.0, 4.0, 0.0], [3.0, 1.0, 0.0], [7.5, 4.0, math.pi]])
    world = arena(SIZE, obstacles, starts, [0.05] * 6)
    lidar = Lidar(SIZE, obstacles, range(6), 1, max_range=5.0)
    kinds = assert_engine_agrees(world, lidar)
    assert kinds["segment"] >= 2 and kinds["zero"] == 1  # robot 4 sits on the thin segment


def test_zero_width_fov_points_every_ray_ahead() -> None:
    world, rng = random_world(11)
    lidar = Lidar(SIZE, world.obstacles, range(world.n), 5, 0.0, max_range=6.0)
    assert (lidar.angles == 0.0).all()
    assert_engine_agrees(world, lidar)
    got = lidar.distances(world.x, world.y, world.theta, world.robots.radius)
    assert (got == got[:, :1]).all()

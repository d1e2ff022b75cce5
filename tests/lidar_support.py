"""The engine as the lidar's oracle: pymunk's own ``Space.segment_query_first`` along every ray
of a :class:`~robotarena.world.lidar.sensor.Lidar`, in the real engine :class:`Arena`."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np
import pymunk

from robotarena.robots.spec import RobotSpec
from robotarena.world.arena import Arena
from robotarena.world.lidar.sensor import Lidar
from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment


def spec(name: str, radius: float = 0.15) -> RobotSpec:
    """A robot of the given radius (the other parameters do not matter to a lidar)."""
    return RobotSpec(mass=1.0, radius=radius, linear_friction=0.8, angular_friction=0.8,
                     name=name)


def arena(size: tuple[float, float], obstacles: Sequence[Obstacle], starts: np.ndarray,
          radii: Sequence[float]) -> Arena:
    """The engine arena with robots of ``radii`` at ``starts`` (N, 3)."""
    specs = [spec(f"r{i}", r) for i, r in enumerate(radii)]
    return Arena(size, obstacles, specs, starts)


def engine_ranges(world: Arena, lidar: Lidar, theta: np.ndarray | None = None
                  ) -> tuple[np.ndarray, Counter[str]]:
    """Per carrier and ray, the distance pymunk reports along the lidar's own ray segments
    (``max_range`` where it reports nothing), with the sensing robot's shape filtered out;
    and a count of what the rays hit (``zero``: a ray starting inside a shape). ``theta``
    overrides the robots' headings (the rays only, not the engine's bodies)."""
    rays = lidar.rays(world.x, world.y, world.theta if theta is None else theta)
    for index, shape in enumerate(world.robots.shapes):
        shape.filter = pymunk.ShapeFilter(group=index + 1)
    robot_bodies = {shape.body for shape in world.robots.shapes}
    out = np.empty(rays.bx.shape)
    kinds: Counter[str] = Counter()
    for m, robot in enumerate(lidar.carriers):
        start = (float(rays.ox[m]), float(rays.oy[m]))
        own = pymunk.ShapeFilter(group=int(robot) + 1)
        for k in range(rays.angles.size):
            end = (float(rays.bx[m, k]), float(rays.by[m, k]))
            info = world.space.segment_query_first(start, end, 0.0, own)
            reach = float(lidar.max_range[m])
            out[m, k] = reach if info is None else info.alpha * reach
            if info is None:
                kinds["none"] += 1
            elif info.alpha == 0.0:
                kinds["zero"] += 1
            elif info.shape.body in robot_bodies:
                kinds["robot"] += 1
            else:
                kinds[type(info.shape).__name__.lower()] += 1
    return out, kinds


def random_obstacles(rng: np.random.Generator, count: int, size: tuple[float, float]
                     ) -> list[Obstacle]:
    """``count`` obstacles cycling through box, circle, polygon and segment (segments of
    radius 0, thin and thick), anywhere in the arena and overlapping freely."""
    w, h = size
    out: list[Obstacle] = []
    for k in range(count):
        c = (float(rng.uniform(0, w)), float(rng.uniform(0, h)))
        kind = k % 4
        if kind == 0:
            out.append(Box(c, (float(rng.uniform(0.1, 1.5)), float(rng.uniform(0.1, 1.5))),
                           float(rng.uniform(-3, 3))))
        elif kind == 1:
            out.append(Circle(c, float(rng.uniform(0.05, 0.8))))
        elif kind == 2:
            n = int(rng.integers(3, 8))
            out.append(Polygon(tuple((c[0] + float(rng.uniform(-0.8, 0.8)),
                                      c[1] + float(rng.uniform(-0.8, 0.8))) for _ in range(n))))
        else:
            b = (c[0] + float(rng.uniform(-2, 2)), c[1] + float(rng.uniform(-2, 2)))
            out.append(Segment(c, b, float(rng.choice([0.0, 0.01, 0.1]))))
    return out

"""Where a recorded contact happened, for the renderer's contact flashes.

``events.csv`` names who touched whom but not where; the point is rebuilt
from the recorded positions at the event: on the robot's rim toward the
other robot, on the nearest wall, or on the obstacle's surface closest to
the robot. All coordinates in m, world frame (origin lower-left, y up).
"""

from __future__ import annotations

import math
import re

from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment

Point = tuple[float, float]

_OBSTACLE_RE = re.compile(r"^obstacle\[(\d+)\]$")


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


def _toward(origin: Point, target: Point, distance: float) -> Point:
    dx, dy = target[0] - origin[0], target[1] - origin[1]
    norm = math.hypot(dx, dy)
    if norm == 0.0:
        return origin
    return (origin[0] + distance * dx / norm, origin[1] + distance * dy / norm)


def closest_on_obstacle(obstacle: Obstacle, p: Point) -> Point:
    """The point on the surface of ``obstacle`` closest to ``p`` (``p`` outside it).

    >>> closest_on_obstacle(Circle((0.0, 0.0), 1.0), (3.0, 0.0))
    (1.0, 0.0)
    >>> closest_on_obstacle(Box((0.0, 0.0), (2.0, 2.0)), (3.0, 0.5))
    (1.0, 0.5)
    """
    if isinstance(obstacle, Circle):
        return _toward(obstacle.center, p, obstacle.radius)
    if isinstance(obstacle, Segment):
        core = closest_on_segment(p, obstacle.a, obstacle.b)
        return _toward(core, p, obstacle.radius)
    if isinstance(obstacle, Box | Polygon):
        vertices = obstacle.vertices()
        best, best_d = vertices[0], math.inf
        for i, a in enumerate(vertices):
            q = closest_on_segment(p, a, vertices[(i + 1) % len(vertices)])
            d = math.hypot(q[0] - p[0], q[1] - p[1])
            if d < best_d:
                best, best_d = q, d
        return best
    raise TypeError(f"obstacle: {obstacle!r} is not a Box, Circle, Polygon or Segment")


def closest_on_walls(p: Point, arena_size: Point) -> Point:
    """The point of the arena border closest to ``p``.

    >>> closest_on_walls((0.2, 1.0), (4.0, 2.0))
    (0.0, 1.0)
    """
    w, h = arena_size
    x, y = p
    candidates = ((x, (0.0, y)), (w - x, (w, y)), (y, (x, 0.0)), (h - y, (x, h)))
    return min(candidates, key=lambda c: c[0])[1]


def contact_point(
    robot_xy: Point,
    robot_radius: float,
    other: str,
    *,
    positions: dict[str, Point],
    obstacles: tuple[Obstacle, ...],
    arena_size: Point,
) -> Point:
    """Where the robot at ``robot_xy`` touched ``other`` (robot name, "wall" or "obstacle[i]").

    Unknown partners give the robot's centre.
    """
    if other in positions:
        return _toward(robot_xy, positions[other], robot_radius)
    if other == "wall":
        return closest_on_walls(robot_xy, arena_size)
    match = _OBSTACLE_RE.match(other)
    if match and int(match.group(1)) < len(obstacles):
        return closest_on_obstacle(obstacles[int(match.group(1))], robot_xy)
    return robot_xy

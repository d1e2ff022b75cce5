"""Where a recorded contact happened, for the renderer's contact flashes.

``events.csv`` names who touched whom but not where; the point is rebuilt
from the recorded positions at the event: on the robot's rim toward the
other robot, on the nearest wall, or on the obstacle's surface closest to
the robot. All coordinates in m, world frame (origin lower-left, y up).
"""

from __future__ import annotations

import re

from robotarena.world.obstacle_math import toward as _toward
from robotarena.world.obstacles import Obstacle

Point = tuple[float, float]

_OBSTACLE_RE = re.compile(r"^obstacle\[(\d+)\]$")


def closest_on_obstacle(obstacle: Obstacle, p: Point) -> Point:
    """The point on the surface of ``obstacle`` closest to ``p`` (``p`` outside it).

    >>> from robotarena.world.obstacles import Box, Circle
    >>> closest_on_obstacle(Circle((0.0, 0.0), 1.0), (3.0, 0.0))
    (1.0, 0.0)
    >>> closest_on_obstacle(Box((0.0, 0.0), (2.0, 2.0)), (3.0, 0.5))
    (1.0, 0.5)
    """
    return obstacle.nearest_point(p)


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

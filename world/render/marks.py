"""The marks a frame is made of, each drawn by one function: the frames and their legend
use the same ones, so the key shows exactly what the arena shows.

Pixel frame: x right, y down (see :mod:`robotarena.world.render.scene`); sizes in px.
"""

from __future__ import annotations

import os

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import pygame  # noqa: E402

from robotarena.world.render.style import RGB, blend  # noqa: E402

Pixel = tuple[float, float]

TRAIL_BANDS = 4  # a trail is drawn as this many polylines, older ones paler
PATH_ALPHA = 0.45  # planned paths: robot colour blended this much over the background


def trail_shades(color: RGB, background: RGB) -> list[RGB]:
    """The colours of a trail's bands, oldest (palest) first."""
    return [blend(color, background, 0.15 + 0.6 * (band + 1) / TRAIL_BANDS)
            for band in range(TRAIL_BANDS)]


def path_shade(color: RGB, background: RGB) -> RGB:
    """The colour of a robot's planned path and waypoints."""
    return blend(color, background, PATH_ALPHA)


def robot_disc(surface: pygame.Surface, color: RGB, heading_color: RGB, center: Pixel,
               radius: int, tip: Pixel | None) -> None:
    """A robot: a disc of ``radius`` px and, when ``tip`` is given, its heading line."""
    pygame.draw.circle(surface, color, center, radius)
    if tip is not None:
        pygame.draw.line(surface, heading_color, center, tip, heading_width(radius))


def heading_width(radius: int) -> int:
    """Width (px) of the heading line of a robot of ``radius`` px."""
    return max(1, round(radius / 5))


def stall_box(surface: pygame.Surface, color: RGB, center: Pixel, radius: int) -> None:
    """The stalled mark: a square frame around a robot of ``radius`` px (a shape no other
    mark has, so it reads in a crowd and in grey print)."""
    gap = max(2, radius // 4)
    width = max(2, round(radius / 5))
    half = radius + gap + width
    rect = pygame.Rect(round(center[0] - half), round(center[1] - half), 2 * half + 1,
                       2 * half + 1)
    pygame.draw.rect(surface, color, rect, width=width)


def target_cross(surface: pygame.Surface, color: RGB, center: Pixel, robot_radius: int) -> None:
    """The moving target: a cross about the robot's radius, in the robot's colour."""
    h, width = max(2, robot_radius // 2), 1 if robot_radius < 8 else 2
    cx, cy = center
    pygame.draw.line(surface, color, (cx - h, cy - h), (cx + h, cy + h), width)
    pygame.draw.line(surface, color, (cx - h, cy + h), (cx + h, cy - h), width)


def waypoint_ring(surface: pygame.Surface, color: RGB, center: Pixel, robot_radius: int) -> None:
    """A planned waypoint: a small ring, a third of the robot's radius."""
    pygame.draw.circle(surface, color, center, max(2, robot_radius // 3), width=1)


def flash_ring(surface: pygame.Surface, color: RGB, center: Pixel, radius: int) -> None:
    """A contact flash: a ring of ``radius`` px (it grows and fades with its age)."""
    pygame.draw.circle(surface, color, center, radius, width=2)


LIDAR_ALPHA = 0.8  # lidar hits: robot colour blended this much over the background


def lidar_shade(color: RGB, background: RGB) -> RGB:
    """The colour of a robot's lidar hits."""
    return blend(color, background, LIDAR_ALPHA)


def lidar_dot_size(robot_radius: float) -> int:
    """Side (px) of a lidar hit's dot for robots of ``robot_radius`` px."""
    return max(2, min(5, round(robot_radius / 4)))


def lidar_dot(surface: pygame.Surface, color: RGB, center: Pixel, size: int) -> None:
    """A lidar hit: a small filled square of ``size`` px (in the robot's colour)."""
    half = size // 2
    surface.fill(color, pygame.Rect(round(center[0]) - half, round(center[1]) - half, size,
                                    size))


def odometry_ghost(surface: pygame.Surface, color: RGB, center: Pixel, radius: int,
                   tip: Pixel | None) -> None:
    """Where a robot's odometry believes it is: an outline of the robot, heading line
    included (a thin ring, so the true robot shows through where they overlap)."""
    pygame.draw.circle(surface, color, center, radius, width=max(1, radius // 6))
    if tip is not None:
        pygame.draw.line(surface, color, center, tip, 1)

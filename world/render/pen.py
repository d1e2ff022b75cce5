"""Obstacle outlines drawn on a pygame surface: the renderer's
:class:`~robotarena.world.obstacles.Pen` (world coordinates in m to pixels)."""

from __future__ import annotations

from collections.abc import Callable

import pygame

Point = tuple[float, float]
RGB = tuple[int, int, int]


class SurfacePen:
    """Draws each obstacle primitive on ``surface`` in ``color``; ``px`` maps a world point
    (m) to a pixel, ``scale`` is pixels per metre."""

    def __init__(self, px: Callable[[Point], tuple[int, int]], scale: float,
                 surface: pygame.Surface, color: RGB) -> None:
        self.px, self.scale = px, scale
        self.surface, self.color = surface, color

    def disc(self, center: Point, radius: float) -> None:
        """A filled disk, at least one pixel across."""
        pygame.draw.circle(self.surface, self.color, self.px(center),
                           max(1, round(radius * self.scale)))

    def capsule(self, a: Point, b: Point, radius: float) -> None:
        """A thick line with round ends (ends left square below a pixel)."""
        half = radius * self.scale
        pa, pb = self.px(a), self.px(b)
        pygame.draw.line(self.surface, self.color, pa, pb, max(1, round(2 * half)))
        if half >= 1:
            pygame.draw.circle(self.surface, self.color, pa, round(half))
            pygame.draw.circle(self.surface, self.color, pb, round(half))

    def polygon(self, points: list[Point]) -> None:
        """A filled polygon."""
        pygame.draw.polygon(self.surface, self.color, [self.px(p) for p in points])

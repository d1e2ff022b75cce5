"""The key of a frame (``render: {legend: true}``): a strip under the arena that names each
mark, drawn with the very functions that draw the marks (:mod:`robotarena.world.render.marks`).

Only the marks the style draws are listed (no trail item with ``trail: 0``). Items flow
left to right and wrap to more rows when the image is narrow; :attr:`Legend.height` px
are kept free at the bottom of the image.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import pygame

from robotarena.world.render.marks import (
    Pixel,
    flash_ring,
    lidar_dot,
    lidar_dot_size,
    lidar_shade,
    odometry_ghost,
    path_shade,
    robot_disc,
    stall_box,
    target_cross,
    trail_shades,
    waypoint_ring,
)
from robotarena.world.render.style import RenderStyle, contrast_color, parse_color

SAMPLE_COLOR = "#4a6fa5"
"""Colour of the sample robot in the key (marks take each robot's own colour in the arena)."""

Draw = Callable[[pygame.Surface, Pixel], None]


@dataclass(frozen=True)
class LegendItem:
    """One entry: ``draw(surface, centre)`` paints the sample mark, ``label`` names it."""

    label: str
    draw: Draw


def legend_items(style: RenderStyle, sample_radius: int) -> list[LegendItem]:
    """The entries for ``style``: robot and heading, stalled, then the optional marks."""
    background = style.rgb("background")
    color = parse_color(SAMPLE_COLOR)
    heading = contrast_color(color)
    r = sample_radius

    def robot(surface: pygame.Surface, c: Pixel) -> None:
        robot_disc(surface, color, heading, c, r, (c[0] + r, c[1]))

    def stalled(surface: pygame.Surface, c: Pixel) -> None:
        robot(surface, c)
        stall_box(surface, style.rgb("text_color"), c, r)

    items = [LegendItem("robot (line: heading)", robot), LegendItem("stalled", stalled)]
    if style.targets:
        items.append(LegendItem("moving target",
                                lambda s, c: target_cross(s, color, c, r)))  # fmt: skip
    if style.paths:
        faded = path_shade(color, background)

        def path(surface: pygame.Surface, c: Pixel) -> None:
            left, right = (c[0] - 2 * r, c[1]), (c[0] + 1.5 * r, c[1])
            pygame.draw.line(surface, faded, left, right, 1)
            waypoint_ring(surface, faded, right, r)

        items.append(LegendItem("planned path, o waypoint", path))
    if style.trail > 0:
        def trail(surface: pygame.Surface, c: Pixel) -> None:
            for band, shade in enumerate(trail_shades(color, background)):
                x0 = c[0] - 2 * r + band * r
                pygame.draw.line(surface, shade, (x0, c[1]), (x0 + r, c[1]), max(1, r // 3))

        items.append(LegendItem(f"trail (last {style.trail:g} s)", trail))
    if style.flash > 0:
        flash = style.rgb("flash_color")
        items.append(LegendItem("contact", lambda s, c: flash_ring(s, flash, c, r)))
    if style.lidar:
        dots, size = lidar_shade(color, background), lidar_dot_size(r)

        def lidar(surface: pygame.Surface, c: Pixel) -> None:
            for k in range(-2, 3):
                lidar_dot(surface, dots, (c[0] + k * 0.8 * r, c[1] + 0.15 * k * k * r), size)

        items.append(LegendItem("lidar hits", lidar))
    if style.odometry:
        items.append(LegendItem("odometry pose", lambda s, c: odometry_ghost(
            s, color, c, r, (c[0] + r, c[1]))))
    return items


class Legend:
    """The laid-out key for an image ``width`` px wide, with ``margin`` px at the sides."""

    def __init__(self, style: RenderStyle, font: pygame.font.Font, width: int,
                 margin: int) -> None:
        self.font = font
        self.text_color = style.rgb("text_color")
        line = font.get_linesize()
        self.sample_radius = max(3, round(0.4 * line))
        self.items = legend_items(style, self.sample_radius)
        self.sample_width = 5 * self.sample_radius
        self.row_height = round(1.6 * line)
        gap = self.sample_radius * 2
        self.labels = [font.render(item.label, True, self.text_color) for item in self.items]
        self.places: list[tuple[int, int]] = []  # (x, row) of each item
        x, row, usable = margin, 0, max(1, width - margin)
        for label in self.labels:
            wide = self.sample_width + gap // 2 + label.get_width()
            if x > margin and x + wide > usable:
                x, row = margin, row + 1
            self.places.append((x, row))
            x += wide + gap
        self.rows = row + 1
        self.height = self.rows * self.row_height + math.ceil(0.5 * line)

    def draw(self, surface: pygame.Surface, top: int) -> None:
        """Paint the key with its first row's top edge at pixel row ``top``."""
        for item, label, (x, row) in zip(self.items, self.labels, self.places, strict=True):
            middle = top + row * self.row_height + self.row_height // 2
            item.draw(surface, (x + self.sample_width / 2, middle))
            surface.blit(label, (x + self.sample_width + self.sample_radius,
                                 middle - label.get_height() // 2))

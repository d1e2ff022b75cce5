"""Headless renderer: draws a :class:`FrameState` snapshot on an off-screen ``pygame.Surface``.

It never touches a pymunk space; a recording or a live arena hands it plain
arrays. Importing this module sets ``SDL_VIDEODRIVER=dummy`` and
``SDL_AUDIODRIVER=dummy`` (unless already set) and the renderer initialises
only ``pygame.display`` and ``pygame.font``, so it works with no screen and no
sound device.

Speed: the arena, obstacles, planned paths, scale bar and legend are drawn once
into a static layer that each frame starts from; name labels are rendered once;
per frame only trails, targets, robots, stall marks, flashes and the time are drawn
with ``pygame.draw`` (a few calls per robot, no per-pixel Python).

Text scales with the image, not with the robots: names are :func:`label_size` px
high whatever the arena's size in m, so they stay readable in a 10 x 8 m arena; with
``labels: auto`` a name is drawn only where it overlaps no other name
(:mod:`robotarena.world.render.labels`). A robot is at least ``MIN_ROBOT_RADIUS_PX`` in
radius however small the scale; the time stamp is drawn last on a cleared box, and names
keep off it and off the scale bar.
Every mark is drawn by :mod:`robotarena.world.render.marks`, which the legend
(:mod:`robotarena.world.render.legend`, ``render: {legend: true}``) uses too.
"""

from __future__ import annotations

import math
import os
from typing import Any

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pygame  # noqa: E402

from robotarena.world.obstacles import Obstacle  # noqa: E402
from robotarena.world.render.labels import Box as LabelBox  # noqa: E402
from robotarena.world.render.labels import arrange_names  # noqa: E402
from robotarena.world.render.legend import Legend  # noqa: E402
from robotarena.world.render.marks import (  # noqa: E402
    PATH_ALPHA,
    TRAIL_BANDS,
    flash_ring,
    heading_width,
    lidar_dot,
    lidar_dot_size,
    lidar_shade,
    odometry_ghost,
    path_shade,
    stall_box,
    target_cross,
    trail_shades,
    waypoint_ring,
)
from robotarena.world.render.pen import SurfacePen  # noqa: E402
from robotarena.world.render.scene import (  # noqa: E402
    FloatArray,
    FrameSource,
    FrameState,
    RenderScene,
    WorldToPixel,
    default_margin,
    fit_arena,
    fitted_size,
    scale_bar_length,
)
from robotarena.world.render.style import (  # noqa: E402
    RGB,
    RenderStyle,
    blend,
    contrast_color,
    parse_color,
)

__all__ = ["PATH_ALPHA", "TRAIL_BANDS", "Renderer", "init_pygame_headless", "label_size",
           "scale_bar_length"]

MAX_TRAIL_POINTS = 48  # longer trails are subsampled to this many points
LABEL_MIN_RADIUS_PX = 6  # labels="auto" shows names only for robots at least this large
MIN_ROBOT_RADIUS_PX = 3  # a robot smaller than this in the image is drawn this large
LABEL_FRACTION = 0.028  # robot names: this fraction of the image's smaller side, in px
TEXT_FRACTION = 0.035  # the time, scale bar and legend text: a little larger
# 24-bit surfaces whose bytes are R, G, B in memory: frames leave as numpy views, no conversion.
RGB_MASKS = (0x0000FF, 0x00FF00, 0xFF0000, 0)


def init_pygame_headless() -> None:
    """Initialise only pygame's display and font modules (idempotent); never ``pygame.init()``."""
    if not pygame.display.get_init():
        pygame.display.init()
    if not pygame.font.get_init():
        pygame.font.init()


def label_size(image_size: tuple[int, int]) -> int:
    """Height (px) of robot names and legend text: 2.8 % of the image's smaller side, 12 to
    32 px (pygame's default font; its capitals are about half as high).

    >>> label_size((800, 800)), label_size((1000, 800)), label_size((300, 200))
    (22, 22, 12)
    """
    return int(min(32, max(12, round(LABEL_FRACTION * min(image_size)))))


class Renderer:
    """Draws frames of one scene in one style; reuse it for every frame of a video.

    ``draw(state)`` returns the renderer's own surface (overwritten by the next
    call); ``rgb()`` copies the last frame out as an (height, width, 3) uint8 array.
    ``size`` is the frame's (width, height) in px: ``style.size`` with ``fit: exact``, else
    the largest frame inside it with the arena's aspect ratio (margins and text sizes come
    from ``style.size`` either way). With ``style.legend`` the key takes a strip at the
    bottom and the arena fits above it.
    """

    def __init__(self, scene: RenderScene, style: RenderStyle, *, margin: int | None = None):
        init_pygame_headless()
        self.scene = scene
        self.style = style
        bound = style.size  # margins and text follow the bound, so fitting keeps them
        self.margin = default_margin(bound) if margin is None else margin
        self._text_font = pygame.font.Font(None, max(12, round(TEXT_FRACTION * min(bound))))
        self._label_font = pygame.font.Font(None, label_size(bound))
        self.size = bound if style.fit == "exact" else self._fitted(bound)
        self.legend: Legend | None = None
        arena_box = self.size
        if style.legend:
            self.legend = Legend(style, self._label_font, self.size[0], self.margin)
            arena_box = (self.size[0], self.size[1] - self.legend.height)
            if arena_box[1] - 2 * self.margin <= 0:  # a tiny image: the arena, no key
                self.legend, arena_box = None, self.size
        self.transform: WorldToPixel = fit_arena(scene.arena_size, arena_box, self.margin)
        self.surface = self._new_surface()
        self._background = style.rgb("background")
        self._text_color = style.rgb("text_color")
        self._flash_color = style.rgb("flash_color")
        n = len(scene.robots)
        self._colors: list[RGB] = [
            parse_color(r.color, f"robots[{i}].color") for i, r in enumerate(scene.robots)
        ]
        self._heading_colors = [contrast_color(c) for c in self._colors]
        shades = [trail_shades(c, self._background) for c in self._colors]
        self._trail_colors = [[s[b] for s in shades] for b in range(TRAIL_BANDS)]
        scale = self.transform.scale
        self._label_radius = [r.radius * scale for r in scene.robots]  # px, before the floor
        self._radius_px = [max(MIN_ROBOT_RADIUS_PX, round(r)) for r in self._label_radius]
        self._radius_arr = np.array(self._radius_px, dtype=np.float64).reshape(n)
        mean_r = float(np.mean(self._radius_arr)) if n else 5.0
        self._line_width = max(1, min(4, round(mean_r / 6)))
        self._flash_radius = max(4.0, 0.9 * mean_r)
        self._dot_size = lidar_dot_size(mean_r)
        self._lidar_colors = [lidar_shade(c, self._background) for c in self._colors]
        self._labels = self._make_labels()
        self._scale_box = (0, 0, 0, 0)  # the scale bar and its text, px: no name covers it
        self.label_boxes: list[LabelBox] = []
        """The last frame's robot names: (left, top, width, height) px each."""
        self.clock_box: LabelBox = (0, 0, 0, 0)
        """The last frame's time stamp box, px (cleared to the background, then written)."""
        self._static = self._draw_static()

    def _fitted(self, bound: tuple[int, int]) -> tuple[int, int]:
        """The frame size inside ``bound`` with the arena's aspect ratio (and the legend)."""
        def legend_height(width: int) -> int:
            return Legend(self.style, self._label_font, width, self.margin).height

        room = self._text_font.size("t = 0000.00 s")[0] + 2 * self.margin
        return fitted_size(self.scene.arena_size, bound, self.margin,
                           legend_height if self.style.legend else None, room)

    # ----------------------------------------------------------------- static layer
    def _new_surface(self) -> pygame.Surface:
        return pygame.Surface(self.size, 0, 24, RGB_MASKS)

    def _make_labels(self) -> list[pygame.Surface | None]:
        mode = self.style.labels
        font = self._label_font
        labels: list[pygame.Surface | None] = []
        for robot, r_px in zip(self.scene.robots, self._label_radius, strict=True):
            show = mode == "all" or (mode == "auto" and round(r_px) >= LABEL_MIN_RADIUS_PX)
            labels.append(font.render(robot.name, True, self._text_color) if show else None)
        return labels

    def _px(self, point: tuple[float, float]) -> tuple[int, int]:
        px, py = self.transform.to_pixel(point[0], point[1])
        return (round(px), round(py))

    def arena_rect(self) -> pygame.Rect:
        """The arena's pixel rectangle (inside the border)."""
        left, top = self._px((0.0, self.scene.arena_size[1]))
        right, bottom = self._px((self.scene.arena_size[0], 0.0))
        return pygame.Rect(left, top, right - left, bottom - top)

    def _draw_obstacle(self, surface: pygame.Surface, obstacle: Obstacle, color: RGB) -> None:
        obstacle.trace(SurfacePen(self._px, self.transform.scale, surface, color))

    def _draw_static(self) -> pygame.Surface:
        layer = self._new_surface()
        layer.fill(self._background)
        obstacle_color = self.style.rgb("obstacle_color")
        for obstacle in self.scene.obstacles:
            self._draw_obstacle(layer, obstacle, obstacle_color)
        rect = self.arena_rect()
        border = max(2, round(0.004 * min(self.size)))
        outline = rect.inflate(2 * border, 2 * border)
        pygame.draw.rect(layer, self.style.rgb("border_color"), outline, width=border)
        if self.style.paths:
            self._draw_paths(layer)
        self._draw_scale_bar(layer, rect)
        if self.legend is not None:  # under the scale bar, or at the bottom when space is short
            self.legend.draw(layer, min(self.size[1] - self.legend.height,
                                        rect.bottom + self.margin))  # fmt: skip
        return layer

    def _draw_paths(self, layer: pygame.Surface) -> None:
        looks = zip(self.scene.robots, self._colors, self._radius_px, strict=True)
        for robot, color, r_px in looks:
            if not robot.path:
                continue
            faded = path_shade(color, self._background)
            points = ([robot.start] if robot.start is not None else []) + list(robot.path)
            pixels = [self._px(p) for p in points]
            if len(pixels) >= 2:
                pygame.draw.lines(layer, faded, False, pixels, 1)
            for p in pixels[1:] if robot.start is not None else pixels:
                waypoint_ring(layer, faded, p, r_px)

    def _draw_scale_bar(self, layer: pygame.Surface, arena: pygame.Rect) -> None:
        length = scale_bar_length(self.scene.arena_size[0])
        length_px = max(1, round(self.transform.length(length)))
        y = min(arena.bottom + max(6, self.margin // 2), self.size[1] - 4)
        x0 = arena.left
        tick = max(3, self.margin // 6)
        pygame.draw.line(layer, self._text_color, (x0, y), (x0 + length_px, y), 2)
        pygame.draw.line(layer, self._text_color, (x0, y - tick), (x0, y + tick), 2)
        pygame.draw.line(layer, self._text_color, (x0 + length_px, y - tick),
                         (x0 + length_px, y + tick), 2)  # fmt: skip
        label = f"{length:g} m"
        text = self._text_font.render(label, True, self._text_color)
        top = y - text.get_height() // 2
        layer.blit(text, (x0 + length_px + 8, top))
        self._scale_box = (x0 - 2, min(top, y - tick) - 2, length_px + 12 + text.get_width(),
                           max(text.get_height(), 2 * tick) + 4)

    # ----------------------------------------------------------------- per frame
    def draw(self, state: FrameState | FrameSource, t: float | None = None) -> pygame.Surface:
        """Draw ``state`` and return the (reused) surface.

        ``state`` is a snapshot, or anything that gives one at ``t`` (s) with this style's
        trail and flash times: a recorded run, a running simulation, its live track.
        """
        if not isinstance(state, FrameState):
            state = state.frame_state(t, self.style.trail, self.style.flash)
        n = len(self.scene.robots)
        for name in ("x", "y", "theta"):
            if getattr(state, name).shape != (n,):
                raise ValueError(
                    f"FrameState.{name}: shape {getattr(state, name).shape} does not match "
                    f"the scene's {n} robots"
                )
        surface = self.surface
        surface.blit(self._static, (0, 0))
        if state.trail_age.size >= 2:
            self._draw_trails(state)
        if self.style.targets and state.target_x.size == n:
            self._draw_targets(state.target_x, state.target_y)
        if self.style.lidar and state.lidar_x.size:
            self._draw_lidar(state)
        if self.style.odometry and state.odo_x.size == n:
            self._draw_odometry(state)
        text = self._text_font.render(f"t = {state.t:.2f} s", True, self._text_color)
        arena = self.arena_rect()
        top = max(2, arena.top - max(6, self.margin // 2) - text.get_height() // 2)
        clock = pygame.Rect(arena.left - 2, top - 1, text.get_width() + 4, text.get_height() + 2)
        names = self._draw_robots(state, (clock.x, clock.y, clock.w, clock.h))
        if state.stalled.size == n and state.stalled.any():
            self._draw_stalls(state)
        if state.flash_age.size and self.style.flash > 0:
            self._draw_flashes(state)
        if names:
            surface.blits(names, doreturn=False)
        self.label_boxes = [(x, y, label.get_width(), label.get_height())
                            for label, (x, y) in names]
        self.clock_box = (clock.x, clock.y, clock.w, clock.h)
        surface.fill(self._background, clock)  # on top of everything: always legible
        surface.blit(text, (arena.left, top))
        return surface

    def rgb(self) -> np.ndarray:
        """The last drawn frame as a new (height, width, 3) uint8 array, rows top to bottom."""
        w, h = self.size
        # Any: pygame's BufferProxy (the buffer protocol), untyped in its stubs
        buffer: Any = self.surface.get_buffer()
        rows = np.frombuffer(buffer, dtype=np.uint8)
        rows = rows.reshape(h, self.surface.get_pitch())  # rows may be padded to 4 bytes
        return rows[:, : 3 * w].reshape(h, w, 3).copy()

    def _pixels(self, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
        px, py = self.transform.to_pixel(x, y)
        return np.rint(px), np.rint(py)

    def _draw_trails(self, state: FrameState) -> None:
        k = state.trail_age.size
        index = np.arange(k)
        if k > MAX_TRAIL_POINTS:
            index = np.unique(np.rint(np.linspace(0, k - 1, MAX_TRAIL_POINTS)).astype(np.int64))
        px, py = self._pixels(state.trail_x[index], state.trail_y[index])
        finite = np.isfinite(px) & np.isfinite(py)
        bounds = np.linspace(0, index.size - 1, TRAIL_BANDS + 1)
        surface, width = self.surface, self._line_width
        for band in range(TRAIL_BANDS):
            lo, hi = int(math.floor(bounds[band])), int(math.ceil(bounds[band + 1]))
            if hi - lo < 1:
                continue
            sl = slice(lo, hi + 1)
            ok = finite[sl].all(axis=0)
            points = np.stack((px[sl], py[sl]), axis=-1).transpose(1, 0, 2).astype(np.int64)
            colors = self._trail_colors[band]
            for j in np.flatnonzero(ok).tolist():
                pygame.draw.lines(surface, colors[j], False, points[j].tolist(), width)

    def _draw_targets(self, target_x: FloatArray, target_y: FloatArray) -> None:
        px, py = self._pixels(target_x, target_y)
        ok = np.flatnonzero(np.isfinite(px) & np.isfinite(py)).tolist()
        xs, ys = px.tolist(), py.tolist()
        surface, colors, radii = self.surface, self._colors, self._radius_px
        for j in ok:
            target_cross(surface, colors[j], (xs[j], ys[j]), radii[j])

    def _draw_robots(self, state: FrameState, clock: LabelBox
                     ) -> list[tuple[pygame.Surface, tuple[int, int]]]:
        """Draw the robots; return their names and where they go (drawn last, on top)."""
        px, py = self._pixels(state.x, state.y)
        ok_pos = np.isfinite(px) & np.isfinite(py)
        theta = np.where(np.isfinite(state.theta), state.theta, np.nan)
        hx = np.rint(px + self._radius_arr * np.cos(theta))
        hy = np.rint(py - self._radius_arr * np.sin(theta))
        ok_heading = (np.isfinite(hx) & np.isfinite(hy)).tolist()
        xs, ys, hxs, hys = px.tolist(), py.tolist(), hx.tolist(), hy.tolist()
        surface = self.surface
        named: list[tuple[int, float, float, float]] = []
        for j in np.flatnonzero(ok_pos).tolist():
            r = self._radius_px[j]
            center = (xs[j], ys[j])
            pygame.draw.circle(surface, self._colors[j], center, r)
            if ok_heading[j]:  # robot_disc's drawing, inlined: this loop runs per robot
                pygame.draw.line(surface, self._heading_colors[j], center, (hxs[j], hys[j]),
                                 heading_width(r))  # fmt: skip
            if self._labels[j] is not None:
                named.append((j, xs[j], ys[j], float(r)))
        return arrange_names(self._labels, named, self.style.labels == "all", self.size,
                             (clock, self._scale_box))

    def _draw_lidar(self, state: FrameState) -> None:
        px, py = self._pixels(state.lidar_x, state.lidar_y)
        ok = (np.isfinite(px) & np.isfinite(py)).nonzero()[0]
        size = self._dot_size
        colors = self._lidar_colors
        surface = self.surface
        for k, j in zip(ok.tolist(), state.lidar_robot[ok].tolist(), strict=True):
            lidar_dot(surface, colors[j], (px[k], py[k]), size)

    def _draw_odometry(self, state: FrameState) -> None:
        px, py = self._pixels(state.odo_x, state.odo_y)
        hx = np.rint(px + self._radius_arr * np.cos(state.odo_theta))
        hy = np.rint(py - self._radius_arr * np.sin(state.odo_theta))
        ok = (np.isfinite(px) & np.isfinite(py) & np.isfinite(hx) & np.isfinite(hy))
        for j in ok.nonzero()[0].tolist():
            odometry_ghost(self.surface, self._colors[j], (px[j], py[j]), self._radius_px[j],
                           (hx[j], hy[j]))

    def _draw_stalls(self, state: FrameState) -> None:
        px, py = self._pixels(state.x, state.y)
        shown = state.stalled & np.isfinite(px) & np.isfinite(py)
        color = self._text_color
        for j in np.flatnonzero(shown).tolist():
            stall_box(self.surface, color, (float(px[j]), float(py[j])), self._radius_px[j])

    def _draw_flashes(self, state: FrameState) -> None:
        px, py = self._pixels(state.flash_x, state.flash_y)
        frac = state.flash_age / self.style.flash
        ok = np.isfinite(px) & np.isfinite(py) & (frac >= 0) & (frac < 1)
        for j in np.flatnonzero(ok).tolist():
            f = float(frac[j])
            color = blend(self._flash_color, self._background, 1.0 - 0.7 * f)
            radius = round(self._flash_radius * (1.0 + f))
            flash_ring(self.surface, color, (px[j], py[j]), radius)

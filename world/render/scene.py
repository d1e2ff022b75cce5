"""What the renderer draws: a static scene, per-frame snapshots, and the world-to-pixel map.

Everything here is plain data (dataclasses and numpy arrays), never a live
pymunk space, so a recorded run and a running simulation draw the same way.
World frame: metres, x right, y up, origin at the arena's lower-left corner,
theta counter-clockwise from +x in radians. Pixel frame: x right, y down,
origin at the image's top-left corner; pixel (i, j) covers [i, i+1) x [j, j+1).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import BoolArray, FloatArray
from robotarena.world.obstacles import Obstacle

Point = tuple[float, float]
_T = TypeVar("_T", float, FloatArray)


@dataclass(frozen=True)
class RobotLook:
    """A robot's static look: name, colour string, radius (m), start and planned waypoints (m)."""

    name: str
    color: str
    radius: float
    start: Point | None = None
    path: tuple[Point, ...] = ()


@dataclass(frozen=True)
class RenderScene:
    """The static part of a frame: arena size (width, height) in m, obstacles, robots in order.

    Obstacles are :mod:`robotarena.world.obstacles` values (Box, Circle, Polygon, Segment).
    """

    arena_size: Point
    obstacles: tuple[Obstacle, ...] = ()
    robots: tuple[RobotLook, ...] = ()

    def __post_init__(self) -> None:
        w, h = self.arena_size
        if not (math.isfinite(w) and math.isfinite(h) and w > 0 and h > 0):
            raise ValueError(f"arena.size: {self.arena_size!r} is not allowed; use positive m")


def _empty() -> FloatArray:
    return np.zeros(0, dtype=np.float64)


def _empty2() -> FloatArray:
    return np.zeros((0, 0), dtype=np.float64)


def _no_flags() -> BoolArray:
    return np.zeros(0, dtype=bool)


@dataclass(frozen=True)
class FrameState:
    """One snapshot at simulated time ``t`` (s), robots in scene order.

    ``x``, ``y`` (m), ``theta`` (rad), ``target_x``, ``target_y`` (m): shape (N,);
    a non-finite entry hides that robot (or its target). ``trail_x``, ``trail_y``:
    shape (K, N), oldest row first, with ``trail_age`` (K,) in s before ``t``.
    ``flash_x``, ``flash_y``, ``flash_age``: contact points (m) and their age (s).
    ``stalled``: (N,) bool, robots drawn with the stalled mark (empty: none).
    ``lidar_x``, ``lidar_y`` (m): lidar hit points, of the robots ``lidar_robot`` (scene
    indices); ``odo_x``, ``odo_y``, ``odo_theta``: (N,) odometry poses, NaN where none
    (empty: none).
    """

    t: float
    x: FloatArray
    y: FloatArray
    theta: FloatArray
    target_x: FloatArray = field(default_factory=_empty)
    target_y: FloatArray = field(default_factory=_empty)
    trail_x: FloatArray = field(default_factory=_empty2)
    trail_y: FloatArray = field(default_factory=_empty2)
    trail_age: FloatArray = field(default_factory=_empty)
    flash_x: FloatArray = field(default_factory=_empty)
    flash_y: FloatArray = field(default_factory=_empty)
    flash_age: FloatArray = field(default_factory=_empty)
    stalled: BoolArray = field(default_factory=_no_flags)
    lidar_x: FloatArray = field(default_factory=_empty)
    lidar_y: FloatArray = field(default_factory=_empty)
    lidar_robot: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    odo_x: FloatArray = field(default_factory=_empty)
    odo_y: FloatArray = field(default_factory=_empty)
    odo_theta: FloatArray = field(default_factory=_empty)


class FrameSource(Protocol):
    """Anything that gives snapshots: a recorded run (``RunRecording``), a running
    simulation (``Simulation``) or its ``LiveTrack``; ``t`` None means its latest time."""

    def frame_state(self, t: float | None = None, trail: float = 2.0,
                    flash: float = 0.3) -> FrameState:
        """The snapshot at ``t`` (s) with ``trail`` s of trail and ``flash`` s of flashes."""
        ...


@dataclass(frozen=True)
class WorldToPixel:
    """Maps world metres (y up) to pixel coordinates (y down): a scale and an offset.

    ``origin_px`` is where the world origin (the arena's lower-left corner) lands.

    >>> tf = fit_arena((4.0, 2.0), (400, 300), margin=20)
    >>> tf.scale
    90.0
    >>> tf.to_pixel(0.0, 0.0), tf.to_pixel(4.0, 2.0)
    ((20.0, 240.0), (380.0, 60.0))
    """

    scale: float
    origin_px: Point

    def to_pixel(self, x: _T, y: _T) -> tuple[_T, _T]:
        """Pixel coordinates (continuous) of world point(s) ``x``, ``y`` in m."""
        return self.origin_px[0] + x * self.scale, self.origin_px[1] - y * self.scale

    def to_world(self, px: _T, py: _T) -> tuple[_T, _T]:
        """World coordinates (m) of pixel coordinate(s); the inverse of :meth:`to_pixel`."""
        return (px - self.origin_px[0]) / self.scale, (self.origin_px[1] - py) / self.scale

    def length(self, metres: float) -> float:
        """A length in m as pixels."""
        return metres * self.scale


def default_margin(image_size: tuple[int, int]) -> int:
    """Pixels kept free around the arena for the time text and the scale bar: 6 % of the
    shorter side, at least 16, but less than half of it (so a tiny image, down to 1 x 1 px,
    still shows the arena)."""
    side = min(image_size)
    margin = max(16, round(0.06 * side))
    return margin if 2 * margin < side else max(0, (side - 1) // 2)


def fit_arena(
    arena_size: Point, image_size: tuple[int, int], margin: int | None = None
) -> WorldToPixel:
    """The transform that fits the arena into the image, aspect ratio kept, centred, with a margin.

    ``arena_size`` is (width, height) in m, ``image_size`` (width, height) in px.
    """
    w_img, h_img = image_size
    m = default_margin(image_size) if margin is None else margin
    if w_img - 2 * m <= 0 or h_img - 2 * m <= 0:
        raise ValueError(f"render.size: {image_size!r} is too small for a {m} px margin")
    aw, ah = arena_size
    scale = min((w_img - 2 * m) / aw, (h_img - 2 * m) / ah)
    left = (w_img - aw * scale) / 2
    bottom = (h_img + ah * scale) / 2
    return WorldToPixel(scale=scale, origin_px=(left, bottom))


def fitted_size(arena_size: Point, bound: tuple[int, int], margin: int,
                extra_height: Callable[[int], int] | None = None,
                min_width: int = 0) -> tuple[int, int]:
    """The frame (width, height) in px that fits inside ``bound`` with the arena's aspect
    ratio: the arena as large as the bound allows, a ``margin`` px on every side and
    ``extra_height(width)`` px below (a legend that wraps with the width); at least
    ``min_width`` px wide (the time stamp's room), never wider or taller than ``bound``.

    A square arena in a square bound fills the bound exactly:

    >>> fitted_size((4.0, 4.0), (800, 800), 48), fitted_size((24.0, 14.0), (800, 800), 48)
    ((800, 800), (800, 507))
    >>> fitted_size((1.0, 3.0), (800, 800), 48)
    (331, 800)
    """
    bound_w, bound_h = bound
    aw, ah = arena_size
    extra = extra_height or (lambda _width: 0)
    scale = min((bound_w - 2 * margin) / aw, (bound_h - extra(bound_w) - 2 * margin) / ah)
    if not scale > 0:
        return bound  # fit_arena says why it does not fit
    width = min(bound_w, max(min_width, 2 * margin + 1, round(aw * scale + 2 * margin)))
    height = min(bound_h, round(ah * scale + 2 * margin) + extra(width))
    return (width, height)


def scale_bar_length(arena_width: float) -> float:
    """Length (m) of the scale bar: 1 m; a shorter round length when the arena is narrower;
    in an arena more than 16 m wide, the longest of 2, 5, 10, 20, 50, ... m that is at most
    an eighth of its width, so the bar stays a readable part of the image.

    >>> scale_bar_length(4.0), scale_bar_length(0.8), scale_bar_length(0.15)
    (1.0, 0.5, 0.1)
    >>> scale_bar_length(24.0), scale_bar_length(60.0), scale_bar_length(1000.0)
    (2.0, 5.0, 100.0)
    """
    if arena_width > 16.0:
        length = 1.0
        for decade in (1.0, 10.0, 100.0, 1000.0, 10000.0):
            for step in (2.0, 5.0, 10.0):
                if step * decade <= arena_width / 8:
                    length = step * decade
        return length
    for length in (1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01):
        if length <= arena_width:
            return length
    return 0.01

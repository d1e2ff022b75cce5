"""Many copies of one arena side by side in one engine space: the batch of learning worlds.

:class:`TiledArena` is an :class:`~robotarena.world.arena.Arena` whose border walls and
static obstacles are laid down once per *tile*: tile m is the arena translated by
``offsets[m]`` (m, world frame), its walls and obstacles on static bodies placed there
(the shapes keep the arena's own coordinates, so each tile's geometry is the arena's),
with at least :data:`TILE_GAP` m of empty floor between two tiles' walls. The robots of
tile m stand inside its walls, and collision filters keep anything of one tile from
touching anything of its neighbours even when a robot breaks through (a diverging world);
a robot's contact partner codes are those of the plain arena (``WALL``, ``-2 - i`` for
obstacle i of its own tile).

:func:`tile_offsets` lays M tiles on a near-square grid (row-major from the origin).
:meth:`TiledArena.place` puts robots back at rest at new poses (a world's new episode):
their grip joints are replaced by fresh ones, so no impulse of the old episode is carried
into the new one (a fresh space's joints start with none).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import pymunk
from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.robots.spec import RobotSpec
from robotarena.world.arena import WALL, Arena
from robotarena.world.obstacles import WALL_THICKNESS, Obstacle, border_walls

TILE_GAP = 1.0
"""Empty floor between the outer faces of two neighbouring tiles' walls, m."""


def tile_offsets(count: int, size: tuple[float, float]) -> FloatArray:
    """(count, 2) offsets, m, of ``count`` tiles of an arena of ``size`` (width, height) m on
    a grid of ceil(sqrt(count)) columns; tile 0 at (0, 0)."""
    if count < 1:
        raise ValueError(f"a tiled arena needs at least one tile, got {count}")
    cols = math.ceil(math.sqrt(count))
    pitch_x = size[0] + 4 * WALL_THICKNESS + TILE_GAP
    pitch_y = size[1] + 4 * WALL_THICKNESS + TILE_GAP
    index = np.arange(count)
    return np.stack([(index % cols) * pitch_x, (index // cols) * pitch_y], axis=1).astype(
        np.float64)


def _tile_filter(m: int, count: int) -> pymunk.ShapeFilter:
    """The collision filter of tile m of ``count``: one of 16 categories, by its place on
    the grid modulo 4 both ways, so no two tiles within three places of each other share
    one (and shapes of different categories never collide, however fast a robot goes)."""
    cols = math.ceil(math.sqrt(count))
    bit = 1 << ((m % cols) % 4 + 4 * ((m // cols) % 4))
    return pymunk.ShapeFilter(categories=bit, mask=bit)


class TiledArena(Arena):
    """``len(offsets)`` tiles of one arena (see the module docstring).

    Args:
        size: one tile's (width, height), m.
        obstacles: one tile's static obstacles, in its own coordinates.
        specs: every robot of every tile.
        starts: (N, 3) start poses in the space's frame (the tile's offset added), m, rad.
        offsets: (M, 2) tile offsets, m (see :func:`tile_offsets`).
        tiles: each robot's tile (default: as many robots in each tile, tile by tile).
    """

    def __init__(self, size: tuple[float, float], obstacles: Sequence[Obstacle],
                 specs: Sequence[RobotSpec], starts: ArrayLike, offsets: ArrayLike,
                 tiles: ArrayLike | None = None) -> None:
        self.offsets = np.asarray(offsets, dtype=np.float64).reshape(-1, 2)
        count = self.offsets.shape[0]
        if tiles is None:
            if len(specs) % count:
                raise ValueError(f"{len(specs)} robots do not split evenly over {count} "
                                 "tiles; say each robot's tile")
            tiles = np.repeat(np.arange(count), len(specs) // count)
        self.tiles = np.asarray(tiles, dtype=np.int64).reshape(-1)
        if self.tiles.shape != (len(specs),) or not (
                (self.tiles >= 0) & (self.tiles < count)).all():
            raise ValueError(f"tiles must give one tile from 0 to {count - 1} per robot")
        self._filters = [_tile_filter(m, count) for m in range(count)]
        super().__init__(size, obstacles, specs, starts)
        for tile, shape in zip(self.tiles.tolist(), self.robots.shapes, strict=True):
            shape.filter = self._filters[tile]

    def _add_tiled(self, code: int, make_shapes: Callable[[pymunk.Body], list[pymunk.Shape]]
                   ) -> None:
        """One static body of partner ``code`` per tile, its shapes from ``make_shapes``
        (which may place the body, as a circle does at its centre) moved by the tile's
        offset, with the tile's collision filter."""
        for (ox, oy), tile_filter in zip(self.offsets.tolist(), self._filters, strict=True):
            body = self._static_body(code)
            shapes = make_shapes(body)
            x, y = body.position
            body.position = (x + ox, y + oy)
            for shape in shapes:
                shape.friction = 0.3
                shape.filter = tile_filter
            self.space.add(body, *shapes)

    def _add_walls(self) -> None:
        walls = border_walls(self.size)
        self._add_tiled(WALL, lambda body: [pymunk.Segment(body, w.a, w.b, w.radius)
                                            for w in walls])

    def _add_obstacle(self, index: int, obstacle: Obstacle) -> None:
        self._add_tiled(-2 - index, obstacle.engine_shapes)

    def place(self, rows: IntArray, poses: FloatArray) -> None:
        """Put robots ``rows`` at ``poses`` (len(rows), 3: x, y in the space's frame, m;
        heading, rad), at rest, with fresh grip joints; the state arrays are read anew."""
        self.robots.place(rows.tolist(), poses.tolist())

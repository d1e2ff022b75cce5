"""The static part of a lidar's world: the engine's wall and obstacle geometry as arrays of
primitives, and a uniform grid that finds the primitives near each sensor.

The geometry is the engine's own: the border walls of
:func:`robotarena.world.obstacles.border_walls` and the segment obstacles as thick segments
(*capsules*) with the engine's unit normal, circles at their centres, and boxes and polygons
as the convex hull pymunk builds from their points (read back from a ``pymunk.Poly``, so the
vertex order and any collinear point it drops are the engine's), split into their edges
(*faces*). World frame, metres.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pymunk

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.world.lidar.raycast import unit_normals
from robotarena.world.obstacles import Obstacle, border_walls

DENSE_PAIRS = 20_000
"""Up to this many (point, box) pairs a containment query tests them all, without the grid."""


def _array(values: Sequence[float]) -> FloatArray:
    return np.array(values, dtype=np.float64)


def _offsets(count: IntArray) -> IntArray:
    """Start of each run of ``count`` consecutive items."""
    return (np.cumsum(count) - count).astype(np.int64)


@dataclass(frozen=True)
class Faces:
    """The edges of the convex polygons, polygon by polygon (polygon p owns the faces
    ``start[p]`` .. ``start[p] + count[p] - 1``): face i runs from ``prev`` to ``v`` with
    outward unit normal ``n``; ``v_dot_n``, ``cross_min`` and ``cross_max`` are the engine's
    per-edge constants (see :func:`robotarena.world.lidar.raycast.face_alpha`)."""

    prev_x: FloatArray
    prev_y: FloatArray
    x: FloatArray
    y: FloatArray
    nx: FloatArray
    ny: FloatArray
    v_dot_n: FloatArray
    cross_min: FloatArray
    cross_max: FloatArray
    start: IntArray
    count: IntArray

    @staticmethod
    def build(hulls: Sequence[Sequence[tuple[float, float]]]) -> Faces:
        """Faces of polygons given by their hull vertices (counter-clockwise)."""
        vx = _array([p[0] for hull in hulls for p in hull])
        vy = _array([p[1] for hull in hulls for p in hull])
        count = np.array([len(h) for h in hulls], dtype=np.int64)
        start = _offsets(count)
        first, size = np.repeat(start, count), np.repeat(count, count)
        prev = first + (np.arange(vx.size) - first - 1) % np.maximum(size, 1)
        px, py = vx[prev], vy[prev]
        nx, ny = unit_normals(px, py, vx, vy)
        return Faces(px, py, vx, vy, nx, ny, vx * nx + vy * ny, nx * py - ny * px,
                     nx * vy - ny * vx, start, count)


class _Grid:
    """Uniform grid of ``cell`` (m) over boxes (x0, y0, x1, y1): each item is listed in every
    cell its box overlaps; :meth:`near` lists each (point, item) pair once."""

    def __init__(self, origin: tuple[float, float], shape: tuple[int, int], cell: float,
                 x0: FloatArray, y0: FloatArray, x1: FloatArray, y1: FloatArray) -> None:
        self.origin, self.cell = origin, cell
        self._per_cell = 1.0 / cell
        self.nx, self.ny = shape
        cx0, cy0 = self.cell_of(x0, y0)
        cx1, cy1 = self.cell_of(x1, y1)
        self.item_cx0, self.item_cy0 = cx0, cy0
        self.x0, self.y0, self.x1, self.y1 = x0, y0, x1, y1
        spans_x = cx1 - cx0 + 1
        per_item = spans_x * (cy1 - cy0 + 1)
        item = np.repeat(np.arange(x0.size), per_item)
        local = np.arange(item.size) - np.repeat(_offsets(per_item), per_item)
        cells = ((cy0[item] + local // spans_x[item]) * self.nx
                 + cx0[item] + local % spans_x[item])
        order = np.argsort(cells, kind="stable")
        self.items = item[order]
        self.count = np.bincount(cells, minlength=self.nx * self.ny).astype(np.int64)
        self.start = _offsets(self.count)

    def cell_of(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, IntArray]:
        """Grid cell (column, row) of points, clipped to the grid."""
        cx = np.floor((x - self.origin[0]) * self._per_cell).astype(np.int64)
        cy = np.floor((y - self.origin[1]) * self._per_cell).astype(np.int64)
        # np.minimum / np.maximum: np.clip costs more than the whole rest on small arrays
        return (np.minimum(np.maximum(cx, 0), self.nx - 1),
                np.minimum(np.maximum(cy, 0), self.ny - 1))

    def near(self, x: FloatArray, y: FloatArray, reach: FloatArray) -> tuple[IntArray, IntArray]:
        """(point, item) pairs whose box overlaps the square of half-side ``reach`` round the
        point, each pair once (reported by the lowest cell the two cell ranges share); on a
        grid of at most 3 x 3 cells, where a point's square covers most of it anyway, simply
        every pair."""
        if self.nx <= 3 and self.ny <= 3:
            items = self.x0.size
            return np.arange(x.size).repeat(items), np.tile(np.arange(items), x.size)
        sx0, sy0 = self.cell_of(x - reach, y - reach)
        sx1, sy1 = self.cell_of(x + reach, y + reach)
        wx, wy = sx1 - sx0 + 1, sy1 - sy0 + 1
        kx, ky = int(wx.max(initial=1)), int(wy.max(initial=1))
        slots = np.arange(kx * ky)
        ox, oy = slots % kx, slots // kx  # the cell offsets of a block (np.tile is slow)
        point, slot = np.nonzero((ox < wx[:, None]) & (oy < wy[:, None]))
        col, row = sx0[point] + ox[slot], sy0[point] + oy[slot]
        cell = row * self.nx + col
        counts = self.count[cell]
        owner = np.repeat(np.arange(cell.size), counts)
        item = self.items[np.arange(owner.size)
                          + np.repeat(self.start[cell] - _offsets(counts), counts)]
        point = point[owner]
        first = np.flatnonzero(
            (col[owner] == np.maximum(self.item_cx0[item], sx0[point]))
            & (row[owner] == np.maximum(self.item_cy0[item], sy0[point])))
        return point[first], item[first]

    def containing(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, IntArray]:
        """(point, item) pairs whose box contains the point (by the grid cell of the point;
        with few pairs, every point against every box)."""
        if x.size * self.x0.size <= DENSE_PAIRS:
            holds = ((self.x0 <= x[:, None]) & (x[:, None] <= self.x1)
                     & (self.y0 <= y[:, None]) & (y[:, None] <= self.y1))
            pairs = holds.nonzero()
            return pairs[0].astype(np.int64), pairs[1].astype(np.int64)
        cx, cy = self.cell_of(x, y)
        cell = cy * self.nx + cx
        counts = self.count[cell]
        point = np.repeat(np.arange(x.size), counts)
        item = self.items[np.arange(point.size) + np.repeat(self.start[cell] - _offsets(counts),
                                                             counts)]
        px, py = x[point], y[point]
        inside = np.flatnonzero((self.x0[item] <= px) & (px <= self.x1[item])
                                & (self.y0[item] <= py) & (py <= self.y1[item]))
        return point[inside], item[inside]


MAX_GRID_SIDE = 1024
"""Most cells along either side of the culling grid (so at most 1024 x 1024 cells, 16 MB
of counts and offsets): a lidar range shorter than the arena / 1024 gets cells of arena /
1024 instead, which culls less but finds the same hits."""


class _Primitives:
    """A :class:`~robotarena.world.obstacles.Pen` that keeps the outlines by kind, in order:
    disks (x, y, r), capsules (ax, ay, bx, by, r) and convex hulls (the engine's, CCW)."""

    def __init__(self) -> None:
        self.circles: list[tuple[float, float, float]] = []
        self.capsules: list[tuple[float, float, float, float, float]] = []
        self.hulls: list[list[tuple[float, float]]] = []

    def disc(self, center: tuple[float, float], radius: float) -> None:
        """Keep a disk."""
        self.circles.append((center[0], center[1], radius))

    def capsule(self, a: tuple[float, float], b: tuple[float, float], radius: float) -> None:
        """Keep a capsule."""
        self.capsules.append((a[0], a[1], b[0], b[1], radius))

    def polygon(self, points: list[tuple[float, float]]) -> None:
        """Keep the convex hull the engine makes of ``points``."""
        self.hulls.append([(float(v.x), float(v.y))
                           for v in pymunk.Poly(None, points).get_vertices()])


class StaticScene:
    """Walls and obstacles of an arena as the engine builds them, with grids for culling.

    Primitives: circles (``circle_*``), capsules (``seg_*``: the walls, then the segment
    obstacles) and polygon faces (:attr:`faces`). :meth:`near` finds the primitives near
    sensors, :meth:`polygons_containing` the polygons whose box holds a point.

    Args:
        size: arena (width, height), m.
        obstacles: the static obstacles, in scenario order.
        cell: grid cell size, m (the longest lidar range is a good choice: a sensor then
            looks at no more than 3 x 3 cells); at least the larger side / MAX_GRID_SIDE.
    """

    def __init__(self, size: tuple[float, float], obstacles: Sequence[Obstacle],
                 cell: float) -> None:
        if not cell > 0:
            raise ValueError(f"cell must be > 0 m, got {cell!r}")
        self.size = (float(size[0]), float(size[1]))
        walls = border_walls(size)
        self.walls = len(walls)
        """The first ``walls`` capsules are the border walls, in
        :func:`~robotarena.world.obstacles.border_walls` order."""
        parts = _Primitives()
        for wall in walls:
            wall.trace(parts)
        for obstacle in obstacles:
            obstacle.trace(parts)
        circles, segments, hulls = parts.circles, parts.capsules, parts.hulls
        self.circle_x = _array([c[0] for c in circles])
        self.circle_y = _array([c[1] for c in circles])
        self.circle_r = _array([c[2] for c in circles])
        self.seg_ax = _array([s[0] for s in segments])
        self.seg_ay = _array([s[1] for s in segments])
        self.seg_bx = _array([s[2] for s in segments])
        self.seg_by = _array([s[3] for s in segments])
        self.seg_r = _array([s[4] for s in segments])
        self.seg_nx, self.seg_ny = unit_normals(self.seg_ax, self.seg_ay, self.seg_bx,
                                                self.seg_by)
        self.faces = f = Faces.build(hulls)
        self.counts = (self.circle_r.size, self.seg_r.size, f.x.size)
        """Number of circles, capsules and faces: :meth:`near` numbers the primitives in this
        order (circles first, then capsules, then faces)."""
        r, sr = self.circle_r, self.seg_r
        x0 = np.concatenate([self.circle_x - r, np.minimum(self.seg_ax, self.seg_bx) - sr,
                             np.minimum(f.prev_x, f.x)])
        x1 = np.concatenate([self.circle_x + r, np.maximum(self.seg_ax, self.seg_bx) + sr,
                             np.maximum(f.prev_x, f.x)])
        y0 = np.concatenate([self.circle_y - r, np.minimum(self.seg_ay, self.seg_by) - sr,
                             np.minimum(f.prev_y, f.y)])
        y1 = np.concatenate([self.circle_y + r, np.maximum(self.seg_ay, self.seg_by) + sr,
                             np.maximum(f.prev_y, f.y)])
        origin = (float(x0.min()), float(y0.min()))
        extent = max(float(x1.max()) - origin[0], float(y1.max()) - origin[1])
        cell = max(float(cell), extent / MAX_GRID_SIDE)  # a short range in a large arena
        shape = (max(1, math.ceil((float(x1.max()) - origin[0]) / cell)),
                 max(1, math.ceil((float(y1.max()) - origin[1]) / cell)))
        self._primitives = _Grid(origin, shape, float(cell), x0, y0, x1, y1)
        if f.count.size:
            starts = f.start
            self._polygons = _Grid(origin, shape, float(cell),
                                   np.minimum.reduceat(f.x, starts),
                                   np.minimum.reduceat(f.y, starts),
                                   np.maximum.reduceat(f.x, starts),
                                   np.maximum.reduceat(f.y, starts))

    def near(self, x: FloatArray, y: FloatArray, reach: FloatArray) -> tuple[IntArray, IntArray]:
        """Pairs (sensor, primitive) whose bounding box overlaps the square of half-side
        ``reach`` (m) round each sensor at (x, y), each pair once; primitives numbered as
        :attr:`counts` says."""
        return self._primitives.near(x, y, reach)

    def polygons_containing(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, IntArray]:
        """Pairs (point, polygon) whose polygon's bounding box contains the point."""
        if not self.faces.count.size:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        return self._polygons.containing(x, y)

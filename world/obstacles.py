"""Static obstacles: one class per kind, each knowing its own geometry and engine shapes.

Every kind (:class:`Box`, :class:`Circle`, :class:`Polygon`, :class:`Segment`) is a frozen
dataclass of plain numbers with the same methods, so code that meets an obstacle asks it
instead of branching on its kind:

- :meth:`~Obstacle.engine_shapes`: its pymunk shapes on a static body;
- :meth:`~Obstacle.trace`: its drawing outline, as one primitive handed to a :class:`Pen`
  (a disc, a capsule or a convex polygon: renderers, the lidar scene and the controllers'
  arena view are pens);
- :meth:`~Obstacle.bounds`, :meth:`~Obstacle.nearest_point`,
  :meth:`~Obstacle.overlaps_disks`, :meth:`~Obstacle.shifted`;
- :meth:`~Obstacle.inflated`: the outline grown by a clearance, a convex CCW polygon (for
  planners; see :data:`~robotarena.world.obstacle_math.ARC_STEP` for its error).

A new kind is one subclass here (it registers itself for :func:`obstacle_from_dict`) plus
its scenario model in ``scenarios/parts/arena_config.py``. All coordinates in m in the world frame
(origin at the arena's lower-left corner, x right, y up); angles in rad counter-clockwise.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar, Protocol

import numpy as np

from robotarena.world import obstacle_math as om

if TYPE_CHECKING:
    import pymunk

Point = tuple[float, float]
Bounds = tuple[float, float, float, float]
"""(x min, y min, x max, y max), m."""


class Pen(Protocol):
    """What an obstacle's outline is traced with (:meth:`Obstacle.trace`), world frame, m."""

    def disc(self, center: Point, radius: float) -> None:
        """A filled disk."""

    def capsule(self, a: Point, b: Point, radius: float) -> None:
        """The segment ``a``-``b`` thickened by ``radius`` on each side, round ends."""

    def polygon(self, points: list[Point]) -> None:
        """A filled convex polygon, vertices in order."""


class Obstacle(ABC):
    """The interface of every obstacle kind (see the module docstring)."""

    kinds: ClassVar[dict[str, type[Obstacle]]] = {}
    """Kind name (the scenario's ``type``) -> class, filled as subclasses are defined."""
    kind: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        if cls.kind:
            Obstacle.kinds[cls.kind] = cls

    @classmethod
    @abstractmethod
    def from_dict(cls, data: dict[str, object]) -> Obstacle:
        """Build from the scenario mapping (KeyError for a missing field)."""

    @abstractmethod
    def engine_shapes(self, body: pymunk.Body) -> list[pymunk.Shape]:
        """Its pymunk shapes on the static ``body`` (a circle also places the body)."""

    @abstractmethod
    def trace(self, pen: Pen) -> None:
        """Hand its outline to ``pen`` as one primitive."""

    @abstractmethod
    def bounds(self) -> Bounds:
        """Its axis-aligned bounding box, m."""

    @abstractmethod
    def nearest_point(self, p: Point) -> Point:
        """The point of its surface closest to ``p`` (``p`` outside it)."""

    @abstractmethod
    def overlaps_disks(self, x: om.FloatArray, y: om.FloatArray, r: om.FloatArray,
                       tolerance: float) -> om.BoolArray:
        """True where the disk (x, y, r) (arrays (N,), m) overlaps it by more than
        ``tolerance`` m."""

    @abstractmethod
    def shifted(self, dx: float, dy: float) -> Obstacle:
        """The same obstacle moved by (dx, dy), m."""

    @abstractmethod
    def core(self) -> tuple[om.FloatArray, float]:
        """Its *core*: the convex hull of a few points ((K, 2), m, CCW) and the radius (m) it
        is grown by (the planner's view: every kind is a hull grown by a radius)."""

    @abstractmethod
    def inflated(self, clearance: float) -> om.FloatArray:
        """(K, 2) convex CCW polygon holding every point within ``clearance`` m of it (its
        rounded parts circumscribed: at most ``R (1 / cos(ARC_STEP / 2) - 1)`` beyond the
        true grown shape, R the rounding radius)."""


def _pt(value: object) -> Point:
    seq: Sequence[float] = value  # type: ignore[assignment]  # scenario data: two numbers
    return (float(seq[0]), float(seq[1]))


def _num(value: object) -> float:
    return float(value)  # type: ignore[arg-type]  # scenario data: a number


@dataclass(frozen=True)
class _Convex(Obstacle):
    """What a box and a polygon share: a convex outline given by :meth:`vertices`."""

    def vertices(self) -> list[Point]:  # pragma: no cover - each kind defines it
        raise NotImplementedError

    def engine_shapes(self, body: pymunk.Body) -> list[pymunk.Shape]:
        import pymunk

        return [pymunk.Poly(body, self.vertices())]

    def trace(self, pen: Pen) -> None:
        pen.polygon(self.vertices())

    def bounds(self) -> Bounds:
        xs, ys = zip(*self.vertices(), strict=True)
        return (min(xs), min(ys), max(xs), max(ys))

    def nearest_point(self, p: Point) -> Point:
        return om.closest_on_polygon(p, self.vertices())

    def core(self) -> tuple[om.FloatArray, float]:
        return om.convex_hull(np.array(self.vertices(), dtype=np.float64)), 0.0

    def inflated(self, clearance: float) -> om.FloatArray:
        return om.inflated_convex(om.counter_clockwise(self.vertices()), clearance)


@dataclass(frozen=True)
class Box(_Convex):
    """A rectangle of ``size`` (width, height) centred at ``center``, rotated by ``angle``."""

    kind: ClassVar[str] = "box"
    center: Point
    size: Point
    angle: float = 0.0
    type: str = field(default="box", init=False)

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> Box:
        return cls(_pt(data["center"]), _pt(data["size"]), _num(data.get("angle", 0.0)))

    def vertices(self) -> list[Point]:
        """Corners in counter-clockwise order, m."""
        cx, cy = self.center
        hw, hh = self.size[0] / 2, self.size[1] / 2
        c, s = math.cos(self.angle), math.sin(self.angle)
        return [(cx + c * px - s * py, cy + s * px + c * py)
                for px, py in ((-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh))]

    def overlaps_disks(self, x: om.FloatArray, y: om.FloatArray, r: om.FloatArray,
                       tolerance: float) -> om.BoolArray:
        cx, cy = self.center
        c, s = math.cos(self.angle), math.sin(self.angle)
        lx = c * (x - cx) + s * (y - cy)
        ly = -s * (x - cx) + c * (y - cy)
        hx, hy = self.size[0] / 2.0, self.size[1] / 2.0
        qx = np.abs(lx) - hx
        qy = np.abs(ly) - hy
        outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
        inside = np.minimum(np.maximum(qx, qy), 0.0)
        return np.asarray(outside + inside - r < -tolerance)

    def shifted(self, dx: float, dy: float) -> Box:
        return Box((self.center[0] + dx, self.center[1] + dy), self.size, self.angle)


@dataclass(frozen=True)
class Circle(Obstacle):
    """A disc of ``radius`` centred at ``center``."""

    kind: ClassVar[str] = "circle"
    center: Point
    radius: float
    type: str = field(default="circle", init=False)

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> Circle:
        return cls(_pt(data["center"]), _num(data["radius"]))

    def engine_shapes(self, body: pymunk.Body) -> list[pymunk.Shape]:
        import pymunk

        body.position = self.center
        return [pymunk.Circle(body, self.radius)]

    def trace(self, pen: Pen) -> None:
        pen.disc(self.center, self.radius)

    def bounds(self) -> Bounds:
        (cx, cy), r = self.center, self.radius
        return (cx - r, cy - r, cx + r, cy + r)

    def nearest_point(self, p: Point) -> Point:
        return om.toward(self.center, p, self.radius)

    def overlaps_disks(self, x: om.FloatArray, y: om.FloatArray, r: om.FloatArray,
                       tolerance: float) -> om.BoolArray:
        cx, cy = self.center
        gap = np.hypot(x - cx, y - cy) - (r + self.radius)
        return np.asarray(gap < -tolerance)

    def shifted(self, dx: float, dy: float) -> Circle:
        return Circle((self.center[0] + dx, self.center[1] + dy), self.radius)

    def core(self) -> tuple[om.FloatArray, float]:
        return np.array([self.center], dtype=np.float64), float(self.radius)

    def inflated(self, clearance: float) -> om.FloatArray:
        return om.circle_outline(self.center, self.radius + clearance)


@dataclass(frozen=True)
class Polygon(_Convex):
    """A convex polygon (the engine takes the convex hull of ``points``)."""

    kind: ClassVar[str] = "polygon"
    points: tuple[Point, ...]
    type: str = field(default="polygon", init=False)

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> Polygon:
        points: Sequence[object] = data["points"]  # type: ignore[assignment]  # a list
        return cls(tuple(_pt(p) for p in points))

    def vertices(self) -> list[Point]:
        """The points as given, m."""
        return list(self.points)

    def overlaps_disks(self, x: om.FloatArray, y: om.FloatArray, r: om.FloatArray,
                       tolerance: float) -> om.BoolArray:
        pts = list(self.points)
        nearest = np.full(x.shape, np.inf)
        for i in range(len(pts)):
            nearest = np.minimum(nearest, om.segment_distance(x, y, pts[i],
                                                              pts[(i + 1) % len(pts)]))
        return np.asarray(om.inside_convex(x, y, pts) | (nearest - r < -tolerance))

    def shifted(self, dx: float, dy: float) -> Polygon:
        return Polygon(tuple((x + dx, y + dy) for x, y in self.points))


@dataclass(frozen=True)
class Segment(Obstacle):
    """A thick segment from ``a`` to ``b`` with half-thickness ``radius``."""

    kind: ClassVar[str] = "segment"
    a: Point
    b: Point
    radius: float = 0.01
    type: str = field(default="segment", init=False)

    @classmethod
    def from_dict(cls, data: dict[str, object]) -> Segment:
        return cls(_pt(data["a"]), _pt(data["b"]), _num(data.get("radius", 0.01)))

    def engine_shapes(self, body: pymunk.Body) -> list[pymunk.Shape]:
        import pymunk

        return [pymunk.Segment(body, self.a, self.b, self.radius)]

    def trace(self, pen: Pen) -> None:
        pen.capsule(self.a, self.b, self.radius)

    def bounds(self) -> Bounds:
        (ax, ay), (bx, by), r = self.a, self.b, self.radius
        return (min(ax, bx) - r, min(ay, by) - r, max(ax, bx) + r, max(ay, by) + r)

    def nearest_point(self, p: Point) -> Point:
        return om.toward(om.closest_on_segment(p, self.a, self.b), p, self.radius)

    def overlaps_disks(self, x: om.FloatArray, y: om.FloatArray, r: om.FloatArray,
                       tolerance: float) -> om.BoolArray:
        gap = om.segment_distance(x, y, self.a, self.b) - (r + self.radius)
        return np.asarray(gap < -tolerance)

    def shifted(self, dx: float, dy: float) -> Segment:
        return Segment((self.a[0] + dx, self.a[1] + dy), (self.b[0] + dx, self.b[1] + dy),
                       self.radius)

    def core(self) -> tuple[om.FloatArray, float]:
        return np.array([self.a, self.b], dtype=np.float64), float(self.radius)

    def inflated(self, clearance: float) -> om.FloatArray:
        return om.inflated_convex([self.a, self.b], self.radius + clearance)


WALL_THICKNESS = 0.05
"""Half-thickness of the border wall segments, m (they lie just outside the border)."""


def border_walls(size: Point) -> list[Segment]:
    """The four border walls of a ``size`` (width, height) arena, m: thick segments whose
    inner faces lie on the border, counter-clockwise from the lower-left corner."""
    w, h = size
    t = WALL_THICKNESS
    corners = [(-t, -t), (w + t, -t), (w + t, h + t), (-t, h + t)]
    return [Segment(corners[i], corners[(i + 1) % 4], t) for i in range(4)]


def obstacle_from_dict(data: dict[str, object]) -> Obstacle:
    """Build an obstacle from its scenario mapping (``type`` plus geometry fields), as
    ``scenario.yaml`` of a run directory holds it."""
    kind = data.get("type")
    cls = Obstacle.kinds.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise ValueError(f"obstacle type {kind!r} is not one of {', '.join(Obstacle.kinds)}")
    try:
        return cls.from_dict(data)
    except KeyError as exc:
        raise ValueError(f"obstacle of type {kind!r} needs the field {exc.args[0]!r}") from None

"""Static obstacle geometry for the arena (plain data, no engine objects).

All coordinates in m in the world frame (origin at the arena's lower-left
corner, x right, y up); angles in rad counter-clockwise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

Point = tuple[float, float]


@dataclass(frozen=True)
class Box:
    """A rectangle of ``size`` (width, height) centred at ``center``, rotated by ``angle``."""

    center: Point
    size: Point
    angle: float = 0.0
    type: str = field(default="box", init=False)

    def vertices(self) -> list[Point]:
        """Corners in counter-clockwise order, m."""
        cx, cy = self.center
        hw, hh = self.size[0] / 2, self.size[1] / 2
        c, s = math.cos(self.angle), math.sin(self.angle)
        return [(cx + c * px - s * py, cy + s * px + c * py)
                for px, py in ((-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh))]


@dataclass(frozen=True)
class Circle:
    """A disc of ``radius`` centred at ``center``."""

    center: Point
    radius: float
    type: str = field(default="circle", init=False)


@dataclass(frozen=True)
class Polygon:
    """A convex polygon (the engine takes the convex hull of ``points``)."""

    points: tuple[Point, ...]
    type: str = field(default="polygon", init=False)

    def vertices(self) -> list[Point]:
        """The points as given, m."""
        return list(self.points)


@dataclass(frozen=True)
class Segment:
    """A thick segment from ``a`` to ``b`` with half-thickness ``radius``."""

    a: Point
    b: Point
    radius: float = 0.01
    type: str = field(default="segment", init=False)


Obstacle = Box | Circle | Polygon | Segment

WALL_THICKNESS = 0.05
"""Half-thickness of the border wall segments, m (they lie just outside the border)."""


def border_walls(size: Point) -> list[Segment]:
    """The four border walls of a ``size`` (width, height) arena, m: thick segments whose
    inner faces lie on the border, counter-clockwise from the lower-left corner."""
    w, h = size
    t = WALL_THICKNESS
    corners = [(-t, -t), (w + t, -t), (w + t, h + t), (-t, h + t)]
    return [Segment(corners[i], corners[(i + 1) % 4], t) for i in range(4)]


def _pt(value: Sequence[float]) -> Point:
    return (float(value[0]), float(value[1]))


def obstacle_from_dict(data: dict[str, object]) -> Obstacle:
    """Build an obstacle from its scenario mapping (``type`` plus geometry fields)."""
    kind = data.get("type")
    try:
        if kind == "box":
            return Box(_pt(data["center"]), _pt(data["size"]),  # type: ignore[arg-type]
                       float(data.get("angle", 0.0)))  # type: ignore[arg-type]
        if kind == "circle":
            return Circle(_pt(data["center"]), float(data["radius"]))  # type: ignore[arg-type]
        if kind == "polygon":
            return Polygon(tuple(_pt(p) for p in data["points"]))  # type: ignore[attr-defined]
        if kind == "segment":
            return Segment(_pt(data["a"]), _pt(data["b"]),  # type: ignore[arg-type]
                           float(data.get("radius", 0.01)))  # type: ignore[arg-type]
    except KeyError as exc:
        raise ValueError(f"obstacle of type {kind!r} needs the field {exc.args[0]!r}") from None
    raise ValueError(f"obstacle type {kind!r} is not one of box, circle, polygon, segment")

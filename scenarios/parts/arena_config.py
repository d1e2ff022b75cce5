"""The ``arena`` section: the walled rectangle and its static obstacles (m, rad, world frame).

World frame: x right, y up, origin at the arena's lower-left corner, angles CCW from +x.
:mod:`robotarena.scenarios.parts.components` re-exports every model here.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, PrivateAttr, model_validator

from robotarena.scenarios import limits
from robotarena.scenarios.parts.fields import (
    NonNegative,
    Number,
    Point,
    Positive,
    Size,
    StrictModel,
    described,
)
from robotarena.scenarios.parts.shapes import convex_polygon_problem
from robotarena.world import obstacles as world


class BoxObstacle(StrictModel):
    """A rectangle centred at ``center``, ``size`` (width, height), m; turned ``angle`` rad."""

    type: Literal["box"] = described("Obstacle kind: a rectangle")
    center: Point = described("Centre (x, y), world frame", "m")
    size: Size = described("Width and height before turning", "m")
    angle: Number = described("Turn about the centre, counter-clockwise", "rad", 0.0)

    def build(self) -> world.Box:
        """The world's obstacle (:class:`robotarena.world.obstacles.Box`)."""
        return world.Box(self.center, self.size, self.angle)


class CircleObstacle(StrictModel):
    """A disk of ``radius`` (m) centred at ``center`` (m)."""

    type: Literal["circle"] = described("Obstacle kind: a disk")
    center: Point = described("Centre (x, y), world frame", "m")
    radius: Positive = described("Disk radius", "m")

    def build(self) -> world.Circle:
        """The world's obstacle (:class:`robotarena.world.obstacles.Circle`)."""
        return world.Circle(self.center, self.radius)


class PolygonObstacle(StrictModel):
    """A convex polygon, vertices in world coordinates (m), either orientation, each once."""

    type: Literal["polygon"] = described("Obstacle kind: a convex polygon")
    points: Annotated[list[Point], Field(min_length=3, max_length=limits.MAX_POLYGON_POINTS)] = (
        described("Vertices (x, y) in order, world frame, each once", "m"))

    @model_validator(mode="after")
    def _convex(self) -> PolygonObstacle:
        problem = convex_polygon_problem(self.points)
        if problem:
            raise ValueError(problem)
        return self

    def build(self) -> world.Polygon:
        """The world's obstacle (:class:`robotarena.world.obstacles.Polygon`)."""
        return world.Polygon(tuple(self.points))


class SegmentObstacle(StrictModel):
    """A wall segment from ``a`` to ``b`` (m), thickened by ``radius`` (m) on each side."""

    type: Literal["segment"] = described("Obstacle kind: a thick wall segment")
    a: Point = described("First end point (x, y), world frame", "m")
    b: Point = described("Second end point (x, y), world frame", "m")
    radius: NonNegative = described("Half the wall's thickness", "m", 0.01)

    @model_validator(mode="after")
    def _not_degenerate(self) -> SegmentObstacle:
        if self.a == self.b:
            raise ValueError(f"segment end points a and b must differ, both are {list(self.a)}")
        return self

    def build(self) -> world.Segment:
        """The world's obstacle (:class:`robotarena.world.obstacles.Segment`)."""
        return world.Segment(self.a, self.b, self.radius)


Obstacle = Annotated[
    BoxObstacle | CircleObstacle | PolygonObstacle | SegmentObstacle, Field(discriminator="type")
]


class ArenaConfig(StrictModel):
    """The walled rectangle [0, w] x [0, h] (m) and its static obstacles."""

    size: Size = described("Width w (along x) and height h (along y) of the walled arena", "m")
    obstacles: Annotated[list[Obstacle], Field(max_length=limits.MAX_OBSTACLES)] = described(
        "Static obstacles inside the arena", "", default_factory=list)
    _shapes: tuple[world.Obstacle, ...] | None = PrivateAttr(default=None)

    def shapes(self) -> tuple[world.Obstacle, ...]:
        """The obstacles as the world's objects (:mod:`robotarena.world.obstacles`), scenario
        order; built on first use and kept (the model is frozen)."""
        if self._shapes is None:
            self._shapes = tuple(o.build() for o in self.obstacles)
        return self._shapes

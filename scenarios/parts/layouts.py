"""Where a group's robots start (``layout``) and where they go (``goals``): the pydantic
models of a group entry's placement, re-exported by :mod:`~robotarena.scenarios.parts.components`.

Coordinates in m in the world frame (x right, y up, origin at the arena's lower-left
corner); angles in rad counter-clockwise from +x.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from robotarena.scenarios.parts.fields import (
    Number,
    Point,
    Positive,
    Region,
    StrictModel,
    described,
)


def _check_region(region: Region, what: str) -> None:
    (x0, y0), (x1, y1) = region
    if not (x1 > x0 and y1 > y0):
        raise ValueError(
            f"{what} [[x0, y0], [x1, y1]] needs x1 > x0 and y1 > y0, "
            f"got {[list(p) for p in region]}"
        )


class GridLayout(StrictModel):
    """Robots on the centres of a grid filling ``region`` [[x0, y0], [x1, y1]] (m).

    The grid shape makes the cells as square as possible; cells fill row by row from the
    lower-left. ``heading`` (rad): null faces each robot toward its goal.
    """

    type: Literal["grid"] = described("Layout kind: a grid of cells")
    region: Region = described("The rectangle [[x0, y0], [x1, y1]] the grid fills", "m")
    heading: Number | None = described(
        "Start heading of every robot, from +x counter-clockwise (null: toward its goal)",
        "rad", None)

    @model_validator(mode="after")
    def _region(self) -> GridLayout:
        _check_region(self.region, "region")
        return self


class CircleLayout(StrictModel):
    """Robots evenly on a circle, the first at ``start_angle`` (rad), heading toward the centre."""

    type: Literal["circle"] = described("Layout kind: evenly on a circle")
    center: Point = described("Circle centre (x, y), world frame", "m")
    radius: Positive = described("Circle radius", "m")
    start_angle: Number = described(
        "Polar angle of the first robot about the centre, from +x counter-clockwise", "rad", 0.0)


Layout = Annotated[GridLayout | CircleLayout, Field(discriminator="type")]


class AntipodalGoals(StrictModel):
    """Goal = start reflected through the layout centre (circle centre or grid region centre).

    ``via_angle`` (rad), when non-zero, adds a first waypoint: the start rotated about the
    centre by that angle, so the robots go round a central obstacle instead of through it.
    """

    type: Literal["antipodal"] = described("Goals kind: the start reflected through the centre")
    via_angle: Number = described(
        "Rotation about the centre of an extra first waypoint (0: none)", "rad", 0.0)


class MirrorGoals(StrictModel):
    """Goal = start mirrored across the arena centre: ``x`` flips x, ``y`` flips y, or ``both``."""

    type: Literal["mirror"] = described("Goals kind: the start mirrored across the arena centre")
    axis: Literal["x", "y", "both"] = described("Which coordinates flip: x, y or both")


class RandomGoals(StrictModel):
    """Goals drawn uniformly in ``region`` from the scenario's seed, kept a diameter apart."""

    type: Literal["random"] = described("Goals kind: drawn at random from the seed")
    region: Region = described("The rectangle [[x0, y0], [x1, y1]] goals are drawn in", "m")

    @model_validator(mode="after")
    def _region(self) -> RandomGoals:
        _check_region(self.region, "region")
        return self


class OffsetGoals(StrictModel):
    """Goal = start + ``offset`` (m): the group moves as a block and keeps its order."""

    type: Literal["offset"] = described("Goals kind: the start moved by offset")
    offset: Point = described("Displacement (dx, dy) from start to goal, world frame", "m")


Goals = Annotated[
    AntipodalGoals | MirrorGoals | RandomGoals | OffsetGoals, Field(discriminator="type")
]

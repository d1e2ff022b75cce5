"""Polygon obstacles: convex and simple (once around), or a message saying which rule fails."""

from __future__ import annotations

import math

import pytest

from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.parts.shapes import convex_polygon_problem


def _star(points: int, step: int) -> list[tuple[float, float]]:
    """Vertices k * step of a regular ``points``-gon around (2, 2), radius 1."""
    return [(2 + math.cos(2 * math.pi * k * step / points),
             2 + math.sin(2 * math.pi * k * step / points)) for k in range(points)]


@pytest.mark.parametrize("points", [
    [(1, 1), (3, 1), (3, 3), (1, 3)],
    [(1, 3), (3, 3), (3, 1), (1, 1)],            # clockwise
    [(1, 1), (2, 1), (3, 1), (3, 3), (1, 3)],    # a collinear vertex on an edge
    _star(5, 1),
])
def test_simple_convex_polygons_pass(points: list[tuple[float, float]]) -> None:
    assert convex_polygon_problem(points) is None


@pytest.mark.parametrize(("points", "words"), [
    (_star(5, 2), "winds 2 times"),                                    # a pentagram
    ([(1, 1), (3, 1), (2, 3)] * 2, "winds 2 times"),                   # a triangle twice
    (_star(7, 3), "winds 3 times"),
    ([(1, 1), (3, 1), (2, 1.5), (3, 3), (1, 3)], "must be convex"),
    ([(1, 1), (2, 2), (3, 3)], "no area"),
    ([(1, 1), (3, 1), (2, 1), (2, 3)], "turn back on themselves"),
])
def test_stars_and_repeated_outlines_are_rejected(points: list[tuple[float, float]],
                                                  words: str) -> None:
    problem = convex_polygon_problem(points)
    assert problem is not None and words in problem


def test_a_pentagram_obstacle_is_a_scenario_error() -> None:
    data = {"name": "star", "arena": {"size": [4.0, 4.0], "obstacles": [
        {"type": "polygon", "points": [list(p) for p in _star(5, 2)]}]},
        "robots": [{"name": "a", "start": [0.5, 0.5, 0.0]}]}
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    assert str(info.value).startswith("<scenario>: arena.obstacles[0]: polygon outline winds 2")

"""The obstacle kinds: each one's bounds, nearest point, disk overlap and inflated outline.

The inflated outline is checked against the exact grown shape: it must hold every point
within ``clearance`` of the obstacle (sampled on the true boundary of the grown shape) and
reach no farther than the documented error bound, and be convex and counter-clockwise.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.world.obstacle_math import ARC_STEP
from robotarena.world.obstacles import (
    Box,
    Circle,
    Obstacle,
    Polygon,
    Segment,
    border_walls,
    obstacle_from_dict,
)

KINDS: list[Obstacle] = [
    Box((1.0, 2.0), (2.0, 0.5), 0.3),
    Circle((-1.0, 0.5), 0.4),
    Polygon(((0.0, 0.0), (0.0, 1.0), (1.0, 1.5), (1.5, 0.0))),  # clockwise as given
    Segment((0.0, 0.0), (2.0, 1.0), 0.1),
]


def _distance(obstacle: Obstacle, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance (m) of points from the obstacle, 0 inside: the smallest disk radius that
    overlaps it, found by bisection on ``overlaps_disks`` (independent of ``inflated``)."""
    lo, hi = np.zeros(x.shape), np.full(x.shape, 100.0)
    for _ in range(60):
        mid = (lo + hi) / 2
        hit = obstacle.overlaps_disks(x, y, mid, 0.0)
        hi = np.where(hit, mid, hi)
        lo = np.where(hit, lo, mid)
    return hi


def _signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _inside(poly: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    a, b = poly, np.roll(poly, -1, axis=0)
    cross = ((b[:, 0] - a[:, 0])[None] * (y[:, None] - a[:, 1][None])
             - (b[:, 1] - a[:, 1])[None] * (x[:, None] - a[:, 0][None]))
    return np.all(cross >= -1e-12, axis=1)


@pytest.mark.parametrize("obstacle", KINDS, ids=lambda o: o.kind)
@pytest.mark.parametrize("clearance", [0.05, 0.3])
def test_inflated_is_a_convex_ccw_polygon_holding_the_grown_shape(
        obstacle: Obstacle, clearance: float) -> None:
    poly = obstacle.inflated(clearance)
    assert poly.ndim == 2 and poly.shape[1] == 2 and poly.shape[0] >= 3
    assert _signed_area(poly) > 0
    edges = np.roll(poly, -1, axis=0) - poly
    turns = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    assert (turns > -1e-12).all()  # convex: every turn left
    # points at exactly `clearance` from the obstacle lie inside the outline
    rng = np.random.default_rng(0)
    x0, y0, x1, y1 = obstacle.bounds()
    px = rng.uniform(x0 - 1, x1 + 1, 4000)
    py = rng.uniform(y0 - 1, y1 + 1, 4000)
    d = _distance(obstacle, px, py)
    near = d <= clearance - 1e-9
    assert _inside(poly, px[near], py[near]).all()
    # and the outline's vertices reach past the grown shape by at most the bound
    rounding = clearance + getattr(obstacle, "radius", 0.0)
    bound = rounding * (1 / math.cos(ARC_STEP / 2) - 1)
    excess = _distance(obstacle, poly[:, 0], poly[:, 1]) - clearance
    assert excess.max() <= bound + 1e-9
    assert excess.max() > 0.5 * bound  # the corners are circumscribed, not inscribed


def test_a_circle_outline_has_32_vertices_on_the_circumscribed_circle() -> None:
    poly = Circle((1.0, 1.0), 0.5).inflated(0.5)
    assert poly.shape == (32, 2)
    np.testing.assert_allclose(np.hypot(poly[:, 0] - 1, poly[:, 1] - 1),
                               1.0 / math.cos(math.pi / 32))


def test_no_clearance_gives_the_vertices_counter_clockwise() -> None:
    poly = KINDS[2].inflated(0.0)
    assert [tuple(p) for p in poly] == [(1.5, 0.0), (1.0, 1.5), (0.0, 1.0), (0.0, 0.0)]


@pytest.mark.parametrize("obstacle", KINDS, ids=lambda o: o.kind)
def test_bounds_hold_the_shape_tightly(obstacle: Obstacle) -> None:
    x0, y0, x1, y1 = obstacle.bounds()
    edge = obstacle.inflated(1e-9)
    assert edge[:, 0].min() == pytest.approx(x0, abs=3e-3)
    assert edge[:, 0].max() == pytest.approx(x1, abs=3e-3)
    assert edge[:, 1].min() == pytest.approx(y0, abs=3e-3)
    assert edge[:, 1].max() == pytest.approx(y1, abs=3e-3)


@pytest.mark.parametrize("obstacle", KINDS, ids=lambda o: o.kind)
def test_the_nearest_point_is_on_the_surface_and_nearest(obstacle: Obstacle) -> None:
    p = (4.0, -3.0)
    q = obstacle.nearest_point(p)
    d = _distance(obstacle, np.array([p[0]]), np.array([p[1]]))[0]
    assert math.hypot(q[0] - p[0], q[1] - p[1]) == pytest.approx(d, abs=1e-9)
    assert _distance(obstacle, np.array([q[0]]), np.array([q[1]]))[0] < 1e-9


@pytest.mark.parametrize("obstacle", KINDS, ids=lambda o: o.kind)
def test_shifted_moves_everything(obstacle: Obstacle) -> None:
    moved = obstacle.shifted(2.0, -1.0)
    assert type(moved) is type(obstacle)
    np.testing.assert_allclose(moved.bounds(), np.add(obstacle.bounds(), (2, -1, 2, -1)))


def test_from_dict_knows_every_kind_and_names_them() -> None:
    for obstacle in KINDS:
        data = {k: v for k, v in vars(obstacle).items() if k != "type"}
        assert obstacle_from_dict({"type": obstacle.kind, **data}) == obstacle
    with pytest.raises(ValueError, match="is not one of box, circle, polygon, segment"):
        obstacle_from_dict({"type": "star"})
    with pytest.raises(ValueError, match="needs the field 'radius'"):
        obstacle_from_dict({"type": "circle", "center": [0, 0]})


def test_border_walls_enclose_the_arena() -> None:
    walls = border_walls((4.0, 2.0))
    assert [w.kind for w in walls] == ["segment"] * 4
    x0 = min(w.bounds()[0] for w in walls)
    assert x0 == pytest.approx(-0.1)

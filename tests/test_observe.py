"""Observations from the world: the arena's obstacle surfaces as a controller sees them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.control.contract import obstacle_code


def test_nearest_surface_matches_brute_force_over_sampled_boundaries() -> None:
    """Box (turned), circle and thick segment: outside them, the distance is the minimum
    over points sampled densely on the box's sides and the exact circle/segment distances
    (and the walls), to the sampling resolution; the point returned is that far away."""
    from robotarena.scenarios.run.observe import arena_info
    from robotarena.world import Box, Circle, Segment

    box = Box((2.0, 2.0), (1.0, 0.5), 0.3)
    info = arena_info((5.0, 4.0), [box, Circle((4.0, 1.0), 0.4),
                                   Segment((1.0, 3.5), (3.0, 3.0), 0.05)])
    corners = np.array(box.vertices())
    s = np.linspace(0, 1, 4000)[:, None]
    sides = np.concatenate([(1 - s) * corners[i] + s * corners[(i + 1) % 4] for i in range(4)])
    a, b = np.array([1.0, 3.5]), np.array([3.0, 3.0])
    rng = np.random.default_rng(1)
    checked = 0
    for x, y in zip(rng.uniform(0.05, 4.95, 400), rng.uniform(0.05, 3.95, 400), strict=True):
        p = np.array([x, y])
        local = np.array([[np.cos(0.3), np.sin(0.3)], [-np.sin(0.3), np.cos(0.3)]]) @ (p - 2.0)
        if abs(local[0]) <= 0.5 and abs(local[1]) <= 0.25:
            continue  # inside the box
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
        candidates = {
            -1: min(x, 5.0 - x, y, 4.0 - y),
            obstacle_code(0): float(np.hypot(*(sides - p).T).min()),
            obstacle_code(1): math.hypot(x - 4.0, y - 1.0) - 0.4,
            obstacle_code(2): float(np.hypot(*(p - (a + t * (b - a))))) - 0.05,
        }
        if min(candidates.values()) < 0:
            continue  # inside the circle or the segment
        want_code = min(candidates, key=lambda c: candidates[c])
        px, py, dist, code = info.nearest_surface([x], [y])
        assert dist[0] == pytest.approx(candidates[want_code], abs=2e-3)
        assert int(code[0]) == want_code or dist[0] == pytest.approx(
            sorted(candidates.values())[1], abs=2e-3)
        assert math.hypot(px[0] - x, py[0] - y) == pytest.approx(dist[0], abs=1e-9)
        checked += 1
    assert checked > 300


def test_nearest_surface_is_negative_inside_a_circle() -> None:
    from robotarena.scenarios.run.observe import arena_info
    from robotarena.world import Circle

    info = arena_info((4.0, 4.0), [Circle((2.0, 2.0), 0.5)])
    px, py, dist, code = info.nearest_surface([2.2, 2.0], [2.0, 2.0], walls=False)
    assert dist.tolist() == pytest.approx([-0.3, -0.5])
    assert px.tolist() == pytest.approx([2.5, 2.5]) and code.tolist() == [-2, -2]

"""Plane geometry the scenario format checks on its own: polygons given as vertex lists (m)."""

from __future__ import annotations

import math
from collections.abc import Sequence


def convex_polygon_problem(pts: Sequence[tuple[float, float]]) -> str | None:
    """Why ``pts`` is not a simple convex polygon (its outline once around), or None.

    Convex: every turn goes the same way. Simple: the turns add up to one full turn, so a
    pentagram or an outline walked twice (whose turns also all go one way) is rejected;
    the engine would use their convex hull while the start checks used the star's edges.
    """
    n = len(pts)
    signs = set()
    area2 = 0.0
    turning = 0.0
    reversal: int | None = None
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = pts[i], pts[(i + 1) % n], pts[(i + 2) % n]
        ux, uy, vx, vy = bx - ax, by - ay, cx - bx, cy - by
        cross = ux * vy - uy * vx
        dot = ux * vx + uy * vy
        if cross != 0.0:
            signs.add(cross > 0)
        elif dot < 0.0 and reversal is None:
            reversal = (i + 1) % n
        turning += math.atan2(cross, dot)
        area2 += ax * by - bx * ay
    if abs(area2) <= 1e-12:
        return "polygon points enclose no area; give at least 3 non-collinear points"
    if reversal is not None:
        return (f"polygon edges at point {reversal} {list(pts[reversal])} turn back on "
                "themselves; list the corners once, in order around the polygon")
    if len(signs) > 1:
        return ("polygon must be convex (the engine uses the convex hull); "
                "split a concave shape into several convex polygons")
    turns = round(abs(turning) / (2.0 * math.pi))
    if turns != 1:
        return (f"polygon outline winds {turns} times around its centre (a star or a "
                "repeated outline); list each corner once, in order around the polygon")
    return None

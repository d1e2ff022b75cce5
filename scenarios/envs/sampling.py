"""Collision-free starts and goals drawn in an arena's free space (``randomize=True``).

A point is free for a robot of radius ``r`` when the disc of radius ``r + clearance``
around it lies inside the arena and overlaps no obstacle (the obstacles inflated by that
radius) and no disc already placed (other robots' starts, or other goals). Draws are
rejection sampling from the caller's ``numpy.random.Generator``, in batches, so the same
generator state gives the same points. Units m, world frame (origin at the arena's
lower-left corner).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import FloatArray
from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment

BATCH = 64
"""Candidate points drawn at once."""
MAX_DRAWS = 200
"""Batches tried for one point before giving up (ValueError: the arena is too full)."""


def _segment_distance(px: FloatArray, py: FloatArray, a: tuple[float, float],
                      b: tuple[float, float]) -> FloatArray:
    ex, ey = b[0] - a[0], b[1] - a[1]
    length2 = ex * ex + ey * ey
    s = ((px - a[0]) * ex + (py - a[1]) * ey) / (length2 if length2 > 0 else 1.0)
    s = np.clip(s, 0.0, 1.0)
    return np.hypot(px - (a[0] + s * ex), py - (a[1] + s * ey))


def _inside_convex(px: FloatArray, py: FloatArray, vertices: Sequence[tuple[float, float]]
                   ) -> NDArray[np.bool_]:
    """Points inside a convex polygon given in either winding order."""
    signs = []
    n = len(vertices)
    for i in range(n):
        ax, ay = vertices[i]
        bx, by = vertices[(i + 1) % n]
        signs.append((bx - ax) * (py - ay) - (by - ay) * (px - ax))
    cross = np.stack(signs)
    return np.all(cross >= 0, axis=0) | np.all(cross <= 0, axis=0)


def obstacle_clearance(px: FloatArray, py: FloatArray, obstacle: Obstacle) -> FloatArray:
    """Distance (m) from each point to the obstacle's surface, negative inside it."""
    if isinstance(obstacle, Circle):
        return np.hypot(px - obstacle.center[0], py - obstacle.center[1]) - obstacle.radius
    if isinstance(obstacle, Segment):
        return _segment_distance(px, py, obstacle.a, obstacle.b) - obstacle.radius
    if isinstance(obstacle, Box | Polygon):
        vertices = obstacle.vertices()
        n = len(vertices)
        dist = np.min([_segment_distance(px, py, vertices[i], vertices[(i + 1) % n])
                       for i in range(n)], axis=0)
        return np.where(_inside_convex(px, py, vertices), -dist, dist)
    raise TypeError(f"unknown obstacle {obstacle!r}")


def free_mask(px: FloatArray, py: FloatArray, radius: float, size: tuple[float, float],
              obstacles: Sequence[Obstacle], taken: FloatArray, taken_radius: FloatArray,
              clearance: float) -> NDArray[np.bool_]:
    """Which candidate centres ``px``, ``py`` (W, B) leave a disc of ``radius +
    clearance`` free of the walls, the obstacles and, row by row, the discs ``taken``
    (W, K, 2) of radii ``taken_radius`` (K,)."""
    reach = radius + clearance
    ok = (px >= reach) & (px <= size[0] - reach) & (py >= reach) & (py <= size[1] - reach)
    for obstacle in obstacles:
        ok &= obstacle_clearance(px, py, obstacle) >= reach
    if taken.shape[1]:
        gap = np.hypot(px[..., None] - taken[:, None, :, 0], py[..., None] - taken[:, None, :, 1])
        ok &= np.all(gap >= reach + taken_radius, axis=2)
    return ok


def sample_points(rngs: Sequence[np.random.Generator], radius: float,
                  size: tuple[float, float], obstacles: Sequence[Obstacle], taken: FloatArray,
                  taken_radius: FloatArray, clearance: float,
                  away_from: FloatArray | None = None, min_distance: float = 0.0
                  ) -> FloatArray:
    """One free centre (m) per generator (W, 2), each drawn uniformly over the free space
    from its own generator, free of its row of ``taken`` (W, K, 2); with ``away_from``
    (W, 2), at least ``min_distance`` m from that row's point. Every generator makes the
    same calls as when drawn alone, so the points do not depend on the others. ValueError
    when one finds none."""
    count = len(rngs)
    out = np.zeros((count, 2))
    todo = np.arange(count)
    for _ in range(MAX_DRAWS):
        # each generator draws its xs, then its ys, as alone (the others are not its own)
        px = np.stack([rngs[w].uniform(0.0, size[0], BATCH) for w in todo.tolist()])
        py = np.stack([rngs[w].uniform(0.0, size[1], BATCH) for w in todo.tolist()])
        ok = free_mask(px, py, radius, size, obstacles, taken[todo], taken_radius, clearance)
        if away_from is not None:
            near = away_from[todo]
            ok &= np.hypot(px - near[:, :1], py - near[:, 1:]) >= min_distance
        found = ok.any(axis=1)
        first = ok.argmax(axis=1)
        rows = np.flatnonzero(found)
        out[todo[rows], 0] = px[rows, first[rows]]
        out[todo[rows], 1] = py[rows, first[rows]]
        todo = todo[~found]
        if not todo.size:
            return out
    raise ValueError(f"randomize: found no free place for a robot of radius {radius:g} m "
                     f"in {MAX_DRAWS * BATCH} draws (arena {size[0]:g} x {size[1]:g} m, "
                     f"{len(obstacles)} obstacles); the arena is too full")


def sample_starts_goals(rngs: Sequence[np.random.Generator], agents: Sequence[int],
                        radius: FloatArray, fixed: FloatArray, size: tuple[float, float],
                        obstacles: Sequence[Obstacle], clearance: float,
                        min_distance: float) -> tuple[FloatArray, FloatArray]:
    """Starts (W, A, 3: x, y, heading in [-pi, pi)) and goals (W, A, 2) for the robots
    ``agents`` (indices into ``radius``), in that order, one set per generator (as each
    would draw alone): every start free of the walls, the obstacles, the other robots'
    starts ``fixed`` (N, 2; the agents' own rows are ignored) and the starts drawn before
    it; every goal free of the walls, the obstacles and the goals drawn before it, and at
    least ``min_distance`` m from its start."""
    count = len(rngs)
    chosen = set(agents)
    others = [i for i in range(radius.shape[0]) if i not in chosen]
    taken = np.broadcast_to(fixed[others].reshape(1, -1, 2), (count, len(others), 2))
    taken_r = radius[others]
    starts = np.zeros((count, len(agents), 3))
    goals = np.zeros((count, len(agents), 2))
    goal_taken = np.zeros((count, 0, 2))
    goal_r = np.zeros(0)
    for k, i in enumerate(agents):
        r = float(radius[i])
        start = sample_points(rngs, r, size, obstacles, taken, taken_r, clearance)
        heading = np.array([float(rng.uniform(-math.pi, math.pi)) for rng in rngs])
        starts[:, k, :2], starts[:, k, 2] = start, heading
        taken = np.concatenate((taken, start[:, None, :]), axis=1)
        taken_r = np.append(taken_r, r)
        goal = sample_points(rngs, r, size, obstacles, goal_taken, goal_r, clearance, start,
                             min_distance)
        goals[:, k] = goal
        goal_taken = np.concatenate((goal_taken, goal[:, None, :]), axis=1)
        goal_r = np.append(goal_r, r)
    return starts, goals

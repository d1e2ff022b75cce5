"""Expanding a robot group into named robots with start poses and paths, deterministically.

Positions in m, headings in rad (world frame, CCW from +x). Randomness only from the
``numpy.random.Generator`` passed in (the scenario's seed), never a global RNG.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotarena.scenarios.parts.components import (
    AntipodalGoals,
    CircleLayout,
    GridLayout,
    GroupEntry,
    MirrorGoals,
    OffsetGoals,
    RandomGoals,
    Region,
)
from robotarena.world.render.style import DEFAULT_PALETTE

PALETTE = DEFAULT_PALETTE
"""Colours given in order to robots that set none (robot i gets PALETTE[i % len]); the
renderer's own default palette, so a run and its frames agree."""

RANDOM_GOAL_ATTEMPTS = 200
"""Candidate draws per robot when looking for a random goal clear of the others."""


@dataclass(frozen=True)
class Member:
    """One robot of an expanded group."""

    name: str
    start: tuple[float, float, float]
    path: list[tuple[float, float]]


def palette_color(index: int) -> str:
    """The automatic colour of the robot at position ``index`` in scenario order."""
    return PALETTE[index % len(PALETTE)]


def member_names(prefix: str, count: int) -> list[str]:
    """``<prefix>_000`` ... zero-padded to 3 digits, wider when count exceeds 1000."""
    width = max(3, len(str(count - 1)))
    return [f"{prefix}_{i:0{width}d}" for i in range(count)]


def grid_shape(count: int, width: float, height: float) -> tuple[int, int]:
    """(rows, cols) for ``count`` cells in a width x height region, cells as square as possible.

    Ties go to the fewest empty cells, then to fewer columns. A square region gives
    about sqrt(count) x sqrt(count).

    >>> grid_shape(9, 1.0, 1.0)
    (3, 3)
    >>> grid_shape(4, 1.6, 0.2)
    (1, 4)
    """
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")

    def score(cols: int) -> tuple[float, int, int]:
        rows = math.ceil(count / cols)
        cell_w, cell_h = width / cols, height / rows
        return (max(cell_w / cell_h, cell_h / cell_w), rows * cols - count, cols)

    cols = min(range(1, count + 1), key=score)
    return math.ceil(count / cols), cols


def grid_positions(region: Region, count: int) -> np.ndarray:
    """Cell centres (count, 2) of the grid filling ``region``, row by row from the lower-left."""
    (x0, y0), (x1, y1) = region
    rows, cols = grid_shape(count, x1 - x0, y1 - y0)
    cw, ch = (x1 - x0) / cols, (y1 - y0) / rows
    idx = np.arange(count)
    return np.column_stack([x0 + (idx % cols + 0.5) * cw, y0 + (idx // cols + 0.5) * ch])


def circle_positions(layout: CircleLayout, count: int) -> np.ndarray:
    """Evenly spaced points (count, 2) on the layout circle, the first at ``start_angle``."""
    angles = layout.start_angle + 2.0 * math.pi * np.arange(count) / count
    cx, cy = layout.center
    return np.column_stack(
        [cx + layout.radius * np.cos(angles), cy + layout.radius * np.sin(angles)]
    )


def layout_center(group: GroupEntry) -> tuple[float, float]:
    """Centre of the layout: the circle centre or the grid region centre (m)."""
    layout = group.layout
    if isinstance(layout, CircleLayout):
        return layout.center
    (x0, y0), (x1, y1) = layout.region
    return (0.5 * (x0 + x1), 0.5 * (y0 + y1))


def _random_goals(
    goals: RandomGoals, count: int, spacing: float, rng: np.random.Generator
) -> np.ndarray:
    (x0, y0), (x1, y1) = goals.region
    chosen: list[np.ndarray] = []
    for _ in range(count):
        for _attempt in range(RANDOM_GOAL_ATTEMPTS):
            candidate = rng.uniform((x0, y0), (x1, y1))
            if not chosen or np.min(np.hypot(*(np.asarray(chosen) - candidate).T)) >= spacing:
                break
        else:
            raise ValueError(
                f"goals.region {[list(p) for p in goals.region]} is too small for {count} "
                f"random goals at least {spacing:g} m apart; enlarge it or lower count"
            )
        chosen.append(candidate)
    return np.asarray(chosen)


def group_goals(
    group: GroupEntry,
    starts: np.ndarray,
    arena_size: tuple[float, float],
    radius: float,
    rng: np.random.Generator,
) -> list[list[tuple[float, float]]]:
    """Paths (one list of waypoints per robot) that the group's ``goals`` give."""
    goals = group.goals
    count = len(starts)
    if goals is None:
        return [[] for _ in range(count)]
    via: np.ndarray | None = None
    if isinstance(goals, AntipodalGoals):
        centre = np.asarray(layout_center(group))
        ends = 2.0 * centre - starts
        if goals.via_angle != 0.0:
            c, s = math.cos(goals.via_angle), math.sin(goals.via_angle)
            rel = starts - centre
            via = centre + np.column_stack(
                [c * rel[:, 0] - s * rel[:, 1], s * rel[:, 0] + c * rel[:, 1]]
            )
    elif isinstance(goals, MirrorGoals):
        ends = starts.copy()
        if goals.axis in ("x", "both"):
            ends[:, 0] = arena_size[0] - starts[:, 0]
        if goals.axis in ("y", "both"):
            ends[:, 1] = arena_size[1] - starts[:, 1]
    elif isinstance(goals, RandomGoals):
        ends = _random_goals(goals, count, 2.0 * radius, rng)
    elif isinstance(goals, OffsetGoals):
        ends = starts + np.asarray(goals.offset)
    else:  # pragma: no cover - the discriminated union admits only the types above
        raise TypeError(f"unknown goals type {type(goals).__name__}")
    paths = []
    for i in range(count):
        path = [] if via is None else [(float(via[i, 0]), float(via[i, 1]))]
        path.append((float(ends[i, 0]), float(ends[i, 1])))
        paths.append(path)
    return paths


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def expand_group(
    group: GroupEntry,
    arena_size: tuple[float, float],
    radius: float,
    rng: np.random.Generator,
) -> list[Member]:
    """The group's robots in order: names, start poses and paths.

    ``radius`` (m) is the members' radius (used to space random goals). Grid members face
    their first waypoint unless the layout sets ``heading``; circle members face the centre.
    """
    layout = group.layout
    if isinstance(layout, GridLayout):
        starts = grid_positions(layout.region, group.count)
    else:
        starts = circle_positions(layout, group.count)
    paths = group_goals(group, starts, arena_size, radius, rng)
    centre = layout_center(group)
    members = []
    names = member_names(group.group, group.count)
    for name, (x, y), path in zip(names, starts, paths, strict=True):
        if isinstance(layout, CircleLayout):
            heading = math.atan2(centre[1] - y, centre[0] - x)
        elif layout.heading is not None:
            members.append(Member(name, (float(x), float(y), layout.heading), path))
            continue
        elif path and (path[0][0] != x or path[0][1] != y):
            heading = math.atan2(path[0][1] - y, path[0][0] - x)
        else:
            heading = 0.0
        members.append(Member(name, (float(x), float(y), _wrap(float(heading))), path))
    return members

"""What an agent observes: one flat float32 vector per agent, in its own frame.

Layout (``ObservationLayout``), every part in the agent's frame (x forward along its
heading, y to its left), SI units:

====================  =====  ==========================================================
part                  size   meaning
====================  =====  ==========================================================
goal                  2      the goal's position relative to the robot, m
speed                 2      the robot's heading speed v (m/s) and turn rate w (rad/s)
neighbours            5 k    per neighbour, nearest first: present (1, or 0 for padding),
                             relative position (m), relative velocity (m/s)
lidar                 R      the latest lidar ranges (m), when the agents carry a lidar
====================  =====  ==========================================================

``k`` is ``neighbours`` (default: the robots' ``sensors.neighbours.k`` when set, else up
to 4, never more than the other robots there are); neighbours farther than their
``sensors.neighbours.range`` (inf when not set) are padding; neighbours at the same distance
(to :data:`TIE` m) come in the order of the scenario's robots.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import FloatArray

DEFAULT_NEIGHBOURS = 4
TIE = 1e-9
"""Neighbours whose distances round to the same multiple of TIE m are ordered by index."""
NEIGHBOUR_WIDTH = 5


@dataclass(frozen=True)
class ObservationLayout:
    """Sizes and bounds of the observation vector (see the module docstring)."""

    neighbours: int
    rays: int
    reach: float
    """Largest relative distance, m (the arena's diagonal plus 1 m)."""
    lidar_range: float
    neighbour_range: float

    @property
    def size(self) -> int:
        """Length of one agent's vector."""
        return 4 + NEIGHBOUR_WIDTH * self.neighbours + self.rays

    def bounds(self) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """``(low, high)`` of one agent's vector (float32; speeds are unbounded)."""
        inf = np.inf
        reach = self.reach
        low = [-reach, -reach, -inf, -inf]
        high = [reach, reach, inf, inf]
        for _ in range(self.neighbours):
            low += [0.0, -reach, -reach, -inf, -inf]
            high += [1.0, reach, reach, inf, inf]
        low += [0.0] * self.rays
        high += [self.lidar_range] * self.rays
        return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)


def to_frame(dx: FloatArray, dy: FloatArray, theta: FloatArray
             ) -> tuple[FloatArray, FloatArray]:
    """World-frame vectors (dx, dy) in the frames of robots with headings ``theta`` rad."""
    c, s = np.cos(theta), np.sin(theta)
    return c * dx + s * dy, -s * dx + c * dy


def observe(layout: ObservationLayout, agents: NDArray[np.int64], state: tuple[FloatArray, ...],
            goals: FloatArray, lidar: FloatArray | None) -> NDArray[np.float32]:
    """The (A, size) observations of the robots ``agents`` from the world's state arrays
    ``(x, y, theta, v, w)`` (N,) each, their goals (A, 2) m and lidar readings (A, R)."""
    many = tuple(part[None, :] for part in state)
    return observe_many(layout, agents, many, goals[None], None if lidar is None else
                        lidar[None])[0]


def observe_many(layout: ObservationLayout, agents: NDArray[np.int64],
                 state: tuple[FloatArray, ...], goals: FloatArray, lidar: FloatArray | None
                 ) -> NDArray[np.float32]:
    """:func:`observe` for M worlds at once: state arrays (M, N) (each world's robots in one
    row), goals (M, A, 2) m, lidar (M, A, R) or None; (M, A, size) float32. A robot's
    neighbours are robots of its own world only."""
    x, y, theta, v, w = state
    (worlds, n), count = x.shape, agents.size
    ax, ay = x[:, agents], y[:, agents]
    cos_all, sin_all = np.cos(theta), np.sin(theta)
    c, s = cos_all[:, agents], sin_all[:, agents]  # of the agents' headings
    out = np.zeros((worlds, count, layout.size))
    dgx, dgy = goals[..., 0] - ax, goals[..., 1] - ay
    reach = layout.reach
    out[..., 0] = np.clip(c * dgx + s * dgy, -reach, reach)
    out[..., 1] = np.clip(-s * dgx + c * dgy, -reach, reach)
    out[..., 2], out[..., 3] = v[:, agents], w[:, agents]
    k = layout.neighbours
    if k:
        dx = x[:, None, :] - ax[:, :, None]
        dy = y[:, None, :] - ay[:, :, None]
        dist = np.sqrt(dx * dx + dy * dy)
        dist[:, np.arange(count), agents] = np.inf  # never its own neighbour
        # nearest first; distances equal to TIE m are a tie, won by the lower robot index
        # (a world of a batch rounds its coordinates differently: exact ties must not flip)
        order = np.argsort(np.round(dist / TIE), axis=2, kind="stable")[:, :, :k]
        # flat indices (np.take is several times faster than fancy indexing here)
        cell = order + (np.arange(worlds * count) * n).reshape(worlds, count, 1)
        robot = order + (np.arange(worlds) * n)[:, None, None]
        present = np.take(dist, cell) <= layout.neighbour_range
        pdx, pdy = np.take(dx, cell), np.take(dy, cell)
        rvx = np.take(v * cos_all, robot) - (v[:, agents] * c)[:, :, None]
        rvy = np.take(v * sin_all, robot) - (v[:, agents] * s)[:, :, None]
        c3, s3 = c[:, :, None], s[:, :, None]
        block = out[..., 4:4 + NEIGHBOUR_WIDTH * k].reshape(worlds, count, k, NEIGHBOUR_WIDTH)
        block[..., 0] = present
        block[..., 1] = np.where(present, c3 * pdx + s3 * pdy, 0.0)
        block[..., 2] = np.where(present, -s3 * pdx + c3 * pdy, 0.0)
        block[..., 3] = np.where(present, c3 * rvx + s3 * rvy, 0.0)
        block[..., 4] = np.where(present, -s3 * rvx + c3 * rvy, 0.0)
        out[..., 4:4 + NEIGHBOUR_WIDTH * k] = block.reshape(worlds, count, -1)
    if layout.rays and lidar is not None:
        out[..., 4 + NEIGHBOUR_WIDTH * k:] = lidar
    return out.astype(np.float32)


def layout_for(n_robots: int, neighbours: int | None, sensors_k: int | None,
               sensors_range: float | None, rays: int, lidar_range: float,
               size: tuple[float, float]) -> ObservationLayout:
    """The layout for a scenario of ``n_robots`` robots (see the module docstring)."""
    if neighbours is None:
        neighbours = sensors_k if sensors_k is not None else DEFAULT_NEIGHBOURS
    if isinstance(neighbours, bool) or not isinstance(neighbours, int) or neighbours < 0:
        raise ValueError(f"neighbours must be an integer >= 0, got {neighbours!r}")
    k = min(neighbours, n_robots - 1)
    reach = math.hypot(*size) + 1.0
    return ObservationLayout(k, rays, reach, lidar_range,
                             math.inf if sensors_range is None else float(sensors_range))

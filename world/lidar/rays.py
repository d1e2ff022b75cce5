"""A lidar's rays, and the rays of each sensor that a shape's angular extent can meet.

Ray k of sensor m starts at the sensor's centre and points at ``theta[m] + angles[k]``; the
angles are evenly spaced (:func:`ray_angles`), so the rays within an arc of directions are a
run of consecutive indices found by arithmetic, not by a search. :class:`RayHits` keeps the
smallest alpha found so far on every ray and turns (sensor, shape) pairs with an arc into the
(pair, ray) candidates worth testing. World frame, metres, radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.world.lidar.raycast import MISS

TWO_PI = 2.0 * math.pi
FOV_TOLERANCE = 1e-9
"""rad: a field of view this close to 2 pi is the full turn."""
HIDDEN_MARGIN = 1e-9
"""Relative margin of the test that a nearer hit hides a candidate."""


def ray_angles(rays: int, fov: float) -> FloatArray:
    """The directions of ``rays`` rays spread over ``fov`` (rad), robot frame (counter-clockwise
    from the heading), ascending: ``fov`` = 2 pi gives ``-pi + 2 pi k / rays`` (no ray twice);
    a smaller ``fov`` gives evenly spaced rays from ``-fov / 2`` to ``fov / 2``; one ray looks
    straight ahead; ``fov`` = 0 points every ray straight ahead."""
    if isinstance(rays, bool) or int(rays) != rays or rays < 1:
        raise ValueError(f"rays must be an integer >= 1, got {rays!r}")
    if not 0.0 <= fov <= TWO_PI + FOV_TOLERANCE:
        raise ValueError(f"fov must be in [0, 2 pi] rad, got {fov!r}")
    count = int(rays)
    if count == 1:
        return np.zeros(1)
    if fov >= TWO_PI - FOV_TOLERANCE:
        return -math.pi + TWO_PI * np.arange(count) / count
    return np.linspace(-0.5 * fov, 0.5 * fov, count)


def angle_step(angles: FloatArray) -> float:
    """The spacing of evenly spaced ascending ray directions (rad); ValueError otherwise."""
    step = float(angles[-1] - angles[0]) / max(angles.size - 1, 1)
    if angles.size > 1 and float(np.abs(np.diff(angles) - step).max()) > 1e-12:
        raise ValueError("angles must be evenly spaced and ascending (see ray_angles)")
    return step


@dataclass(frozen=True)
class Rays:
    """M sensors' rays: origins ``ox``, ``oy`` (M,), headings ``theta`` (M,), ray directions
    ``angles`` (R,) in the sensor's frame, evenly spaced by ``step`` (rad; 0 when all rays
    point one way), and end points ``bx``, ``by`` (M, R) at ``max_range`` (M,) along each
    ray: the segments the engine would be asked about."""

    ox: FloatArray
    oy: FloatArray
    theta: FloatArray
    angles: FloatArray
    step: float
    max_range: FloatArray
    bx: FloatArray
    by: FloatArray

    @staticmethod
    def build(ox: FloatArray, oy: FloatArray, theta: FloatArray, angles: FloatArray,
              max_range: FloatArray, step: float | None = None,
              cos_sin: tuple[FloatArray, FloatArray] | None = None) -> Rays:
        """Rays from (ox, oy) at headings ``theta`` + ``angles`` (as :func:`ray_angles` makes
        them; ``step`` is their spacing, checked with :func:`angle_step` when not given, and
        ``cos_sin`` their cosines and sines, computed when not given), ``max_range`` long."""
        angles = np.asarray(angles, dtype=np.float64)
        step = angle_step(angles) if step is None else step
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        ca, sa = (np.cos(angles), np.sin(angles)) if cos_sin is None else cos_sin
        reach = max_range[:, None]
        bx = ox[:, None] + reach * (c * ca - s * sa)
        by = oy[:, None] + reach * (s * ca + c * sa)
        return Rays(ox, oy, theta, angles, step, max_range, bx, by)


class RayHits:
    """The rays of one cast as flat arrays (ray k of sensor m at index ``m * R + k``): end
    points, directions b - a, the smallest alpha found so far (``best``), and which sensors
    start inside a shape (``zero``)."""

    def __init__(self, rays: Rays) -> None:
        self.rays = rays
        self.count = count = rays.angles.size
        self.step = rays.step
        self.full_turn = count > 1 and abs(rays.step * count - TWO_PI) < FOV_TOLERANCE
        self.bx, self.by = rays.bx.ravel(), rays.by.ravel()
        self.dx = (rays.bx - rays.ox[:, None]).ravel()
        self.dy = (rays.by - rays.oy[:, None]).ravel()
        self.best = np.full(self.bx.size, MISS)
        self.zero = np.zeros(rays.ox.size, dtype=np.bool_)
        self._first = rays.theta + rays.angles[0]  # world direction of each sensor's ray 0
        self._per_step = 1.0 / self.step if self.step > 0 else 0.0
        self._turn = TWO_PI * self._per_step  # a full turn in ray steps

    def alphas(self) -> FloatArray:
        """The smallest alpha on every ray, (M, R)."""
        return self.best.reshape(-1, self.count)

    def candidates(self, sensor: IntArray, lo: FloatArray, width: FloatArray,
                   nearest: FloatArray) -> tuple[IntArray, IntArray]:
        """For pairs (``sensor``, shape) with the shape's directions [lo, lo + width] (world,
        rad) and the smallest alpha at which it could be hit (``nearest``): the pair index
        and flat ray index of each ray in the arc that no hit found so far hides."""
        count = self.count
        if self.step == 0.0:  # every ray points one way (one ray, or no field of view)
            rel = lo - self._first[sensor]
            rel -= TWO_PI * np.floor(rel / TWO_PI)
            pair = ((rel == 0.0) | (rel + width >= TWO_PI)).nonzero()[0]
            pair, ray = self._runs(sensor, pair, np.zeros_like(pair), np.full(pair.size, count))
        else:
            u = (lo - self._first[sensor]) * self._per_step  # arc start, in ray steps
            u -= self._turn * np.floor(u / self._turn)  # in [0, turn] up to rounding
            k0 = np.ceil(u)
            hi = u + width * self._per_step  # arc end, in ray steps
            last = np.floor(hi)  # the last ray in the arc, unwrapped
            every = np.arange(sensor.size)
            start = k0.astype(np.int64)
            if self.full_turn:  # ray count + k is ray k
                n = np.minimum(last - k0 + 1.0, count).astype(np.int64)
                pair, ray = self._runs(sensor, every, start, n, wrap=True)
            else:
                n = (np.minimum(last, count - 1.0) - k0 + 1.0).astype(np.int64)
                pair, ray = self._runs(sensor, every, start, n)
                wraps = (hi >= self._turn).nonzero()[0]  # the arc passes 2 pi: rays 0.. too
                if wraps.size:
                    k2 = np.floor(hi[wraps] - self._turn).astype(np.int64) + 1
                    k2 = np.minimum(np.minimum(k2, start[wraps]), count)  # not past the first run
                    more = self._runs(sensor, wraps, np.zeros_like(k2), k2)
                    pair, ray = np.concatenate([pair, more[0]]), np.concatenate([ray, more[1]])
        seen = (self.best[ray] > nearest[pair] * (1.0 - HIDDEN_MARGIN)).nonzero()[0]
        return pair[seen], ray[seen]

    def _runs(self, sensor: IntArray, pair: IntArray, start: IntArray, counts: IntArray,
              wrap: bool = False) -> tuple[IntArray, IntArray]:
        """(pair, flat ray) for rays ``start`` .. ``start + counts - 1`` of each pair's
        sensor (none where counts <= 0); with ``wrap``, ray count + k is ray k."""
        n = np.maximum(counts, 0)
        ends = n.cumsum()
        total = int(ends[-1]) if ends.size else 0
        local = np.arange(n.size).repeat(n)  # one np.repeat, then gathers (cheaper per pair)
        owner = pair[local]
        k = np.arange(total) + (start - (ends - n))[local]
        if wrap:
            k -= self.count * (k >= self.count)
        return owner, sensor[owner] * self.count + k

    def add(self, ray: IntArray, alpha: FloatArray) -> None:
        """Keep the smaller alpha on each ray."""
        np.minimum.at(self.best, ray, alpha)

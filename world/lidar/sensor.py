"""A 2D lidar on each of a set of robots: ranges per ray, robot frame, from the engine's own
geometry.

A :class:`Lidar` is one sensor model (ray count and field of view) carried by M robots; each
carrier has its own ``max_range``, ``min_range`` and ``noise_std``. :meth:`Lidar.distances`
is the exact geometry (the distance along each ray to the first wall, obstacle or other
robot, equal to pymunk's ``Space.segment_query_first`` along the same segment, see
:mod:`robotarena.world.lidar.cast`); :meth:`Lidar.scan` is what the sensor reports:

- a ray that meets nothing within ``max_range`` reads ``max_range`` exactly (no noise);
- a hit at distance d reads ``d + noise_std * N(0, 1)`` (one standard normal per ray per
  scan from the generator given, drawn for every ray so the stream does not depend on the
  scene), clipped to [``min_range``, ``max_range``]: a reading of ``min_range`` means
  "something at or nearer than min_range" (the blind zone), a noisy reading pushed past
  ``max_range`` reads as nothing hit;
- rays start at the robot's centre, inside its own circle, which they never see; a robot
  whose centre is inside another shape (or on its edge) sees it at distance 0 on every ray,
  as the engine reports a ray that starts inside a shape, so it reads ``min_range`` plus
  any noise above it.

Ray k of carrier m points at ``theta[m] + angles[k]`` (rad, counter-clockwise from the
heading; see :func:`robotarena.world.lidar.rays.ray_angles`). Units: m, rad.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.world.lidar.cast import cast_rays
from robotarena.world.lidar.rays import TWO_PI, Rays, angle_step, ray_angles
from robotarena.world.lidar.scene import StaticScene
from robotarena.world.obstacles import Obstacle


def _per_robot(name: str, value: ArrayLike, count: int) -> FloatArray:
    array = np.broadcast_to(np.asarray(value, dtype=np.float64), (count,)).copy()
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite, got {value!r}")
    return array


class Lidar:
    """One lidar model (``rays`` rays over ``fov`` rad) on the robots ``carriers`` (indices
    into the world's robots, (M,)).

    Args:
        size: arena (width, height), m.
        obstacles: the arena's static obstacles.
        carriers: robot index of each lidar, (M,).
        rays: rays per scan (>= 1).
        fov: field of view, rad, in [0, 2 pi] (2 pi: all round; 0: every ray straight ahead).
        max_range: m, per carrier or one for all (> min_range).
        min_range: m, per carrier or one for all (>= 0).
        noise_std: standard deviation of the range noise, m (>= 0).
        scene: a :class:`StaticScene` of the same arena to share (built if None).
    """

    def __init__(self, size: tuple[float, float], obstacles: Sequence[Obstacle],
                 carriers: ArrayLike, rays: int, fov: float = TWO_PI,
                 max_range: ArrayLike = 4.0, min_range: ArrayLike = 0.0,
                 noise_std: ArrayLike = 0.0, scene: StaticScene | None = None) -> None:
        self.carriers = np.asarray(carriers, dtype=np.int64).reshape(-1)
        count = self.carriers.size
        self.angles = ray_angles(rays, float(fov))
        self._step = angle_step(self.angles)
        self._cos_sin = (np.cos(self.angles), np.sin(self.angles))
        self.max_range = _per_robot("max_range", max_range, count)
        self.min_range = _per_robot("min_range", min_range, count)
        self.noise_std = _per_robot("noise_std", noise_std, count)
        if (self.min_range < 0).any():
            raise ValueError(f"min_range must be >= 0 m, got {min_range!r}")
        if (self.max_range <= self.min_range).any():
            raise ValueError(f"max_range must be > min_range, got {max_range!r} and "
                             f"{min_range!r}")
        if (self.noise_std < 0).any():
            raise ValueError(f"noise_std must be >= 0 m, got {noise_std!r}")
        longest = float(self.max_range.max(initial=1.0))
        self.scene = scene if scene is not None else StaticScene(size, obstacles, longest)

    def rays(self, x: FloatArray, y: FloatArray, theta: FloatArray,
             rows: IntArray | None = None) -> Rays:
        """The carriers' rays for the robot poses (x, y, theta), (N,) each; ``rows``
        (indices into :attr:`carriers`) takes only those carriers."""
        c = self.carriers if rows is None else self.carriers[rows]
        reach = self.max_range if rows is None else self.max_range[rows]
        return Rays.build(x[c], y[c], theta[c], self.angles, reach, self._step, self._cos_sin)

    def distances(self, x: FloatArray, y: FloatArray, theta: FloatArray,
                  radius: FloatArray, rows: IntArray | None = None) -> FloatArray:
        """Exact distance along each carrier's rays to the first wall, obstacle or other
        robot, (M, R), m; ``max_range`` where nothing is hit. All robots are circles of
        ``radius`` at (x, y) with heading ``theta``, (N,) each; ``rows`` (indices into
        :attr:`carriers`) scans only those carriers."""
        own = self.carriers if rows is None else self.carriers[rows]
        return cast_rays(self.scene, self.rays(x, y, theta, rows), x, y, radius, own)

    def scan(self, x: FloatArray, y: FloatArray, theta: FloatArray, radius: FloatArray,
             rng: np.random.Generator, rows: IntArray | None = None) -> FloatArray:
        """The readings (M, R), m: :meth:`distances` with the noise and clipping of the
        module docstring; ``rng`` draws M x R standard normals when any noise_std > 0."""
        exact = self.distances(x, y, theta, radius, rows)
        pick = slice(None) if rows is None else rows
        reach, floor, std = (self.max_range[pick][:, None], self.min_range[pick][:, None],
                             self.noise_std[pick][:, None])
        reading = exact
        if (std > 0).any():
            reading = exact + std * rng.standard_normal(exact.shape)
        reading = np.minimum(np.maximum(reading, floor), reach)
        return np.where(exact < reach, reading, reach)

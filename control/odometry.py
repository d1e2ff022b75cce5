"""Odometry: a dead-reckoned pose per robot from its measured speeds, with drift.

:class:`DeadReckoning` starts at the true start poses and, at each update, integrates the
measured heading speed v (m/s) and turn rate w (rad/s), held constant over the interval dt
since the previous update, exactly: the robot moves along the circular arc of curvature w/v,

    ds = v dt + e_s,   dth = w dt + e_th,
    x += ds cos(theta + dth/2) sinc(dth/2),  y += ds sin(theta + dth/2) sinc(dth/2),
    theta += dth,

with sinc(u) = sin(u)/u (the chord of the arc), so with no noise the pose is the exact
integral of the piecewise-constant speeds, however long the interval.

The errors e_s (m) and e_th (rad) are Gaussian, independent per robot and update, from the
generator given at construction:

- ``per="sqrt_s"`` (default): std ``linear_std * sqrt(dt)`` and ``angular_std * sqrt(dt)``,
  a random walk whose standard deviation after time T is ``std * sqrt(T)`` whatever the
  update rate (``linear_std`` in m/sqrt(s), ``angular_std`` in rad/sqrt(s));
- ``per="step"``: std ``linear_std`` (m) and ``angular_std`` (rad) per update, so the
  drift after K updates has standard deviation ``std * sqrt(K)``.

The errors accrue whether or not the robot moves (a time-driven random walk). World frame:
x right, y up, theta counter-clockwise from +x, not wrapped (like the robots' own heading).
Pure numpy, vectorised over N robots.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
NoisePer = Literal["sqrt_s", "step"]
NOISE_PER: tuple[NoisePer, ...] = ("sqrt_s", "step")


def _per_robot(name: str, value: ArrayLike, count: int) -> FloatArray:
    array = np.broadcast_to(np.asarray(value, dtype=np.float64), (count,)).copy()
    if not (np.isfinite(array).all() and (array >= 0).all()):
        raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
    return array


def arc_step(pose: FloatArray, ds: FloatArray, dth: FloatArray) -> FloatArray:
    """The poses (N, 3) moved ``ds`` (m) along arcs turning by ``dth`` (rad): the exact
    motion of a unicycle whose speeds are constant over the step."""
    half = 0.5 * dth
    chord = ds * np.sinc(half / np.pi)  # np.sinc(u) = sin(pi u) / (pi u)
    heading = pose[:, 2] + half
    out = np.empty_like(pose)
    out[:, 0] = pose[:, 0] + chord * np.cos(heading)
    out[:, 1] = pose[:, 1] + chord * np.sin(heading)
    out[:, 2] = pose[:, 2] + dth
    return out


class DeadReckoning:
    """Dead-reckoned poses of N robots (see the module docstring).

    Args:
        start: (N, 3) true start poses (x, y, theta), m, m, rad.
        linear_std: noise on the distance travelled, per robot or one for all (m/sqrt(s),
            or m per update with ``per="step"``).
        angular_std: noise on the heading change (rad/sqrt(s), or rad per update).
        per: ``"sqrt_s"`` or ``"step"``.
        rng: the generator of the noise (seed it for deterministic runs).
    """

    def __init__(self, start: ArrayLike, linear_std: ArrayLike = 0.0,
                 angular_std: ArrayLike = 0.0, per: NoisePer = "sqrt_s",
                 rng: np.random.Generator | None = None) -> None:
        pose = np.array(start, dtype=np.float64).reshape(-1, 3)
        if not np.isfinite(pose).all():
            raise ValueError("start poses must be finite")
        if per not in NOISE_PER:
            raise ValueError(f"per must be one of {', '.join(NOISE_PER)}, got {per!r}")
        n = pose.shape[0]
        self.linear_std = _per_robot("linear_std", linear_std, n)
        self.angular_std = _per_robot("angular_std", angular_std, n)
        self.per: NoisePer = per
        self.noisy = bool((self.linear_std > 0).any() or (self.angular_std > 0).any())
        if self.noisy and rng is None:
            raise ValueError("a noisy DeadReckoning needs rng, a numpy Generator")
        self.rng = rng
        self._pose = pose

    @property
    def pose(self) -> FloatArray:
        """The estimated poses (N, 3): x, y (m), theta (rad)."""
        return self._pose

    def update(self, v: ArrayLike, w: ArrayLike, dt: float) -> FloatArray:
        """Integrate the measured speeds v (m/s) and w (rad/s), (N,) or scalars, held over
        ``dt`` s (> 0); returns the new poses."""
        if not dt > 0:
            raise ValueError(f"dt must be > 0 s, got {dt!r}")
        ds = np.asarray(v, dtype=np.float64) * dt
        dth = np.asarray(w, dtype=np.float64) * dt
        ds, dth = np.broadcast_arrays(ds, dth)
        if self.noisy and self.rng is not None:
            scale = np.sqrt(dt) if self.per == "sqrt_s" else 1.0
            noise = self.rng.standard_normal((2, self._pose.shape[0]))
            ds = ds + self.linear_std * scale * noise[0]
            dth = dth + self.angular_std * scale * noise[1]
        self._pose = arc_step(self._pose, ds, dth)
        return self._pose

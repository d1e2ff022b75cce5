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

from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray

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
        per: ``"sqrt_s"`` or ``"step"``, for all robots or one per robot.
        rng: the generator of the noise (seed it for deterministic runs).
    """

    def __init__(self, start: ArrayLike, linear_std: ArrayLike = 0.0,
                 angular_std: ArrayLike = 0.0, per: NoisePer | Sequence[NoisePer] = "sqrt_s",
                 rng: np.random.Generator | None = None) -> None:
        pose = np.array(start, dtype=np.float64).reshape(-1, 3)
        if not np.isfinite(pose).all():
            raise ValueError("start poses must be finite")
        n = pose.shape[0]
        kinds = [per] * n if isinstance(per, str) else list(per)
        if len(kinds) != n or any(k not in NOISE_PER for k in kinds):
            raise ValueError(f"per must be one of {', '.join(NOISE_PER)} (or one per robot), "
                             f"got {per!r}")
        self.linear_std = _per_robot("linear_std", linear_std, n)
        self.angular_std = _per_robot("angular_std", angular_std, n)
        self.per_sqrt_s = np.array([k == "sqrt_s" for k in kinds], dtype=bool)
        """Per robot: noise per sqrt(s) (True) or per update (False)."""
        self.noisy = bool((self.linear_std > 0).any() or (self.angular_std > 0).any())
        if self.noisy and rng is None:
            raise ValueError("a noisy DeadReckoning needs rng, a numpy Generator")
        self.rng = rng
        self._pose = pose

    @property
    def pose(self) -> FloatArray:
        """The estimated poses (N, 3): x, y (m), theta (rad)."""
        return self._pose

    def update(self, v: ArrayLike, w: ArrayLike, dt: ArrayLike,
               rows: ArrayLike | None = None) -> FloatArray:
        """Integrate the measured speeds v (m/s) and w (rad/s), held over ``dt`` s (> 0),
        of every robot, or of the robots ``rows`` only (then v, w and dt are per row or
        scalars); returns the new poses of all robots."""
        index = None if rows is None else np.asarray(rows, dtype=np.int64).reshape(-1)
        n = self._pose.shape[0] if index is None else index.size
        step = np.broadcast_to(np.asarray(dt, dtype=np.float64), (n,))
        if not (step > 0).all():
            raise ValueError(f"dt must be > 0 s, got {dt!r}")
        ds = np.broadcast_to(np.asarray(v, dtype=np.float64), (n,)) * step
        dth = np.broadcast_to(np.asarray(w, dtype=np.float64), (n,)) * step
        pick = slice(None) if index is None else index
        if self.noisy and self.rng is not None:
            scale = np.where(self.per_sqrt_s[pick], np.sqrt(step), 1.0)
            noise = self.rng.standard_normal((2, n))
            ds = ds + self.linear_std[pick] * scale * noise[0]
            dth = dth + self.angular_std[pick] * scale * noise[1]
        if index is None:
            self._pose = arc_step(self._pose, ds, dth)
        else:
            self._pose[index] = arc_step(self._pose[index], ds, dth)
        return self._pose

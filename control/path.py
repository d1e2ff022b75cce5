"""Path2D: the slides' path follower (segments of StraightLine2DMotion), vectorised, with
stall detection. World frame: x right, y up (m); theta CCW from +x (rad)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from robotarena.control._arrays import (
    SCALAR_MAX,
    ArrayLikeFloat,
    BoolArray,
    FloatArray,
    FloatOrArray,
    Numeric,
    as_floats,
    check_dt,
    const,
    is_scalar_params,
    operand,
    param,
    points,
)
from robotarena.control.control2d import Pose, StraightLine2DMotion

Point = Sequence[float]
Op = Callable[[Any], Any]


def progress_law(ex: Numeric, ey: Numeric, best: Numeric, timer: Numeric, dt: Numeric,
                 threshold: Numeric, progress_distance: Numeric,
                 sqrt: Op = np.sqrt) -> tuple[Numeric, Numeric, Numeric, Numeric]:
    """Arrival and progress of robots ``(ex, ey)`` (m) from their waypoints, on arrays or
    on one robot's floats alike: ``(distance, reached, progress, timer + dt)``; where
    ``progress`` the caller sets ``best`` (the closest distance so far, m) to the
    distance and the timer (s) to 0 (in place on arrays)."""
    dist = sqrt(ex * ex + ey * ey)
    return dist, dist < threshold, dist <= best - progress_distance, timer + dt


class Path2D:
    """Follow waypoints one straight segment at a time; per robot status and stall detection.

    ``set_path([(x, y), ...])`` (one robot) or ``set_paths([[...], ...])`` (N robots, ragged,
    empty allowed), then ``start(start_pos)`` with ``(x, y)`` or (N, 2), then
    ``evaluate(dt, pose)`` every step. As on the slides, the ROBOT position (from ``pose``)
    is compared with the current waypoint; within ``threshold`` (m) the next segment starts
    from the current virtual target point, after the last waypoint the robot is COMPLETED.
    Repeated waypoints (zero-length segments) pass one step each.

    Stall: per robot the distance to the current waypoint must shrink by at least
    ``progress_distance`` (m) within ``stall_timeout`` (s, of evaluate time) or the robot is
    STALLED; the clock restarts at each new waypoint and whenever such progress is made.
    Completed robots keep their last waypoint as target, stalled ones their last target,
    EMPTY ones (no path) their start position. :meth:`release` makes robots without a path
    ACTIVE but untracked (free: never reached, never stalled, their target their start);
    :meth:`finish` completes robots whatever their distance (a success rule said so).

    Scalar use (set_path, scalar parameters, start with (x, y)) returns ``(xt, yt)`` floats,
    or None once completed or stalled (``status`` says which). Otherwise ``(xt, yt)`` arrays
    (N,). Attributes (arrays): ``status`` int8 (ACTIVE, COMPLETED, STALLED, EMPTY),
    ``waypoint_index``, ``goal`` (N, 2), and per step ``reached``, ``newly_completed``,
    ``newly_stalled``, with the bools ``any_reached`` and ``any_stalled`` (their ``any()``).
    ``active`` (status == ACTIVE) and ``all_active`` are cached, so ``status`` is changed
    only by ``start`` and ``evaluate`` (read it, do not write it).

    >>> path = Path2D(1.0, 2.0, 2.0, 0.01)
    >>> path.set_path([(1.0, 0.0), (1.0, 1.0)])
    >>> path.start((0.0, 0.0))
    >>> target = path.evaluate(1e-3, (1.0, 0.0, 0.0))   # robot on the first waypoint
    >>> path.waypoint_index.tolist(), path.reached.tolist()
    ([1], [True])
    >>> path.evaluate(1e-3, (1.0, 1.0, 0.0)) is None, path.status.tolist()
    (True, [1])
    """

    ACTIVE = 0
    COMPLETED = 1
    STALLED = 2
    EMPTY = 3

    def __init__(self, v_max: ArrayLikeFloat, accel: ArrayLikeFloat, decel: ArrayLikeFloat,
                 threshold: ArrayLikeFloat, stall_timeout: ArrayLikeFloat = 3.0,
                 progress_distance: ArrayLikeFloat = 0.01) -> None:
        self.trajectory = StraightLine2DMotion(v_max, accel, decel)
        self.threshold: FloatOrArray = param("threshold", threshold, positive=True)
        self.stall_timeout: FloatOrArray = param("stall_timeout", stall_timeout, positive=True,
                                                 allow_inf=True)
        self.progress_distance: FloatOrArray = param("progress_distance", progress_distance,
                                                     nonnegative=True)
        self._scalar_params = self.trajectory._scalar_params and is_scalar_params(
            self.threshold, self.stall_timeout, self.progress_distance)
        # hot-loop operands (0-d arrays for scalar parameters: same results, cheaper)
        self._threshold = operand(self.threshold)
        self._stall_timeout = operand(self.stall_timeout)
        self._progress_distance = operand(self.progress_distance)
        self._dt, self._dt_for = const(math.nan), math.nan
        self._float_params_for = (math.nan, 0)
        self._float_params: tuple[list[float], ...] = ()
        self._waypoints: FloatArray | None = None
        self._free: BoolArray | None = None
        self._single = True
        self._scalar = False
        self._started = False

    # -- setup (Python loops allowed) ------------------------------------------------------
    def set_path(self, path: Sequence[Point]) -> None:
        """Waypoints ``[(x, y), ...]`` (m) for a single robot."""
        self._store([path], single=True)

    def set_paths(self, paths: Sequence[Sequence[Point]]) -> None:
        """Waypoint lists for N robots (ragged; an empty list means "no path: hold")."""
        self._store(paths, single=False)

    def _store(self, paths: Sequence[Sequence[Point]], single: bool) -> None:
        if isinstance(paths, str | bytes) or len(paths) == 0:
            raise ValueError("paths must be a non-empty list of waypoint lists")
        arrays = []
        for i, path in enumerate(paths):
            arr = points(f"paths[{i}]", path) if len(path) else np.zeros((0, 2))
            arrays.append(arr.reshape(-1, 2))
        lengths = np.array([len(a) for a in arrays], dtype=np.int64)
        waypoints = np.zeros((len(arrays), max(1, int(lengths.max())), 2))
        for i, arr in enumerate(arrays):
            waypoints[i, : len(arr)] = arr
        self._waypoints, self.lengths, self._single = waypoints, lengths, single
        self._started = False

    @property
    def n(self) -> int:
        """Number of robots (paths set)."""
        return 0 if self._waypoints is None else self._waypoints.shape[0]

    @property
    def active(self) -> BoolArray:
        """(N,) bool: ``status == ACTIVE``, kept until a status changes (do not modify)."""
        return self._active

    @property
    def target(self) -> FloatArray:
        """(N, 2): the targets ``(xt, yt)`` of the last ``evaluate_arrays``, as rows (m).

        A view of the arrays returned (no copy); valid until the next evaluation.
        """
        return self.trajectory.target_rows.T

    @property
    def all_active(self) -> bool:
        """True while every robot is ACTIVE."""
        return self._all_active

    def start(self, start_pos: object) -> None:
        """Start every robot from ``start_pos`` ((x, y) or (N, 2), m) toward its first waypoint."""
        if self._waypoints is None:
            raise RuntimeError("call set_path() or set_paths() before start()")
        n = self._waypoints.shape[0]
        pos = points("start_pos", start_pos)
        if pos.ndim == 2 and pos.shape[0] != n:
            raise ValueError(f"start_pos has {pos.shape[0]} rows but {n} paths are set")
        pos2 = np.broadcast_to(pos, (n, 2))
        has_path = self.lengths > 0
        self.goal: FloatArray = np.where(has_path[:, None], self._waypoints[:, 0], pos2)
        self._gx, self._gy = self.goal[:, 0], self.goal[:, 1]
        self.status: npt.NDArray[np.int8] = np.where(has_path, self.ACTIVE, self.EMPTY).astype(
            np.int8)
        self.waypoint_index: npt.NDArray[np.int64] = np.zeros(n, dtype=np.int64)
        self._best = np.full(n, np.inf)
        self._timer = np.zeros(n)
        self._free = None
        self._status_changed()
        self._no_flags = np.zeros(n, dtype=bool)
        self._no_flags.flags.writeable = False
        self.reached: BoolArray = self._no_flags
        self.any_reached = self.any_stalled = False
        self.newly_completed: BoolArray = self._no_flags
        self.newly_stalled: BoolArray = self._no_flags
        self.trajectory.start_motion(pos2.copy(), self.goal.copy())
        self._scalar = self._single and pos.ndim == 1 and self._scalar_params
        self._started = True

    # -- hot loop ------------------------------------------------------------------------
    def evaluate_arrays(self, dt: float, pose: Pose) -> tuple[FloatArray, FloatArray]:
        """Advance by ``dt`` (s) for the robots at ``pose``; targets ``(xt, yt)`` as (N,) (m)."""
        if not self._started:
            raise RuntimeError("call start(start_pos) before evaluate()")
        if dt != self._dt_for:
            check_dt(dt)
            self._dt, self._dt_for = const(dt), dt
        x, y = pose[0], pose[1]
        if self.n <= SCALAR_MAX and type(x) is type(y) is np.ndarray:
            xt, yt, reached, stalled = self._advance_floats(dt, x.tolist(), y.tolist())
        else:
            xt, yt = self.trajectory.evaluate_arrays(dt)
            # operators and new arrays rather than in-place updates: cheaper at small N
            dist, reached, progress, timer = progress_law(
                x - self._gx, y - self._gy, self._best, self._timer, self._dt,
                self._threshold, self._progress_distance)
            np.copyto(self._best, dist, where=progress)
            np.copyto(timer, 0.0, where=progress)
            self._timer = timer
            stalled = timer >= self._stall_timeout
            if self._masked:  # the tracked mask only changes with the status
                reached &= self._tracked
                stalled &= self._tracked
        self.reached = reached
        self.newly_completed = self.newly_stalled = self._no_flags
        # count_nonzero: a far cheaper test than .any() (~0.2 us against ~1 us)
        self.any_reached = any_reached = bool(np.count_nonzero(reached))
        self.any_stalled = bool(np.count_nonzero(stalled))
        if any_reached:
            stalled &= ~reached
            self._on_reached(reached, xt, yt)
            self.any_stalled = bool(np.count_nonzero(stalled))
        if self.any_stalled:
            self.status[stalled] = self.STALLED
            self._status_changed()
            self.newly_stalled = stalled
            here = np.stack((xt, yt), axis=1)
            self.trajectory.start_motion(here, here, mask=stalled)
        return xt, yt

    def float_params(self, dt: float) -> tuple[list[float], ...]:
        """``(threshold, progress_distance, stall_timeout)`` per robot as floats (m, m, s):
        the operands of :func:`progress_law` on one robot's floats (cached per ``dt``)."""
        n = self.n
        if self._float_params_for != (dt, n):
            self._float_params = (as_floats(self._threshold, n),
                                  as_floats(self._progress_distance, n),
                                  as_floats(self._stall_timeout, n))
            self._float_params_for = (dt, n)
        return self._float_params

    def _advance_floats(self, dt: float, x: list[float], y: list[float]
                        ) -> tuple[FloatArray, FloatArray, BoolArray, BoolArray]:
        """The segment motion and :func:`progress_law` on Python floats, robot by robot
        (N <= SCALAR_MAX; bitwise the array path): targets, reached and stalled flags."""
        n = self.n
        threshold, progress_distance, stall_timeout = self.float_params(dt)
        xs, ys = self.trajectory.evaluate_floats(dt)
        gx, gy = self._gx.tolist(), self._gy.tolist()
        best, timer = self._best.tolist(), self._timer.tolist()
        active = self._tracked.tolist() if self._masked else None
        reached, stalled = [False] * n, [False] * n
        for i in range(n):
            dist, reached[i], progress, timer[i] = progress_law(
                x[i] - gx[i], y[i] - gy[i], best[i], timer[i], dt, threshold[i],
                progress_distance[i], math.sqrt)
            if progress:
                best[i], timer[i] = dist, 0.0
            stalled[i] = timer[i] >= stall_timeout[i]
            if active is not None and not active[i]:
                reached[i] = stalled[i] = False
        self._best, self._timer = np.array(best), np.array(timer)
        target = np.array((xs, ys))
        self.trajectory.target_rows = target
        no_flags = self._no_flags
        any_reached = True in reached
        # stalled is updated in place when a robot reached its waypoint: a fresh array then
        return (target[0], target[1], np.array(reached) if any_reached else no_flags,
                np.array(stalled) if any_reached or True in stalled else no_flags)

    def _status_changed(self) -> None:
        self._active: BoolArray = self.status == self.ACTIVE
        self._all_active = bool(self._active.all())
        free = self._free
        self._tracked: BoolArray = self._active if free is None else self._active & ~free
        self._masked = not self._all_active or free is not None

    def release(self, free: BoolArray) -> None:
        """Make the robots ``free`` (N,) bool, which must have no path, ACTIVE but untracked:
        never reached nor stalled; they stay ACTIVE until :meth:`finish` (after ``start``)."""
        free = np.asarray(free, dtype=bool).reshape(-1)
        if free.shape != (self.n,) or (self.lengths[free] > 0).any():
            raise ValueError("release(free): one bool per robot, true only for robots "
                             "without a path")
        if not free.any():
            return
        self._free = free.copy()
        self.status[free] = self.ACTIVE
        self._status_changed()

    def finish(self, done: BoolArray, xt: FloatArray, yt: FloatArray) -> BoolArray:
        """Complete the ACTIVE robots among ``done`` (N,) bool now, whatever their distance;
        they hold their targets ``xt``, ``yt`` (m, updated in place: unchanged). Returns the
        robots completed, which ``newly_completed`` now includes."""
        newly = np.asarray(done, dtype=bool) & self._active
        if not newly.any():
            return newly
        self.status[newly] = self.COMPLETED
        self._status_changed()
        self.newly_completed = self.newly_completed | newly
        here = np.stack((xt, yt), axis=1)
        self.trajectory.start_motion(here, here, mask=newly)
        return newly

    def _on_reached(self, reached: BoolArray, xt: FloatArray, yt: FloatArray) -> None:
        assert self._waypoints is not None
        last = reached & (self.waypoint_index + 1 >= self.lengths)
        advance = reached & ~last
        if advance.any():
            self.waypoint_index[advance] += 1
            rows = np.flatnonzero(advance)
            self.goal[rows] = self._waypoints[rows, self.waypoint_index[rows]]
            self._best[rows] = np.inf
            self._timer[rows] = 0.0
            # the next segment starts from the current virtual target point (slides)
            self.trajectory.start_motion(np.stack((xt, yt), axis=1), self.goal, mask=advance)
        if last.any():
            self.status[last] = self.COMPLETED
            self._status_changed()
            self.newly_completed = last
            xt[last] = self._gx[last]
            yt[last] = self._gy[last]
            self.trajectory.start_motion(self.goal, self.goal, mask=last)

    def evaluate(self, dt: float, pose: Pose
                 ) -> tuple[FloatOrArray, FloatOrArray] | None:
        """Advance by ``dt`` (s); target ``(xt, yt)`` (m), or None (scalar use) when finished."""
        xt, yt = self.evaluate_arrays(dt, pose)
        if not self._scalar:
            return xt, yt
        if self.status[0] in (self.COMPLETED, self.STALLED):
            return None
        return float(xt[0]), float(yt[0])

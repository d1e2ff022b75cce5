"""The control bank's steady periods for a few built-in robots, on Python floats.

With up to :data:`~robotarena.control.SCALAR_MAX` robots, all driven by the slides'
polar controller (``mode: trajectory``), most control periods change nothing but
numbers: no robot reaches a waypoint, none stalls. :class:`SteadyLane` runs such a
period as one pass over the robots' floats, through the same arithmetic as the
classes it stands in for (:func:`~robotarena.control.path.progress_law`,
:func:`~robotarena.control.virtual_robot.profile_law`,
:func:`~robotarena.control.control2d.line_target`,
:meth:`Polar2DController.evaluate_floats`, :meth:`PIDSat.evaluate_floats`), so the
force and torque are bitwise those of :meth:`ControlBank.control`'s general path.

The arrival and stall checks come first and change nothing: a period in which some
robot would reach a waypoint or stall is left to the general path (the lane first
writes its state back into the path follower; the general path's state is read
back before the next steady period). Between those hand-overs the lane owns the
path follower's progress clocks and its virtual robots' positions and speeds, as
lists (the objects keep their last arrays until the hand-over); the PIDSat loops
keep their own float state; targets, speed targets and path flags are set on the
bank and the path follower every period, as the general path sets them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from robotarena.control import SCALAR_MAX, Path2D, fclamp, fmin
from robotarena.control._arrays import FloatArray, ffloor, frint
from robotarena.control.control2d import _FLOAT_CONSTANTS, line_target, polar_law
from robotarena.control.path import progress_law
from robotarena.control.pid import pid_float
from robotarena.control.virtual_robot import profile_law


# Any: the ControlBank and Fleet live a layer up (run/bank.py, run/fleet.py)
def lane_for(bank: Any) -> SteadyLane | None:
    """A lane for ``bank`` (a :class:`~robotarena.scenarios.run.bank.ControlBank`) when
    its robots qualify: at most SCALAR_MAX, one built-in group (the trusted
    :class:`~robotarena.scenarios.run.fleet.Fleet`), every robot on the polar controller;
    None otherwise."""
    single = bank._single
    if bank.n == 0 or bank.n > SCALAR_MAX or single is None or not single.trusted:
        return None
    fleet = single.controller  # trusted: the built-in Fleet (scenarios/run/assign.py)
    if fleet.any_profiled:
        return None
    pids = (fleet.polar.linear, fleet.polar.angular, bank.linear, bank.angular)
    if not all(pid._on_floats and pid._n == bank.n for pid in pids):
        return None
    return SteadyLane(bank, fleet)


class SteadyLane:
    """Steady control periods of ``bank``'s robots (see the module docstring)."""

    # Any: the ControlBank and Fleet live a layer up
    def __init__(self, bank: Any, fleet: Any) -> None:
        self.bank = bank
        self.path: Path2D = bank.path
        self.line = self.path.trajectory
        self.polar = fleet.polar
        self.n = bank.n
        self.loaded = False
        self._dt = math.nan

    def unload(self) -> None:
        """Hand the state back to the path follower (before a general period)."""
        if not self.loaded:
            return
        self.loaded = False
        path, vr = self.path, self.line.virtual_robot
        path._best, path._timer = np.array(self._best), np.array(self._timer)
        if self._stepped:
            vr._p, vr._v = np.array(self._p), np.array(self._v)
            vr._pending = self._pending
            for pid, integral, prev, unsat, raw in zip(self._pids, self._integral,
                                                       self._prev, self._unsat, self._raw,
                                                       strict=True):
                pid.set_float_state(integral, prev, raw, unsat if unsat is not None else [])

    def _load(self, dt: float) -> None:
        """Read the path follower's state and the period's operands."""
        path = self.path
        vr = self.line.virtual_robot
        self._best, self._timer = path._best.tolist(), path._timer.tolist()
        self._p, self._v = vr._p.tolist(), vr._v.tolist()
        self._distance = vr.distance.tolist()
        self._segments = [(inv, (xe, ye), (dx, dy))
                          for inv, xe, ye, dx, dy in self.line.segments()]
        self._goal = list(zip(path._gx.tolist(), path._gy.tolist(), strict=True))
        self._active = path.active.tolist()
        self._all_active = path.all_active
        self._path_params = path.float_params(dt)
        self._vr_params = vr.float_params(dt)
        bank = self.bank
        self._pids = (self.polar.linear, self.polar.angular, bank.linear, bank.angular)
        self._pid_ops = [pid.float_operands(dt) for pid in self._pids]
        states = [pid.float_state() for pid in self._pids]
        self._integral = [list(state[0]) for state in states]
        self._prev = [list(state[1]) for state in states]
        self._unsat = [None if state[2] is None else list(state[2]) for state in states]
        self._raw = [[0.0] * self.n for _ in states]  # every robot's is set by a step
        for pid in self._pids:
            pid._scalar_out = False  # as evaluate_floats leaves it
        self._limits = (bank._max_force if bank._limit_force else None,
                        bank._max_torque if bank._limit_torque else None)
        self._stepped = False
        self._dt = dt
        self.loaded = True

    def control(self, dt: float) -> tuple[FloatArray, FloatArray] | None:
        """Force (N) and torque (N m) of a steady period ``dt`` (s), or None when some
        robot reaches its waypoint or stalls in it (nothing is changed then)."""
        if not self.loaded or dt != self._dt:
            self.unload()
            self._load(dt)
        bank, path = self.bank, self.path
        world = bank.observations.world
        x, y, theta, v, w = world.floats()
        threshold, progress_distance, stall_timeout = self._path_params
        accel_dt, v_max, two_decel = self._vr_params
        best, timer, active = self._best[:], self._timer[:], self._active
        p, v_old, distance = self._p, self._v, self._distance
        n = self.n
        p_new, v_out, capped, brake, v_new = [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n
        xt, yt, dx, dy = [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n
        for i, ((gx, gy), (inv, end, delta)) in enumerate(zip(self._goal, self._segments,
                                                               strict=True)):
            # arrival and progress (Path2D), before anything is kept
            dist, reached, progress, timer[i] = progress_law(
                x[i] - gx, y[i] - gy, best[i], timer[i], dt, threshold[i],
                progress_distance[i], math.sqrt)
            if progress:
                best[i], timer[i] = dist, 0.0
            if (reached or timer[i] >= stall_timeout[i]) and active[i]:
                self.unload()
                return None
            # the segment motion (StraightLine2DMotion.evaluate_floats)
            d = distance[i]
            p_new[i], v_out[i], capped[i], brake[i], v_new[i] = profile_law(
                p[i], v_old[i], d, accel_dt[i], v_max[i], two_decel[i], dt, math.sqrt, fmin)
            xt[i], yt[i] = target_i = line_target(d, p_new[i], inv, end, delta)
            dx[i], dy[i] = target_i[0] - x[i], target_i[1] - y[i]
        self._best, self._timer = best, timer
        self._p, self._v, self._pending = p_new, v_out, (v_old, capped, brake, v_new)
        self._stepped = True
        target = np.array((xt, yt))
        self.line.target_rows = target
        path.reached = path.newly_completed = path.newly_stalled = path._no_flags
        path.any_reached = path.any_stalled = False
        return self._loops(target, dx, dy, theta, v, w)

    def _loops(self, target: FloatArray, dx: list[float], dy: list[float], theta: list[float],
               v: list[float], w: list[float]) -> tuple[FloatArray, FloatArray]:
        """The polar controller (Polar2DController.evaluate_floats) on the offsets ``dx``,
        ``dy`` (m) to the targets ``target``, the hold of done robots and the speed loops
        with the limits (ControlBank.close_loops), robot by robot; the four PIDSat loops'
        state stays in the lane's lists until unload."""
        bank = self.bank
        bearing = np.arctan2(dy, dx).tolist()
        (i_d, i_h, i_v, i_w), (p_d, p_h, p_v, p_w) = self._integral, self._prev
        (u_d, u_h, u_v, u_w), (r_d, r_h, r_v, r_w) = self._unsat, self._raw
        (kp_d, kd_d, sat_d, ki_d, dt_d, int_d, der_d), (
            kp_h, kd_h, sat_h, ki_h, dt_h, int_h, der_h), (
            kp_v, kd_v, sat_v, ki_v, dt_v, int_v, der_v), (
            kp_w, kd_w, sat_w, ki_w, dt_w, int_w, der_w) = self._pid_ops
        active, n = self._active, self.n
        speed_v, speed_w, force, torque = [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n
        for i, th in enumerate(theta):
            e, e_h, _ = polar_law(bearing[i], dx[i], dy[i], th, math.sqrt, frint, ffloor,
                                  _FLOAT_CONSTANTS)
            vt, r_d[i], i_d[i] = pid_float(e, p_d[i], i_d[i], None if u_d is None else u_d[i],
                                           kp_d[i], ki_d[i], kd_d[i], sat_d[i], dt_d, int_d,
                                           der_d)
            p_d[i] = e
            if u_d is not None:
                u_d[i] = vt == r_d[i]
            wt, r_h[i], i_h[i] = pid_float(e_h, p_h[i], i_h[i],
                                           None if u_h is None else u_h[i], kp_h[i], ki_h[i],
                                           kd_h[i], sat_h[i], dt_h, int_h, der_h)
            p_h[i] = e_h
            if u_h is not None:
                u_h[i] = wt == r_h[i]
            if not active[i]:  # done robots hold still
                vt = wt = 0.0
            speed_v[i], speed_w[i] = vt, wt
            e = vt - v[i]
            f, r_v[i], i_v[i] = pid_float(e, p_v[i], i_v[i], None if u_v is None else u_v[i],
                                          kp_v[i], ki_v[i], kd_v[i], sat_v[i], dt_v, int_v,
                                          der_v)
            p_v[i] = e
            if u_v is not None:
                u_v[i] = f == r_v[i]
            e = wt - w[i]
            t, r_w[i], i_w[i] = pid_float(e, p_w[i], i_w[i], None if u_w is None else u_w[i],
                                          kp_w[i], ki_w[i], kd_w[i], sat_w[i], dt_w, int_w,
                                          der_w)
            p_w[i] = e
            if u_w is not None:
                u_w[i] = t == r_w[i]
            force[i], torque[i] = f, t
        limits = self._limits
        if limits[0] is not None:
            force = fclamp(force, limits[0])
        if limits[1] is not None:
            torque = fclamp(torque, limits[1])
        bank.target_x, bank.target_y = target[0], target[1]
        bank._speed_targets = (speed_v, speed_w)
        return np.array(force), np.array(torque)

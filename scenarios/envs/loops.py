"""The agents' control period of a Simulation, over every robot of a batch at once.

:class:`AgentLoops` does for the batch kernel (:mod:`.batch`) what one control period of
:class:`~robotarena.scenarios.run.bank.ControlBank` does for robots driven by
:class:`~.slot.ActionSlot` under the goal tasks that :class:`~.prepare.Prepared` gives
them, in the same order and with the same arithmetic:

1. an ACTIVE robot within ``control.motion.threshold`` of its goal (the path follower's
   arrival, ``sqrt(ex^2 + ey^2) < threshold``) or within the goal task's tolerance
   (``hypot(ex, ey) < tolerance``) is completed;
2. completed robots are held: zero speed targets through their speed loops;
3. the actions go through the PIDSat speed loops of the robots' ``control`` sections
   (``speed``: v m/s and w rad/s targets) or straight to the engine (``wrench``: force N and
   torque N m; the speed loops idle with zero error);
4. force and torque are clamped to each robot's limits.

Up to SCALAR_MAX robots the period runs on Python floats, robot by robot, as the bank
does (the same numbers). Units SI; goals in the engine space's frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from robotarena.control import SCALAR_MAX
from robotarena.control._arrays import BoolArray, FloatArray, IntArray, fclamp
from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.run.bank import speed_loop


def within(ex: float, ey: float, tolerance: float) -> bool:
    """``np.hypot(ex, ey) < tolerance`` (the goal task's test) on floats: math.hypot, which
    may differ from numpy's in the last bit, decides unless it is that close."""
    gap = math.hypot(ex, ey)
    if abs(gap - tolerance) > 1e-9 * tolerance:
        return gap < tolerance
    return bool(np.hypot(ex, ey) < tolerance)


class AgentLoops:
    """The control state of ``count`` copies of ``robots`` (rows copy by copy): goals,
    completion, speed loops, limits, and which robots are parked (no force at all).

    Args:
        robots: one world's resolved robots (their ``control`` sections).
        specs: their specs (force and torque limits).
        count: the copies (worlds).
        tolerances: one world's goal tolerances, m.
        wrench: whether the actions are force and torque (else speed targets).
    """

    def __init__(self, robots: Sequence[Any], specs: Sequence[RobotSpec], count: int,
                 tolerances: FloatArray, wrench: bool) -> None:
        ctl = [r.control for r in robots]
        self.linear = speed_loop([c.linear_speed for c in ctl] * count)
        self.angular = speed_loop([c.angular_speed for c in ctl] * count)
        self.threshold = np.tile([float(c.motion.threshold) for c in ctl], count)
        self.tolerance = np.tile(tolerances, count)
        self.max_force = np.tile([float(s.max_force) for s in specs], count)
        self.max_torque = np.tile([float(s.max_torque) for s in specs], count)
        self._limit_force = bool(np.isfinite(self.max_force).any())
        self._limit_torque = bool(np.isfinite(self.max_torque).any())
        self.wrench = bool(wrench)
        self.total = total = count * len(robots)
        self.few = total <= SCALAR_MAX
        self.goal = np.zeros((total, 2))
        self.active = np.ones(total, dtype=bool)
        """The path status ACTIVE: not yet completed."""
        self.frozen = np.zeros(total, dtype=bool)
        self.action = np.zeros((total, 2))
        self.force, self.torque = np.zeros(total), np.zeros(total)
        self._max_force_floats = self.max_force.tolist()
        self._max_torque_floats = self.max_torque.tolist()
        self._active_floats = self.active.tolist()
        self._goal_floats = self._floats_of_goals()
        self._action_floats: list[list[float]] = []
        self._commands: tuple[list[float], list[float]] = ([], [])
        self._any_frozen = False

    def _floats_of_goals(self) -> tuple[list[float], ...]:
        return (self.goal[:, 0].tolist(), self.goal[:, 1].tolist(), self.threshold.tolist(),
                self.tolerance.tolist())

    def set_goals(self, rows: IntArray | slice, goals: FloatArray) -> None:
        """The goals (m, the space's frame) of robots ``rows``."""
        self.goal[rows] = goals
        if self.few:  # the float path's copy (a few robots: cheap)
            self._goal_floats = self._floats_of_goals()

    def restart(self, rows: IntArray) -> None:
        """Robots ``rows`` begin a new episode: ACTIVE, not parked, speed loops zeroed."""
        picked = rows.tolist()
        self.linear.reset(picked)
        self.angular.reset(picked)
        self.active[rows] = True
        self._active_floats = self.active.tolist()
        self.frozen[rows] = False
        self._any_frozen = bool(self.frozen.any())
        self.force[rows] = self.torque[rows] = 0.0

    def park(self, rows: IntArray) -> None:
        """Robots ``rows`` get no force and no torque until they restart."""
        self.frozen[rows] = True
        self._any_frozen = True

    def set_action(self, action: FloatArray) -> None:
        """The action of every robot (total, 2), held until the next one."""
        self.action = action
        if self.few:
            self._action_floats = action.tolist()
            self._commands = (action[:, 0].tolist(), action[:, 1].tolist())

    def period(self, dt: float, state: tuple[Any, ...]) -> None:
        """One control period of ``dt`` s from the state ``(x, y, v, w)`` (the engine
        arena's arrays, or its floats when :attr:`few`): :attr:`force`, :attr:`torque`."""
        if self.few:
            self._period_floats(dt, *state)
            return
        x, y, v, w = state
        active = self.active
        ex, ey = x - self.goal[:, 0], y - self.goal[:, 1]
        arrived = np.sqrt(ex * ex + ey * ey) < self.threshold  # the path follower's rule
        reached = np.hypot(ex, ey) < self.tolerance  # the goal task's
        newly = active & (arrived | reached)
        if newly.any():
            active &= ~newly
            self._active_floats = active.tolist()
        if self.wrench:
            v_t, w_t = np.where(active, v, 0.0), np.where(active, w, 0.0)
        else:
            v_t = np.where(active, self.action[:, 0], 0.0)
            w_t = np.where(active, self.action[:, 1], 0.0)
        force = np.asarray(self.linear.evaluate(dt, v_t, v), dtype=np.float64)
        torque = np.asarray(self.angular.evaluate(dt, w_t, w), dtype=np.float64)
        if self.wrench:
            force = np.where(active, self.action[:, 0], force)
            torque = np.where(active, self.action[:, 1], torque)
        if self._limit_force:
            force = np.minimum(np.maximum(force, -self.max_force), self.max_force)
        if self._limit_torque:
            torque = np.minimum(np.maximum(torque, -self.max_torque), self.max_torque)
        if self._any_frozen:
            force[self.frozen] = torque[self.frozen] = 0.0
        self.force, self.torque = force, torque

    def _period_floats(self, dt: float, xs: list[float], ys: list[float], vs: list[float],
                       ws: list[float]) -> None:
        """:meth:`period` on Python floats, robot by robot (at most SCALAR_MAX robots,
        where numpy's calls cost more than the arithmetic): the same numbers."""
        active = self._active_floats
        gx, gy, threshold, tolerance = self._goal_floats
        for i, on in enumerate(active):
            if on:
                ex, ey = xs[i] - gx[i], ys[i] - gy[i]
                if math.sqrt(ex * ex + ey * ey) < threshold[i] or within(ex, ey, tolerance[i]):
                    active[i] = False
                    self.active[i] = False
        action = self._action_floats
        if self.wrench:
            v_t = [v if on else 0.0 for v, on in zip(vs, active, strict=True)]
            w_t = [w if on else 0.0 for w, on in zip(ws, active, strict=True)]
        elif all(active):
            v_t, w_t = self._commands
        else:
            v_t = [a[0] if on else 0.0 for a, on in zip(action, active, strict=True)]
            w_t = [a[1] if on else 0.0 for a, on in zip(action, active, strict=True)]
        force = self.linear.evaluate_floats(dt, [a - b for a, b in zip(v_t, vs, strict=True)])
        torque = self.angular.evaluate_floats(dt, [a - b for a, b in zip(w_t, ws, strict=True)])
        if self.wrench:
            force = [a[0] if on else f for a, f, on in zip(action, force, active, strict=True)]
            torque = [a[1] if on else t for a, t, on in zip(action, torque, active,
                                                            strict=True)]
        if self._limit_force:
            force = fclamp(force, self._max_force_floats)
        if self._limit_torque:
            torque = fclamp(torque, self._max_torque_floats)
        if self._any_frozen:
            frozen = self.frozen.tolist()
            force = [0.0 if off else f for f, off in zip(force, frozen, strict=True)]
            torque = [0.0 if off else t for t, off in zip(torque, frozen, strict=True)]
        self.force, self.torque = np.array(force), np.array(torque)

    @property
    def completed(self) -> BoolArray:
        """Per robot: its goal reached (no longer ACTIVE)."""
        return ~self.active

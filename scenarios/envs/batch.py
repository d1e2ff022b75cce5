"""Many worlds of one scenario in one engine space, stepped as one batch.

:class:`Batch` is how the environments step their worlds when the scenario allows it
(:func:`~.options.batch_refusal` says when it does not): world m is tile m of a
:class:`~robotarena.world.tiled.TiledArena` (the arena translated by its offset, with its
own walls and obstacles), so one ``space.step`` moves every robot of every world and the
numpy stages around it run once over all of them. A world's new episode puts its robots
back at rest at their new starts (:meth:`EngineCylinders.place`: fresh grip joints, no
position-correction velocity left over) and zeroes their speed loops' state, so it starts
as a freshly built Simulation does.

Each world does what the Simulation of a single environment does, in the same order and
with the same arithmetic (the engine arena, the robots' PIDSat speed loops from their
``control`` sections, their force and torque limits): on every control period its agents'
goals are checked (the path follower's arrival within ``control.motion.threshold``, and the
goal task's tolerance), done agents are held at zero speed targets, the actions go through
the speed loops (``speed``) or straight to the engine (``wrench``), then the arena steps;
contacts begun are counted per robot; a robot that is not finite or has left its tile's
arena ends its world's episode (its robots get no more force until the world restarts).

With one world (tile 0 lies at the origin) the trajectories are the single environment's
bit for bit. With more, world m's coordinates carry its tile's offset, which rounds them
differently: measured within 1e-13 m of the single environments; the engine also orders
the contacts of one space its own way, so a robot touching two things at once can be
solved in another order than in a world alone (once measured: 7e-5 m in one of 6 worlds
after 9 s of random actions at dt 0.05 s). ``batched=False`` is bit for bit always.

Units SI (m, s, rad, N, N m); poses, goals and observations in each world's own frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control import SCALAR_MAX
from robotarena.control._arrays import BoolArray, FloatArray, fclamp
from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.checking.robot_errors import check_all_stable
from robotarena.scenarios.envs.observation import ObservationLayout, observe_many
from robotarena.scenarios.envs.prepare import Prepared
from robotarena.scenarios.envs.reward import (
    RewardFunction,
    RewardInputs,
    default_reward,
    rewards_of,
)
from robotarena.scenarios.run.bank import speed_loop
from robotarena.world.tiled import TiledArena, tile_offsets


@dataclass
class BatchStep:
    """One action step of the worlds stepped, per world and agent (M, A): ``rewards``,
    ``done`` (the agent's episode ended this step or before), ``reached`` (the goal, this
    step); per world (M,): ``over`` (every agent done), ``truncated`` (the duration came
    first) and ``diverged`` (a message, or "")."""

    rewards: FloatArray
    done: BoolArray
    reached: BoolArray
    over: BoolArray
    truncated: BoolArray
    diverged: list[str]


def _within(ex: float, ey: float, tolerance: float) -> bool:
    """``np.hypot(ex, ey) < tolerance`` (the goal task's test) on floats: math.hypot, which
    may differ from numpy's in the last bit, decides unless it is that close."""
    gap = math.hypot(ex, ey)
    if abs(gap - tolerance) > 1e-9 * tolerance:
        return gap < tolerance
    return bool(np.hypot(ex, ey) < tolerance)


class Batch:
    """``count`` worlds of ``prepared`` in one engine space (see the module docstring).

    Every robot of the scenario is an agent (A = N per world); rows of the state arrays run
    world by world (world m's robots are rows m N .. m N + N - 1).
    """

    def __init__(self, prepared: Prepared, count: int, layout: ObservationLayout,
                 reward: RewardFunction, terminate_on_collision: bool,
                 draws: list[tuple[int, FloatArray | None, FloatArray]]) -> None:
        base = prepared.base
        self.prepared, self.layout, self.reward = prepared, layout, reward
        self.terminate_on_collision = bool(terminate_on_collision)
        robots = base.robots_resolved()
        self.count, self.n = count, len(robots)
        self.dt = float(base.dt)
        self.control_every = int(base.control_every)
        self.control_dt = self.dt * self.control_every
        self.total_steps = round(float(base.duration) / self.dt)
        specs: list[RobotSpec] = [r.spec() for r in robots]
        check_all_stable(specs, self.dt)
        self.agents = np.arange(self.n, dtype=np.int64)
        self.offsets = tile_offsets(count, prepared.size)
        self.row_offset = np.repeat(self.offsets, self.n, axis=0)
        self.radius = np.tile(prepared.radius, count)
        ctl = [r.control for r in robots]
        self.linear = speed_loop([c.linear_speed for c in ctl] * count)
        self.angular = speed_loop([c.angular_speed for c in ctl] * count)
        self.threshold = np.tile([float(c.motion.threshold) for c in ctl], count)
        self.tolerance = np.tile(prepared.tolerances, count)
        self.max_force = np.tile([float(s.max_force) for s in specs], count)
        self.max_torque = np.tile([float(s.max_torque) for s in specs], count)
        self._limit_force = bool(np.isfinite(self.max_force).any())
        self._limit_torque = bool(np.isfinite(self.max_torque).any())
        self.wrench = prepared.action == "wrench"
        total = count * self.n
        self.goal = np.zeros((total, 2))  # the space's frame
        self.active = np.ones(total, dtype=bool)  # the path status ACTIVE
        self.done = np.zeros((count, self.n), dtype=bool)
        self.collisions = np.zeros(total, dtype=np.int64)
        self.baseline = np.zeros(total, dtype=np.int64)  # the counts when the episode began
        self.last = np.zeros(total, dtype=np.int64)  # the counts at the last outcome
        self.steps = np.zeros(count, dtype=np.int64)
        self.action = np.zeros((total, 2))
        self.force, self.torque = np.zeros(total), np.zeros(total)
        self.frozen = np.zeros(total, dtype=bool)
        starts = np.tile(prepared.starts, (count, 1))
        for m, (_, drawn, goals) in enumerate(draws):
            rows = self._rows(m)
            if drawn is not None:
                starts[rows] = drawn
            self.goal[rows] = goals + self.offsets[m]
        starts[:, :2] += self.row_offset
        self.arena = TiledArena(prepared.size, prepared.obstacles, specs * count, starts,
                                self.offsets)
        self.distance = self._distance()
        self._width, self._height = prepared.size
        self._tiles_floats = (self.row_offset[:, 0].tolist(), self.row_offset[:, 1].tolist(),
                              self.radius.tolist())
        self._max_force_floats = self.max_force.tolist()
        self._max_torque_floats = self.max_torque.tolist()
        self._action_floats: list[list[float]] = []
        self._commands: tuple[list[float], list[float]] = ([], [])
        self._floats = self._goal_floats()
        self._active_floats = self.active.tolist()
        self._any_frozen = False

    def _goal_floats(self) -> tuple[list[float], list[float], list[float], list[float]]:
        return (self.goal[:, 0].tolist(), self.goal[:, 1].tolist(), self.threshold.tolist(),
                self.tolerance.tolist())

    def _rows(self, m: int) -> slice:
        return slice(m * self.n, (m + 1) * self.n)

    # ------------------------------------------------------------------ episodes
    def restart(self, worlds: list[int],
                draws: list[tuple[int, FloatArray | None, FloatArray]]) -> None:
        """New episodes for ``worlds`` from their draws (:meth:`Prepared.draw`)."""
        if not worlds:
            return
        prepared = self.prepared
        rows = np.concatenate([np.arange(m * self.n, (m + 1) * self.n) for m in worlds])
        poses = np.zeros((rows.size, 3))
        for k, (m, (_, drawn, goals)) in enumerate(zip(worlds, draws, strict=True)):
            block = slice(k * self.n, (k + 1) * self.n)
            poses[block] = prepared.starts if drawn is None else drawn
            poses[block, :2] += self.offsets[m]
            self.goal[self._rows(m)] = goals + self.offsets[m]
        self.arena.place(rows, poses)
        self._floats = self._goal_floats()
        self.linear.reset(rows.tolist())
        self.angular.reset(rows.tolist())
        self.active[rows] = True
        self._active_floats = self.active.tolist()
        self.frozen[rows] = False
        self._any_frozen = bool(self.frozen.any())
        self.force[rows] = self.torque[rows] = 0.0
        self.baseline[rows] = self.last[rows] = self.collisions[rows]
        picked = np.array(worlds, dtype=np.int64)
        self.done[picked] = False
        self.steps[picked] = 0
        self.distance[rows] = self._distance()[rows]

    def _distance(self) -> FloatArray:
        arena = self.arena
        return np.hypot(arena.x - self.goal[:, 0], arena.y - self.goal[:, 1])

    # ------------------------------------------------------------------ stepping
    def _control(self) -> None:
        """One control period of every robot: goals checked, force and torque (N, N m)."""
        arena = self.arena
        x, y, v, w = arena.x, arena.y, arena.v, arena.w
        active = self.active
        ex, ey = x - self.goal[:, 0], y - self.goal[:, 1]
        arrived = np.sqrt(ex * ex + ey * ey) < self.threshold  # the path follower's rule
        within = np.hypot(ex, ey) < self.tolerance  # the goal task's
        newly = active & (arrived | within)
        if newly.any():
            active &= ~newly
            self._active_floats = active.tolist()
        if self.wrench:
            v_t, w_t = np.where(active, v, 0.0), np.where(active, w, 0.0)
        else:
            v_t = np.where(active, self.action[:, 0], 0.0)
            w_t = np.where(active, self.action[:, 1], 0.0)
        force = np.asarray(self.linear.evaluate(self.control_dt, v_t, v), dtype=np.float64)
        torque = np.asarray(self.angular.evaluate(self.control_dt, w_t, w), dtype=np.float64)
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

    def _control_floats(self) -> None:
        """:meth:`_control` on Python floats, robot by robot (a batch of at most SCALAR_MAX
        robots, where numpy's calls cost more than the arithmetic): the same numbers."""
        xs, ys, _, vs, ws = self.arena.floats()
        active = self._active_floats
        gx, gy, threshold, tolerance = self._floats
        for i, on in enumerate(active):
            if on:
                ex, ey = xs[i] - gx[i], ys[i] - gy[i]
                if math.sqrt(ex * ex + ey * ey) < threshold[i] or _within(ex, ey, tolerance[i]):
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
        dt = self.control_dt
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

    def _sound_floats(self) -> bool:
        """True when every robot is surely finite and inside its tile (at most SCALAR_MAX
        robots, on the floats); False sends the caller to :meth:`_unsound`."""
        xs, ys, ths, vs, ws = self.arena.floats()
        if not math.isfinite(sum(xs) + sum(ys) + sum(ths) + sum(vs) + sum(ws)):
            return False
        ox, oy, radius = self._tiles_floats
        width, height = self._width, self._height
        for x, y, a, b, r in zip(xs, ys, ox, oy, radius, strict=True):
            if not (-r <= x - a <= width + r and -r <= y - b <= height + r):
                return False
        return True

    def _unsound(self) -> BoolArray:
        """Per robot: not finite, or outside its tile's arena (by more than its radius)."""
        arena = self.arena
        x = arena.x - self.row_offset[:, 0]
        y = arena.y - self.row_offset[:, 1]
        r = self.radius
        total = x + y + arena.theta + arena.v + arena.w
        return ~np.isfinite(total) | (x < -r) | (x > self._width + r) | (y < -r) | (
            y > self._height + r)

    def step(self, actions: FloatArray, stepping: BoolArray) -> BatchStep:
        """One action step: ``actions`` (M, A, 2), checked by the caller; the worlds not
        ``stepping`` (M,) move too but their outcome is not asked for (they restart)."""
        live = ~self.done & stepping[:, None]
        self.action = np.where(live[..., None], actions, 0.0).reshape(-1, 2)
        diverged = [""] * self.count
        few = self.count * self.n <= SCALAR_MAX
        control = self._control_floats if few else self._control
        if few:
            self._action_floats = self.action.tolist()
            self._commands = (self.action[:, 0].tolist(), self.action[:, 1].tolist())
        arena = self.arena
        for k in range(self.prepared.steps_per_action):
            if k % self.control_every == 0:
                control()
            arena.step(self.dt, self.force, self.torque)
            events = arena.contact_changes()
            if events.begin_a.size:
                np.add.at(self.collisions, events.begin_a, 1)
                robot_b = events.begin_b[events.begin_b >= 0]
                np.add.at(self.collisions, robot_b, 1)
            if few and self._sound_floats():
                continue
            bad = self._unsound()
            if bad.any():
                self._diverge(bad, stepping, diverged, k + 1)
        self.steps += self.prepared.steps_per_action
        return self._outcome(stepping, diverged)

    def _diverge(self, bad: BoolArray, stepping: BoolArray, diverged: list[str],
                 taken: int) -> None:
        """Name each world's first diverged robot (once); its robots are given no more
        force or torque until the world restarts."""
        arena = self.arena
        for row in np.flatnonzero(bad & ~self.frozen).tolist():
            m = row // self.n
            if diverged[m] or not stepping[m]:
                continue
            name = self.prepared.names[row % self.n]
            x = float(arena.x[row] - self.row_offset[row, 0])
            y = float(arena.y[row] - self.row_offset[row, 1])
            what = "non-finite state" if not math.isfinite(x + y) else (
                f"left the arena at ({x:.4g}, {y:.4g}) m")
            steps = int(self.steps[m]) + taken
            diverged[m] = (f"robot {name!r}: {what} at step {steps} "
                           f"(t = {steps * self.dt:.6g} s)")
            self.frozen[self._rows(m)] = True
            self._any_frozen = True

    def _outcome(self, stepping: BoolArray, diverged: list[str]) -> BatchStep:
        m, a = self.count, self.n
        before = self.distance
        self.distance = self._distance()
        begun = (self.collisions - self.last).reshape(m, a)
        self.last = self.collisions.copy()
        live = ~self.done & stepping[:, None]
        completed = ~self.active.reshape(m, a)
        reached = completed & live
        rewards = np.where(live, self._rewards(before, begun, reached), 0.0)
        ended = reached.copy()
        if self.terminate_on_collision:
            ended |= begun > 0
        gone = np.array([bool(d) for d in diverged])
        ended |= gone[:, None] & live
        self.done |= ended & stepping[:, None]
        over = self.done.all(axis=1)
        truncated = (self.steps >= self.total_steps) & ~over
        return BatchStep(rewards, self.done.copy(), reached, over & stepping,
                         truncated & stepping, diverged)

    def _rewards(self, before: FloatArray, begun: NDArray[np.int64], reached: BoolArray
                 ) -> FloatArray:
        m, a = self.count, self.n
        arena = self.arena
        x = (arena.x - self.row_offset[:, 0]).reshape(m, a)
        y = (arena.y - self.row_offset[:, 1]).reshape(m, a)
        theta, v, w = (arena.theta.reshape(m, a), arena.v.reshape(m, a),
                       arena.w.reshape(m, a))
        distance, before2 = self.distance.reshape(m, a), before.reshape(m, a)
        action = self.action.reshape(m, a, 2)
        never = np.zeros((m, a), dtype=bool)
        t = self.steps * self.dt
        if self.reward is default_reward:  # elementwise: every world at once
            inputs = RewardInputs(before2, distance, begun, reached, never, x, y, theta, v, w,
                                  action, 0.0, self.prepared.action_dt)
            return np.asarray(default_reward(inputs), dtype=np.float64)
        out = np.zeros((m, a))
        for k in range(m):
            inputs = RewardInputs(before2[k], distance[k], begun[k], reached[k], never[k],
                                  x[k], y[k], theta[k], v[k], w[k], action[k], float(t[k]),
                                  self.prepared.action_dt)
            out[k] = rewards_of(self.reward, inputs)
        return out

    # ------------------------------------------------------------------ reading
    def observe(self) -> NDArray[np.float32]:
        """Every world's agents' observations now, (M, A, size) float32."""
        m, a = self.count, self.n
        arena = self.arena
        state = ((arena.x - self.row_offset[:, 0]).reshape(m, a),
                 (arena.y - self.row_offset[:, 1]).reshape(m, a),
                 arena.theta.reshape(m, a), arena.v.reshape(m, a), arena.w.reshape(m, a))
        goals = (self.goal - self.row_offset).reshape(m, a, 2)
        return observe_many(self.layout, self.agents, state, goals, None)

    def state(self) -> FloatArray:
        """Every world's robots' (x, y, theta, v, w) in its own frame, (M, N, 5) float64."""
        arena = self.arena
        x = arena.x - self.row_offset[:, 0]
        y = arena.y - self.row_offset[:, 1]
        return np.stack([x, y, arena.theta, arena.v, arena.w], axis=1).reshape(
            self.count, self.n, 5)

    def infos(self) -> dict[str, Any]:
        """Per world (M,) ``t`` s; per world and agent (M, A) ``distance`` m,
        ``is_success``, ``collisions``; ``goal`` (M, A, 2) m and ``pose`` (M, A, 3)."""
        m, a = self.count, self.n
        arena = self.arena
        x = arena.x - self.row_offset[:, 0]
        y = arena.y - self.row_offset[:, 1]
        return {"t": self.steps * self.dt,
                "distance": self.distance.reshape(m, a).copy(),
                "is_success": ~self.active.reshape(m, a),
                "collisions": (self.collisions - self.baseline).reshape(m, a),
                "goal": (self.goal - self.row_offset).reshape(m, a, 2),
                "pose": np.stack([x, y, arena.theta], axis=1).reshape(m, a, 3),
                "agent_terminated": self.done.copy()}

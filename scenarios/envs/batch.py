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
differently in the last bits, and the engine orders the contacts of one space its own way:
while no robot touches two things at once the worlds stay within 1e-13 m of their single
environments (measured); in piles the contact order differs and the worlds drift apart as
any two runs differing in the last bit do (measured over 300 action steps: 0.06 m in
``pileup``, 0.13 m in randomized ``warehouse``). ``batched=False`` is bit for bit always.

Units SI (m, s, rad, N, N m); poses, goals and observations in each world's own frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import BoolArray, FloatArray
from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.checking.robot_errors import check_all_stable
from robotarena.scenarios.envs.loops import AgentLoops
from robotarena.scenarios.envs.observation import ObservationLayout, observe_many
from robotarena.scenarios.envs.prepare import Prepared
from robotarena.scenarios.envs.reward import (
    RewardFunction,
    RewardInputs,
    default_reward,
    rewards_of,
)
from robotarena.world.tiled import TiledArena, tile_offsets

Draw = tuple[int, FloatArray | None, FloatArray]
"""What :meth:`Prepared.draw` gives an episode: seed, starts (or None), goals."""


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


class Batch:
    """``count`` worlds of ``prepared`` in one engine space (see the module docstring).

    Every robot of the scenario is an agent (A = N per world); rows of the state arrays run
    world by world (world m's robots are rows m N .. m N + N - 1).
    """

    def __init__(self, prepared: Prepared, count: int, layout: ObservationLayout,
                 reward: RewardFunction, terminate_on_collision: bool,
                 draws: list[Draw]) -> None:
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
        self.loops = AgentLoops(robots, specs, count, prepared.tolerances,
                                prepared.action == "wrench")
        total = count * self.n
        self.goal_local = np.zeros((total, 2))
        """Each robot's goal in its world's own frame, m, as drawn."""
        self.starts = np.tile(prepared.starts, (count, 1))
        """The episodes' starts, the space's frame (m, m, rad)."""
        self.snapshots: dict[int, FloatArray] = {}
        """A diverged world's robots' (x, y, theta, v, w), own frame, (N, 5), as they were
        when it diverged (its robots are parked at their starts until it restarts)."""
        self.done = np.zeros((count, self.n), dtype=bool)
        self.collisions = np.zeros(total, dtype=np.int64)
        self.baseline = np.zeros(total, dtype=np.int64)  # the counts when the episode began
        self.last = np.zeros(total, dtype=np.int64)  # the counts at the last outcome
        self.steps = np.zeros(count, dtype=np.int64)
        self._raw_actions = np.zeros((count, self.n, 2))
        self._taken = np.zeros(count, dtype=np.int64)
        for m, draw in enumerate(draws):
            self._set_episode(m, draw)
        self.arena = TiledArena(prepared.size, prepared.obstacles, specs * count, self.starts,
                                self.offsets)
        self.distance = self._distance()
        self._width, self._height = prepared.size
        self._tiles_floats = (self.row_offset[:, 0].tolist(), self.row_offset[:, 1].tolist(),
                              self.radius.tolist())

    def _rows(self, m: int) -> slice:
        return slice(m * self.n, (m + 1) * self.n)

    def _set_episode(self, m: int, draw: Draw) -> None:
        """World m's starts and goals from its draw (the space's frame and its own)."""
        _, drawn, goals = draw
        rows = self._rows(m)
        self.starts[rows] = self.prepared.starts if drawn is None else drawn
        self.starts[rows, :2] += self.offsets[m]
        self.goal_local[rows] = goals
        self.loops.set_goals(rows, goals + self.offsets[m])
        self.snapshots.pop(m, None)

    @property
    def force(self) -> FloatArray:
        """The force of the last control period per robot, N."""
        return self.loops.force

    @property
    def torque(self) -> FloatArray:
        """The torque of the last control period per robot, N m."""
        return self.loops.torque

    # ------------------------------------------------------------------ episodes
    def restart(self, worlds: list[int], draws: list[Draw]) -> None:
        """New episodes for ``worlds`` from their draws (:meth:`Prepared.draw`)."""
        if not worlds:
            return
        for m, draw in zip(worlds, draws, strict=True):
            self._set_episode(m, draw)
        rows = np.concatenate([np.arange(m * self.n, (m + 1) * self.n) for m in worlds])
        self.arena.place(rows, self.starts[rows])
        self.loops.restart(rows)
        self.baseline[rows] = self.last[rows] = self.collisions[rows]
        picked = np.array(worlds, dtype=np.int64)
        self.done[picked] = False
        self.steps[picked] = 0
        self.distance[rows] = self._distance()[rows]

    def _distance(self) -> FloatArray:
        x, y = self._state()[:2]
        return np.hypot(x - self.goal_local[:, 0], y - self.goal_local[:, 1])

    def _state(self) -> tuple[FloatArray, ...]:
        """``(x, y, theta, v, w)`` of every robot (N M,), each world's own frame (a
        diverged world: as it was when it diverged)."""
        arena = self.arena
        state = (arena.x - self.row_offset[:, 0], arena.y - self.row_offset[:, 1],
                 arena.theta, arena.v, arena.w)
        if not self.snapshots:
            return state
        out = tuple(np.array(part, dtype=np.float64) for part in state)
        for m, snap in self.snapshots.items():
            for part, column in zip(out, snap.T, strict=True):
                part[self._rows(m)] = column
        return out

    # ------------------------------------------------------------------ stepping
    def step(self, actions: FloatArray, stepping: BoolArray) -> BatchStep:
        """One action step: ``actions`` (M, A, 2), checked by the caller; the worlds not
        ``stepping`` (M,) move too but their outcome is not asked for (they restart)."""
        live = ~self.done & stepping[:, None]
        self._raw_actions = actions
        loops, arena = self.loops, self.arena
        loops.set_action(np.where(live[..., None], actions, 0.0).reshape(-1, 2))
        diverged = [""] * self.count
        before = self.steps.copy()
        for k in range(self.prepared.steps_per_action):
            if k % self.control_every == 0:
                if loops.few:
                    xs, ys, _, vs, ws = arena.floats()
                    loops.period(self.control_dt, (xs, ys, vs, ws))
                else:
                    loops.period(self.control_dt, (arena.x, arena.y, arena.v, arena.w))
            arena.step(self.dt, loops.force, loops.torque)
            events = arena.contact_changes()
            if events.begin_a.size:
                np.add.at(self.collisions, events.begin_a, 1)
                robot_b = events.begin_b[events.begin_b >= 0]
                np.add.at(self.collisions, robot_b, 1)
            if loops.few and self._sound_floats():
                continue
            bad = self._unsound()
            if bad.any():
                self._diverge(bad, stepping, diverged, k + 1)
        self.steps += self.prepared.steps_per_action
        for m, message in enumerate(diverged):
            if message:  # its clock stopped at the step it diverged, as a Simulation's does
                self.steps[m] = before[m] + self._taken[m]
        return self._outcome(stepping, diverged)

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

    def _diverge(self, bad: BoolArray, stepping: BoolArray, diverged: list[str],
                 taken: int) -> None:
        """Name each world's first diverged robot (once) as a Simulation does, keep its
        world's state as it is now (what the world reports until it restarts, as a
        Simulation stops there) and park its robots at rest at their starts, without force
        or torque, until the world restarts."""
        x, y, theta, v, w = self._state()
        parked: list[int] = []
        for row in np.flatnonzero(bad & ~self.loops.frozen).tolist():
            m = row // self.n
            if diverged[m] or not stepping[m]:
                continue
            name = self.prepared.names[row % self.n]
            total = float(x[row] + y[row] + theta[row] + v[row] + w[row])
            what = "non-finite state" if not math.isfinite(total) else (
                f"left the arena at ({x[row]:.4g}, {y[row]:.4g}) m")
            steps = int(self.steps[m]) + taken
            diverged[m] = (f"robot {name!r}: {what} at step {steps} "
                           f"(t = {steps * self.dt:.6g} s)")
            self._taken[m] = taken
            rows = self._rows(m)
            self.snapshots[m] = np.stack([x[rows], y[rows], theta[rows], v[rows], w[rows]],
                                         axis=1)
            parked.extend(range(rows.start, rows.stop))
        if parked:
            picked = np.array(parked, dtype=np.int64)
            self.loops.park(picked)
            self.arena.place(picked, self.starts[picked])

    def _outcome(self, stepping: BoolArray, diverged: list[str]) -> BatchStep:
        m, a = self.count, self.n
        before = self.distance
        self.distance = self._distance()
        begun = (self.collisions - self.last).reshape(m, a)
        self.last = self.collisions.copy()
        live = ~self.done & stepping[:, None]
        completed = self.loops.completed.reshape(m, a)
        reached = completed & live
        rewards = np.where(live, self._rewards(before, begun, reached, stepping), 0.0)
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

    def _rewards(self, before: FloatArray, begun: NDArray[np.int64], reached: BoolArray,
                 stepping: BoolArray) -> FloatArray:
        """Per world and agent (M, A): the reward function on the step's outcome, with the
        actions as the caller gave them (a custom function: world by world, those stepping
        only)."""
        m, a = self.count, self.n
        x, y, theta, v, w = (part.reshape(m, a) for part in self._state())
        distance, before2 = self.distance.reshape(m, a), before.reshape(m, a)
        action = self._raw_actions
        never = np.zeros((m, a), dtype=bool)
        if self.reward is default_reward:  # elementwise: every world at once
            inputs = RewardInputs(before2, distance, begun, reached, never, x, y, theta, v, w,
                                  action, 0.0, self.prepared.action_dt)
            return np.asarray(default_reward(inputs), dtype=np.float64)
        out = np.zeros((m, a))
        t = self.steps * self.dt
        for k in np.flatnonzero(stepping).tolist():
            inputs = RewardInputs(before2[k], distance[k], begun[k], reached[k], never[k],
                                  x[k], y[k], theta[k], v[k], w[k], action[k], float(t[k]),
                                  self.prepared.action_dt)
            out[k] = rewards_of(self.reward, inputs)
        return out

    # ------------------------------------------------------------------ reading
    def observe(self) -> NDArray[np.float32]:
        """Every world's agents' observations now, (M, A, size) float32."""
        m, a = self.count, self.n
        state = tuple(part.reshape(m, a) for part in self._state())
        return observe_many(self.layout, self.agents, state,
                            self.goal_local.reshape(m, a, 2), None)

    def state(self) -> FloatArray:
        """Every world's robots' (x, y, theta, v, w) in its own frame, (M, N, 5) float64."""
        return np.stack(self._state(), axis=1).reshape(self.count, self.n, 5)

    def infos(self) -> dict[str, Any]:
        """Per world (M,) ``t`` s; per world and agent (M, A) ``distance`` m,
        ``is_success``, ``collisions``; ``goal`` (M, A, 2) m and ``pose`` (M, A, 3)."""
        m, a = self.count, self.n
        x, y, theta = self._state()[:3]
        return {"t": self.steps * self.dt,
                "distance": self.distance.reshape(m, a).copy(),
                "is_success": self.loops.completed.reshape(m, a),
                "collisions": (self.collisions - self.baseline).reshape(m, a),
                "goal": self.goal_local.reshape(m, a, 2).copy(),
                "pose": np.stack([x, y, theta], axis=1).reshape(m, a, 3),
                "agent_terminated": self.done.copy()}

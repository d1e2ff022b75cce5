"""One world of an environment: its Simulation, the agents' actions, observations, rewards.

:class:`World` is what every environment class steps (``ArenaEnv``: one; ``ArenaVectorEnv``:
``num_envs`` of them). It owns nothing of Gymnasium: numpy in, numpy out. One action step
stores the agents' actions in their controller (:class:`~.slot.ActionSlot`) and calls
:meth:`Simulation.step` ``steps_per_action`` times (the engine keeps the scenario's dt),
exactly as ``robotarena run`` steps a scenario, then reads the goal distances, the
contacts begun and the path follower's statuses.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control import Path2D
from robotarena.control._arrays import BoolArray, FloatArray
from robotarena.scenarios.envs.observation import ObservationLayout, layout_for, observe
from robotarena.scenarios.envs.prepare import AGENT_CONTROLLER, Prepared
from robotarena.scenarios.envs.recording import EpisodeRecorder
from robotarena.scenarios.envs.reward import RewardFunction, RewardInputs, rewards_of
from robotarena.scenarios.envs.slot import ActionSlot
from robotarena.scenarios.run.simulation import Simulation


@dataclass
class StepResult:
    """One action step of one world, per agent (A,): observations (A, size) float32,
    rewards, ``terminated`` (the agent's episode ended this step or before), ``reached``
    (the goal, this step), ``truncated`` (the world reached the scenario's duration) and
    ``diverged`` (a message, or "")."""

    obs: NDArray[np.float32]
    rewards: FloatArray
    terminated: BoolArray
    reached: BoolArray
    truncated: bool
    diverged: str


def check_action(action: object, low: FloatArray, high: FloatArray, label: str) -> FloatArray:
    """``action`` as a float64 array of ``low``'s shape, finite and within [low, high];
    ValueError naming the first bad entry."""
    try:
        arr = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{label} {action!r:.60} is not numeric") from None
    if arr.shape != low.shape:
        if arr.size == low.size:
            arr = arr.reshape(low.shape)
        else:
            raise ValueError(f"{label} has shape {arr.shape}; expected {low.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{label} holds NaN or inf ({arr.tolist()}); actions must be finite")
    tol = 1e-6 * np.maximum(1.0, np.abs(high))  # float32 rounding of the bounds
    bad = (arr < low - tol) | (arr > high + tol)
    if bad.any():
        at = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"{label} {arr.tolist()} is outside the action space: entry {at} "
                         f"= {float(arr[at])!r} is not in "
                         f"[{float(low[at])!r}, {float(high[at])!r}]")
    return np.clip(arr, low, high)


def agent_info(info: dict[str, Any], k: int) -> dict[str, Any]:
    """Agent k's part of a world's :meth:`World.info`: t (s), goal (2,) m, distance m,
    pose (3,), collisions and is_success as plain Python numbers where scalar."""
    return {"t": info["t"], "goal": info["goal"][k], "distance": float(info["distance"][k]),
            "pose": info["pose"][k], "collisions": int(info["collisions"][k]),
            "is_success": bool(info["is_success"][k])}


def agent_layout(prepared: Prepared, neighbours: int | None) -> ObservationLayout:
    """The observation layout of ``prepared``'s agents (``neighbours``: k, None for the
    sensors' or the default); ValueError when the agents carry different lidars."""
    robots = prepared.base.robots_resolved()
    sensors = [robots[i].sensors for i in prepared.agents]
    ks = {s.neighbours.k for s in sensors if s.neighbours is not None}
    ranges = {s.neighbours.range for s in sensors if s.neighbours is not None}
    lidars = {(s.lidar.rays, s.lidar.range) if s.lidar else None for s in sensors}
    if len(lidars) > 1:
        raise ValueError("the agents must all carry the same lidar (rays, range) or none")
    lidar = lidars.pop()
    rays, reach = (0, 0.0) if lidar is None else (int(lidar[0]), float(lidar[1]))
    return layout_for(len(robots), neighbours, max(ks) if ks else None,
                      max(ranges) if ranges else None, rays, reach, prepared.size)


class World:
    """One world of ``prepared`` (see the module docstring).

    ``record_to``: a directory under which each episode is written as a run directory
    ``episode_NNNNNN`` (None: nothing is written).
    """

    def __init__(self, prepared: Prepared, reward: RewardFunction, *,
                 neighbours: int | None = None, terminate_on_collision: bool = False,
                 record_to: Path | None = None) -> None:
        self.prepared = prepared
        self.reward = reward
        self.terminate_on_collision = bool(terminate_on_collision)
        self.record_to = record_to
        self.episodes = 0
        self.agents = np.array(prepared.agents, dtype=np.int64)
        self.layout = agent_layout(prepared, neighbours)
        self.sim: Simulation | None = None
        self.recorder: EpisodeRecorder | None = None
        self.slot = ActionSlot(prepared.action, self.agents.size)
        self.goals = prepared.goals
        self.done = np.zeros(self.agents.size, dtype=bool)
        self.over = True

    # ---------------------------------------------------------------- episodes
    def reset(self, rng: np.random.Generator) -> NDArray[np.float32]:
        """Start a new episode (closing a recording still open); its observations."""
        self.close_recording("interrupted", "the episode was cut short by reset()")
        scenario, self.goals = self.prepared.episode(rng)
        self.slot = ActionSlot(self.prepared.action, self.agents.size)
        self.sim = sim = Simulation(scenario, "engine", controllers={AGENT_CONTROLLER: self.slot})
        self.total_steps = round(float(scenario.duration) / sim.dt)
        self.done = np.zeros(self.agents.size, dtype=bool)
        self.over = False
        self.collisions = np.zeros(self.agents.size, dtype=np.int64)
        self.distance = self._distance()
        if self.record_to is not None:
            out = self.record_to / f"episode_{self.episodes:06d}"
            self.recorder = EpisodeRecorder(out, sim, self.prepared.agents,
                                            self.prepared.action,
                                            self.prepared.steps_per_action // sim.control_every)
        self.episodes += 1
        return self.observe()

    def _distance(self) -> FloatArray:
        world = self.sim.world  # type: ignore[union-attr]
        a = self.agents
        return np.hypot(world.x[a] - self.goals[:, 0], world.y[a] - self.goals[:, 1])

    def observe(self) -> NDArray[np.float32]:
        """The agents' observations now (A, size), float32."""
        sim = self.sim
        assert sim is not None
        w = sim.world
        lidar = None
        if self.layout.rays and sim.sensing is not None:
            scan = sim.sensing.lidar(self.agents)
            lidar = None if scan is None else scan.ranges
        return observe(self.layout, self.agents, (w.x, w.y, w.theta, w.v, w.w), self.goals,
                       lidar)

    def step(self, action: FloatArray) -> StepResult:
        """One action step: ``action`` (A, 2), checked by the caller; agents already done
        are given zero actions (their robots hold through the speed loops)."""
        sim = self.sim
        if sim is None or self.over:
            raise RuntimeError("step() called on an episode that is over; call reset() first")
        self.slot.action[:] = np.where(self.done[:, None], 0.0, action)
        if self.recorder is not None:
            self.recorder.actions.append(self.slot.action.tolist())
        diverged = ""
        recorder = self.recorder
        for _ in range(self.prepared.steps_per_action):
            if sim.steps >= self.total_steps:
                break
            change = sim.step()
            if recorder is not None:
                recorder.after_step(change)
            problem = sim.divergence()
            if problem is not None:
                diverged = problem
                if recorder is not None:
                    recorder.diverged(sim.diverged_index)
                break
        return self._outcome(action, diverged)

    def _outcome(self, action: FloatArray, diverged: str) -> StepResult:
        sim = self.sim
        assert sim is not None
        a = self.agents
        status = sim.status[a]
        before = self.distance
        self.distance = self._distance()
        collisions = sim.metrics.collisions[a]
        begun = collisions - self.collisions
        self.collisions = collisions.copy()
        live = ~self.done
        reached = (status == Path2D.COMPLETED) & live
        stalled = (status == Path2D.STALLED) & live
        w = sim.world
        inputs = RewardInputs(before, self.distance, begun, reached, stalled, w.x[a], w.y[a],
                              w.theta[a], w.v[a], w.w[a], np.asarray(action), sim.t,
                              self.prepared.action_dt)
        rewards = np.where(live, rewards_of(self.reward, inputs), 0.0)
        ended = reached | (self.prepared.terminate_on_stall & stalled)
        if self.terminate_on_collision:
            ended |= begun > 0
        if diverged:
            ended |= live
        self.done = self.done | ended
        truncated = sim.steps >= self.total_steps and not bool(self.done.all())
        if bool(self.done.all()) or truncated:
            self.over = True
            if diverged:
                self.close_recording("diverged", diverged)
            else:
                why = "every agent's episode ended" if not truncated else "the duration"
                self.close_recording("", f"episode over: {why} at t = {sim.t:.6g} s")
        return StepResult(self.observe(), rewards, self.done.copy(), reached, truncated,
                          diverged)

    def close_recording(self, stopped: str, message: str) -> Path | None:
        """Finish the episode's run directory, if one is being written."""
        recorder, self.recorder = self.recorder, None
        if recorder is None:
            return None
        return recorder.close(stopped, message)

    def state(self) -> FloatArray:
        """Every robot's (x, y, theta, v, w), (N, 5) float64, world frame."""
        if self.sim is None:
            raise RuntimeError("state() before reset()")
        w = self.sim.world
        return np.stack([w.x, w.y, w.theta, w.v, w.w], axis=1)

    def info(self) -> dict[str, Any]:
        """What the info dicts carry: t (s), goals (A, 2) m, distances (A,) m, poses (A, 3)."""
        sim = self.sim
        assert sim is not None
        w = sim.world
        a = self.agents
        return {"t": sim.t, "goal": self.goals.copy(), "distance": self.distance.copy(),
                "pose": np.stack([w.x[a], w.y[a], w.theta[a]], axis=1),
                "collisions": self.collisions.copy(),
                "is_success": (sim.status[a] == Path2D.COMPLETED)}

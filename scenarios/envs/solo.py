"""One world on the batch kernel, with the interface of :class:`~.episode.World`.

:class:`BatchedWorld` is what ``ArenaEnv`` and ``ArenaParallelEnv`` step when their
scenario allows the batch kernel (:func:`~.options.batch_refusal`): a
:class:`~.batch.Batch` of one world, built anew for every episode (so each starts from a
fresh engine space, as the Simulation of :class:`~.episode.World` does), with the same
observations, rewards, flags and info bit for bit at a fraction of the cost per step.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import FloatArray
from robotarena.scenarios.envs.batch import Batch
from robotarena.scenarios.envs.episode import StepResult
from robotarena.scenarios.envs.observation import ObservationLayout
from robotarena.scenarios.envs.prepare import Prepared
from robotarena.scenarios.envs.reward import RewardFunction

_ONE = np.ones(1, dtype=bool)


class BatchedWorld:
    """One world of ``prepared`` on the batch kernel (see the module docstring)."""

    sim = None
    """No Simulation: nothing to render or record (the batch is not used then)."""

    def __init__(self, prepared: Prepared, layout: ObservationLayout, reward: RewardFunction,
                 terminate_on_collision: bool) -> None:
        self.prepared = prepared
        self.layout = layout
        self.reward = reward
        self.terminate_on_collision = bool(terminate_on_collision)
        self.agents = np.array(prepared.agents, dtype=np.int64)
        self.batch: Batch | None = None
        self.episodes = 0
        self.done = np.zeros(self.agents.size, dtype=bool)
        self.over = True

    def reset(self, rng: np.random.Generator) -> NDArray[np.float32]:
        """Start a new episode; its observations (A, size)."""
        self.batch = Batch(self.prepared, 1, self.layout, self.reward,
                           self.terminate_on_collision, [self.prepared.draw(rng)])
        self.done = np.zeros(self.agents.size, dtype=bool)
        self.over = False
        self.episodes += 1
        return self.batch.observe()[0]

    def step(self, action: FloatArray) -> StepResult:
        """One action step: ``action`` (A, 2), checked by the caller."""
        batch = self.batch
        if batch is None or self.over:
            raise RuntimeError("step() called on an episode that is over; call reset() first")
        result = batch.step(action[None], _ONE)
        self.done = result.done[0]
        truncated = bool(result.truncated[0])
        self.over = bool(result.over[0]) or truncated
        return StepResult(batch.observe()[0], result.rewards[0], self.done.copy(),
                          result.reached[0], truncated, result.diverged[0])

    def info(self) -> dict[str, Any]:
        """As :meth:`World.info`: t (s), goals (A, 2) m, distances (A,) m, poses (A, 3)."""
        assert self.batch is not None
        infos = self.batch.infos()
        return {"t": float(infos["t"][0]), "goal": infos["goal"][0],
                "distance": infos["distance"][0], "pose": infos["pose"][0],
                "collisions": infos["collisions"][0], "is_success": infos["is_success"][0]}

    def state(self) -> FloatArray:
        """Every robot's (x, y, theta, v, w), (N, 5) float64, world frame."""
        if self.batch is None:
            raise RuntimeError("state() before reset()")
        return self.batch.state()[0]

    def close_recording(self, stopped: str, message: str) -> Path | None:
        """Nothing is recorded on the batch kernel."""
        return None

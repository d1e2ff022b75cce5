"""``ArenaVectorEnv``: ``num_envs`` independent worlds of one scenario stepped together, a
``gymnasium.vector.VectorEnv`` with Gymnasium 1.x's next-step autoreset.

Shapes (M = ``num_envs``, A = agents per world, D = one agent's observation size):

- one agent (A = 1): observations (M, D), actions (M, 2), rewards (M,);
- several agents: observations (M, A, D), actions (M, A, 2), rewards (M, A);
- ``terminations`` and ``truncations`` (M,): the world's episode is over (every agent's
  episode ended; or the scenario's duration); ``infos["agent_terminated"]`` (M, A) says
  which agents are done; an agent that is done is held still and its actions are ignored
  until its world resets.

Autoreset (``metadata["autoreset_mode"]`` NEXT_STEP): the ``step`` after a world's episode
ended resets that world (its action is ignored) and returns its first observation with
reward 0 and both flags False. ``reset(seed=s)`` seeds world m with ``s + m``, so world m
replays the single env (``ArenaEnv``, or ``ArenaParallelEnv`` with several agents) reset
with ``seed=s + m`` bit for bit.

Where the worlds allow it (every robot an agent, no lidar, no success function, no
``terminate_on_stall``, ``record_to`` or ``render_mode``: see
:func:`~robotarena.scenarios.envs.options.batch_refusal`), they share one engine space side
by side and step as one batch (:mod:`.batch`; ``batched`` says which, ``batched=False``
asks for the other way); otherwise each world is its own Simulation. One world batched
equals the single env bit for bit; several to rounding while no robot touches two things at
once, and drift apart in piles (see docs/LEARNING.md for the numbers and the choice).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from robotarena.scenarios.envs.batch import Batch
from robotarena.scenarios.envs.episode import World, check_action
from robotarena.scenarios.envs.frames import LiveFrames
from robotarena.scenarios.envs.options import RENDER_MODES, Agents, EnvOptions, ScenarioSource
from robotarena.scenarios.envs.reward import load_reward
from robotarena.scenarios.envs.spaces import EXTRA_HINT, action_box, observation_box
from robotarena.scenarios.limits import MAX_ROBOTS

try:
    from gymnasium.utils import seeding
    from gymnasium.vector import AutoresetMode, VectorEnv
except ImportError as exc:  # the rl extra
    raise ImportError(f"{__name__} needs the rl extra: {EXTRA_HINT}") from exc

MAX_ENVS = MAX_ROBOTS
"""At most this many worlds, and at most this many robots in all of them together."""


class ArenaVectorEnv(VectorEnv):
    """``num_envs`` worlds of ``scenario``, ``agents`` (names or indices; None: every robot)
    driven; keyword arguments as :class:`~robotarena.scenarios.envs.options.EnvOptions`
    (``batched``: one engine space for every world, or one Simulation each)."""

    metadata = {"render_modes": list(RENDER_MODES), "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, scenario: ScenarioSource = "crossing", num_envs: int = 1,
                 agents: Agents = None, action_dt: float = 0.1, action: str = "speed",
                 randomize: bool = False, render_mode: str | None = None,
                 # Any: passed on to EnvOptions, each field its own type
                 **options: Any) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or not (
                1 <= num_envs <= MAX_ENVS):
            raise ValueError(f"num_envs must be an integer from 1 to {MAX_ENVS}, "
                             f"got {num_envs!r}")
        self.options = EnvOptions(action_dt=action_dt, action=action, randomize=randomize,
                                  render_mode=render_mode, **options)
        self.prepared = self.options.prepared(scenario, agents)
        total = num_envs * len(self.prepared.names)
        if total > MAX_ROBOTS:
            raise ValueError(f"num_envs {num_envs} worlds of {len(self.prepared.names)} robots "
                             f"are {total:,} robots; at most {MAX_ROBOTS:,} robots in all "
                             "(use fewer worlds, or several processes)")
        self.num_envs = num_envs
        layout = self.options.layout(self.prepared)
        self.batched = self.options.use_batch(self.prepared)
        """Whether the worlds step as one batch in one engine space."""
        self._layout = layout
        self._batch: Batch | None = None
        self.worlds: list[World] = [] if self.batched else [
            self.options.simulated(self.prepared, f"world_{m:04d}") for m in range(num_envs)]
        self.agents = list(self.prepared.agent_names)
        self.n_agents = len(self.agents)
        self.render_mode = render_mode
        low, high = self.prepared.low, self.prepared.high
        if self.n_agents == 1:
            self.single_observation_space = observation_box(layout)
            self.single_action_space = action_box(low[0], high[0])
            self._low, self._high = np.broadcast_to(low[0], (num_envs, 2)), np.broadcast_to(
                high[0], (num_envs, 2))
        else:
            self.single_observation_space = observation_box(layout, (self.n_agents,))
            self.single_action_space = action_box(low, high)
            self._low = np.broadcast_to(low, (num_envs, *low.shape))
            self._high = np.broadcast_to(high, (num_envs, *high.shape))
        self.observation_space = observation_box(
            layout, (num_envs,) if self.n_agents == 1 else (num_envs, self.n_agents))
        self.action_space = action_box(np.array(self._low), np.array(self._high))
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._obs = np.zeros((num_envs, self.n_agents, layout.size), dtype=np.float32)
        self._frames: list[LiveFrames] = []

    def _shaped(self, per_agent: np.ndarray) -> np.ndarray:
        return per_agent[:, 0] if self.n_agents == 1 else per_agent

    def reset(self, *, seed: int | list[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every world (``seed``: an int seeds world m with seed + m; a list gives
        each world's seed); ``(observations, infos)``. ``options`` is unused."""
        if seed is not None:
            seeds = [int(seed) + m for m in range(self.num_envs)] if isinstance(
                seed, int | np.integer) else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset(seed=...) got {len(seeds)} seeds for "
                                 f"{self.num_envs} worlds")
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
        self._autoreset[:] = False
        if self.batched:
            draws = self.prepared.draws(self._rngs)
            self._batch = Batch(self.prepared, self.num_envs, self._layout,
                                load_reward(self.options.reward),
                                self.options.terminate_on_collision, draws)
            self._obs[:] = self._batch.observe()
            return self._shaped(self._obs.copy()), self._infos()
        for m, world in enumerate(self.worlds):
            self._obs[m] = world.reset(self._rngs[m])
        return self._shaped(self._obs.copy()), self._infos()

    def step(self, actions: object) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                         dict[str, Any]]:
        """One action step of every world (see the module docstring for shapes)."""
        checked = check_action(actions, np.asarray(self._low), np.asarray(self._high),
                               "actions")
        per_agent = checked.reshape(self.num_envs, self.n_agents, 2)
        if self.batched:
            return self._step_batch(per_agent)
        rewards = np.zeros((self.num_envs, self.n_agents))
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        diverged = [""] * self.num_envs
        for m, world in enumerate(self.worlds):
            if self._autoreset[m]:
                self._obs[m] = world.reset(self._rngs[m])
                continue
            result = world.step(per_agent[m])
            self._obs[m] = result.obs
            rewards[m] = result.rewards
            terminated[m] = bool(result.terminated.all())
            truncated[m] = result.truncated
            diverged[m] = result.diverged
        self._autoreset = terminated | truncated
        return (self._shaped(self._obs.copy()), self._shaped(rewards), terminated, truncated,
                self._infos(diverged))

    def _step_batch(self, per_agent: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                          np.ndarray, dict[str, Any]]:
        """:meth:`step` of the batch: every world moves, those due restart afterwards."""
        batch = self._batch
        if batch is None:
            raise RuntimeError("step() called before reset()")
        restarting = self._autoreset
        result = batch.step(per_agent, ~restarting)
        worlds = np.flatnonzero(restarting).tolist()
        batch.restart(worlds, self.prepared.draws([self._rngs[m] for m in worlds]))
        self._obs[:] = batch.observe()
        terminated, truncated = result.over, result.truncated
        self._autoreset = terminated | truncated
        return (self._shaped(self._obs.copy()), self._shaped(result.rewards), terminated,
                truncated, self._infos(result.diverged))

    def _infos(self, diverged: list[str] | None = None) -> dict[str, Any]:
        """Per world: ``t`` (M,), and per agent ``distance``, ``is_success``, ``collisions``
        (M, A; (M,) with one agent), ``goal`` (M, A, 2), ``pose`` (M, A, 3),
        ``agent_terminated`` (M, A); each with its all-True ``_key`` mask; after a step in
        which a world diverged, ``diverged`` (M,) its message ("" elsewhere, and
        ``_diverged`` True only where there is one)."""
        infos = self._world_infos()
        masked = self._masked(infos)
        if diverged is not None and any(diverged):
            masked["diverged"] = np.array(diverged, dtype=object)
            masked["_diverged"] = np.array([bool(d) for d in diverged])
        return masked

    def _world_infos(self) -> dict[str, Any]:
        """The infos of every world, before their masks."""
        if self._batch is not None:
            return {key: value if key == "t" else self._shaped(value)
                    for key, value in self._batch.infos().items()}
        parts = [w.info() for w in self.worlds]
        infos = {
            "t": np.array([p["t"] for p in parts]),
            "distance": self._shaped(np.stack([p["distance"] for p in parts])),
            "is_success": self._shaped(np.stack([p["is_success"] for p in parts])),
            "collisions": self._shaped(np.stack([p["collisions"] for p in parts])),
            "goal": self._shaped(np.stack([p["goal"] for p in parts])),
            "pose": self._shaped(np.stack([p["pose"] for p in parts])),
            "agent_terminated": self._shaped(np.stack([w.done for w in self.worlds])),
        }
        return infos

    def _masked(self, infos: dict[str, Any]) -> dict[str, Any]:
        mask = np.ones(self.num_envs, dtype=bool)
        for key in list(infos):
            infos[f"_{key}"] = mask
        return infos

    def render(self) -> tuple[np.ndarray, ...] | None:
        """With ``render_mode="rgb_array"``: every world's frame now, a tuple of
        (height, width, 3) uint8 arrays (one renderer each, built on first use)."""
        if self.render_mode is None or any(w.sim is None for w in self.worlds):
            return None
        if len(self._frames) != self.num_envs:
            self._frames = [LiveFrames() for _ in self.worlds]
        return tuple(f.frame(w.sim) for f, w in zip(self._frames, self.worlds, strict=True)
                     if w.sim is not None)

    def close_extras(self, **kwargs: object) -> None:
        """Finish the episodes still being recorded."""
        for world in self.worlds:
            world.close_recording("interrupted", "the environment was closed mid-episode")

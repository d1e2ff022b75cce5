"""``ArenaParallelEnv``: every robot (or those named) an agent, as a ``pettingzoo.ParallelEnv``.

Agents are the robots' names in scenario order (``possible_agents``); each has the
spaces of :class:`~robotarena.scenarios.envs.single.ArenaEnv`. An agent leaves
``agents`` when its episode ends (goal reached, or a contact or stall when those
terminate): it appears one last time with ``terminations[a] = True`` and is then held
still by its speed loops; giving it an action afterwards is an error. At the scenario's
duration every agent left gets ``truncations[a] = True``.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from robotarena.scenarios.envs.episode import agent_info, check_action
from robotarena.scenarios.envs.frames import LiveFrames
from robotarena.scenarios.envs.options import RENDER_MODES, Agents, EnvOptions, ScenarioSource
from robotarena.scenarios.envs.spaces import EXTRA_HINT, action_box, need, observation_box

_audio = os.environ.get("SDL_AUDIODRIVER")
try:
    from pettingzoo import ParallelEnv
except ImportError as exc:  # the rl extra
    raise ImportError(f"{__name__} needs the rl extra: {EXTRA_HINT}") from exc
finally:
    # pettingzoo sets SDL_AUDIODRIVER=dsp on import; the renderer's choice (dummy, or the
    # user's own) is put back so importing the environments changes nothing of the process.
    if _audio is None:
        os.environ.pop("SDL_AUDIODRIVER", None)
    else:
        os.environ["SDL_AUDIODRIVER"] = _audio


class ArenaParallelEnv(ParallelEnv):
    """``agents`` (names or indices; None: every robot) of ``scenario``; keyword arguments
    as :class:`~robotarena.scenarios.envs.options.EnvOptions`."""

    metadata = {"render_modes": list(RENDER_MODES), "name": "robotarena_parallel_v0",
                "render_fps": 10}

    def __init__(self, scenario: ScenarioSource = "crossing", agents: Agents = None,
                 action_dt: float = 0.1, action: str = "speed", randomize: bool = False,
                 render_mode: str | None = None,
                 # Any: passed on to EnvOptions, each field its own type
                 **options: Any) -> None:
        self.options = EnvOptions(action_dt=action_dt, action=action, randomize=randomize,
                                  render_mode=render_mode, **options)
        self.prepared = self.options.prepared(scenario, agents)
        self.world = self.options.world(self.prepared)
        self.render_mode = render_mode
        self.possible_agents = list(self.prepared.agent_names)
        self.agents: list[str] = []
        self._index = {name: k for k, name in enumerate(self.possible_agents)}
        self.observation_spaces = {a: observation_box(self.world.layout)
                                   for a in self.possible_agents}
        self.action_spaces = {a: action_box(self.prepared.low[k], self.prepared.high[k])
                              for a, k in self._index.items()}
        self._rng = np.random.default_rng()
        self._frames = LiveFrames()

    def observation_space(self, agent: str) -> Any:
        """The observation Box of ``agent``."""
        return self.observation_spaces[self._known(agent)]

    def action_space(self, agent: str) -> Any:
        """The action Box of ``agent``."""
        return self.action_spaces[self._known(agent)]

    def _known(self, agent: str) -> str:
        if agent not in self._index:
            raise KeyError(f"unknown agent {agent!r}; the agents are "
                           f"{', '.join(map(repr, self.possible_agents))}")
        return agent

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """A new episode; ``(observations, infos)`` keyed by agent (``options`` unused)."""
        if seed is not None:
            self._rng = need("gymnasium.utils.seeding").np_random(seed)[0]
        obs = self.world.reset(self._rng)
        self.agents = list(self.possible_agents)
        return ({a: obs[k] for a, k in self._index.items()},
                {a: self._info(k) for a, k in self._index.items()})

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, Any], ...]:
        """Every live agent's action held for ``action_dt`` s; ``(observations, rewards,
        terminations, truncations, infos)`` keyed by the agents live before the step."""
        if not self.agents:
            raise RuntimeError("step() after every agent left; call reset() first")
        full = np.zeros((len(self.possible_agents), 2))
        for name, value in actions.items():
            if name not in self._index:
                self._known(name)
            if name not in self.agents:
                raise ValueError(f"agent {name!r} has left (its episode ended); give actions "
                                 f"only for {', '.join(map(repr, self.agents)) or 'nobody'}")
            k = self._index[name]
            full[k] = check_action(value, self.prepared.low[k], self.prepared.high[k],
                                   f"action for agent {name!r}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for agent {missing[0]!r}; give one for every agent "
                             "in env.agents")
        result = self.world.step(full)
        live = list(self.agents)
        idx = [self._index[a] for a in live]
        obs = {a: result.obs[k] for a, k in zip(live, idx, strict=True)}
        rewards = {a: float(result.rewards[k]) for a, k in zip(live, idx, strict=True)}
        terms = {a: bool(result.terminated[k]) for a, k in zip(live, idx, strict=True)}
        truncs = {a: bool(result.truncated) and not terms[a] for a in live}
        infos = {a: self._info(k) for a, k in zip(live, idx, strict=True)}
        if result.diverged:
            for a in live:
                infos[a]["diverged"] = result.diverged
        self.agents = [a for a in live if not (terms[a] or truncs[a])]
        return obs, rewards, terms, truncs, infos

    def _info(self, k: int) -> dict[str, Any]:
        return agent_info(self.world.info(), k)

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the frame now, (height, width, 3) uint8."""
        return self._frames.live(self.render_mode, self.world.sim)

    def close(self) -> None:
        """Finish an episode still being recorded."""
        self.world.close_recording("interrupted", "the environment was closed mid-episode")

    def state(self) -> np.ndarray:
        """The world's state: every robot's (x, y, theta, v, w), (N, 5) float64."""
        return self.world.state()

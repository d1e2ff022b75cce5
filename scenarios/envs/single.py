"""``ArenaEnv``: one robot of a scenario as a ``gymnasium.Env``; the others keep their
controllers.

Spaces: ``action_space`` Box (2,) float32: ``speed`` (v m/s, w rad/s) within the robot's
``control.polar`` v_max and w_max, through its PI speed loops; ``wrench`` (force N,
torque N m) within its limits. ``observation_space`` Box (size,) float32, the layout of
:mod:`robotarena.scenarios.envs.observation`. ``step`` holds the action for ``action_dt``
s of physics steps of the scenario's dt; ``terminated`` when the goal is reached within
``tolerance`` m (or, when asked, on a contact or a stall), ``truncated`` at the
scenario's duration. ``info``: ``t`` s, ``goal`` (2,) m, ``distance`` m, ``pose`` (3,),
``collisions``, ``is_success``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from robotarena.scenarios.envs.episode import agent_info, check_action
from robotarena.scenarios.envs.frames import LiveFrames
from robotarena.scenarios.envs.options import RENDER_MODES, EnvOptions, ScenarioSource
from robotarena.scenarios.envs.spaces import EXTRA_HINT, action_box, observation_box

try:
    import gymnasium
except ImportError as exc:  # the rl extra
    raise ImportError(f"{__name__} needs the rl extra: {EXTRA_HINT}") from exc


class ArenaEnv(gymnasium.Env):
    """One agent (``agent``: a robot name or index; default the first robot) in
    ``scenario`` (built-in name, YAML path, mapping or Scenario); keyword arguments as
    :class:`~robotarena.scenarios.envs.options.EnvOptions`."""

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10}

    def __init__(self, scenario: ScenarioSource = "crossing", agent: str | int | None = None,
                 action_dt: float = 0.1, action: str = "speed", randomize: bool = False,
                 render_mode: str | None = None,
                 # Any: passed on to EnvOptions, each field its own type
                 **options: Any) -> None:
        self.options = EnvOptions(action_dt=action_dt, action=action, randomize=randomize,
                                  render_mode=render_mode, **options)
        self.prepared = self.options.prepared(scenario, 0 if agent is None else agent)
        self.world = self.options.world(self.prepared)
        self.render_mode = render_mode
        self.agent = self.prepared.agent_names[0]
        self.metadata = {**self.metadata, "render_fps": 1.0 / self.prepared.action_dt}
        self.observation_space = observation_box(self.world.layout)
        self.action_space = action_box(self.prepared.low[0], self.prepared.high[0])
        self._frames = LiveFrames()

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """A new episode (``seed`` reseeds the environment's RNG; ``options`` unused);
        ``(obs, info)``."""
        super().reset(seed=seed)
        obs = self.world.reset(self.np_random)
        return obs[0], self._info()

    def step(self, action: object) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Hold ``action`` for ``action_dt`` s; ``(obs, reward, terminated, truncated,
        info)``."""
        checked = check_action(action, self.prepared.low[0], self.prepared.high[0],
                               f"action for agent {self.agent!r}")
        result = self.world.step(checked[None, :])
        info = self._info()
        if result.diverged:
            info["diverged"] = result.diverged
        return (result.obs[0], float(result.rewards[0]), bool(result.terminated[0]),
                bool(result.truncated), info)

    def _info(self) -> dict[str, Any]:
        return agent_info(self.world.info(), 0)

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: the frame now, (height, width, 3) uint8."""
        return self._frames.live(self.render_mode, self.world.sim)

    def close(self) -> None:
        """Finish an episode still being recorded."""
        self.world.close_recording("interrupted", "the environment was closed mid-episode")

    @property
    def last_recording(self) -> Path | None:
        """The run directory of the latest episode when ``record_to`` is set."""
        if self.options.record_to is None or self.world.episodes == 0:
            return None
        return Path(self.options.record_to) / f"episode_{self.world.episodes - 1:06d}"

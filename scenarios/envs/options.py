"""The keyword arguments every environment class takes, checked once, turned into worlds."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robotarena.scenarios.envs.episode import World
from robotarena.scenarios.envs.prepare import Prepared
from robotarena.scenarios.envs.reward import RewardFunction, load_reward
from robotarena.scenarios.schema import Scenario

RENDER_MODES = ("rgb_array",)

ScenarioSource = str | Path | Mapping[str, Any] | Scenario
"""What an environment takes as its scenario: a built-in name, a YAML path, a mapping or
a loaded Scenario."""
Agents = Sequence[str | int] | str | int | None
"""The robots an environment drives: names or indices (None: every robot)."""


@dataclass
class EnvOptions:
    """What ``ArenaEnv``, ``ArenaParallelEnv`` and ``ArenaVectorEnv`` share.

    ``action_dt`` s per action (a whole number of control periods); ``action`` ``speed``
    or ``wrench``; ``randomize`` draws starts and goals per episode; ``tolerance`` m
    (None: the goal task's, else 0.05); ``neighbours`` k in the observation; ``reward``
    ``module:function`` or a callable
    (None: the default); ``terminate_on_collision`` / ``terminate_on_stall``;
    ``record_to`` a directory for the episodes' run directories; ``overrides`` applied
    to the scenario (``{"dt": 0.01}``); ``render_mode`` None or ``rgb_array``.
    """

    action_dt: float = 0.1
    action: str = "speed"
    randomize: bool = False
    tolerance: float | None = None
    neighbours: int | None = None
    reward: str | RewardFunction | None = None
    terminate_on_collision: bool = False
    terminate_on_stall: bool = False
    record_to: str | Path | None = None
    overrides: Mapping[str, Any] = field(default_factory=dict)
    render_mode: str | None = None

    def __post_init__(self) -> None:
        if self.render_mode is not None and self.render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode {self.render_mode!r} is not one of None, "
                             f"{', '.join(RENDER_MODES)}")

    def prepared(self, scenario: ScenarioSource, agents: Agents) -> Prepared:
        """The scenario with ``agents`` made agents."""
        return Prepared(scenario, agents, action_dt=self.action_dt, action=self.action,
                        randomize=self.randomize, tolerance=self.tolerance,
                        terminate_on_stall=self.terminate_on_stall, overrides=self.overrides)

    def world(self, prepared: Prepared, record_under: str = "") -> World:
        """One world of ``prepared``; its episodes recorded under ``record_to /
        record_under`` when ``record_to`` is set."""
        target = None
        if self.record_to is not None:
            target = Path(self.record_to) / record_under if record_under else Path(
                self.record_to)
        return World(prepared, load_reward(self.reward), neighbours=self.neighbours,
                     terminate_on_collision=self.terminate_on_collision, record_to=target)

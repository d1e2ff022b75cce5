"""The keyword arguments every environment class takes, checked once, turned into worlds."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from robotarena.scenarios.envs.episode import World, agent_layout
from robotarena.scenarios.envs.observation import ObservationLayout
from robotarena.scenarios.envs.prepare import Prepared
from robotarena.scenarios.envs.reward import RewardFunction, load_reward
from robotarena.scenarios.envs.solo import BatchedWorld
from robotarena.scenarios.schema import Scenario

RENDER_MODES = ("rgb_array",)

ScenarioSource = str | Path | Mapping[str, Any] | Scenario
"""What an environment takes as its scenario: a built-in name, a YAML path, a mapping or
a loaded Scenario."""
Agents = Sequence[str | int] | str | int | None
"""The robots an environment drives: names or indices (None: every robot)."""


def batch_refusal(prepared: Prepared, *, lidar: bool, record: bool, render: bool
                  ) -> str | None:
    """Why the worlds of ``prepared`` cannot share one engine space (None: they can)."""
    robots = prepared.base.robots_resolved()
    others = [n for i, n in enumerate(prepared.names) if i not in set(prepared.agents)]
    if others:
        return (f"robots {', '.join(repr(n) for n in others[:3])} run their own controllers "
                "(a world's new episode would have to reset their state)")
    if lidar:
        return "the agents carry a lidar (its scan would see the other worlds' robots)"
    if any(getattr(r.task, "success", None) for r in robots if getattr(r, "task", None)):
        return "a task names a success function"
    if prepared.terminate_on_stall:
        return "terminate_on_stall is set"
    if record:
        return "record_to is set (each episode is recorded from its own Simulation)"
    if render:
        return "render_mode is set (frames are drawn from each world's own Simulation)"
    steps = round(float(prepared.base.duration) / float(prepared.base.dt))
    if steps % prepared.steps_per_action:
        return (f"the duration ({prepared.base.duration!r} s) is not a whole number of "
                f"action steps ({prepared.action_dt!r} s)")
    return None


@dataclass
class EnvOptions:
    """What ``ArenaEnv``, ``ArenaParallelEnv`` and ``ArenaVectorEnv`` share.

    ``action_dt`` s per action (a whole number of control periods); ``action`` ``speed``
    or ``wrench``; ``randomize`` draws starts and goals per episode; ``tolerance`` m
    (None: the goal task's, else 0.05); ``neighbours`` k in the observation; ``reward``
    ``module:function`` or a callable
    (None: the default); ``terminate_on_collision`` / ``terminate_on_stall``;
    ``record_to`` a directory for the episodes' run directories; ``overrides`` applied
    to the scenario (``{"dt": 0.01}``); ``render_mode`` None or ``rgb_array``; ``batched``
    True (the worlds step on the batch kernel, :mod:`.batch`: ValueError saying why when
    they cannot), False (each world is a Simulation) or None (the batch where it can).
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
    batched: bool | None = None

    def __post_init__(self) -> None:
        if self.render_mode is not None and self.render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode {self.render_mode!r} is not one of None, "
                             f"{', '.join(RENDER_MODES)}")
        if self.batched not in (None, True, False):
            raise ValueError(f"batched must be True, False or None, got {self.batched!r}")

    def layout(self, prepared: Prepared) -> ObservationLayout:
        """The agents' observation layout."""
        return agent_layout(prepared, self.neighbours)

    def refusal(self, prepared: Prepared) -> str | None:
        """Why ``prepared``'s worlds cannot run on the batch kernel (None: they can)."""
        return batch_refusal(prepared, lidar=self.layout(prepared).rays > 0,
                             record=self.record_to is not None,
                             render=self.render_mode is not None)


    def use_batch(self, prepared: Prepared) -> bool:
        """Whether the worlds run on the batch kernel (``batched`` and :meth:`refusal`)."""
        if self.batched is False:
            return False
        refusal = self.refusal(prepared)
        if self.batched is True and refusal is not None:
            raise ValueError(f"batched=True: these worlds cannot run as one batch: {refusal}")
        return refusal is None

    def prepared(self, scenario: ScenarioSource, agents: Agents) -> Prepared:
        """The scenario with ``agents`` made agents."""
        return Prepared(scenario, agents, action_dt=self.action_dt, action=self.action,
                        randomize=self.randomize, tolerance=self.tolerance,
                        terminate_on_stall=self.terminate_on_stall, overrides=self.overrides)

    def world(self, prepared: Prepared, record_under: str = "") -> World | BatchedWorld:
        """One world of ``prepared`` (on the batch kernel where :meth:`use_batch`); its
        episodes recorded under ``record_to / record_under`` when ``record_to`` is set."""
        if self.use_batch(prepared):
            return BatchedWorld(prepared, self.layout(prepared), load_reward(self.reward),
                                self.terminate_on_collision)
        return self.simulated(prepared, record_under)

    def simulated(self, prepared: Prepared, record_under: str = "") -> World:
        """One world of ``prepared`` on its own Simulation (see :meth:`world`)."""
        target = None
        if self.record_to is not None:
            target = Path(self.record_to) / record_under if record_under else Path(
                self.record_to)
        return World(prepared, load_reward(self.reward), neighbours=self.neighbours,
                     terminate_on_collision=self.terminate_on_collision, record_to=target)

"""The agents' controller: the actions set from outside, and the same actions replayed.

:class:`ActionSlot` is the controller group an environment puts its agents in: its
``compute`` returns the action the environment last stored (``speed``: SpeedTargets v m/s,
w rad/s, through the robots' PI speed loops; ``wrench``: Wrench force N, torque N m,
clamped to the robots' limits), so the agents go through the same control bank, engine
and recorder as ``robotarena run``.

:class:`ActionReplay` is a controller a scenario file can name
(``robotarena.scenarios.envs.slot:ActionReplay``): it returns recorded actions one after
another, each for ``every`` control periods. An episode recorded with ``record_to``
writes its scenario with the agents on this controller and their actions as its params,
so ``robotarena run EPISODE/scenario.yaml`` replays the episode step for step.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from robotarena.control._arrays import FloatArray
from robotarena.control.contract import ArenaInfo, Observation, RobotSpecs, SpeedTargets, Wrench

REPLAY_CONTROLLER = "robotarena.scenarios.envs.slot:ActionReplay"


def _output(kind: str, a: FloatArray, b: FloatArray) -> SpeedTargets | Wrench:
    return SpeedTargets(a, b) if kind == "speed" else Wrench(a, b)


class ActionSlot:
    """Returns ``action`` (A, 2) as set by the environment, rows in the agents' order."""

    def __init__(self, kind: str, n: int) -> None:
        self.kind = kind
        self.action = np.zeros((n, 2))

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Nothing to prepare: the environment stores the actions."""

    def compute(self, obs: Observation) -> SpeedTargets | Wrench:
        """The stored action: column 0 v (m/s) or force (N), column 1 w (rad/s) or torque."""
        action = self.action
        return _output(self.kind, action[:, 0].copy(), action[:, 1].copy())


class ActionReplay:
    """Recorded actions played back, ``every`` control periods each.

    Args:
        kind: ``speed`` or ``wrench`` (as the environment's ``action``).
        every: control periods per action (``action_dt / control_dt``).
        agents: the agents' names, in the order of the columns of ``actions``.
        actions: per action step, per agent, the pair (v, w) or (force, torque); after the
            last one the robots are given zero speed targets or zero wrench.
    """

    def __init__(self, kind: str, every: int, agents: Sequence[str],
                 actions: Sequence[Sequence[Sequence[float]]]) -> None:
        if kind not in ("speed", "wrench"):
            raise ValueError(f"kind must be 'speed' or 'wrench', got {kind!r}")
        if not isinstance(every, int) or every < 1:
            raise ValueError(f"every must be an integer >= 1, got {every!r}")
        table = np.asarray(actions, dtype=np.float64).reshape(-1, len(agents), 2)
        self.kind = kind
        self.every = every
        self.agents = list(agents)
        self.actions = table
        self.columns = np.zeros(0, dtype=np.int64)
        self.calls = 0

    def reset(self, names: Sequence[str], specs: RobotSpecs, dt: float,
              rng: np.random.Generator, arena: ArenaInfo) -> None:
        """Line up the robots of the group with the recorded columns by name."""
        missing = [n for n in names if n not in self.agents]
        if missing:
            raise ValueError(f"no recorded actions for robot {missing[0]!r}")
        self.columns = np.array([self.agents.index(n) for n in names], dtype=np.int64)
        self.calls = 0

    def compute(self, obs: Observation) -> SpeedTargets | Wrench:
        """The action of the current action step (zero after the last)."""
        k = self.calls // self.every
        self.calls += 1
        if k < self.actions.shape[0]:
            row = self.actions[k][self.columns]
            return _output(self.kind, row[:, 0].copy(), row[:, 1].copy())
        zero = np.zeros(self.columns.size)
        return _output(self.kind, zero, zero.copy())


def replay_params(kind: str, every: int, agents: Sequence[str],
                  actions: Sequence[Any]) -> dict[str, Any]:
    """The ``control.params`` of :class:`ActionReplay` for a recorded episode."""
    return {"kind": kind, "every": int(every), "agents": list(agents),
            "actions": [[[float(v) for v in pair] for pair in step] for step in actions]}

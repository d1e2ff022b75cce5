"""The reward of one action step, per agent: the default from the task, or a user's function.

Default (:func:`default_reward`), per agent and action step of ``action_dt`` s::

    reward = PROGRESS * (distance_before - distance)     # 1 per m closer to the goal
             - CONTACT * contacts_begun                  # 0.25 per contact begun
             + SUCCESS * reached                         # 1 on the step the goal is reached
             - TIME_COST * action_dt                     # 0.1 per s

``reward="package.module:function"`` (or a callable) replaces it: the function receives a
:class:`RewardInputs` and returns one float per agent (a sequence or array of shape (A,);
a plain float with one agent).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from robotarena.control._arrays import BoolArray, FloatArray

PROGRESS = 1.0
CONTACT = 0.25
SUCCESS = 1.0
TIME_COST = 0.1


@dataclass(frozen=True)
class RewardInputs:
    """What happened to the A agents (arrays (A,), agents' order) in one action step.

    ``distance_before`` / ``distance``: to the goal, m, before and after the step;
    ``contacts_begun``: contacts that began (with robots, walls or obstacles);
    ``reached``: the goal reached in this step; ``stalled``: the stall detector fired;
    ``x``, ``y`` (m), ``theta`` (rad), ``v`` (m/s), ``w`` (rad/s): the agents' state after
    the step; ``action`` (A, 2); ``t`` (s) after the step; ``action_dt`` (s).
    """

    distance_before: FloatArray
    distance: FloatArray
    contacts_begun: NDArray[np.int64]
    reached: BoolArray
    stalled: BoolArray
    x: FloatArray
    y: FloatArray
    theta: FloatArray
    v: FloatArray
    w: FloatArray
    action: FloatArray
    t: float
    action_dt: float


RewardFunction = Callable[[RewardInputs], object]


def default_reward(inputs: RewardInputs) -> FloatArray:
    """The documented default (module docstring), per agent."""
    return (PROGRESS * (inputs.distance_before - inputs.distance)
            - CONTACT * inputs.contacts_begun + SUCCESS * inputs.reached
            - TIME_COST * inputs.action_dt)


def load_reward(reward: str | RewardFunction | None) -> RewardFunction:
    """The reward function: None -> the default; ``module:function`` imported; a callable
    used as it is. ValueError naming what is wrong."""
    if reward is None:
        return default_reward
    if callable(reward):
        return reward
    if not isinstance(reward, str) or reward.count(":") != 1:
        raise ValueError(f"reward must be 'package.module:function' or a callable, "
                         f"got {reward!r}")
    module_name, name = reward.split(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ValueError(f"reward {reward!r}: cannot import {module_name!r} ({exc})") from None
    fn = getattr(module, name, None)
    if not callable(fn):
        raise ValueError(f"reward {reward!r}: {module_name!r} has no function {name!r}")
    return fn


def rewards_of(fn: RewardFunction, inputs: RewardInputs) -> FloatArray:
    """``fn(inputs)`` as a finite float64 array (A,); ValueError otherwise."""
    n = inputs.distance.shape[0]
    try:
        out = np.asarray(fn(inputs), dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"the reward function returned something not numeric ({exc})") from None
    if out.shape == (1,) and n != 1:
        out = np.full(n, out[0])
    if out.shape != (n,) or not np.isfinite(out).all():
        raise ValueError(f"the reward function must return {n} finite floats (one per agent), "
                         f"got {out!r:.80}")
    return out

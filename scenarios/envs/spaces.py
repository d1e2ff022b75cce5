"""Gymnasium's import, said clearly when missing, and the spaces every environment shares."""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import Any

import numpy as np

from robotarena.scenarios.envs.observation import ObservationLayout

EXTRA_HINT = "pip install 'robotarena[rl]'"


def need(module: str) -> ModuleType:
    """Import ``module`` (gymnasium, pettingzoo), or ImportError naming the extra."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError(f"robotarena's learning environments need {module.split('.')[0]}: "
                          f"{EXTRA_HINT}") from exc


def observation_box(layout: ObservationLayout, shape: tuple[int, ...] = ()) -> Any:
    """A float32 Box of one agent's observation vector, batched to ``shape + (size,)``."""
    spaces = need("gymnasium.spaces")
    low, high = layout.bounds()
    if shape:
        low = np.broadcast_to(low, (*shape, low.size)).copy()
        high = np.broadcast_to(high, (*shape, high.size)).copy()
    return spaces.Box(low, high, dtype=np.float32)


def action_box(low: np.ndarray, high: np.ndarray) -> Any:
    """A float32 Box of actions between ``low`` and ``high``."""
    spaces = need("gymnasium.spaces")
    return spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)

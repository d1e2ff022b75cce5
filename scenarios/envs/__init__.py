"""Learning environments on any scenario: Gymnasium, PettingZoo and vectorised worlds.

``ArenaEnv`` (a ``gymnasium.Env``, one agent), ``ArenaParallelEnv`` (a
``pettingzoo.ParallelEnv``, several agents) and ``ArenaVectorEnv`` (a
``gymnasium.vector.VectorEnv`` of ``num_envs`` worlds) drive the same Simulation,
controllers, speed loops and recorder as ``robotarena run``; see docs/LEARNING.md.
They need the ``rl`` extra (``pip install 'robotarena[rl]'``) and load on first use.
Importing this package registers the Gymnasium ids of :mod:`.registry`
(``gymnasium.make("robotarena/Navigation-v0")``) when Gymnasium is installed.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from robotarena.scenarios.envs.parallel import ArenaParallelEnv
    from robotarena.scenarios.envs.single import ArenaEnv
    from robotarena.scenarios.envs.vector import ArenaVectorEnv

__all__ = ["ArenaEnv", "ArenaParallelEnv", "ArenaVectorEnv"]

_HOMES = {"ArenaEnv": "single", "ArenaParallelEnv": "parallel", "ArenaVectorEnv": "vector"}
_EXTRA = {"single": "gymnasium", "vector": "gymnasium", "parallel": "pettingzoo"}


def __getattr__(name: str) -> Any:
    """Load an environment class on first use (PEP 562), naming the extra when missing."""
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'robotarena.scenarios.envs' has no attribute {name!r}")
    try:
        module = importlib.import_module(f"robotarena.scenarios.envs.{home}")
    except ModuleNotFoundError as exc:
        if exc.name is None or exc.name.split(".")[0] not in ("gymnasium", "pettingzoo"):
            raise
        raise ImportError(f"robotarena.scenarios.envs.{name} needs {_EXTRA[home]}: "
                          "pip install 'robotarena[rl]'") from exc
    value = getattr(module, name)
    globals()[name] = value
    return value


def _register() -> None:
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        return
    from robotarena.scenarios.envs.registry import register_all

    register_all()


_register()

"""Robot models: the slides' analytic Cart2D and the pymunk engine cylinder.

The names below load on first use (PEP 562): ``RobotSpec`` alone does not import pymunk.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from robotarena.robots.cart2d import Cart2D, CartState, cart2d_step
    from robotarena.robots.engine import EngineCylinders
    from robotarena.robots.engine_cart import EngineCart
    from robotarena.robots.spec import GRAVITY, RobotSpec
    from robotarena.robots.system import RoboticSystem

_HOME = {"Cart2D": "cart2d", "CartState": "cart2d", "cart2d_step": "cart2d",
         "EngineCart": "engine_cart", "EngineCylinders": "engine", "GRAVITY": "spec",
         "RobotSpec": "spec", "RoboticSystem": "system"}

__all__ = ["Cart2D", "CartState", "EngineCart", "EngineCylinders", "GRAVITY", "RobotSpec",
           "RoboticSystem", "cart2d_step"]


def __getattr__(name: str) -> Any:
    """Load a public name from its module on first use."""
    home = _HOME.get(name)
    if home is None:
        raise AttributeError(f"module 'robotarena.robots' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"robotarena.robots.{home}"), name)
    globals()[name] = value
    return value

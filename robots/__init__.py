"""Robot models: the slides' analytic Cart2D and the pymunk engine cylinder.

The names below load on first use (PEP 562): ``RobotSpec`` alone does not import pymunk.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robotarena.robots._lazy import lazy_exports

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

__getattr__ = lazy_exports(__name__, _HOME)

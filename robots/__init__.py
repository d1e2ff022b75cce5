"""Robot models: the slides' analytic Cart2D and the pymunk engine cylinder."""

from robotarena.robots.cart2d import Cart2D, CartState, cart2d_step
from robotarena.robots.engine import EngineCart, EngineCylinders
from robotarena.robots.spec import GRAVITY, RobotSpec
from robotarena.robots.system import RoboticSystem

__all__ = ["Cart2D", "CartState", "EngineCart", "EngineCylinders", "GRAVITY", "RobotSpec",
           "RoboticSystem", "cart2d_step"]

"""What a world is (:class:`World`) and the registry of models that build one.

A *model* is a named way to step N robots under force and torque: ``engine`` (the pymunk
arena, :class:`~robotarena.world.arena.Arena`: walls, obstacles, collisions) and
``analytic`` (the slides' Cart2D, :class:`~robotarena.world.arena.AnalyticWorld`: no
contacts). Everything above the world (the simulation, the bank, the sensors, compare)
talks to the :class:`World` protocol only, so a third model is one module with a class
that satisfies it plus one :func:`register_model` line in :data:`MODELS` below.

State is per robot, arrays of shape (N,), world frame: ``x``, ``y`` (m), ``theta``
(rad, CCW from +x), ``v`` (heading speed, m/s), ``w`` (rad/s), ``lateral_speed`` (m/s).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Protocol

from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray

if TYPE_CHECKING:
    from robotarena.robots.spec import RobotSpec
    from robotarena.world.arena import Contacts
    from robotarena.world.contacts import ContactEvents
    from robotarena.world.obstacles import Obstacle

Floats = tuple[list[float], list[float], list[float], list[float], list[float]]


class World(Protocol):
    """N robots in a (width, height) arena, stepped by force (N) and torque (N m)."""

    n: int
    """Number of robots."""
    size: tuple[float, float]
    """Arena (width, height), m."""
    names: list[str]
    """Robot names, in scenario order."""

    @property
    def x(self) -> FloatArray: ...
    @property
    def y(self) -> FloatArray: ...
    @property
    def theta(self) -> FloatArray: ...
    @property
    def v(self) -> FloatArray: ...
    @property
    def w(self) -> FloatArray: ...
    @property
    def lateral_speed(self) -> FloatArray: ...
    @property
    def contacts(self) -> Contacts:
        """Touching pairs after the last step."""
        ...

    def floats(self) -> Floats:
        """``x``, ``y``, ``theta``, ``v``, ``w`` as lists of floats (the small-N paths)."""
        ...

    def step(self, dt: float, force: ArrayLike, torque: ArrayLike,
             external_force: ArrayLike | None = None, contacts: bool = True) -> None:
        """Advance by ``dt`` s under ``force`` (N) and ``torque`` (N m), one per robot."""
        ...

    def contact_changes(self) -> ContactEvents:
        """Pairs that began and ended touching since the previous call."""
        ...


WorldBuilder = Callable[
    [tuple[float, float], Sequence["Obstacle"], Sequence["RobotSpec"], FloatArray], World]
"""Builds a world from the arena size (m), its obstacles, the robots and their (N, 3) starts."""


def _engine(size: tuple[float, float], obstacles: Sequence[Obstacle],
            specs: Sequence[RobotSpec], starts: FloatArray) -> World:
    from robotarena.world.arena import Arena  # the engine loads only when a model needs it

    return Arena(size, obstacles, specs, starts)


def _analytic(size: tuple[float, float], obstacles: Sequence[Obstacle],
              specs: Sequence[RobotSpec], starts: FloatArray) -> World:
    from robotarena.world.arena import AnalyticWorld

    return AnalyticWorld(size, specs, starts)  # Cart2D has no obstacles to meet


MODELS: dict[str, WorldBuilder] = {}
"""Model name -> builder, in the order the command line lists them."""


def register_model(name: str, builder: WorldBuilder) -> None:
    """Make ``name`` a model (``--model name``, ``Simulation(scenario, name)``)."""
    if name in MODELS:
        raise ValueError(f"model {name!r} is already registered")
    MODELS[name] = builder


register_model("engine", _engine)
register_model("analytic", _analytic)


def build_world(model: str, size: tuple[float, float], obstacles: Sequence[Obstacle],
                specs: Sequence[RobotSpec], starts: FloatArray) -> World:
    """The world of ``model``; ValueError naming the registered models for another name."""
    builder = MODELS.get(model)
    if builder is None:
        raise ValueError(f"model {model!r} is not one of {', '.join(MODELS)}")
    return builder(size, obstacles, specs, starts)

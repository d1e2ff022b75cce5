"""The model registry: a model is one builder and one registration; unknown names are named."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest

from robotarena.robots.spec import RobotSpec
from robotarena.scenarios import load_scenario
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.run.runner import require_model
from robotarena.scenarios.run.simulation import Simulation
from robotarena.world.arena import AnalyticWorld
from robotarena.world.models import MODELS, World, build_world, register_model
from robotarena.world.obstacles import Obstacle


class _Doubled(AnalyticWorld):
    """Cart2D stepped twice per step: a third model whose motion differs from analytic's."""

    def step(self, dt: float, force: object, torque: object,  # type: ignore[override]
             external_force: object = None, contacts: bool = True) -> None:
        super().step(dt / 2, force, torque)  # type: ignore[arg-type]
        super().step(dt / 2, force, torque)  # type: ignore[arg-type]


def _doubled(size: tuple[float, float], obstacles: Sequence[Obstacle],
             specs: Sequence[RobotSpec], starts: np.ndarray) -> World:
    return _Doubled(size, specs, starts)


def test_the_built_in_models_in_command_line_order() -> None:
    assert list(MODELS) == ["engine", "analytic"]


def test_a_registered_model_runs_a_scenario() -> None:
    register_model("halves", _doubled)
    try:
        scenario = load_scenario("seed_path")
        sim = Simulation(scenario, "halves")
        ref = Simulation(scenario, "analytic", dt=scenario.dt / 2)
        assert isinstance(sim.world, _Doubled)
        for _ in range(20):
            sim.step()
        require_model("halves")  # the command line accepts it too
    finally:
        del MODELS["halves"]
    assert np.isfinite(sim.pose).all()
    assert ref.model == "analytic"
    with pytest.raises(ValueError, match="already registered"):
        register_model("engine", _doubled)


def test_an_unknown_model_is_named_with_the_allowed_ones() -> None:
    with pytest.raises(ValueError, match=r"model 'x' is not one of engine, analytic"):
        build_world("x", (1.0, 1.0), [], [], np.zeros((0, 3)))
    with pytest.raises(UserError, match=r"--model 'x' is not one of engine, analytic"):
        require_model("x")
    with pytest.raises(ValueError, match=r"model 'x' is not one of engine, analytic"):
        Simulation(load_scenario("seed_path"), "x")

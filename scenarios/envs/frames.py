"""``render()``: the live world drawn by the renderer that draws a recorded run.

The static scene (arena, obstacles, robots' looks and planned paths) comes from the
episode's scenario as :class:`~robotarena.world.render_scene.RenderScene`, the moment
from the Simulation's state as a :class:`~robotarena.world.render_scene.FrameState`
(poses, targets, stalled robots): the same data types ``render`` builds from a run
directory, drawn by the same :class:`~robotarena.world.render.Renderer`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control import Path2D
from robotarena.scenarios.run.simulation import Simulation
from robotarena.world import obstacle_from_dict
from robotarena.world.render_scene import FrameState, RenderScene, RobotLook
from robotarena.world.render_style import RenderStyle


def scene_of(scenario: Any) -> RenderScene:
    """The renderer's static scene of a loaded scenario."""
    looks = tuple(RobotLook(r.name, r.color, float(r.radius), (r.start[0], r.start[1]),
                            tuple((float(p[0]), float(p[1])) for p in r.path))
                  for r in scenario.robots_resolved())
    obstacles = tuple(obstacle_from_dict(o.model_dump()) for o in scenario.arena.obstacles)
    size = (float(scenario.arena.size[0]), float(scenario.arena.size[1]))
    return RenderScene(size, obstacles, looks)


def live_state(sim: Simulation) -> FrameState:
    """The Simulation's moment as a frame: poses, the controllers' targets, stalls."""
    w = sim.world
    return FrameState(sim.t, np.array(w.x), np.array(w.y), np.array(w.theta),
                      np.asarray(sim.bank.target_x, dtype=np.float64),
                      np.asarray(sim.bank.target_y, dtype=np.float64),
                      stalled=sim.status == Path2D.STALLED)


class LiveFrames:
    """Draws the frames of one episode's scenario (a Renderer built per scenario)."""

    def __init__(self) -> None:
        self._renderer: Any = None
        self._scenario: Any = None

    def frame(self, sim: Simulation) -> NDArray[np.uint8]:
        """An RGB array (height, width, 3) of ``sim`` now, at the scenario's render size."""
        from robotarena.world.render import Renderer

        if self._scenario is not sim.scenario:
            style = RenderStyle.from_mapping(sim.scenario.render.model_dump())
            self._renderer = Renderer(scene_of(sim.scenario), style)
            self._scenario = sim.scenario
        self._renderer.draw(live_state(sim))
        return np.asarray(self._renderer.rgb(), dtype=np.uint8)

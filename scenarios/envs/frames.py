"""``render()``: the live world drawn by the renderer that draws a recorded run.

The static scene (arena, obstacles, robots' looks and planned paths), the style and the
moment (poses, targets, stalled robots, the pairs touching now, lidar hits) come from the
Simulation through :mod:`robotarena.scenarios.run.live`, as ``render_frame(sim)`` has
them: the same data types ``render`` builds from a run directory, drawn by the same
:class:`~robotarena.world.render.renderer.Renderer`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from robotarena.scenarios.run.live import live_scene, live_style
from robotarena.scenarios.run.simulation import Simulation

if TYPE_CHECKING:
    from robotarena.world.render.renderer import Renderer


class LiveFrames:
    """Draws the frames of one episode's scenario (a Renderer built per scenario)."""

    def __init__(self) -> None:
        self._renderer: Renderer | None = None
        self._scenario: object = None  # compared by identity only

    def frame(self, sim: Simulation) -> NDArray[np.uint8]:
        """An RGB array (height, width, 3) of ``sim`` now, inside the scenario's render size."""
        from robotarena.world.render.renderer import Renderer

        if self._scenario is not sim.scenario or self._renderer is None:
            self._renderer = Renderer(live_scene(sim), live_style(sim))
            self._scenario = sim.scenario
        self._renderer.draw(sim)
        return np.asarray(self._renderer.rgb(), dtype=np.uint8)

    def live(self, render_mode: str | None, sim: Simulation | None) -> NDArray[np.uint8] | None:
        """An environment's ``render()``: :meth:`frame` with ``render_mode="rgb_array"``
        and a Simulation running, else None."""
        if render_mode is None or sim is None:
            return None
        return self.frame(sim)

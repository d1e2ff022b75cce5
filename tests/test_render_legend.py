"""The frame's key: a strip under the arena naming each mark, drawn with the marks' own code."""

from __future__ import annotations

import numpy as np

from robotarena.world.render.legend import SAMPLE_COLOR, Legend, legend_items
from robotarena.world.render.renderer import Renderer
from robotarena.world.render.scene import FrameState, RenderScene, RobotLook
from robotarena.world.render.style import RenderStyle, parse_color

SIZE = (400, 400)


def frame(style: RenderStyle) -> tuple[Renderer, np.ndarray]:
    scene = RenderScene((4.0, 4.0), (), (RobotLook("r", "#ffdd00", 0.2),))
    renderer = Renderer(scene, style)
    renderer.draw(FrameState(0.0, np.array([2.0]), np.array([2.0]), np.array([0.0])))
    return renderer, renderer.rgb()


def has(img: np.ndarray, color: str) -> bool:
    return bool(np.any(np.all(img == parse_color(color), axis=-1)))


def test_legend_takes_a_strip_under_the_arena_and_shows_each_mark() -> None:
    plain, _ = frame(RenderStyle(size=SIZE))
    keyed, img = frame(RenderStyle(size=SIZE, legend=True))
    assert plain.legend is None and keyed.legend is not None
    assert keyed.transform.scale < plain.transform.scale  # the arena shrinks to make room
    arena_bottom = keyed.arena_rect().bottom
    strip = img[arena_bottom + keyed.margin:]
    assert strip.shape[0] >= keyed.legend.height
    assert has(strip, SAMPLE_COLOR)  # the sample robot
    assert has(strip, "#ff3b1f")  # the contact ring, in the flash colour
    assert has(strip, "#111111")  # labels and the stalled frame, in the text colour
    labels = [item.label for item in keyed.legend.items]
    assert labels == ["robot (line: heading)", "stalled", "moving target",
                      "planned path, o waypoint", "trail (last 2 s)", "contact"]


def test_legend_lists_only_the_marks_that_are_drawn() -> None:
    style = RenderStyle(size=SIZE, legend=True, trail=0.0, flash=0.0, targets=False,
                        paths=False)  # fmt: skip
    renderer, img = frame(style)
    assert renderer.legend is not None
    assert [i.label for i in renderer.legend.items] == ["robot (line: heading)", "stalled"]
    assert not has(img, "#ff3b1f")


def test_legend_wraps_on_narrow_images() -> None:
    import pygame

    from robotarena.world.render.renderer import init_pygame_headless

    init_pygame_headless()
    font = pygame.font.Font(None, 22)
    style = RenderStyle(size=(1600, 400), legend=True)
    wide = Legend(style, font, 1600, 20)
    narrow = Legend(style, font, 300, 20)
    assert wide.rows == 1 and narrow.rows > 2
    assert narrow.height > wide.height
    assert all(x + narrow.sample_width <= 300 for x, _ in narrow.places)
    assert len(legend_items(style, 8)) == 6

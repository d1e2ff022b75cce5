"""Renderer pixels: positions, heading, y-up, obstacles, trails, flashes; the world->pixel map."""

from __future__ import annotations

import doctest
import math
import os

import numpy as np
import pytest

import robotarena.world.render.renderer as render_module
import robotarena.world.render.scene as scene_module
import robotarena.world.render.style as style_module
from robotarena.world.obstacles import Box, Circle, Polygon, Segment
from robotarena.world.render.renderer import Renderer, init_pygame_headless, scale_bar_length
from robotarena.world.render.scene import (
    FrameState,
    RenderScene,
    RobotLook,
    WorldToPixel,
    fit_arena,
)
from robotarena.world.render.style import RenderStyle, blend, parse_color

YELLOW = (255, 221, 0)  # light robot colour: its heading line is black
WHITE = (255, 255, 255)
GREY = parse_color("#9e9e9e")
SIZE = (400, 400)
MARGIN = 20  # 4 m arena in 360 px: 90 px per m, origin at pixel (20, 380)


def one_robot_scene(radius: float = 0.2, **look: object) -> RenderScene:
    robot = RobotLook("r", "#ffdd00", radius, **look)  # type: ignore[arg-type]
    return RenderScene((4.0, 4.0), (), (robot,))


def plain_style(**kwargs: object) -> RenderStyle:
    base: dict[str, object] = {"size": SIZE, "labels": "none", "targets": False, "trail": 0.0}
    base.update(kwargs)
    return RenderStyle(**base)  # type: ignore[arg-type]


def state_at(x: float, y: float, theta: float, t: float = 0.0) -> FrameState:
    return FrameState(t, np.array([x]), np.array([y]), np.array([theta]))


def draw(renderer: Renderer, state: FrameState) -> np.ndarray:
    renderer.draw(state)
    return renderer.rgb()


def pixel(img: np.ndarray, px: float, py: float) -> tuple[int, int, int]:
    r, g, b = img[int(math.floor(py)), int(math.floor(px))]
    return (int(r), int(g), int(b))


def test_headless_environment_and_only_display_initialised() -> None:
    init_pygame_headless()
    import pygame

    assert os.environ["SDL_VIDEODRIVER"] == "dummy"
    assert os.environ["SDL_AUDIODRIVER"] == "dummy"
    assert pygame.display.get_init()
    assert not pygame.mixer.get_init()  # pygame.init() would have started the mixer


def test_world_to_pixel_keeps_aspect_centres_and_flips_y() -> None:
    tf = fit_arena((4.0, 2.0), (400, 400), margin=20)
    assert tf.scale == pytest.approx(90.0)  # width limits: 360 px / 4 m
    assert tf.to_pixel(0.0, 0.0) == pytest.approx((20.0, 290.0))  # lower-left, centred vertically
    assert tf.to_pixel(4.0, 2.0) == pytest.approx((380.0, 110.0))  # upper-right is up in the image
    px, py = tf.to_pixel(np.array([1.0, 3.0]), np.array([0.5, 1.5]))
    assert np.allclose(tf.to_world(px, py), ([1.0, 3.0], [0.5, 1.5]))
    tall = fit_arena((1.0, 3.0), (400, 400), margin=20)
    assert tall.scale == pytest.approx(120.0)  # height limits: 360 px / 3 m
    assert tall.to_pixel(0.5, 1.5) == pytest.approx((200.0, 200.0))
    with pytest.raises(ValueError, match="render.size"):
        fit_arena((1.0, 1.0), (30, 30), margin=20)


@pytest.mark.parametrize("x, y", [(1.0, 1.0), (3.1, 0.7), (2.345, 3.456)])
def test_robot_appears_in_its_colour_at_the_expected_pixel(x: float, y: float) -> None:
    renderer = Renderer(one_robot_scene(), plain_style(), margin=MARGIN)
    img = draw(renderer, state_at(x, y, 0.0))
    ex, ey = renderer.transform.to_pixel(x, y)
    assert (ex, ey) == pytest.approx((20 + 90 * x, 380 - 90 * y))
    # pixels covered by the disc (its colour or its heading line), inside the arena
    window = img[int(ey) - 30:int(ey) + 30, int(ex) - 30:int(ex) + 30].astype(int)
    covered = np.argwhere(np.any(window != WHITE, axis=-1))
    rows, cols = covered[:, 0] + int(ey) - 30, covered[:, 1] + int(ex) - 30
    centre_x = (cols.min() + cols.max() + 1) / 2
    centre_y = (rows.min() + rows.max() + 1) / 2
    assert abs(centre_x - ex) <= 1.0 and abs(centre_y - ey) <= 1.0
    assert cols.max() - cols.min() + 1 == pytest.approx(2 * 18 + 1, abs=1)  # 0.2 m = 18 px radius
    assert pixel(img, ex, ey - 9) == YELLOW  # off the heading line: the robot's colour


@pytest.mark.parametrize("theta", [0.0, math.pi / 2, math.pi, -math.pi / 2, 3 * math.pi / 4])
def test_heading_line_points_along_theta(theta: float) -> None:
    renderer = Renderer(one_robot_scene(radius=0.3), plain_style(), margin=MARGIN)
    img = draw(renderer, state_at(2.0, 2.0, theta))
    cx, cy = renderer.transform.to_pixel(2.0, 2.0)
    r = 27.0  # 0.3 m at 90 px/m
    ahead = (cx + 0.7 * r * math.cos(theta), cy - 0.7 * r * math.sin(theta))
    behind = (cx - 0.7 * r * math.cos(theta), cy + 0.7 * r * math.sin(theta))
    side = (cx - 0.7 * r * math.sin(theta), cy - 0.7 * r * math.cos(theta))
    assert pixel(img, *ahead) == (0, 0, 0)  # black on a light disc
    assert pixel(img, *behind) == YELLOW
    assert pixel(img, *side) == YELLOW


def test_y_is_up() -> None:
    scene = RenderScene((4.0, 4.0), (), (RobotLook("top", "#ffdd00", 0.2),
                                         RobotLook("bottom", "#1f77b4", 0.2)))  # fmt: skip
    renderer = Renderer(scene, plain_style(), margin=MARGIN)
    img = draw(renderer, FrameState(0.0, np.array([2.0, 2.0]), np.array([3.7, 0.3]),
                                    np.array([0.0, 0.0])))  # fmt: skip
    yellow_rows = np.argwhere(np.all(img == YELLOW, axis=-1))[:, 0]
    blue_rows = np.argwhere(np.all(img == parse_color("#1f77b4"), axis=-1))[:, 0]
    assert yellow_rows.mean() < SIZE[1] * 0.25 < SIZE[1] * 0.75 < blue_rows.mean()


def test_obstacles_cover_their_pixels() -> None:
    obstacles = (
        Box((1.0, 3.0), (1.0, 0.4), angle=math.pi / 2),  # rotated: 0.4 wide, 1.0 tall
        Circle((3.0, 3.0), 0.4),
        Polygon(((0.5, 0.5), (1.5, 0.5), (1.0, 1.5))),
        Segment((2.5, 0.5), (3.5, 0.5), radius=0.05),
    )
    renderer = Renderer(RenderScene((4.0, 4.0), obstacles, ()), plain_style(), margin=MARGIN)
    img = draw(renderer, FrameState(0.0, np.zeros(0), np.zeros(0), np.zeros(0)))
    tf = renderer.transform

    def at(x: float, y: float) -> tuple[int, int, int]:
        return pixel(img, *tf.to_pixel(x, y))

    for x, y in [(1.0, 3.0), (1.0, 3.45), (1.0, 2.55), (0.85, 3.0), (1.15, 3.0)]:
        assert at(x, y) == GREY, (x, y)
    for x, y in [(1.0, 3.6), (0.7, 3.0), (1.3, 3.0)]:  # outside the rotated box
        assert at(x, y) == WHITE, (x, y)
    assert at(3.0, 3.0) == GREY and at(3.35, 3.0) == GREY and at(3.0, 3.5) == WHITE
    assert at(1.0, 0.8) == GREY and at(0.6, 1.2) == WHITE
    assert at(3.0, 0.5) == GREY and at(3.0, 0.62) == WHITE


def test_border_frames_the_arena_and_scale_bar_is_one_metre() -> None:
    renderer = Renderer(RenderScene((4.0, 4.0)), plain_style(), margin=MARGIN)
    img = draw(renderer, FrameState(0.0, np.zeros(0), np.zeros(0), np.zeros(0)))
    border = parse_color("#222222")
    assert pixel(img, 19, 200) == border and pixel(img, 380, 200) == border
    assert pixel(img, 200, 19) == border and pixel(img, 200, 380) == border
    assert pixel(img, 21, 200) == WHITE  # the border sits outside the arena
    bar_y = 380 + 10
    dark = np.flatnonzero(np.all(img[bar_y] == parse_color("#111111"), axis=-1))
    bar = dark[: np.flatnonzero(np.diff(dark) > 1)[0] + 1]  # the label "1 m" follows a gap
    assert bar.min() == 20 and bar.max() == pytest.approx(20 + 90, abs=1)
    assert scale_bar_length(0.5) == 0.5 and scale_bar_length(16.0) == 1.0
    assert scale_bar_length(30.0) == 2.0  # a wide arena: an eighth of it, rounded down


def test_path_target_trail_and_flash_are_drawn() -> None:
    scene = one_robot_scene(start=(0.5, 0.5), path=((0.5, 3.5), (3.5, 3.5)))
    style = plain_style(targets=True, trail=1.0, flash=0.3)
    renderer = Renderer(scene, style, margin=MARGIN)
    tf, robot = renderer.transform, parse_color("#ffdd00")
    k = 11
    trail_x = np.linspace(1.0, 3.0, k).reshape(k, 1)
    trail_y = np.full((k, 1), 2.0)
    state = FrameState(1.0, np.array([3.0]), np.array([2.0]), np.array([0.0]),
                       target_x=np.array([3.0]), target_y=np.array([1.0]),
                       trail_x=trail_x, trail_y=trail_y, trail_age=np.linspace(1.0, 0.0, k),
                       flash_x=np.array([1.0]), flash_y=np.array([1.0]),
                       flash_age=np.array([0.0]))  # fmt: skip
    img = draw(renderer, state)

    def at(x: float, y: float) -> tuple[int, int, int]:
        return pixel(img, *tf.to_pixel(x, y))

    path_color = blend(robot, WHITE, render_module.PATH_ALPHA)
    assert at(0.5, 2.0) == path_color  # on the planned path's first leg
    old, new = np.array(at(1.05, 2.0)), np.array(at(2.7, 2.0))
    assert WHITE != tuple(old) != robot and WHITE != tuple(new) != robot
    assert np.abs(new - robot).sum() < np.abs(old - robot).sum()  # older trail is paler
    assert at(3.0, 1.0) == robot  # the target's cross centre, in the robot's colour
    cx, cy = tf.to_pixel(1.0, 1.0)
    ring = img[int(cy) - 20:int(cy) + 21, int(cx) - 20:int(cx) + 21]
    assert np.any(np.all(ring == parse_color("#ff3b1f"), axis=-1))
    faded = FrameState(1.0, state.x, state.y, state.theta, flash_x=np.array([1.0]),
                       flash_y=np.array([1.0]), flash_age=np.array([0.31]))  # fmt: skip
    img2 = draw(renderer, faded)
    ring2 = img2[int(cy) - 20:int(cy) + 21, int(cx) - 20:int(cx) + 21]
    assert np.all(ring2 == WHITE)  # older than the flash duration: gone


def test_non_finite_robot_is_skipped_and_labels_follow_mode() -> None:
    scene = RenderScene((4.0, 4.0), (), (RobotLook("ghost", "#1f77b4", 0.2),
                                         RobotLook("named", "#ffdd00", 0.2)))  # fmt: skip
    blank = Renderer(scene, plain_style(labels="none"), margin=MARGIN)
    state = FrameState(0.0, np.array([np.nan, 2.0]), np.array([1.0, 2.0]), np.array([0.0, 0.0]))
    img = draw(blank, state)
    assert not np.any(np.all(img == parse_color("#1f77b4"), axis=-1))
    labelled = Renderer(scene, plain_style(labels="all"), margin=MARGIN)
    img2 = draw(labelled, state)
    cx, cy = labelled.transform.to_pixel(2.0, 2.0)
    above_right = (slice(int(cy) - 40, int(cy) - 12), slice(int(cx) + 10, int(cx) + 60))
    assert np.any(img2[above_right] != img[above_right])
    with pytest.raises(ValueError, match="FrameState.x"):
        blank.draw(FrameState(0.0, np.zeros(3), np.zeros(3), np.zeros(3)))


def test_time_text_changes_the_image() -> None:
    renderer = Renderer(one_robot_scene(), plain_style(), margin=MARGIN)
    a = draw(renderer, state_at(2.0, 2.0, 0.0, t=0.0))
    b = draw(renderer, state_at(2.0, 2.0, 0.0, t=1.5))
    assert not np.array_equal(a[:MARGIN], b[:MARGIN])
    assert np.array_equal(a[MARGIN:], b[MARGIN:])


def test_style_validation_names_the_field() -> None:
    with pytest.raises(ValueError, match="render.fps"):
        RenderStyle(fps=0.0)
    with pytest.raises(ValueError, match="render.size"):
        RenderStyle(size=(0, 10))
    with pytest.raises(ValueError, match="render.background"):
        RenderStyle(background="#zzzzzz")
    with pytest.raises(ValueError, match="render.labels"):
        RenderStyle(labels="sometimes")
    style = RenderStyle.from_mapping({"fps": 24, "size": [320, 240], "future_key": 1})
    assert style.fps == 24.0 and style.size == (320, 240) and style.trail == 2.0
    with pytest.raises(ValueError, match="robots\\[0\\].color"):
        Renderer(RenderScene((1.0, 1.0), (), (RobotLook("r", "not a colour", 0.1),)),
                 RenderStyle(size=(100, 100)))  # fmt: skip


def test_doctests() -> None:
    for module in (render_module, scene_module, style_module):
        result = doctest.testmod(module)
        assert result.failed == 0 and result.attempted > 0, module.__name__


def test_transform_type() -> None:
    tf = WorldToPixel(scale=10.0, origin_px=(5.0, 105.0))
    assert tf.to_pixel(1.0, 1.0) == (15.0, 95.0) and tf.length(2.5) == 25.0


def test_stalled_robot_gets_a_square_frame_in_the_text_colour() -> None:
    renderer = Renderer(one_robot_scene(radius=0.2), plain_style(), margin=MARGIN)
    moving = draw(renderer, state_at(2.0, 2.0, 0.0))
    stuck = draw(renderer, FrameState(0.0, np.array([2.0]), np.array([2.0]), np.array([0.0]),
                                      stalled=np.array([True])))  # fmt: skip
    cx, cy = renderer.transform.to_pixel(2.0, 2.0)
    ink = parse_color("#111111")
    changed = np.argwhere(np.any(stuck != moving, axis=-1))
    assert changed.size and np.all(stuck[changed[:, 0], changed[:, 1]] == ink)
    rows, cols = changed[:, 0], changed[:, 1]
    half = (cols.max() - cols.min()) / 2
    assert half > 18 + 2  # outside the 18 px disc, with a gap
    assert abs((cols.max() + cols.min()) / 2 - cx) <= 1
    assert abs((rows.max() + rows.min()) / 2 - cy) <= 1
    assert pixel(stuck, cols.max(), rows.max()) == ink  # a square: its corner is drawn
    assert pixel(stuck, cx, cy - 9) == YELLOW  # the robot keeps its own colour


def test_labels_scale_with_the_image_not_the_arena() -> None:
    def label_height(arena: tuple[float, float], size: tuple[int, int]) -> int:
        scene = RenderScene(arena, (), (RobotLook("bot07", "#ffdd00", 0.15),))
        renderer = Renderer(scene, plain_style(size=size, labels="all"))
        label = renderer._labels[0]
        assert label is not None
        return label.get_height()

    big_arena = label_height((10.0, 8.0), (1000, 800))
    assert big_arena == label_height((2.0, 2.0), (1000, 800))  # same image, same text
    assert render_module.label_size((1000, 800)) == 22
    assert big_arena >= 16  # pygame's default font draws size 22 about 17 px high
    assert label_height((10.0, 8.0), (400, 320)) < big_arena


def test_style_legend_key_and_schema_accept_it() -> None:
    from robotarena.scenarios.loader import load_scenario

    assert RenderStyle().legend is False and RenderStyle.from_mapping({"legend": True}).legend
    scenario = load_scenario("crossing", ["render.legend=true"])
    assert scenario.render.legend is True

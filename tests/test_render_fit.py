"""Frames that scale: the arena's aspect ratio inside the size bound, names that never
overlap, tiny robots still visible, a legible scale bar and time stamp; checked by pixels."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from render_support import make_run_dir

from robotarena.world.render.labels import overlaps
from robotarena.world.render.renderer import MIN_ROBOT_RADIUS_PX, Renderer
from robotarena.world.render.scene import FrameState, RenderScene, RobotLook, scale_bar_length
from robotarena.world.render.style import RenderStyle, parse_color

BORDER = parse_color("#222222")
TEXT = parse_color("#111111")
WHITE = (255, 255, 255)
BLUE = "#1f77b4"


def frame(scene: RenderScene, state: FrameState, **style: object) -> tuple[Renderer, np.ndarray]:
    renderer = Renderer(scene, RenderStyle(**style))  # type: ignore[arg-type]
    renderer.draw(state)
    return renderer, renderer.rgb()


def empty(t: float = 0.0) -> FrameState:
    return FrameState(t, np.zeros(0), np.zeros(0), np.zeros(0))


def border_box(img: np.ndarray) -> tuple[int, int, int, int]:
    """(left, top, right, bottom) px of the arena's border, found by its colour."""
    ink = np.all(img == BORDER, axis=-1)  # anti-aliased text has a few such pixels too
    rows = np.flatnonzero(ink.sum(axis=1) > ink.sum(axis=1).max() // 2)
    cols = np.flatnonzero(ink.sum(axis=0) > ink.sum(axis=0).max() // 2)
    return int(cols.min()), int(rows.min()), int(cols.max()), int(rows.max())


def test_the_frame_takes_the_arenas_aspect_ratio_inside_the_bound() -> None:
    renderer, img = frame(RenderScene((24.0, 14.0)), empty())
    assert renderer.size == (800, 507) and img.shape == (507, 800, 3)
    left, top, right, bottom = border_box(img)
    assert (right - left) / (bottom - top) == pytest.approx(24 / 14, rel=0.01)
    tall, img = frame(RenderScene((2.0, 6.0)), empty(), size=(900, 600))
    assert tall.size[1] == 600 and tall.size[0] < 300 and img.shape[:2] == (600, tall.size[0])
    left, top, right, bottom = border_box(img)
    assert (bottom - top) / (right - left) == pytest.approx(3.0, rel=0.02)


def test_a_square_arena_keeps_the_square_default_and_exact_keeps_the_size() -> None:
    square, img = frame(RenderScene((4.0, 4.0)), empty())
    assert square.size == (800, 800) and img.shape == (800, 800, 3)
    exact, img = frame(RenderScene((24.0, 14.0)), empty(), fit="exact")
    assert exact.size == (800, 800) and img.shape == (800, 800, 3)
    wide, _ = frame(RenderScene((4.0, 4.0)), empty(), size=(1000, 600))
    assert wide.size == (600, 600)  # the bound is the limit, not the shape


def crowd(n: int = 40) -> tuple[RenderScene, FrameState]:
    """``n`` robots of radius 0.3 m packed in two rows: their names cannot all fit."""
    looks = tuple(RobotLook(f"robot{i:03d}", BLUE, 0.3) for i in range(n))
    x = 1.0 + 0.65 * (np.arange(n) % (n // 2))
    y = np.where(np.arange(n) < n // 2, 5.0, 5.7)
    return RenderScene((16.0, 10.0), (), looks), FrameState(1.0, x, y, np.zeros(n))


def test_auto_labels_never_overlap_and_are_really_drawn_there() -> None:
    scene, state = crowd()
    auto, img = frame(scene, state, labels="auto", targets=False)
    boxes = auto.label_boxes
    assert 3 <= len(boxes) < 40  # some names, not all of them
    for i, a in enumerate(boxes):
        assert not any(overlaps(a, b) for b in boxes[i + 1:])
        assert not overlaps(a, auto.clock_box)
        left, top, w, h = a
        inside = img[top:top + h, left:left + w]
        assert np.all(inside == TEXT, axis=-1).sum() >= 10  # text pixels where the box is
    every, _ = frame(scene, state, labels="all", targets=False)
    assert len(every.label_boxes) == 40
    pairs = [(a, b) for i, a in enumerate(every.label_boxes) for b in every.label_boxes[i + 1:]]
    assert any(overlaps(a, b) for a, b in pairs)  # on request: all names, overlapping
    none, _ = frame(scene, state, labels="none")
    assert none.label_boxes == []


def test_a_tiny_robot_still_covers_a_few_pixels() -> None:
    look = (RobotLook("speck", BLUE, 0.01),)  # 0.1 px at this scale
    renderer, img = frame(RenderScene((60.0, 10.0), (), look),
                          FrameState(0.0, np.array([30.0]), np.array([5.0]), np.array([0.0])),
                          targets=False)
    blank = Renderer(RenderScene((60.0, 10.0), (), look), RenderStyle(targets=False))
    blank.draw(FrameState(0.0, np.array([np.nan]), np.array([np.nan]), np.array([np.nan])))
    changed = np.any(img != blank.rgb(), axis=-1)
    assert MIN_ROBOT_RADIUS_PX == 3 and changed.sum() >= 20
    assert np.all(img == parse_color(BLUE), axis=-1).sum() >= 15
    rows, cols = np.nonzero(changed)
    assert cols.max() - cols.min() + 1 >= 5 and rows.max() - rows.min() + 1 >= 5  # px wide


def longest_run(row: np.ndarray) -> np.ndarray:
    """The columns of the longest run of True in ``row``."""
    ink = np.flatnonzero(row)
    if ink.size == 0:
        return ink
    runs = np.split(ink, np.flatnonzero(np.diff(ink) > 1) + 1)
    return max(runs, key=len)


def test_the_scale_bar_is_a_round_length_that_reads_in_any_arena() -> None:
    for arena, metres in (((60.0, 10.0), 5.0), ((4.0, 4.0), 1.0), ((200.0, 120.0), 20.0)):
        renderer, img = frame(RenderScene(arena), empty())
        assert scale_bar_length(arena[0]) == metres
        _, _, _, bottom = border_box(img)
        below = img[bottom + 1:]
        dark = np.all(below == TEXT, axis=-1)
        bar = max((longest_run(dark[r]) for r in range(dark.shape[0])), key=len)
        assert abs((bar.max() - bar.min()) - renderer.transform.length(metres)) <= 1.5
        assert bar.max() - bar.min() >= 40  # a readable length, not a few pixels
        assert dark[:, bar.max() + 4:].sum() > 20  # its label beside it


def test_the_time_stamp_stays_legible_under_crowding_names() -> None:
    looks = tuple(RobotLook(f"robot{i:03d}", BLUE, 0.3) for i in range(8))
    scene = RenderScene((16.0, 10.0), (), looks)
    state = FrameState(12.5, np.linspace(0.3, 3.0, 8), np.full(8, 9.8), np.zeros(8))
    clear = Renderer(scene, RenderStyle(labels="all", targets=False))
    clear.draw(FrameState(12.5, np.full(8, np.nan), np.full(8, np.nan), np.full(8, np.nan)))
    for labels in ("all", "auto"):
        crowded, img = frame(scene, state, labels=labels, targets=False)
        left, top, w, h = crowded.clock_box
        assert np.array_equal(img[top:top + h, left:left + w],
                              clear.rgb()[top:top + h, left:left + w])
        assert np.all(img[top:top + h, left:left + w] == TEXT, axis=-1).sum() > 30


def test_render_run_writes_frames_of_the_arenas_shape(tmp_path: Path) -> None:
    from robotarena.scenarios import render_run

    t = np.array([0.0, 0.1, 0.2])
    run = make_run_dir(tmp_path / "run", t=t, x=np.full((3, 1), 12.0), y=np.full((3, 1), 7.0),
                       theta=np.zeros((3, 1)), robots=[{"name": "a", "radius": 0.2}],
                       arena=(24.0, 14.0), render={"fps": 10, "size": [800, 800]})
    written = render_run(run, fmt="png", out_dir=tmp_path / "out")
    with Image.open(written[0]) as image:
        assert image.size == (800, 507)
    written = render_run(run, fmt="png", size=(400, 400), out_dir=tmp_path / "small")
    with Image.open(written[0]) as image:
        assert image.size == (400, 253)  # margins 24 px: 352 x 205 px of arena


def test_render_takes_labels_and_fit_on_the_command_line(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    t = np.array([0.0, 0.1])
    run = make_run_dir(tmp_path / "run", t=t, x=np.full((2, 1), 12.0), y=np.full((2, 1), 7.0),
                       theta=np.zeros((2, 1)), robots=[{"name": "a", "radius": 0.6}],
                       arena=(24.0, 14.0), render={"fps": 10, "size": [400, 400]})
    base = ["render", str(run), "--format", "png", "--no-progress", "--out"]
    assert run_cli(base + [str(tmp_path / "auto")], monkeypatch, capsys)[0] == 0
    assert run_cli(base + [str(tmp_path / "bare"), "--labels", "none", "--fit", "exact"],
                   monkeypatch, capsys)[0] == 0
    with Image.open(tmp_path / "auto" / "frames" / "frame_000000.png") as image:
        auto = np.asarray(image.convert("RGB"))
    with Image.open(tmp_path / "bare" / "frames" / "frame_000000.png") as image:
        bare = np.asarray(image.convert("RGB"))
    assert auto.shape == (253, 400, 3) and bare.shape == (400, 400, 3)
    unnamed = Renderer(RenderScene((24.0, 14.0), (), (RobotLook("a", BLUE, 0.6),)),
                       RenderStyle(size=(400, 400), labels="none", trail=0.5))
    unnamed.draw(FrameState(0.0, np.array([12.0]), np.array([7.0]), np.zeros(1),
                            np.array([12.05]), np.array([7.0])))
    assert auto.shape == unnamed.rgb().shape
    changed = np.argwhere(np.any(auto != unnamed.rgb(), axis=-1))  # only the name differs
    assert 10 <= len(changed) <= 60 and changed[:, 0].max() < 253 / 2  # above the robot
    code, _, err = run_cli(base + [str(tmp_path / "bad"), "--labels", "some"], monkeypatch, capsys)
    assert code == 2 and "--labels: 'some' is not allowed; use one of auto, all, none" in err

"""Frames, MP4 and GIF from a hand-built run directory; recording reads; CLI errors exit 2."""

from __future__ import annotations

import doctest
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from render_support import BLUE, RED, hex_rgb, moving_pair

import robotarena.scenarios.report.options as options_module
import robotarena.scenarios.run.contact_points as contacts_module
import robotarena.scenarios.run.recording as recording_module
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.report.frames import render_benchmark, render_run
from robotarena.scenarios.report.options import parse_size
from robotarena.scenarios.report.writers import Mp4Writer, encode_png
from robotarena.scenarios.run.recording import RunRecording, frame_count
from robotarena.world.render.scene import default_margin, fit_arena


def run(run_dir: Path, **kwargs: object) -> list[Path]:
    options: dict[str, object] = {"fps": None, "size": None, "fmt": "png", "frames": False,
                                  "t_from": None, "t_to": None, "progress": False}  # fmt: skip
    options.update(kwargs)
    return render_run(run_dir, **options)  # type: ignore[arg-type]


def cli(argv: list[str], monkeypatch: pytest.MonkeyPatch) -> int:
    from robotarena.scenarios.cli.main import main

    monkeypatch.setattr(sys, "argv", ["robotarena", *argv])
    with pytest.raises(SystemExit) as stop:
        main()
    return int(stop.value.code or 0)


@pytest.fixture(scope="module")
def pair(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """1 s at 100 Hz; a contact of red with the wall at 0.5 s."""
    return moving_pair(tmp_path_factory.mktemp("pair") / "run",
                       events=[(0.5, "contact_begin", "red", "wall", 0.1),
                               (0.6, "contact_end", "red", "wall", 0.0)])  # fmt: skip


def test_frame_count_rule() -> None:
    assert frame_count(1.0, 10.0) == 10
    assert frame_count(2.0, 30.0) == 60
    assert frame_count(0.7 - 0.2, 10.0) == 5  # float noise does not add a frame
    assert frame_count(1.05, 10.0) == 11  # a partial frame interval still gets its frame


def test_png_frames_count_names_and_robot_positions(pair: Path, tmp_path: Path) -> None:
    written = run(pair, fmt="png", fps=10, out_dir=tmp_path)
    assert [p.name for p in written] == [f"frame_{k:06d}.png" for k in range(10)]  # 1 s * 10 fps
    tf = fit_arena((4.0, 4.0), (200, 200), default_margin((200, 200)))
    for k in (0, 4, 9):
        img = np.asarray(Image.open(written[k]).convert("RGB"))
        assert img.shape == (200, 200, 3)
        red_x = 0.5 + 2.0 * (k / 10)  # frame k shows t = k / fps
        px, py = tf.to_pixel(red_x, 1.0)
        assert tuple(img[int(py) - 3, int(px)]) == hex_rgb(RED)  # above the heading line
        bx, by = tf.to_pixel(3.0, 3.0)
        assert tuple(img[int(by), int(bx) - 3]) == hex_rgb(BLUE)


def test_from_to_narrow_the_span(pair: Path, tmp_path: Path) -> None:
    assert len(run(pair, fmt="png", fps=10, t_from=0.2, t_to=0.7, out_dir=tmp_path)) == 5
    assert len(run(pair, fmt="png", fps=10, t_from=0.5, t_to=99.0, out_dir=tmp_path)) == 5
    assert len(list((tmp_path / "frames").glob("*.png"))) == 5  # stale frames were removed


def test_render_replaces_nothing_robotarena_did_not_write(pair: Path, tmp_path: Path) -> None:
    mine = tmp_path / "mine"
    (mine / "frames").mkdir(parents=True)
    (mine / "frames" / "frame_000000.png").write_bytes(b"my own picture")
    (mine / "animation.gif").write_bytes(b"my own gif")
    for fmt in ("png", "gif"):
        with pytest.raises(UserError, match="is not a directory robotarena wrote"):
            run(pair, fmt=fmt, fps=10, out_dir=mine)
    assert (mine / "frames" / "frame_000000.png").read_bytes() == b"my own picture"
    assert (mine / "animation.gif").read_bytes() == b"my own gif"
    assert sorted(p.name for p in mine.iterdir()) == ["animation.gif", "frames"]
    assert len(run(pair, fmt="mp4", fps=10, out_dir=mine)) == 1  # nothing of the user's in the way
    assert not (mine / ".robotarena").exists()  # a user's folder is not claimed
    fresh = tmp_path / "renders"
    assert len(run(pair, fmt="png", fps=10, out_dir=fresh)) == 10
    assert len(run(pair, fmt="png", fps=5, out_dir=fresh)) == 5  # its own rendering, replaced
    assert len(list((fresh / "frames").glob("*.png"))) == 5


def test_two_renders_are_pixel_identical(pair: Path, tmp_path: Path) -> None:
    a = run(pair, fmt="png", fps=10, out_dir=tmp_path / "a")
    b = run(pair, fmt="png", fps=10, out_dir=tmp_path / "b")
    assert len(a) == len(b) == 10
    for pa_, pb in zip(a, b, strict=True):
        assert pa_.read_bytes() == pb.read_bytes()
        assert np.array_equal(np.asarray(Image.open(pa_)), np.asarray(Image.open(pb)))


def test_mp4_opens_with_frame_count_and_size(pair: Path, tmp_path: Path) -> None:
    [path] = run(pair, fmt="mp4", fps=10, size=(160, 120), out_dir=tmp_path)
    assert path.name == "animation.mp4"
    frames = _read_ffmpeg(path)
    # --size is a bound: the square arena's frame is the largest square inside 160 x 120
    assert len(frames) == 10 and frames[0].shape == (120, 120, 3)
    tf = fit_arena((4.0, 4.0), (120, 120), default_margin((160, 120)))
    px, py = tf.to_pixel(0.5 + 2.0 * 0.5, 1.0)  # red robot in frame 5 (t = 0.5 s)
    decoded = frames[5][int(py) - 2, int(px)].astype(int)
    assert np.abs(decoded - hex_rgb(RED)).max() < 40  # lossy, but clearly the robot's colour
    odd = run(pair, fmt="mp4", fps=10, size=(161, 121), out_dir=tmp_path / "odd")[0]
    frames = _read_ffmpeg(odd)
    assert len(frames) == 10 and frames[0].shape == (122, 122, 3)  # padded to even for yuv420p


def _read_ffmpeg(path: Path) -> list[np.ndarray]:
    import imageio.v2 as imageio

    with imageio.get_reader(str(path), format="FFMPEG") as reader:
        return list(reader.iter_data())


def test_gif_has_frame_count_and_size(pair: Path, tmp_path: Path) -> None:
    written = run(pair, fmt="gif", fps=10, frames=True, out_dir=tmp_path)
    gif = tmp_path / "animation.gif"
    assert gif in written and len(written) == 11  # 10 PNG frames + the GIF
    with Image.open(gif) as image:
        assert image.n_frames == 10 and image.size == (200, 200)
        assert image.info["duration"] == 100


def test_png_encoder_round_trips(tmp_path: Path) -> None:
    rng = np.random.default_rng(1)
    for shape in ((7, 5, 3), (64, 33, 3)):
        rgb = rng.integers(0, 256, shape, dtype=np.uint8)
        (tmp_path / "x.png").write_bytes(encode_png(rgb))
        assert np.array_equal(np.asarray(Image.open(tmp_path / "x.png")), rgb)


def test_failing_encoder_keeps_frames_and_says_so(
    pair: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    original = Mp4Writer.write

    def flaky(self: Mp4Writer, rgb: np.ndarray) -> None:
        if self.count == 3:
            raise OSError("disk full")
        original(self, rgb)

    monkeypatch.setattr(Mp4Writer, "write", flaky)
    with pytest.raises(UserError, match="MP4 encoder failed at frame 3 of 10: disk full") as err:
        run(pair, fmt="mp4", fps=10, frames=True, out_dir=tmp_path)
    assert "4 PNG frames in" in str(err.value) and "3 MP4 frames in" in str(err.value)
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == [
        f"frame_{k:06d}.png" for k in range(4)
    ]


def test_recording_snapshots(pair: Path) -> None:
    rec = RunRecording(pair)
    assert rec.robot_names == ("red", "blue") and rec.ticks.size == 101
    assert rec.t_start == 0.0 and rec.t_end == pytest.approx(1.0)
    state = rec.frame_state(0.2349, trail=0.1, flash=0.3)
    assert state.t == pytest.approx(0.23)  # the tick at or before t
    assert state.x[0] == pytest.approx(0.5 + 2.0 * 0.23)
    assert state.trail_x.shape == (10, 2) and state.trail_age[-1] == 0.0
    assert np.all(state.trail_age < 0.1)
    assert state.flash_age.size == 0
    flash = rec.frame_state(0.55, trail=0.5, flash=0.3)
    assert flash.flash_age == pytest.approx([0.05])
    assert (flash.flash_x[0], flash.flash_y[0]) == pytest.approx((0.5 + 2.0 * 0.5, 0.0))  # wall
    times = rec.frame_times(30.0)
    assert times.size == 30 and times[1] == pytest.approx(1 / 30)


def test_missing_robot_rows_are_nan(tmp_path: Path) -> None:
    import pyarrow.parquet as pq

    run_dir = moving_pair(tmp_path / "run", duration=0.1)
    table = pq.read_table(run_dir / "trajectory.parquet")
    pq.write_table(table.slice(0, table.num_rows - 1), run_dir / "trajectory.parquet")
    rec = RunRecording(run_dir, verify=False)
    assert np.isnan(rec.column("x")[-1, 1]) and not np.isnan(rec.column("x")[-1, 0])


def test_render_errors_raise_user_error(pair: Path, tmp_path: Path) -> None:
    with pytest.raises(UserError, match="--format 'avi' is not allowed"):
        run(pair, fmt="avi")
    with pytest.raises(UserError, match="--fps"):
        run(pair, fps=0.0)
    with pytest.raises(UserError, match="outside the run"):
        run(pair, t_from=5.0)
    with pytest.raises(UserError, match="must be later"):
        run(pair, t_from=0.5, t_to=0.5)
    with pytest.raises(UserError, match="WxH"):
        parse_size("800by600")


@pytest.mark.parametrize("argv, reason", [
    (["--fps", "0"], "--fps 0.0 is not allowed"),
    (["--fps", "-3"], "--fps -3.0 is not allowed"),
    (["--size", "800by600"], "--size '800by600' is not allowed; use WxH"),
    (["--size", "0x100"], "--size '0x100' is not allowed"),
    (["--format", "avi"], "--format 'avi' is not allowed; use one of mp4, gif, png"),
    (["--from", "3"], "outside the run"),
])  # fmt: skip
def test_render_cli_bad_input_exits_2(
    pair: Path, argv: list[str], reason: str, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    assert cli(["render", str(pair), "--no-progress", *argv], monkeypatch) == 2
    assert reason in capsys.readouterr().err


def test_render_cli_not_a_run_and_unwritable_out(
    pair: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    partial = tmp_path / "partial"
    partial.mkdir()
    for name in ("scenario.yaml", "summary.json", "events.csv"):
        (partial / name).write_bytes((pair / name).read_bytes())
    assert cli(["render", str(partial)], monkeypatch) == 2
    assert "not a run directory: missing trajectory.parquet" in capsys.readouterr().err
    assert cli(["report", str(tmp_path / "nowhere")], monkeypatch) == 2
    assert "not a run directory" in capsys.readouterr().err
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    assert cli(["render", str(pair), "--out", str(blocker / "sub")], monkeypatch) == 2
    assert "cannot write output to" in capsys.readouterr().err


def test_render_cli_writes_frames(pair: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                  capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    argv = ["render", str(pair), "--format", "png", "--fps", "5", "--size", "120x90",
            "--out", str(tmp_path), "--no-progress"]  # fmt: skip
    assert cli(argv, monkeypatch) == 0
    assert "frames: 5 PNG files" in capsys.readouterr().out
    with Image.open(tmp_path / "frames" / "frame_000004.png") as image:
        assert image.size == (90, 90)  # --size is a bound; the arena is square
    argv = ["render", str(pair), "--format", "gif", "--fps", "5", "--out", str(tmp_path)]
    assert cli(argv, monkeypatch) == 0  # with the progress bar (on stderr)
    out, err = capsys.readouterr()
    assert f"video: {tmp_path / 'animation.gif'}" in out and "5 frames at 5 fps" in err


def test_benchmark_helper_returns_a_rate() -> None:
    for fmt in ("mp4", "png"):
        assert render_benchmark(5, 3, size=(120, 120), fmt=fmt) > 0
    with pytest.raises(ValueError, match="n_robots"):
        render_benchmark(0, 3)


def test_doctests() -> None:
    for module in (recording_module, contacts_module, options_module):
        result = doctest.testmod(module)
        assert result.failed == 0 and result.attempted > 0, module.__name__


def test_run_frames_equal_render_frames(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = tmp_path / "run"
    argv = ["run", "crossing", "--out", str(run_dir), "--duration", "0.3", "--frames",
            "--fps", "10", "--no-progress"]  # fmt: skip
    assert cli(argv, monkeypatch) == 0
    assert f"frames: 3 PNG files in {run_dir / 'frames'}" in capsys.readouterr().out
    again = tmp_path / "again"
    argv = ["render", str(run_dir), "--format", "png", "--fps", "10", "--out", str(again),
            "--no-progress"]  # fmt: skip
    assert cli(argv, monkeypatch) == 0
    first = sorted((run_dir / "frames").glob("frame_*.png"))
    second = sorted((again / "frames").glob("frame_*.png"))
    assert [p.name for p in first] == [p.name for p in second] and len(first) == 3
    for a, b in zip(first, second, strict=True):
        assert np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))
        assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize(("argv", "said"), [
    (["--fps", "1e9"], "--fps 1000000000.0 is not allowed; use a number of frames per second "
                       "from 0.1 to 1000"),
    (["--fps", "1e-300"], "--fps 1e-300 is not allowed"),
    (["--size", "100000x100000"], "whole numbers from 1 to 8192 px"),
])
def test_absurd_render_options_exit_2_naming_the_option_and_the_range(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        argv: list[str], said: str) -> None:
    pair = moving_pair(tmp_path / "run")
    before = sorted(p.name for p in pair.iterdir())
    assert cli(["render", str(pair), *argv], monkeypatch) == 2
    assert said in capsys.readouterr().err
    assert sorted(p.name for p in pair.iterdir()) == before


def test_too_many_frames_are_refused_before_any_is_drawn(tmp_path: Path) -> None:
    pair = moving_pair(tmp_path / "run", duration=1100.0, rate=0.1)
    with pytest.raises(UserError, match="1,100,000 frames at 1000 fps is too many"):
        run(pair, fps=1000.0)
    assert not (pair / "frames").exists()


def test_ctrl_c_while_rendering_leaves_no_partial_video_and_says_so(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from robotarena.scenarios.errors import StoppedError
    from robotarena.world.render.renderer import Renderer

    pair = moving_pair(tmp_path / "run")
    real_draw = Renderer.draw
    drawn = []

    def draw_until_ctrl_c(self: Renderer, state: object) -> None:
        if len(drawn) == 5:
            raise KeyboardInterrupt
        drawn.append(state)
        real_draw(self, state)  # type: ignore[arg-type]

    monkeypatch.setattr(Renderer, "draw", draw_until_ctrl_c)
    with pytest.raises(StoppedError, match="stopped after 5 of 10 frames") as info:
        run(pair, fmt="mp4", fps=10, frames=True)
    assert "animation.mp4 (incomplete) was removed" in str(info.value)
    assert not (pair / "animation.mp4").exists()
    assert sorted(p.name for p in (pair / "frames").iterdir()) == [
        f"frame_{k:06d}.png" for k in range(5)]

"""Frames, video and re-rendering of a recorded run; the renderer benchmark.

:func:`render_run` draws a run directory's recording (no re-simulation) into
``frames/frame_000000.png``..., ``animation.mp4`` or ``animation.gif``.
``robotarena run --video/--frames`` and ``robotarena render`` both call it, so
their frames are identical by construction. Frame times follow
:mod:`robotarena.scenarios.run.recording` (``ceil(duration * fps)`` frames).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import typer

from robotarena.scenarios.errors import StoppedError, UserError
from robotarena.scenarios.guard.safeio import followed, output_dir
from robotarena.scenarios.limits import frame_size_problem
from robotarena.scenarios.report.options import (
    MAX_FPS,
    MIN_FPS,
    check_format,
    check_fps,
    check_frame_count,
)
from robotarena.scenarios.report.writers import (
    FrameWriter,
    GifWriter,
    Mp4Writer,
    PngFrameWriter,
    RGBFrame,
    check_targets,
)
from robotarena.scenarios.run.live import LiveTrack, live_scene, live_style
from robotarena.scenarios.run.outdir import FRAMES_DIR, lstat_or_none, output_kind, write_marker
from robotarena.scenarios.run.recording import RunRecording, frame_count
from robotarena.scenarios.run.simulation import Simulation
from robotarena.world.render.renderer import Renderer
from robotarena.world.render.scene import FrameState, RenderScene, RobotLook
from robotarena.world.render.style import DEFAULT_PALETTE, RenderStyle


def writable_dir(path: Path) -> Path:
    """Create ``path`` if needed and check that files can be written there (UserError if not,
    or if ``path`` is a symbolic link)."""
    output_dir(path)
    try:
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise UserError(f"cannot write output to {path}: {exc.strerror or exc}") from None
    return path


def render_targets(out: Path, fmt: str, frames: bool) -> list[Path]:
    """The paths ``render_run`` writes in ``out``: the video file and/or the ``frames/``
    folder (whose old ``frame_*.png`` it replaces)."""
    targets = [out / FRAMES_DIR] if fmt == "png" or frames else []
    return targets + ([out / f"animation.{fmt}"] if fmt != "png" else [])


def claim_render_dir(out: Path, targets: Sequence[Path]) -> bool:
    """Check that rendering into ``out`` replaces nothing robotarena did not write.

    A robotarena output directory (a run's, a comparison's, an earlier rendering's: it has
    the marker) may be rendered into again. Elsewhere a target that already exists is a
    UserError naming it: robotarena cannot tell it wrote it. Returns True when ``out`` is new
    or empty, so the caller marks it as a rendering's once it is written.
    """
    if not out.is_dir() or not any(out.iterdir()):
        return True
    if output_kind(out) is not None:
        return False
    clash = [t for t in targets if lstat_or_none(t, f"cannot write output to {t}") is not None]
    if clash:
        raise UserError(f"--out {out}: {clash[0]} exists and {out} is not a directory robotarena "
                        "wrote, so it is not replaced; choose a new or empty --out, or move "
                        f"{clash[0].name} away")
    return False


def _make_writers(targets: Sequence[Path], fps: float) -> list[FrameWriter]:
    """One writer per path of :func:`render_targets`: PNG frames into the folder, the video
    by its suffix."""
    writers: list[FrameWriter] = []
    try:
        for target in targets:
            if target.suffix == ".mp4":
                writers.append(Mp4Writer(target, fps))
            elif target.suffix == ".gif":
                writers.append(GifWriter(target, fps))
            else:
                writers.append(PngFrameWriter(target))
    except OSError as exc:
        raise UserError(f"cannot write output to {target.parent}: {exc}") from None
    return writers


def write_frames(
    draw: Callable[[int], RGBFrame],
    count: int,
    writers: Sequence[FrameWriter],
    *,
    progress: bool = True,
    label: str = "rendering",
) -> float:
    """Draw frames ``0..count-1`` with ``draw(k)`` into every writer; returns frames per second.

    A writer that fails raises a UserError that says how many frames were written and where.
    """
    start = time.perf_counter()
    done = 0

    def rate() -> str:
        elapsed = time.perf_counter() - start
        return f"{done / elapsed:.0f} frames/s" if elapsed > 0 and done else ""

    # Any: typer's progress bar is a generic click type without a usable stub
    bar: Any = typer.progressbar(length=count, label=label, file=sys.stderr,
                            item_show_func=lambda _: rate())  # fmt: skip
    try:
        with bar if progress else _NoBar() as shown:
            for k in range(count):
                frame = draw(k)
                for writer in writers:
                    try:
                        writer.write(frame)
                    except Exception as exc:
                        _fail(writer, writers, k, count, exc)
                done = k + 1
                if progress:
                    shown.update(1)
    except KeyboardInterrupt:
        _interrupted(writers, done, count)
    for writer in writers:
        try:
            writer.close()
        except Exception as exc:
            _fail(writer, writers, count, count, exc)
    elapsed = time.perf_counter() - start
    return count / elapsed if elapsed > 0 else math.inf


class _NoBar:
    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *_: object) -> None:
        return None

    def update(self, n: int, current_item: object = None) -> None:
        return None


def _interrupted(writers: Sequence[FrameWriter], done: int, count: int) -> None:
    """Ctrl-C while rendering: no partial video is left (it would look complete); the PNG
    frames written so far stay. Raises :class:`StoppedError` saying so."""
    kept, removed = [], []
    for writer in writers:
        if writer.label == "PNG":
            cut = writer.target / f"frame_{writer.count:06d}.png"  # the one being written
            with contextlib.suppress(OSError):
                cut.unlink()
            if writer.count:
                kept.append(f"{writer.count} PNG frames in {writer.target}")
        else:
            with contextlib.suppress(Exception):
                writer.abort()  # the temporary file goes; the target stays as it was
            if writer.count:
                removed.append(f"{writer.target} (incomplete) was removed")
    said = "; ".join(removed + [f"kept {k}" for k in kept]) or "nothing was written"
    raise StoppedError(f"rendering stopped after {done} of {count} frames: {said}")


def _fail(failed: FrameWriter, writers: Sequence[FrameWriter], k: int, count: int,
          exc: Exception) -> None:  # fmt: skip
    for writer in writers:
        if writer is not failed:
            with contextlib.suppress(Exception):  # already failing: report the first error
                writer.close()
    kept = [f"{w.count} {w.label} frames in {w.target}" for w in writers if w.paths and w.count]
    left = "; kept what was written: " + ", ".join(kept) if kept else "; nothing was written"
    raise UserError(f"{failed.label} encoder failed at frame {k} of {count}: {exc}{left}") from exc


def render_run(
    run_dir: Path | str,
    *,
    fmt: str = "mp4",
    fps: float | None = None,
    size: tuple[int, int] | None = None,
    frames: bool = False,
    t_from: float | None = None,
    t_to: float | None = None,
    out_dir: Path | str | None = None,
    progress: bool = False,
    labels: str | None = None,
    fit: str | None = None,
    verify: bool = True,
) -> list[Path]:
    """Render the recording in ``run_dir`` (no re-simulation); returns the files written.

    ``fmt`` mp4 -> ``animation.mp4``, gif -> ``animation.gif``, png -> ``frames/``;
    ``frames`` also writes the PNG frames with mp4/gif. ``fps`` (frames per simulated
    second) and ``size`` (width, height in px) default to the scenario's ``render``
    section; ``t_from``/``t_to`` (s) narrow the span. Output goes to ``out_dir`` (default
    ``run_dir``); ``progress`` draws a bar on stderr and prints where the files went.
    ``labels`` (auto, all, none) and ``fit`` (arena, exact) replace the scenario's
    ``render.labels`` and ``render.fit``; ``verify`` False skips the digests' checks (the
    files are still checked against each other).
    """
    check_format(fmt)
    if fps is not None:
        check_fps(fps)
    if size is not None and (len(size) != 2 or min(size) <= 0):
        raise UserError(f"--size {size!r} is not allowed; use WxH with positive integers")
    if size is not None and frame_size_problem(size):
        raise UserError(f"--size: {frame_size_problem(size)}")
    recording = RunRecording(run_dir, verify)
    style = recording.style(fps, size)
    try:
        style = dataclasses.replace(style, labels=style.labels if labels is None else labels,
                                    fit=style.fit if fit is None else fit)
    except ValueError as exc:
        raise UserError(str(exc).replace("render.", "--", 1)) from None
    if fps is None and not MIN_FPS <= style.fps <= MAX_FPS:
        raise UserError(f"{Path(run_dir) / 'scenario.yaml'} render.fps: {style.fps:g} is not "
                        f"allowed; give --fps from {MIN_FPS:g} to {MAX_FPS:g}")
    start = recording.t_start if t_from is None else float(t_from)
    end = recording.t_end if t_to is None else min(float(t_to), recording.t_end)
    if math.isfinite(end - start) and end > start:  # before the frame times are built
        check_frame_count(frame_count(end - start, style.fps), style.fps)
    times = recording.frame_times(style.fps, t_from, t_to)
    try:
        renderer = Renderer(recording.scene(), style)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    out = Path(out_dir) if out_dir is not None else followed(run_dir)
    targets = render_targets(out, fmt, frames)
    fresh = claim_render_dir(out, targets)
    out = writable_dir(out)
    check_targets(targets)  # a link where an output goes: refused before anything changes
    if fresh:
        try:
            write_marker(out, "render")
        except OSError as exc:
            raise UserError(f"cannot write output to {out}: {exc.strerror or exc}") from None
    writers = _make_writers(targets, style.fps)

    def draw(k: int) -> RGBFrame:
        state = recording.frame_state(float(times[k]), style.trail, style.flash)
        renderer.draw(state)
        return renderer.rgb()

    rate = write_frames(draw, times.size, writers, progress=progress,
                        label=f"rendering {times.size} frames")  # fmt: skip
    written = [p for w in writers for p in w.paths]
    if progress:
        where = ", ".join(str(path) for path in targets)
        typer.echo(f"{times.size} frames at {style.fps:g} fps ({rate:.0f} frames/s) -> {where}",
                   err=True)  # fmt: skip
    return written


def written_lines(written: Sequence[Path]) -> list[str]:
    """What ``render_run`` wrote, one line per output: ``video: PATH``, ``frames: N PNG files
    in DIR``; the command line prints them whether or not a progress bar was shown."""
    lines = [f"video: {path}" for path in written if path.suffix != ".png"]
    pngs = [path for path in written if path.suffix == ".png"]
    if pngs:
        lines.append(f"frames: {len(pngs)} PNG files in {pngs[0].parent}")
    return lines


def render_frame(run: Path | str | RunRecording | Simulation | LiveTrack,
                 t: float | None = None, *, size: tuple[int, int] | None = None) -> RGBFrame:
    """One frame as an RGB array of shape (height, width, 3), uint8.

    ``run`` is a run directory or a :class:`RunRecording`: ``t`` (s) picks the recorded tick
    at or before it (default: the run's last tick), and the pixels equal the frame
    ``render_run`` writes for that tick, so a notebook can ``plt.imshow`` what a video
    would show. Or a running :class:`Simulation`, drawn as it is now (``t`` None or its
    ``t``; no trail, the pairs touching now as contact flashes), or its
    :class:`~robotarena.scenarios.run.live.LiveTrack`, which adds the trail and the
    flashes of the recent past: at a record tick, the frame of the recorded run at that
    time. ``size`` (width, height in px, a bound) defaults to the scenario's
    ``render.size``.
    """
    if size is not None and frame_size_problem(size):
        raise UserError(f"size: {frame_size_problem(size)}")
    if isinstance(run, Simulation | LiveTrack):
        sim = run if isinstance(run, Simulation) else run.sim
        try:
            renderer = Renderer(live_scene(sim), live_style(sim, size))
            renderer.draw(run, t)
        except ValueError as exc:
            raise UserError(str(exc)) from None
        return renderer.rgb()
    recording = run if isinstance(run, RunRecording) else RunRecording(run)
    style = recording.style(None, size)
    try:
        renderer = Renderer(recording.scene(), style)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    when = recording.t_end if t is None else float(t)
    renderer.draw(recording.frame_state(when, style.trail, style.flash))
    return renderer.rgb()


def synthetic_scene(n_robots: int, arena: float = 10.0) -> RenderScene:
    """A square arena ``arena`` m wide with ``n_robots`` robots (radius 0.15 m), for benchmarks."""
    looks = tuple(RobotLook(f"r{i}", DEFAULT_PALETTE[i % len(DEFAULT_PALETTE)], 0.15)
                  for i in range(n_robots))  # fmt: skip
    return RenderScene((arena, arena), (), looks)


def render_benchmark(
    n_robots: int, frames: int, size: tuple[int, int] = (800, 800), fmt: str = "mp4"
) -> float:
    """Frames per second of drawing plus encoding ``frames`` frames of ``n_robots`` robots.

    Robots circle at random centres (seeded generator) with 1 s trails and targets;
    ``fmt`` mp4 encodes to a temporary MP4, png writes temporary PNG frames.
    """
    if n_robots < 1 or frames < 1:
        raise ValueError(
            f"render_benchmark: n_robots={n_robots}, frames={frames}; both must be >= 1"
        )
    check_format(fmt)
    fps, trail_ticks = 30.0, 30
    rng = np.random.default_rng(0)
    scene = synthetic_scene(n_robots)
    style = RenderStyle(fps=fps, size=size, trail=1.0)
    renderer = Renderer(scene, style)
    cx, cy = rng.uniform(1.5, 8.5, n_robots), rng.uniform(1.5, 8.5, n_robots)
    radius, omega = rng.uniform(0.3, 1.2, n_robots), rng.uniform(0.3, 1.0, n_robots)
    phase = rng.uniform(0, 2 * np.pi, n_robots)
    ages = np.arange(trail_ticks, -1, -1) / fps

    def draw(k: int) -> RGBFrame:
        t = k / fps
        angle = phase + omega * (t - ages)[:, None]
        x, y = cx + radius * np.cos(angle), cy + radius * np.sin(angle)
        lead = phase + omega * (t + 0.3)
        state = FrameState(t, x[-1], y[-1], angle[-1] + np.pi / 2,
                           cx + radius * np.cos(lead), cy + radius * np.sin(lead), x, y, ages)
        renderer.draw(state)
        return renderer.rgb()

    with tempfile.TemporaryDirectory() as tmp:
        writers = _make_writers(render_targets(Path(tmp), fmt, False), fps)
        return write_frames(draw, frames, writers, progress=False)


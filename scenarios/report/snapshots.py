"""The report's frames, chosen at the moments that matter, and its video.

Moments: the start; the first contact; each stall (up to :data:`MAX_STALL_FRAMES`, robots
that stall at the same tick share a frame); when a run has neither, the moment the robots
are farthest from their starts (a lap that ends where it began would otherwise show two
alike frames); and the end. Each frame is drawn by the same renderer, in the scenario's
own render style and size, as the frames and video of ``robotarena render``, with the
legend on. Frames at a contact or stall show the first recorded tick at or after it, so
its flash or stall mark is drawn.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Sequence
from html import escape
from pathlib import Path
from urllib.parse import quote

import numpy as np

from robotarena.scenarios.report.writers import encode_png
from robotarena.scenarios.run.recording import RunRecording
from robotarena.world.render.renderer import Renderer

MAX_STALL_FRAMES = 4
NAMES_SHOWN = 4  # robots a caption names
VIDEO_NAMES = ("animation.mp4", "animation.gif")


def _tick_after(rec: RunRecording, t: float) -> float:
    """The first recorded tick at or after ``t`` (s), or the last one."""
    index = min(int(np.searchsorted(rec.ticks, t - 1e-9)), rec.ticks.size - 1)
    return float(rec.ticks[index])


def _farthest_from_start(rec: RunRecording) -> float:
    x, y = rec.column("x"), rec.column("y")
    away = np.nanmean(np.hypot(x - x[:1], y - y[:1]), axis=1)
    return float(rec.ticks[int(np.nanargmax(away))]) if np.isfinite(away).any() else rec.t_end


def _some(names: list[str]) -> str:
    """Up to :data:`NAMES_SHOWN` names, then how many more: a caption stays one line.

    >>> _some(["a", "b"]), _some([f"r{i}" for i in range(9)])
    ('a, b', 'r0, r1, r2, r3 and 5 more')
    """
    if len(names) <= NAMES_SHOWN + 1:
        return ", ".join(names)
    return f"{', '.join(names[:NAMES_SHOWN])} and {len(names) - NAMES_SHOWN} more"


def report_moments(rec: RunRecording) -> list[tuple[str, float]]:
    """(caption, time in s) of each frame, in time order, one per recorded tick."""
    moments = [("start", rec.t_start)]
    contacts = rec.contacts()
    if contacts:
        first = contacts[0]
        moments.append((f"first contact: {first.robot} - {first.other or '?'}",
                        _tick_after(rec, first.t)))  # fmt: skip
    stalled: dict[float, list[str]] = {}
    for name, t in zip(rec.robot_names, rec.stall_times().tolist(), strict=True):
        if np.isfinite(t):
            stalled.setdefault(_tick_after(rec, t), []).append(name)
    for t in sorted(stalled)[:MAX_STALL_FRAMES]:
        moments.append((f"stalled: {_some(stalled[t])}", t))
    far = _farthest_from_start(rec)
    if not contacts and not stalled and rec.tick_at(far) != rec.tick_at(rec.t_end):
        moments.append(("robots farthest from their starts", far))
    moments.append(("end", rec.t_end))
    merged: dict[float, list[str]] = {}
    for caption, t in moments:
        tick = float(rec.ticks[rec.tick_at(t)])
        merged.setdefault(tick, []).append(caption)
    return [("; ".join(dict.fromkeys(captions)), t) for t, captions in sorted(merged.items())]


def report_frames(rec: RunRecording, colors: Sequence[str] | None = None
                  ) -> list[tuple[str, bytes]]:  # fmt: skip
    """(caption, PNG) of each moment, drawn in the run's render style with the legend;
    ``colors`` (one per robot, scenario order) replace the robots' own, as the report's."""
    style = dataclasses.replace(rec.style(), legend=True)
    scene = rec.scene()
    if colors is not None:
        scene = dataclasses.replace(scene, robots=tuple(
            dataclasses.replace(look, color=c) for look, c in zip(scene.robots, colors,
                                                                  strict=True)))
    renderer = Renderer(scene, style)
    shots = []
    for caption, t in report_moments(rec):
        state = rec.frame_state(t, style.trail, style.flash)
        renderer.draw(state)
        shots.append((f"{caption} (t = {state.t:.2f} s)", encode_png(renderer.rgb(), 6)))
    return shots


def video_path(run_dir: Path) -> Path | None:
    """The run's video (``animation.mp4``, else ``animation.gif``), if it has one."""
    return next((run_dir / n for n in VIDEO_NAMES if (run_dir / n).is_file()), None)


def video_html(run_dir: Path, report: Path) -> str:
    """The run's video for a report written at ``report``, or a note on how to make one.

    The video is referenced by a path relative to the report, not embedded: a video is
    megabytes (base64 adds a third), it stays beside ``report.html`` in the run
    directory, and the page's figures, embedded, still work when the page travels alone.
    """
    video = video_path(run_dir)
    if video is None:
        return ('<p class="note">No video in this run directory; <code>robotarena render '
                f"{escape(str(run_dir))}</code> writes one, and the next report shows it.</p>")
    relative = Path(os.path.relpath(video.resolve(), report.resolve().parent)).as_posix()
    src = quote(relative)
    if video.resolve().parent == report.resolve().parent:
        note = (f'<p class="note">{escape(video.name)}, beside this report '
                f'(<a href="{src}">open</a>): it is linked, not embedded, so copy it along '
                f"with {escape(report.name)}.</p>")  # fmt: skip
    else:
        note = (f'<p class="note">{escape(video.name)} of the run directory '
                f'{escape(str(run_dir))} (<a href="{src}">open</a>), linked from this page '
                f"as {escape(relative)}: it is not embedded, so move the page and the run "
                "directory together, or the link breaks.</p>")  # fmt: skip
    if video.suffix == ".gif":
        return f'<figure><img class="video" alt="the run as a GIF" src="{src}"></figure>{note}'
    return (f'<video class="video" controls muted preload="metadata" src="{src}">'
            f'<a href="{src}">{escape(video.name)}</a></video>{note}')

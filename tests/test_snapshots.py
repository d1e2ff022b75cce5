"""The report's frames: chosen at meaningful moments, drawn like the video with the legend."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image
from render_support import make_run_dir, moving_pair

from robotarena.scenarios.report.snapshots import MAX_STALL_FRAMES, report_frames, report_moments
from robotarena.scenarios.run.recording import RunRecording
from robotarena.world.render.legend import SAMPLE_COLOR
from robotarena.world.render.style import parse_color


def lap(path: Path, events: list[tuple[float, str, str, str, float]]) -> RunRecording:
    """One robot drives a 2 s circle and ends where it started; 10 Hz."""
    t = np.round(np.arange(0.0, 2.05, 0.1), 9)
    angle = np.pi * t
    x = (2.0 + np.sin(angle)).reshape(-1, 1)
    y = (2.0 - np.cos(angle) + 1.0).reshape(-1, 1)
    robots = [{"name": "r", "color": "#d62728", "radius": 0.15, "start": [2.0, 2.0, 0.0],
               "path": [[2.0, 4.0], [2.0, 2.0]]}]  # fmt: skip
    return RunRecording(make_run_dir(path, t=t, x=x, y=y, theta=angle.reshape(-1, 1),
                                     robots=robots, events=events))  # fmt: skip


def test_a_lap_without_contacts_shows_where_the_robot_got_farthest(tmp_path: Path) -> None:
    moments = report_moments(lap(tmp_path / "run", []))
    assert [caption for caption, _ in moments] == [
        "start", "robots farthest from their starts", "end"]
    assert [t for _, t in moments] == [0.0, 1.0, 2.0]  # halfway round: the far side


def test_first_contact_and_each_stall_get_a_frame(tmp_path: Path) -> None:
    events = [(0.33, "contact_begin", "blue", "red", 0.2), (0.61, "stalled", "red", "", 0.0),
              (0.61, "stalled", "blue", "", 0.0)]  # fmt: skip
    rec = RunRecording(moving_pair(tmp_path / "run", events=events))
    assert report_moments(rec) == [("start", 0.0), ("first contact: blue - red", 0.33),
                                   ("stalled: red, blue", 0.61), ("end", 1.0)]
    # (events name only the run's robots: render and report refuse others since the
    # events would come from another run)
    many = [(0.1 * (i + 1), "stalled", "r", "", 0.0) for i in range(MAX_STALL_FRAMES + 2)]
    assert len(report_moments(lap(tmp_path / "lap", []))) == 3
    moments = report_moments(lap(tmp_path / "stalls", many))
    assert sum(c.startswith("stalled") for c, _ in moments) <= MAX_STALL_FRAMES


def test_a_stall_at_the_end_shares_the_end_frame(tmp_path: Path) -> None:
    rec = RunRecording(moving_pair(tmp_path / "run", events=[(1.0, "stalled", "red", "", 0.0)]))
    assert report_moments(rec) == [("start", 0.0), ("stalled: red; end", 1.0)]


def test_frames_are_the_runs_own_size_with_the_legend(tmp_path: Path) -> None:
    rec = RunRecording(moving_pair(tmp_path / "run", render={"size": [300, 240], "fit": "exact",
                                                              "trail": 0.5}))
    shots = report_frames(rec)
    assert [caption for caption, _ in shots][-1] == "end (t = 1.00 s)"
    (tmp_path / "f.png").write_bytes(shots[-1][1])
    img = np.asarray(Image.open(tmp_path / "f.png").convert("RGB"))
    assert img.shape == (240, 300, 3)  # not rescaled: the look of the frames and the video
    assert np.any(np.all(img[150:] == parse_color(SAMPLE_COLOR), axis=-1))  # the key's robot


def test_the_video_note_says_where_the_video_is(tmp_path: Path) -> None:
    from robotarena.scenarios.report.snapshots import video_html

    run_dir = tmp_path / "runs" / "r1"
    run_dir.mkdir(parents=True)
    (run_dir / "animation.mp4").write_bytes(b"\0")
    beside = video_html(run_dir, run_dir / "report.html")
    assert 'src="animation.mp4"' in beside and "beside this report" in beside
    elsewhere = video_html(run_dir, tmp_path / "pages" / "r1.html")
    assert 'src="../runs/r1/animation.mp4"' in elsewhere
    assert "beside" not in elsewhere and f"run directory {run_dir}" in elsewhere

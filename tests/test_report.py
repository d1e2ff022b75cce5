"""report.html: per-robot rows, embedded plots and frames, offline-safe; the compare report."""

from __future__ import annotations

import base64
import json
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from render_support import moving_pair

from robotarena.scenarios import write_report
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.report.plots import contact_intervals, tracking_error
from robotarena.scenarios.report.snapshots import video_html
from robotarena.scenarios.run.recording import RunRecording


class Collector(HTMLParser):
    """Collects table rows (cell texts) and every URL-bearing attribute."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[list[str]] = []
        self.urls: list[str] = []
        self._row: list[str] | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.urls += [v or "" for k, v in attrs if k in ("src", "href")]
        if tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._row is not None and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    run_dir = moving_pair(
        tmp_path_factory.mktemp("rep") / "run",
        obstacles=[{"type": "box", "center": [2.0, 2.0], "size": [0.4, 0.4], "angle": 0.0}],
        events=[(0.30, "contact_begin", "blue", "red", 0.2),  # one row per pair: the later robot
                (0.40, "contact_end", "blue", "red", 0.0), (0.50, "contact_begin", "red", "wall",
                 0.1), (0.80, "completed", "red", "", 0.0)],
    )  # fmt: skip
    path = write_report(run_dir)
    return path, path.read_text(encoding="utf-8")


def test_report_has_parameters_and_robot_rows(report: tuple[Path, str]) -> None:
    path, html = report
    assert path.name == "report.html"
    parser = Collector()
    parser.feed(html)
    rows = {r[0]: r for r in parser.rows}
    assert rows["red"][1:] == ["completed", "reached its last waypoint at t = 0.8 s", "0.8", "1",
                               "0", "0.01", "0.5"]
    assert rows["blue"][1:] == ["completed", "no path: it holds its start", "0.9", "2", "1",
                                "0.01", "0.5"]
    assert rows["robots"][1] == "2" and rows["dt (s)"][1] == "0.001"
    assert "<h1>handmade</h1>" in html and "A run written by the test itself." in html


def test_report_images_are_embedded_pngs_and_nothing_external(report: tuple[Path, str]) -> None:
    _, html = report
    parser = Collector()
    parser.feed(html)
    assert parser.urls and all(u.startswith("data:image/png;base64,") for u in parser.urls)
    assert not re.search(r"https?://", html)
    images = [base64.b64decode(u.split(",", 1)[1]) for u in parser.urls]
    assert len(images) == 3 + 5  # frames: start, first contact, end; five plots
    for data in images:
        assert data.startswith(b"\x89PNG\r\n\x1a\n")
    assert "first contact: blue - red (t = 0.30 s)" in html
    assert "end (t = 1.00 s)" in html
    assert "No video in this run directory" in html


def test_report_frames_show_the_robots(report: tuple[Path, str], tmp_path: Path) -> None:
    _, html = report
    parser = Collector()
    parser.feed(html)
    first = base64.b64decode(parser.urls[0].split(",", 1)[1])
    (tmp_path / "f.png").write_bytes(first)
    img = np.asarray(Image.open(tmp_path / "f.png").convert("RGB"))
    assert np.any(np.all(img == (0xD6, 0x27, 0x28), axis=-1))  # red robot's colour present
    assert np.any(np.all(img == (0x1F, 0x77, 0xB4), axis=-1))


def test_contact_intervals_and_tracking_error(report: tuple[Path, str]) -> None:
    path, _ = report
    rec = RunRecording(path.parent)
    spans = contact_intervals(rec)
    assert spans["red"] == [(0.30, 0.40, "blue"), (0.50, 1.0, "wall")]  # both sides of a pair;
    assert spans["blue"] == [(0.30, 0.40, "red")]  # the wall contact never ended: to the end
    assert np.allclose(tracking_error(rec), 0.05)  # target 5 cm ahead in the test data


def test_compare_report(tmp_path: Path) -> None:
    results = [{"dt": dt, "robot": "r1", "steps": int(1 / dt), "new_field": "kept",
                "closed_loop": {"max_position_error": 1e-15, "rms_position_error": 1e-16,
                                "max_heading_error": 2e-16},
                "open_loop": {"max_position_error": 3e-14},
                "analytic_vs_continuous": {"max_position_error": 4.6e-4 * dt / 2e-3},
                "engine_vs_continuous": {"max_position_error": 4.6e-4 * dt / 2e-3}}
               for dt in (2e-3, 1e-3)]  # fmt: skip
    data = {"scenario": "seed_trajectory", "dts": [2e-3, 1e-3], "duration": 5.0,
            "results": results, "convergence_order": {"analytic": 1.0, "engine": None},
            "versions": {"pymunk": "7.4.0"}, "unexpected": {"nested": 1}}  # fmt: skip
    (tmp_path / "compare.json").write_text(json.dumps(data))
    Image.new("RGB", (20, 10), "red").save(tmp_path / "convergence.png")
    Image.new("RGB", (20, 10), "blue").save(tmp_path / "extra_plot.png")
    Image.new("RGB", (20, 10), "lime").save(tmp_path / "paths.png")
    html = write_report(tmp_path).read_text()
    parser = Collector()
    parser.feed(html)
    header = next(r for r in parser.rows if r and r[0] == "dt")
    assert header[:4] == ["dt", "robot", "steps", "new_field"]
    assert "closed_loop: max position error" in header
    row = next(r for r in parser.rows if r and r[0] == "0.001")
    assert row[1] == "r1" and row[header.index("engine_vs_continuous: max position error")] == \
        "0.00023"  # fmt: skip
    assert ["analytic", "1"] in parser.rows and ["engine", "n/a"] in parser.rows
    colors = []
    for url in parser.urls:
        (tmp_path / "decoded.png").write_bytes(base64.b64decode(url.split(",", 1)[1]))
        colors.append(Image.open(tmp_path / "decoded.png").convert("RGB").getpixel((0, 0)))
    assert colors == [(0, 255, 0), (255, 0, 0), (0, 0, 255)]  # paths, convergence, then others
    assert "seed_trajectory" in html


def test_compare_report_bad_json(tmp_path: Path) -> None:
    (tmp_path / "compare.json").write_text("[1, 2]")
    with pytest.raises(UserError, match="expected a JSON object"):
        write_report(tmp_path)


def test_report_cli(report: tuple[Path, str], tmp_path: Path) -> None:
    out = tmp_path / "elsewhere" / "r.html"
    done = subprocess.run([sys.executable, "-c", "from robotarena.scenarios.cli.main import main; "
                           "main()", "report", str(report[0].parent), "--out", str(out)],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert out.is_file() and "report:" in done.stdout


def test_report_legend_names_every_robot_in_its_colour(report: tuple[Path, str]) -> None:
    _, html = report
    legend = re.search(r'<ul class="legend"[^>]*>(.*?)</ul>', html, re.S)
    assert legend is not None
    items = re.findall(r'background:(#[0-9a-f]{6})"></span>([^<]+)</li>', legend.group(1))
    assert items == [("#d62728", "red"), ("#1f77b4", "blue")]


@pytest.mark.parametrize("name", ["animation.mp4", "animation.gif"])
def test_report_shows_the_runs_video_beside_it(tmp_path: Path, name: str) -> None:
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    assert "No video in this run directory" in video_html(run_dir, run_dir / "report.html")
    (run_dir / name).write_bytes(b"not really a video")
    html = video_html(run_dir, run_dir / "report.html")
    tag = "<video" if name.endswith(".mp4") else '<img class="video"'
    assert f'{tag} ' in html and f'src="{name}"' in html
    elsewhere = video_html(run_dir, tmp_path / "pages" / "r.html")
    assert f'src="../run/{name}"' in elsewhere  # relative to where the page is written


def test_report_out_replaces_only_its_own_pages_never_the_runs_files(
        report: tuple[Path, str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    from robotarena.scenarios.guard import safeio
    from robotarena.scenarios.report import html

    run_dir = report[0].parent
    mine = tmp_path / "base.yaml"
    mine.write_text("name: mine\n")
    data = {p: p.read_bytes() for p in run_dir.iterdir()}
    for target, why in [(run_dir / "summary.json", "is one of the files of"),
                        (run_dir / "sensors.parquet", "is one of the files of"),
                        (mine, "exists and is not a report robotarena wrote")]:
        code, _, err = run_cli(["report", str(run_dir), "--out", str(target)], monkeypatch,
                               capsys)
        assert code == 2 and why in err and str(target) in err, err
    assert mine.read_text() == "name: mine\n" and not (run_dir / "sensors.parquet").exists()
    assert {p: p.read_bytes() for p in run_dir.iterdir()} == data
    old = tmp_path / "old.html"  # a page written before the generator tag is still its own
    old.write_text(report[1].replace(html.GENERATOR_META + "\n", ""))
    assert write_report(run_dir, old).read_text() == report[1]
    monkeypatch.setattr(safeio.os, "replace", _full_disk)
    with pytest.raises(UserError, match="No space left"):
        write_report(run_dir, old)
    assert old.read_text() == report[1]  # never half-written, and no temporary file left
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base.yaml", "old.html"]


def _full_disk(*_: object) -> None:
    import errno
    import os

    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

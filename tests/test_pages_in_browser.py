"""Every page robotarena writes, opened in headless Chromium as a reader would open it:
no console errors or failed loads, every image decoded, the video playable, the legend
there, nothing wider than the window. Skipped where Debian's chromium is not installed."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import pytest
from browser_support import CHROMIUM, SKIP_REASON, inspect_page
from render_support import moving_pair

from robotarena.scenarios import load_scenario, render_run, run_scenario, write_report

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason=SKIP_REASON)


def check_clean(page: dict[str, Any], errors: list[str]) -> None:
    assert errors == []
    assert page["images"], "no images"
    for img in page["images"]:
        assert img["complete"] and img["width"] > 0 and img["height"] > 0, img
    assert page["overflow"] <= 0  # nothing sticks out sideways: wide tables scroll


@pytest.fixture(scope="module")
def crossing(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """crossing's first 1.5 s with an MP4 (6 fps, 320 x 320) and its report."""
    run_dir = run_scenario(load_scenario("crossing", ["duration=1.5", "render.size=[320,320]"]),
                           tmp_path_factory.mktemp("browser") / "crossing").run_dir
    render_run(run_dir, fmt="mp4", fps=6)
    write_report(run_dir)
    return run_dir


def test_run_report_with_its_mp4(crossing: Path) -> None:
    seen = inspect_page(crossing / "report.html")
    page = seen.page
    check_clean(page, seen.errors)
    assert page["title"] == "robotarena report: crossing"
    assert len(page["images"]) == 2 + 4  # frames: start, end; plots (no contacts)
    [video] = page["videos"]
    assert video["error"] is None and video["ready"] >= 1
    assert (video["width"], video["height"]) == (320, 320)
    assert video["duration"] == pytest.approx(1.5, abs=0.2)
    assert video["src"].endswith("/crossing/animation.mp4")
    [legend] = page["legends"]
    assert legend.split() == ["west", "south", "east", "north"]
    assert "animation.mp4" in page["links"]


def test_run_report_with_a_gif_written_elsewhere(tmp_path: Path) -> None:
    run_dir = moving_pair(tmp_path / "run")
    render_run(run_dir, fmt="gif", fps=5)
    report = write_report(run_dir, tmp_path / "pages" / "report.html")
    seen = inspect_page(report)
    check_clean(seen.page, seen.errors)
    gifs = [img for img in seen.page["images"] if img["alt"] == "the run as a GIF"]
    assert len(gifs) == 1 and (gifs[0]["width"], gifs[0]["height"]) == (200, 200)
    assert seen.page["videos"] == []


def test_a_broken_page_is_caught(tmp_path: Path, crossing: Path) -> None:
    """The check itself fails when a reader would see a problem (a missing video)."""
    copy = tmp_path / "copy"
    shutil.copytree(crossing, copy)
    (copy / "animation.mp4").unlink()
    seen = inspect_page(copy / "report.html")
    assert any("ERR_FILE_NOT_FOUND" in e for e in seen.errors)
    assert seen.page["videos"][0]["error"] is not None


def test_compare_report(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from robotarena.scenarios.cli.main import main

    out = tmp_path / "cmp"
    monkeypatch.setattr(sys, "argv", ["robotarena", "compare", "seed_trajectory", "--duration",
                                      "0.2", "--dt", "2e-3,1e-3", "--out", str(out)])
    with pytest.raises(SystemExit) as stop:
        main()
    assert stop.value.code in (0, None)
    seen = inspect_page(out / "report.html")
    check_clean(seen.page, seen.errors)
    assert [img["alt"].split(",")[0] for img in seen.page["images"]] == [
        "x-y paths of both models (and the continuous-time reference)",
        "position error against time", "log-log max position error against dt"]


def test_sweep_page_and_the_run_reports_it_links(tmp_path: Path) -> None:
    from robotarena.scenarios.sweep.driver import SweepConfig, run_sweep

    out = tmp_path / "sweep"
    run_sweep(SweepConfig("seed_trajectory", ["defaults.mass=0.5,1"], out, workers=1,
                          overrides=["duration=0.2"], report=True, progress=False))
    seen = inspect_page(out / "sweep.html")
    check_clean(seen.page, seen.errors)  # the wide table scrolls in its own box
    links = [link for link in seen.page["links"] if link.startswith("runs/")]
    assert len(links) == 2 and all(link.endswith("/report.html") for link in links)
    ids = [c for c in seen.page["cells"] if c["cls"] == "id"]
    assert len(ids) == 2 and all(c["wrap"] == "nowrap" for c in ids)
    assert min(c["px"] for c in seen.page["cells"]) >= 13  # readable, not 12 px
    report = inspect_page(out / links[0])
    check_clean(report.page, report.errors)
    assert report.page["legends"] == ["robot"]

"""The report of a 200-robot run in headless Chromium: the replay draws, plays and answers
the pointer, the table sorts and filters. Skipped where Debian's chromium is not installed."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from browser_support import CHROMIUM, SKIP_REASON, inspect_page
from swarm_support import swarm_run

from robotarena.scenarios import write_report

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason=SKIP_REASON)

# Runs in the loaded page: reads the canvas, moves the slider, points at and clicks robot 0,
# plays for a moment, sorts the table by path length both ways and filters it by status.
SCRIPT = """
(async () => {
  const root = document.getElementById('replay');
  const canvas = root.querySelector('canvas'), ctx = canvas.getContext('2d');
  const slider = root.querySelector('input[name="time"]');
  const pixels = () => ctx.getImageData(0, 0, canvas.width, canvas.height).data;
  const rgbAt = ([x, y]) => [...ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data]
    .slice(0, 3);
  const data = JSON.parse(root.querySelector('script.replay-data').textContent);
  const start = pixels(), startTime = root.replay.time, robot0 = rgbAt(root.replay.pixel(0));
  slider.value = slider.max; slider.dispatchEvent(new Event('input'));
  const end = pixels();
  let changed = 0;
  for (let i = 0; i < start.length; i += 4) {
    if ([0, 1, 2].some(c => start[i + c] !== end[i + c])) changed++;
  }
  const box = canvas.getBoundingClientRect(), [x, y] = root.replay.pixel(0);
  const at = {clientX: box.left + x * box.width / canvas.width,
              clientY: box.top + y * box.height / canvas.height, bubbles: true};
  canvas.dispatchEvent(new MouseEvent('mousemove', at));
  const tip = root.querySelector('.tip');
  const tipText = tip.hidden ? null : tip.innerText;
  canvas.dispatchEvent(new MouseEvent('click', at));
  const highlighted = root.replay.highlight;
  slider.value = '0'; slider.dispatchEvent(new Event('input'));
  root.querySelector('button[name="play"]').click();
  await new Promise(done => setTimeout(done, 600));
  root.querySelector('button[name="play"]').click();
  const played = root.replay.time;
  slider.value = '0'; slider.dispatchEvent(new Event('input'));
  canvas.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight'}));
  const stepped = [root.replay.time, data.t[1]];
  const rows = () => [...document.querySelectorAll('#robots tbody tr')];
  const th = [...document.querySelectorAll('#robots th')]
    .find(h => h.textContent.startsWith('path length'));
  th.click();
  const ascending = rows().map(r => r.dataset.robot);
  th.click();
  const descending = rows().map(r => r.dataset.robot);
  const status = document.querySelector('#robots select[name="status"]');
  status.value = 'stalled'; status.dispatchEvent(new Event('input'));
  const stalled = rows().filter(r => !r.hidden).map(r => r.dataset.robot);
  const text = document.querySelector('#robots input[name="filter"]');
  text.value = 'ring'; text.dispatchEvent(new Event('input'));
  const stalledRing = rows().filter(r => !r.hidden).map(r => r.dataset.robot);
  return {changed, total: start.length / 4, startTime, robot0, color0: data.robots[0].color,
          tipText, highlighted, played, stepped, ascending, descending, stalled, stalledRing,
          shown: document.querySelector('#robots .shown').textContent};
})()
"""


@pytest.fixture(scope="module")
def swarm(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    run_dir = swarm_run(tmp_path_factory.mktemp("swarm-browser"))
    write_report(run_dir)
    return run_dir, json.loads((run_dir / "summary.json").read_text())["robots"]


def test_the_replay_and_the_table_work_in_a_browser(swarm: tuple[Path, dict[str, Any]]) -> None:
    run_dir, robots = swarm
    seen = inspect_page(run_dir / "report.html", script=SCRIPT)
    assert seen.errors == []
    assert seen.page["overflow"] <= 0
    got = seen.result
    assert got["changed"] > 0.005 * got["total"]  # the slider moved the robots
    assert got["robot0"] == [int(got["color0"][i:i + 2], 16) for i in (1, 3, 5)]
    assert got["tipText"] is not None
    lines = got["tipText"].splitlines()
    assert lines[0] == "east_000 (east)" and lines[1].startswith("status: ")
    assert lines[2].endswith(" m/s") and lines[3].startswith("touching: ")
    assert got["highlighted"] == 0
    assert got["played"] > got["startTime"]  # play advances the clock
    assert got["stepped"][0] == got["stepped"][1]  # the right arrow steps one sample
    by_length = sorted(robots, key=lambda n: (robots[n]["path_length"], list(robots).index(n)))
    assert got["ascending"] == by_length
    assert got["descending"][0] == by_length[-1]
    stalled = [n for n in robots if robots[n]["status"] == "stalled"]
    assert sorted(got["stalled"]) == sorted(stalled) and stalled
    assert sorted(got["stalledRing"]) == sorted(n for n in stalled if n.startswith("ring"))
    assert got["shown"] == f"showing {len(got['stalledRing'])} of 200 robots"


def test_a_broken_replay_is_caught(swarm: tuple[Path, dict[str, Any]], tmp_path: Path) -> None:
    """The check fails when the page's script fails (its data cut short)."""
    page = (swarm[0] / "report.html").read_text(encoding="utf-8")
    broken = page.replace('"pose":"', '"pose":"!', 1)
    (tmp_path / "report.html").write_text(broken, encoding="utf-8")
    seen = inspect_page(tmp_path / "report.html")
    assert any("exception" in e for e in seen.errors), seen.errors

"""The report of a 200-robot run: the summary first, one colouring for legend, rows and plots,
group bands instead of 200 lines, a table that sorts and filters, the replay's data."""

from __future__ import annotations

import base64
import json
import re
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from swarm_support import GROUPS, Tables, hues, swarm_run, swatch

from robotarena.scenarios import write_report
from robotarena.scenarios.report.plots import contact_intervals
from robotarena.scenarios.report.replay import MAX_SAMPLES, MAX_VALUES, quantum, sample_ticks
from robotarena.scenarios.report.styles import GROUP_PALETTE
from robotarena.scenarios.run.recording import RunRecording


@pytest.fixture(scope="module")
def swarm(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str, Tables]:
    run_dir = swarm_run(tmp_path_factory.mktemp("swarm"))
    html = write_report(run_dir).read_text(encoding="utf-8")
    parser = Tables()
    parser.feed(html)
    return run_dir, html, parser


def _statuses(run_dir: Path) -> dict[str, str]:
    summary = json.loads((run_dir / "summary.json").read_text())
    return {name: entry["status"] for name, entry in summary["robots"].items()}


def test_the_summary_comes_first_and_counts_each_status_per_group(
        swarm: tuple[Path, str, Tables]) -> None:  # fmt: skip
    run_dir, html, parser = swarm
    status = _statuses(run_dir)
    counts = Counter(status.values())
    assert len(counts) >= 2 and counts["stalled"] > 0  # a jam: the reasons have work to do
    assert html.index("<h2>Summary</h2>") < html.index("<h2>Robots</h2>") < html.index(
        '<table class="robots">')
    headline = re.search(r'<p class="headline">([^<]*)</p>', html)
    assert headline is not None and headline.group(1).startswith("200 robots: ")
    rows, _ = parser.table("counts")
    header, body = rows[0], rows[1:]
    assert header[:2] == ["group", "robots"] and sorted(header[2:]) == sorted(counts)
    by_group = {swatch(r[0])[1] if r[0].startswith("[") else r[0]: r for r in body}
    assert list(by_group) == [*GROUPS, "all"]
    for group, row in by_group.items():
        members = {n: s for n, s in status.items() if group == "all" or n.startswith(group)}
        assert int(row[1]) == len(members)
        for state, cell in zip(header[2:], row[2:], strict=True):
            assert int(cell or 0) == sum(1 for s in members.values() if s == state)


def test_the_reasons_are_grouped_and_add_up(swarm: tuple[Path, str, Tables]) -> None:
    run_dir, _, parser = swarm
    status = _statuses(run_dir)
    rows, _ = parser.table("reasons")
    header, body = rows[0], rows[1:]
    assert header == ["status", "why", "robots", *GROUPS, "which"]
    assert len(body) < 12  # kinds, not 200 sentences
    per_status: Counter[str] = Counter()
    for row in body:
        per_status[row[0]] += int(row[2])
        assert int(row[2]) == sum(int(c or 0) for c in row[3:3 + len(GROUPS)])
        named = [n for n in re.split(r",\s*|and \d+ more", row[-1]) if n.strip()]
        assert len(named) == int(row[2]) and all(status[n] == row[0] for n in named)
    assert per_status == Counter(status.values())
    stalled = [r[1] for r in body if r[0] == "stalled"]
    assert stalled and all(re.fullmatch(r"[a-z ,;]+", kind) for kind in stalled)


def test_one_legend_of_groups_and_rows_in_shades_of_their_group(
        swarm: tuple[Path, str, Tables]) -> None:  # fmt: skip
    _, html, parser = swarm
    assert html.count('class="legend"') == 1
    legend = re.search(r'<ul class="legend"[^>]*>(.*?)</ul>', html, re.S)
    assert legend is not None
    items = re.findall(r'background:(#[0-9a-f]{6})"></span>([^<]+)</li>', legend.group(1))
    assert items == [(c, f"{g} ({n} robots)") for (g, n), c in
                     zip(GROUPS.items(), GROUP_PALETTE, strict=False)]  # fmt: skip
    rows, attrs = parser.table("robots")
    assert rows[0][:3] == ["robot", "group", "status"] and len(rows) == 201
    shades: dict[str, set[str]] = {}
    for row, attr in zip(rows[1:], attrs[1:], strict=True):
        color, name = swatch(row[0])
        assert attr["data-robot"] == name and attr["data-group"] == row[1] == name.split("_")[0]
        shades.setdefault(row[1], set()).add(color)
    legend_color = {name.split(" ")[0]: color for color, name in items}
    for group, colors in shades.items():
        assert len(colors) == GROUPS[group]  # each robot its own shade ...
        assert legend_color[group] not in others_of(shades, group)
        assert not colors & others_of(shades, group)  # ... never another group's


def others_of(shades: dict[str, set[str]], group: str) -> set[str]:
    """The colours of the rows of every group but ``group``."""
    return set().union(*(c for g, c in shades.items() if g != group))


def test_the_table_carries_what_sorting_and_filtering_need(
        swarm: tuple[Path, str, Tables]) -> None:  # fmt: skip
    run_dir, html, parser = swarm
    status = _statuses(run_dir)
    _, attrs = parser.table("robots")
    assert [a["data-status"] for a in attrs[1:]] == list(status.values())
    summary = json.loads((run_dir / "summary.json").read_text())["robots"]
    lengths = re.findall(r'<td data-v="([^"]*)" class="num">', html)
    assert len(lengths) >= 200 * 3
    path_lengths = [float(v) for v in re.findall(
        r'<tr data-robot="[^"]+"[^>]*>(?:<td[^>]*>.*?</td>){5}<td data-v="([^"]*)"', html)]
    assert path_lengths == [summary[n]["path_length"] for n in status]  # exact, for sorting
    assert '<select name="status">' in html and '<select name="group">' in html
    assert not re.search(r"https?://", html) and "<script src" not in html


def _plots(html: str, tmp_path: Path) -> dict[str, Path]:
    found = {}
    for alt, data in re.findall(r'<img alt="([^"]*)"[^>]*src="data:image/png;base64,([^"]+)"',
                                html):  # fmt: skip
        path = tmp_path / f"{len(found)}.png"
        path.write_bytes(base64.b64decode(data))
        found[alt] = path
    return found


@pytest.mark.parametrize("alt", ["linear speed v and angular speed w",
                                 "commanded force and torque with limits",
                                 "tracking error: distance to the target point",
                                 "x-y trajectories over the arena"])  # fmt: skip
def test_plots_draw_each_group_in_its_colour_not_a_block_of_lines(
        swarm: tuple[Path, str, Tables], tmp_path: Path, alt: str) -> None:  # fmt: skip
    from PIL import Image

    png = _plots(swarm[1], tmp_path)[alt]
    rgb = np.asarray(Image.open(png).convert("RGB")).astype(int)
    background = float((rgb.min(axis=2) >= 245).mean())
    assert background > 0.6, background  # mostly white: bands and a few lines
    group_hues = sorted({int(h) for h in (_hue(c) for c in GROUP_PALETTE[:len(GROUPS)])})
    found = hues(png)
    assert set(group_hues) <= set(found)  # every group's colour is drawn ...
    assert len(found) <= 2 * len(GROUPS), found  # ... and hardly any other colour


def _hue(color: str) -> int:
    from PIL import Image

    pixel = Image.new("RGB", (1, 1), color).convert("HSV").getpixel((0, 0))
    assert isinstance(pixel, tuple)
    return (int(pixel[0]) * 36) // 256


def test_the_replay_data_is_the_trajectory_downsampled_and_quantised(
        swarm: tuple[Path, str, Tables]) -> None:  # fmt: skip
    run_dir, html, _ = swarm
    match = re.search(r'<script type="application/json" class="replay-data">(.*?)</script>',
                      html, re.S)  # fmt: skip
    assert match is not None
    data = json.loads(match.group(1))
    rec = RunRecording(run_dir)
    kept = sample_ticks(rec.ticks.size, 200)
    assert data["t"] == [round(float(t), 4) for t in rec.ticks[kept]]
    assert kept[-1] == rec.ticks.size - 1 and len(kept) <= MAX_SAMPLES
    poses = np.frombuffer(base64.b64decode(data["pose"]), dtype="<i2").reshape(len(kept), 200, 4)
    q = data["q"]
    assert q == quantum((24.0, 14.0)) == 0.01
    for column, k, step in (("x", 0, q), ("y", 1, q), ("v", 3, data["speedStep"])):
        assert np.abs(poses[..., k] * step - rec.column(column)[kept]).max() <= step / 2 + 1e-9
    heading = poses[..., 2] * data["headingStep"] - rec.column("theta")[kept]
    assert np.abs(np.angle(np.exp(1j * heading))).max() <= 1e-4
    assert [r["name"] for r in data["robots"]] == list(rec.robot_names)
    assert [r["path"] for r in data["robots"]] == [
        [[round(x, 2), round(y, 2)] for x, y in look.path] for look in rec.scene().robots]
    assert all(r["path"] for r in data["robots"])  # every robot of the swarm has a goal
    spans = contact_intervals(rec)
    for name, contacts in zip(rec.robot_names, data["contacts"], strict=True):
        assert [data["others"][c[2]] for c in contacts] == [o for _, _, o in spans.get(name, [])]


def test_the_sampling_rule_bounds_the_page() -> None:
    """200 robots x 90 s at 50 Hz keep 600 samples each (1.3 MB of base64 poses); 10,000
    robots still stay within MAX_VALUES samples in all."""
    kept = sample_ticks(4501, 200)
    assert kept.size == 564 and set(np.diff(kept[:-1]).tolist()) == {8}
    assert kept.size * 200 <= MAX_VALUES and kept[-1] == 4500
    assert sample_ticks(4501, 10_000).size * 10_000 <= MAX_VALUES + 10_000
    assert sample_ticks(3, 200).tolist() == [0, 1, 2]
    assert 4 * (kept.size * 200 * 8) / 3 < 1.3e6


def test_the_band_quantiles_are_numpys_with_missing_values_left_out() -> None:
    import warnings

    from robotarena.scenarios.report.bands import quantiles, spread

    rng = np.random.default_rng(3)
    data = rng.normal(size=(400, 37))
    data[rng.random(data.shape) < 0.2] = np.nan
    data[5] = np.nan  # a tick where no robot was recorded
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        expected = np.nanpercentile(data, [10, 50, 90], axis=1)
    for got, want in zip(quantiles(data, [10, 50, 90]), expected, strict=True):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    data[:, 7] = 50.0 + np.arange(400)  # far from every median: named first
    assert spread(data, list(range(37))).worst[0] == 7


def test_few_robots_sharing_a_colour_have_the_same_shade_in_legend_rows_and_replay(
        tmp_path: Path) -> None:  # fmt: skip
    from render_support import RED, make_run_dir

    t = np.linspace(0.0, 1.0, 11)
    x = np.column_stack((0.5 + t, np.full_like(t, 3.0)))
    y = np.column_stack((np.full_like(t, 1.0), np.full_like(t, 3.0)))
    robots = [{"name": n, "color": RED, "radius": 0.2, "start": [float(x[0, j]), float(
        y[0, j]), 0.0], "path": []} for j, n in enumerate(["red", "pink"])]
    run_dir = make_run_dir(tmp_path / "run", t=t, x=x, y=y, theta=np.zeros_like(x),
                           robots=robots)  # fmt: skip
    html = write_report(run_dir).read_text(encoding="utf-8")
    legend = re.search(r'<ul class="legend"[^>]*>(.*?)</ul>', html, re.S)
    assert legend is not None
    items = re.findall(r'background:(#[0-9a-f]{6})"></span>([^<]+)</li>', legend.group(1))
    parser = Tables()
    parser.feed(html)
    rows, _ = parser.table("robots")
    assert [swatch(r[0]) for r in rows[1:]] == items
    assert len({c for c, _ in items}) == 2 and RED not in {c for c, _ in items}  # two shades
    data = re.search(r'class="replay-data">(.*?)</script>', html, re.S)
    assert data is not None
    assert [(r["color"], r["name"]) for r in json.loads(data.group(1))["robots"]] == items


def test_frame_captions_stay_short_when_many_robots_stall_at_once(
        swarm: tuple[Path, str, Tables]) -> None:  # fmt: skip
    captions = re.findall(r"<figcaption>([^<]*)</figcaption>", swarm[1])
    stalls = [c for c in captions if c.startswith("stalled: ")]
    assert stalls and all(len(c) < 100 for c in captions), captions
    assert any(re.search(r" and \d+ more \(t = ", c) for c in stalls), stalls

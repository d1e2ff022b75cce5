"""A real 200-robot run (four groups, five obstacles, 24 x 14 m) for the report-at-scale tests."""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
from PIL import Image

SWARM_YAML = """\
name: swarm200
description: 200 robots in four groups cross a 24 x 14 m arena with five obstacles.
dt: 0.002
duration: 8.0
seed: 1
arena:
  size: [24.0, 14.0]
  obstacles:
    - {type: circle, center: [12.0, 7.0], radius: 1.0}
    - {type: box, center: [7.0, 3.5], size: [1.5, 0.8]}
    - {type: box, center: [17.0, 10.5], size: [1.5, 0.8]}
    - {type: circle, center: [7.0, 10.5], radius: 0.6}
    - {type: box, center: [17.0, 3.5], size: [0.8, 1.6], angle: 0.5}
defaults:
  radius: 0.15
  control:
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}
    motion: {v_max: 1.0, accel: 1.0, decel: 1.0, threshold: 0.01}
robots:
  - {group: east, count: 60, layout: {type: grid, region: [[0.5, 2.0], [3.0, 12.0]]},
     goals: {type: mirror, axis: x}}
  - {group: west, count: 60, layout: {type: grid, region: [[21.0, 2.0], [23.5, 12.0]]},
     goals: {type: mirror, axis: x}}
  - {group: north, count: 40, layout: {type: grid, region: [[5.0, 0.3], [19.0, 1.5]]},
     goals: {type: mirror, axis: y}}
  - {group: ring, count: 40, layout: {type: circle, center: [12.0, 7.0], radius: 3.5},
     goals: {type: antipodal}}
record: {rate: 20}
render: {fps: 10, size: [480, 280]}
"""
GROUPS = {"east": 60, "west": 60, "north": 40, "ring": 40}


def swarm_run(directory: Path) -> Path:
    """Run the 200-robot scenario (8 s) into ``directory / "run"``; returns the run directory."""
    from robotarena.scenarios import load_scenario, run_scenario

    directory.mkdir(parents=True, exist_ok=True)
    (directory / "swarm200.yaml").write_text(SWARM_YAML)
    return run_scenario(load_scenario(str(directory / "swarm200.yaml")),
                        directory / "run").run_dir  # fmt: skip


class Tables(HTMLParser):
    """Every table's rows (cell texts), with the attributes of each row and first-cell swatch."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: list[dict[str, object]] = []
        self._row: list[str] | None = None
        self._cell: list[str] | None = None
        self._attrs: dict[str, str] = {}

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        found = {k: v or "" for k, v in attrs}
        if tag == "table":
            self.tables.append({"class": found.get("class", ""), "rows": [], "attrs": []})
        elif tag == "tr":
            self._row, self._attrs = [], found
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "span" and "swatch" in found.get("class", "") and self._cell is not None:
            self._cell.append(f"[{found.get('style', '').split(':')[-1]}]")

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._row is not None and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None and self.tables:
            self.tables[-1]["rows"].append(self._row)  # type: ignore[attr-defined]
            self.tables[-1]["attrs"].append(self._attrs)  # type: ignore[attr-defined]
            self._row = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)

    def table(self, css_class: str) -> tuple[list[list[str]], list[dict[str, str]]]:
        """(rows, row attributes) of the first table with ``css_class``."""
        found = next(t for t in self.tables if t["class"] == css_class)
        return found["rows"], found["attrs"]  # type: ignore[return-value]


def swatch(text: str) -> tuple[str, str]:
    """(colour, name) of a first cell ``[#rrggbb]name``."""
    match = re.fullmatch(r"\[(#[0-9a-f]{6})\](.*)", text)
    assert match is not None, text
    return match.group(1), match.group(2)


def hues(png: Path, min_share: float = 0.01) -> list[int]:
    """The 10-degree hue bins that hold at least ``min_share`` of the image's coloured pixels
    (saturation above 0.35 and value above 0.25: lines and bands, not text, grid or white)."""
    hsv = np.asarray(Image.open(png).convert("RGB").convert("HSV")).reshape(-1, 3)
    coloured = hsv[(hsv[:, 1] > 0.35 * 255) & (hsv[:, 2] > 0.25 * 255)]
    counts = np.bincount((coloured[:, 0].astype(int) * 36) // 256, minlength=36)
    return [int(b) for b in np.flatnonzero(counts >= min_share * max(1, coloured.shape[0]))]

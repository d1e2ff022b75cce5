"""Look of a rendered frame: image size, frame rate, colours, what is drawn.

:class:`RenderStyle` is read from a scenario's ``render`` section (a plain
mapping). Keys, their defaults and meaning:

==================  ============  ==============================================
key                 default       meaning
==================  ============  ==============================================
fps                 30            frames per second of simulated time (> 0)
size                [800, 800]    the frame's bound, width and height in pixels
                                  (positive ints): the frame fits inside it
fit                 "arena"       "arena": the frame takes the arena's aspect ratio
                                  (a square arena fills the whole bound), "exact":
                                  the frame is exactly ``size``
background          "#ffffff"     image and arena floor colour
trail               2.0           seconds of recent positions drawn as a trail
                                  (0 disables trails)
flash               0.3           seconds a contact flash stays visible
border_color        "#222222"     arena border (walls)
obstacle_color      "#9e9e9e"     static obstacles
text_color          "#111111"     robot names, time, scale bar, stalled mark
flash_color         "#ff3b1f"     contact flashes
labels              "auto"        robot names: "all", "none", or "auto" (only
                                  when a robot is at least 6 px in radius, and
                                  only where a name overlaps no other name)
paths               true          draw planned paths and their waypoints
targets             true          draw each controller's moving target point
legend              false         a key of the marks in a strip under the arena
                                  (reports always draw it)
lidar               false         each robot's latest recorded lidar hits, as dots
odometry            false         each robot's odometry pose, as a ghost outline
==================  ============  ==============================================

Colours are ``"#rrggbb"`` strings or colour names pygame knows (``"red"``).
Unknown keys are ignored here: the scenario schema (pydantic, extra keys
forbidden) is the place that rejects them.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

# Matplotlib's tab10 then ten darker tones: the colours robots get when the scenario gives
# none (robot i gets DEFAULT_PALETTE[i % len]); the scenario resolver uses the same list.
DEFAULT_PALETTE: tuple[str, ...] = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173", "#3182bd",
    "#e6550d", "#31a354", "#756bb1", "#636363",
)  # fmt: skip

LABEL_MODES = ("auto", "all", "none")
FIT_MODES = ("arena", "exact")

RGB = tuple[int, int, int]


def parse_color(value: object, field: str = "color") -> RGB:
    """An ``(r, g, b)`` tuple (0-255) from ``"#rrggbb"``, ``"#rgb"`` or a pygame colour name.

    >>> parse_color("#ff8000")
    (255, 128, 0)
    >>> parse_color("white")
    (255, 255, 255)
    """
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame  # deferred: importing pygame costs ~50 ms

    if not isinstance(value, str):
        raise TypeError(f"{field}: expected a colour string such as '#1f77b4', got {value!r}")
    text = value.strip()
    if text.startswith("#") and len(text) == 4:
        text = "#" + "".join(ch * 2 for ch in text[1:])
    try:
        c = pygame.Color(text)
    except ValueError:
        raise ValueError(
            f"{field}: {value!r} is not a colour; use '#rrggbb' or a name such as 'red'"
        ) from None
    return (int(c.r), int(c.g), int(c.b))


def to_hex(rgb: RGB) -> str:
    """``"#rrggbb"`` for an ``(r, g, b)`` tuple.

    >>> to_hex((255, 128, 0))
    '#ff8000'
    """
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def blend(color: RGB, background: RGB, alpha: float) -> RGB:
    """``alpha * color + (1 - alpha) * background``, rounded; alpha in [0, 1].

    >>> blend((255, 0, 0), (255, 255, 255), 0.5)
    (255, 128, 128)
    """
    a = min(1.0, max(0.0, alpha))
    return (
        int(round(a * color[0] + (1 - a) * background[0])),
        int(round(a * color[1] + (1 - a) * background[1])),
        int(round(a * color[2] + (1 - a) * background[2])),
    )


def contrast_color(color: RGB) -> RGB:
    """Black or white, whichever reads better on ``color`` (heading lines on discs)."""
    luminance = 0.299 * color[0] + 0.587 * color[1] + 0.114 * color[2]
    return (0, 0, 0) if luminance > 150 else (255, 255, 255)


@dataclass(frozen=True)
class RenderStyle:
    """How frames look; see the module docstring for every key. Times in s, sizes in px."""

    fps: float = 30.0
    size: tuple[int, int] = (800, 800)
    fit: str = "arena"
    background: str = "#ffffff"
    trail: float = 2.0
    flash: float = 0.3
    border_color: str = "#222222"
    obstacle_color: str = "#9e9e9e"
    text_color: str = "#111111"
    flash_color: str = "#ff3b1f"
    labels: str = "auto"
    paths: bool = True
    targets: bool = True
    legend: bool = False
    lidar: bool = False
    odometry: bool = False

    def __post_init__(self) -> None:
        if not (isinstance(self.fps, int | float) and math.isfinite(self.fps) and self.fps > 0):
            raise ValueError(f"render.fps: {self.fps!r} is not allowed; use a number > 0")
        size = self.size
        if (
            len(size) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in size)
            or min(size) <= 0
        ):
            raise ValueError(
                f"render.size: {size!r} is not allowed; use [width, height], positive integers"
            )
        for name in ("trail", "flash"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ValueError(f"render.{name}: {value!r} is not allowed; use seconds >= 0")
        for name in ("background", "border_color", "obstacle_color", "text_color", "flash_color"):
            parse_color(getattr(self, name), f"render.{name}")
        if self.fit not in FIT_MODES:
            raise ValueError(f"render.fit: {self.fit!r} is not allowed; use one of "
                             f"{', '.join(FIT_MODES)}")
        if self.labels not in LABEL_MODES:
            allowed = ", ".join(LABEL_MODES)
            raise ValueError(f"render.labels: {self.labels!r} is not allowed; use one of {allowed}")

    @classmethod
    def from_mapping(cls, render: Mapping[str, Any] | None) -> RenderStyle:
        """The style for a scenario's ``render`` section; missing keys take their defaults."""
        if render is None:
            return cls()
        known = {f.name for f in fields(cls)}
        kwargs: dict[str, Any] = {k: v for k, v in render.items() if k in known and v is not None}
        if "size" in kwargs:
            size = kwargs["size"]
            if not isinstance(size, list | tuple):
                raise ValueError(f"render.size: {size!r} is not allowed; use [width, height]")
            kwargs["size"] = tuple(size)
        fps = kwargs.get("fps")
        if isinstance(fps, int) and not isinstance(fps, bool):
            kwargs["fps"] = float(fps)
        return cls(**kwargs)

    def rgb(self, name: str) -> RGB:
        """The colour field ``name`` as ``(r, g, b)``."""
        return parse_color(getattr(self, name), f"render.{name}")

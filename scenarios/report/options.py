"""The render options of the command line (``--format``, ``--size``, ``--fps``, ``--labels``,
``--fit``), checked.

Kept apart from :mod:`robotarena.scenarios.report.frames` so that the command line can name
and check them without importing the renderer, the encoders and the recording reader.
"""

from __future__ import annotations

import math
import re

from robotarena.scenarios import limits
from robotarena.scenarios.errors import UserError
from robotarena.world.render.style import FIT_MODES, LABEL_MODES  # no pygame: only names

FORMATS = ("mp4", "gif", "png")
"""Output formats of a rendered run: a video (mp4, gif) or frames (png)."""
_SIZE_RE = re.compile(r"^\s*(\d+)\s*[xX]\s*(\d+)\s*$")

# the bounds are the scenario format's (one source for the schema and the command line)
MIN_FPS, MAX_FPS, MAX_FRAMES, MAX_SIDE = limits.MIN_FPS, limits.MAX_FPS, limits.MAX_FRAMES, (
    limits.MAX_FRAME_SIDE)


def parse_size(text: str) -> tuple[int, int]:
    """``"800x600"`` -> ``(800, 600)`` pixels; anything else is a UserError saying what is
    allowed.

    >>> parse_size("640x480")
    (640, 480)
    """
    match = _SIZE_RE.match(text)
    if not match or not all(1 <= int(side) <= MAX_SIDE for side in match.groups()):
        raise UserError(f"--size {text!r} is not allowed; use WxH with whole numbers from 1 "
                        f"to {MAX_SIDE} px, e.g. 800x600")  # fmt: skip
    return (int(match.group(1)), int(match.group(2)))


def check_fps(fps: float) -> float:
    """``fps`` (frames per second of simulated time) if it is a number in
    [:data:`MIN_FPS`, :data:`MAX_FPS`], else a UserError naming the allowed range."""
    if not (isinstance(fps, int | float) and math.isfinite(fps) and MIN_FPS <= fps <= MAX_FPS):
        raise UserError(f"--fps {fps!r} is not allowed; use a number of frames per second "
                        f"from {MIN_FPS:g} to {MAX_FPS:g}")
    return float(fps)


def check_frame_count(count: int, fps: float) -> int:
    """``count`` frames if at most :data:`MAX_FRAMES`, else a UserError saying what to narrow."""
    if count > MAX_FRAMES:
        raise UserError(f"{count:,} frames at {fps:g} fps is too many; allowed: at most "
                        f"{MAX_FRAMES:,} frames (lower --fps or narrow --from/--to)")
    return count


def check_format(fmt: str) -> str:
    """``fmt`` if it is one of mp4, gif, png, else a UserError."""
    if fmt not in FORMATS:
        raise UserError(f"--format {fmt!r} is not allowed; use one of {', '.join(FORMATS)}")
    return fmt


LABEL_CHOICES = LABEL_MODES
"""``--labels``: names where no two overlap, every name, or none (``render.labels``)."""
FIT_CHOICES = FIT_MODES
"""``--fit``: the arena's aspect ratio inside ``--size``, or ``--size`` itself (``render.fit``)."""


def check_choice(option: str, value: str, allowed: tuple[str, ...]) -> str:
    """``value`` if it is one of ``allowed``, else a UserError naming ``option`` and them.

    >>> check_choice("--fit", "exact", FIT_CHOICES)
    'exact'
    """
    if value not in allowed:
        raise UserError(f"{option}: {value!r} is not allowed; use one of {', '.join(allowed)}")
    return value

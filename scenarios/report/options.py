"""The render options of the command line (``--format``, ``--size``, ``--fps``), checked.

Kept apart from :mod:`robotarena.scenarios.report.frames` so that the command line can name
and check them without importing the renderer, the encoders and the recording reader.
"""

from __future__ import annotations

import math
import re

from robotarena.scenarios.errors import UserError

FORMATS = ("mp4", "gif", "png")
"""Output formats of a rendered run: a video (mp4, gif) or frames (png)."""
_SIZE_RE = re.compile(r"^\s*(\d+)\s*[xX]\s*(\d+)\s*$")


def parse_size(text: str) -> tuple[int, int]:
    """``"800x600"`` -> ``(800, 600)`` pixels; anything else is a UserError saying what is
    allowed.

    >>> parse_size("640x480")
    (640, 480)
    """
    match = _SIZE_RE.match(text)
    if not match or int(match.group(1)) <= 0 or int(match.group(2)) <= 0:
        raise UserError(f"--size {text!r} is not allowed; use WxH with positive integers, "
                        "e.g. 800x600")  # fmt: skip
    return (int(match.group(1)), int(match.group(2)))


def check_fps(fps: float) -> float:
    """``fps`` (frames per second of simulated time) if it is a finite number > 0, else a
    UserError."""
    if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
        raise UserError(f"--fps {fps!r} is not allowed; use a number of frames per second > 0")
    return float(fps)


def check_format(fmt: str) -> str:
    """``fmt`` if it is one of mp4, gif, png, else a UserError."""
    if fmt not in FORMATS:
        raise UserError(f"--format {fmt!r} is not allowed; use one of {', '.join(FORMATS)}")
    return fmt

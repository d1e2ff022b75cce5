"""One progress line on stderr, redrawn in place (only where stderr is a terminal)."""

from __future__ import annotations

import sys

BAR_WIDTH = 30


def draw_progress(fraction: float, text: str, end: bool = False) -> None:
    """Redraw ``[#####     ] text`` for ``fraction`` in [0, 1]; ``end`` finishes the line."""
    filled = int(BAR_WIDTH * min(1.0, max(0.0, fraction)))
    sys.stderr.write(f"\r[{'#' * filled:<{BAR_WIDTH}}] {text}")
    if end:
        sys.stderr.write("\n")
    sys.stderr.flush()

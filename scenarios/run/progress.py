"""One progress line on stderr, redrawn in place (only where stderr is a terminal)."""

from __future__ import annotations

import sys
import time

BAR_WIDTH = 30


def draw_progress(fraction: float, text: str, end: bool = False) -> None:
    """Redraw ``[#####     ] text`` for ``fraction`` in [0, 1]; ``end`` finishes the line."""
    filled = int(BAR_WIDTH * min(1.0, max(0.0, fraction)))
    sys.stderr.write(f"\r[{'#' * filled:<{BAR_WIDTH}}] {text}")
    if end:
        sys.stderr.write("\n")
    sys.stderr.flush()


class Progress:
    """A one-line progress report on stderr: simulated time and real-time factor."""

    def __init__(self, duration: float, enabled: bool) -> None:
        self.duration = duration
        self.enabled = enabled and sys.stderr.isatty()
        self.start = time.perf_counter()
        self.last = self.start

    def update(self, t: float, done: int, n: int, force: bool = False) -> None:
        """Redraw at most a few times a second (or when ``force``)."""
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self.last < 0.25:
            return
        self.last = now
        wall = max(now - self.start, 1e-9)
        frac = t / self.duration if self.duration > 0 else 1.0
        draw_progress(frac, f"t = {t:8.3f} / {self.duration:.3f} s  "
                      f"real-time x{t / wall:7.2f}  done {done}/{n}", end=force)

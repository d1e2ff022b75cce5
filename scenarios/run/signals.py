"""Stopping cleanly on a signal: SIGINT (Ctrl-C), SIGTERM and SIGHUP all mean "stop and keep
what was recorded".

While :func:`stop_on_signals` is active a signal only sets a :class:`StopFlag`; the run loop
checks it every step, and the files are closed and the run directory renamed while the
handler is still installed, so a second Ctrl-C during that writing waits instead of
killing the process half-way. While the loop itself runs (``flag.abortable``), a second
signal raises :class:`StopRun` where the main thread is: a controller's ``compute`` that
never returns cannot keep the run from stopping with the data recorded so far.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

STOP_SIGNALS: tuple[signal.Signals, ...] = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
"""The signals that stop a run or a sweep cleanly."""


class StopRun(KeyboardInterrupt):
    """Raised by a second stop signal while a run's loop is busy (a stuck controller)."""


class StopFlag:
    """Set by a stop signal: ``reason`` is the first signal's name, ``count`` how many came;
    while ``abortable``, the second and later signals raise :class:`StopRun`."""

    def __init__(self) -> None:
        self.reason = ""
        self.count = 0
        self.abortable = False

    def __bool__(self) -> bool:
        return bool(self.reason)

    def set(self, reason: str) -> None:
        """Record one stop request (the first reason is kept)."""
        self.reason = self.reason or reason
        self.count += 1


@contextmanager
def stop_on_signals(flag: StopFlag) -> Iterator[None]:
    """Turn SIGINT, SIGTERM and SIGHUP into ``flag`` while the block runs (main thread only;
    elsewhere signals keep their handlers, as Python allows no others)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, _frame: FrameType | None) -> None:
        flag.set(signal.Signals(signum).name)
        if flag.abortable and flag.count >= 2:
            raise StopRun(f"a second {signal.Signals(signum).name}")

    old = {sig: signal.signal(sig, handler) for sig in STOP_SIGNALS}
    try:
        yield
    finally:
        for sig, previous in old.items():
            signal.signal(sig, previous)


def _raise_interrupt(signum: int, _frame: FrameType | None) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


@contextmanager
def interrupt_on_signals() -> Iterator[None]:
    """Make SIGTERM and SIGHUP raise KeyboardInterrupt like Ctrl-C while the block runs
    (main thread only), so code that stops cleanly on Ctrl-C stops cleanly on them too."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {sig: signal.signal(sig, _raise_interrupt) for sig in STOP_SIGNALS
           if sig != signal.SIGINT}
    try:
        yield
    finally:
        for sig, previous in old.items():
            signal.signal(sig, previous)

"""Shared fixtures: headless backends and small scenario files."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("MPLBACKEND", "Agg")

if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    # pytest started as a background job of a non-interactive shell: SIGINT arrives
    # ignored, and commands the tests start would inherit that. The Ctrl-C tests need what
    # Python has under a terminal (a handler here; the default again in each child).
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture
def write_scenario(tmp_path: Path) -> Callable[..., Path]:
    """Write a scenario mapping to ``tmp_path/<name>.yaml`` and return its path."""

    def write(data: dict[str, object], name: str = "scenario") -> Path:
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        return path

    return write


@pytest.fixture(autouse=True)
def _untrusted(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every test starts without ROBOTARENA_TRUST, whatever the shell running pytest has."""
    monkeypatch.delenv("ROBOTARENA_TRUST", raising=False)


@pytest.fixture
def trusted(monkeypatch: pytest.MonkeyPatch) -> None:
    """ROBOTARENA_TRUST=1: the scenarios' own controller files and modules may be imported
    (what ``--trust`` does), here and in the commands a test starts."""
    monkeypatch.setenv("ROBOTARENA_TRUST", "1")

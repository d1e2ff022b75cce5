"""Run the console entry point in-process, as a user would from the shell."""

from __future__ import annotations

import sys
from typing import Any

import pytest

from robotarena.scenarios.cli.main import main


def run_cli(args: list[str], monkeypatch: pytest.MonkeyPatch,
            capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    """``robotarena ARGS...`` in this process; returns (exit code, stdout, stderr)."""
    monkeypatch.setattr(sys, "argv", ["robotarena", *args])
    code: Any = 0
    try:
        main()
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return (0 if code is None else int(code)), out, err

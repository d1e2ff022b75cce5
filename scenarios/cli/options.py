"""Options several commands share: ``--duration`` as an override blamed on itself,
``--out`` read as the user typed it, and ``--trust``."""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from robotarena.scenarios.errors import UserError


def out_path(text: str) -> Path:
    """``--out TEXT`` as a Path, a leading ``~`` expanded (as the shell would have, had it
    not been quoted: every output path is read so); UserError for an empty TEXT.

    ``Path("")`` is ``Path(".")``, so past this point an empty ``--out`` would be reported
    as ``--out '.'``, which the user never wrote.
    """
    if not text:
        raise UserError("--out '' is not allowed: give a directory or file by name "
                        "(e.g. --out runs/crossing), not an empty path")
    return Path(os.path.expanduser(text))


def with_duration(overrides: Sequence[str], duration: float | None) -> list[str]:
    """``overrides`` plus ``duration=...`` for ``--duration`` (s); UserError unless it is a
    finite number > 0."""
    texts = list(overrides)
    if duration is None:
        return texts
    if not (math.isfinite(duration) and duration > 0):
        raise UserError(f"--duration {duration!r} is not allowed; use a number of seconds > 0")
    return [*texts, f"duration={duration!r}"]


@contextmanager
def blame_duration(duration: float | None) -> Iterator[None]:
    """Inside, a scenario error caused by ``--duration`` says ``(from --duration D)``
    rather than ``(from --set duration=D)``."""
    try:
        yield
    except UserError as exc:
        if duration is None:
            raise
        text = str(exc).replace(f"(from --set duration={duration!r})",
                                f"(from --duration {duration!r})")
        raise type(exc)(text) from None


TRUST_HELP = ("Import the Python code the scenario names (controller files, modules outside "
              "robotarena): it runs with your rights, so only for scenarios you trust "
              "(also: ROBOTARENA_TRUST=1).")
"""What ``--trust`` does, for the commands that load a scenario."""


def trust_flag(flag: bool) -> bool | None:
    """``--trust`` as the loader's ``trust``: True, or None (the environment decides)."""
    return True if flag else None

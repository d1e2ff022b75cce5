"""``robotarena bench --commands``: whole commands as a user runs them, each a fresh process.

Start-up (imports, reading the scenario), the work and the output files all count: each
command of :data:`COMMANDS` runs ``repeats`` times after one warm-up run (which fills the
file cache and Python's bytecode cache), in a fresh interpreter started the way the
``robotarena`` console script starts, writing into a temporary directory; the table shows
the median, min and max wall time in seconds.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

COMMANDS: dict[str, tuple[str, ...]] = {
    "list": ("list",),
    "validate crossing": ("validate", "crossing"),
    "run seed_trajectory": ("run", "seed_trajectory", "--no-progress", "--out", "{out}"),
    "compare seed_trajectory": ("compare", "seed_trajectory", "--out", "{out}"),
    "compare seed_path": ("compare", "seed_path", "--out", "{out}"),
}
"""The timed commands (the README's first command among them); ``{out}`` is a fresh
output directory for each run."""

ENTRY = "from robotarena.scenarios.cli.main import main; main()"
"""What the ``robotarena`` console script runs."""


@dataclass(frozen=True)
class CommandRow:
    """One command: the wall time of each counted run and their median, min, max (s)."""

    command: str
    seconds: list[float]

    @property
    def median(self) -> float:
        """Median wall time, s."""
        return float(statistics.median(self.seconds))

    def as_json(self) -> dict[str, Any]:
        """The row as plain data."""
        return {**asdict(self), "median": self.median}


def time_command(args: Sequence[str], repeats: int, workdir: Path) -> list[float]:
    """Wall seconds of ``robotarena ARGS`` in a fresh process, ``repeats`` times after a
    warm-up; RuntimeError (with its stderr) if it fails."""
    times = []
    for k in range(repeats + 1):
        argv = [a.replace("{out}", str(workdir / f"out-{k}")) for a in args]
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-c", ENTRY, *argv], capture_output=True,
                              text=True, cwd=workdir, check=False)
        elapsed = time.perf_counter() - start
        if done.returncode != 0:
            raise RuntimeError(f"robotarena {' '.join(argv)} exited {done.returncode}: "
                               f"{done.stderr.strip()[-500:]}")
        if k > 0:
            times.append(elapsed)
    return times


def run_commands(repeats: int, names: Sequence[str] | None = None,
                 log: Callable[[str], None] | None = None) -> list[CommandRow]:
    """Time each named command of :data:`COMMANDS` (default: all of them; see the module
    docstring)."""
    names = list(COMMANDS) if names is None else list(names)
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats!r}")
    unknown = [name for name in names if name not in COMMANDS]
    if unknown:
        raise ValueError(f"unknown commands {unknown}; known: {', '.join(COMMANDS)}")
    rows = []
    for name in names:
        with tempfile.TemporaryDirectory(prefix="robotarena-bench-") as tmp:
            row = CommandRow(name, time_command(COMMANDS[name], repeats, Path(tmp)))
        if log is not None:
            log(f"{name}: median {row.median:.2f} s")
        rows.append(row)
    return rows


def format_commands(rows: Sequence[CommandRow], repeats: int) -> str:
    """The command table: median, min and max wall time per command."""
    width = max([len("command"), *(len(r.command) for r in rows)])
    lines = [f"whole commands, each a fresh process: wall time in s, median of {repeats} "
             "runs after one warm-up",
             f"{'command':<{width}} {'median':>8} {'min':>8} {'max':>8}"]
    for r in rows:
        lines.append(f"{r.command:<{width}} {r.median:>8.2f} {min(r.seconds):>8.2f} "
                     f"{max(r.seconds):>8.2f}")
    return "\n".join(lines)

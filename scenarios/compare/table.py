"""What ``robotarena compare`` prints: the table, what each of its columns means, and the
files it wrote. ``compare.json`` and the compare report use the same words.

Errors are the worst over the run (after every step); positions in m, headings in rad.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import Any

COMPARISON_MEANINGS = {
    "closed_loop": "the engine against the analytic model (Cart2D), each closing its own "
                   "control loop",
    "open_loop": "the engine driven open loop by the analytic run's force and torque, "
                 "against the analytic run (no feedback to hide differences)",
    "analytic_vs_continuous": "the analytic model against the continuous-time model under "
                              "the same zero-order-hold inputs (the slides' discretisation "
                              "error)",
    "engine_vs_continuous": "the engine's open-loop replay against the continuous-time model",
}
"""Each comparison of ``compare.json`` and the table, in words."""

COLUMNS = (  # (header, comparison, metric, meaning)
    ("closed_loop", "closed_loop", "max_position_error", COMPARISON_MEANINGS["closed_loop"]),
    ("open_loop", "open_loop", "max_position_error", COMPARISON_MEANINGS["open_loop"]),
    ("analytic-ct", "analytic_vs_continuous", "max_position_error",
     COMPARISON_MEANINGS["analytic_vs_continuous"]),
    ("engine-ct", "engine_vs_continuous", "max_position_error",
     COMPARISON_MEANINGS["engine_vs_continuous"]),
    ("head a-ct", "analytic_vs_continuous", "max_heading_error",
     "max heading error (rad) of the analytic model against continuous time"),
)

ORDER_MEANING = ("convergence order: the log-log slope of the worst position error against "
                 "dt; the slides' explicit update is first order, so about 1 is expected")

FILE_MEANINGS = {
    "compare.json": "every number of the table, per dt and robot, with the versions",
    "paths.png": "x-y paths of the four models at the finest dt",
    "error_vs_time.png": "position error against time, one line per dt",
    "convergence.png": "worst error against dt, log-log, with a first-order reference slope",
    "report.html": "all of it on one page (robotarena report DIR rewrites it)",
}
"""What each file of a compare output directory holds."""

WIDTH = 100


def _sci(value: float | None) -> str:
    return "diverged" if value is None else f"{value:.3e}"


def _wrap(text: str, indent: str, hang: int = 2) -> list[str]:
    return textwrap.wrap(text, WIDTH, initial_indent=indent,
                         subsequent_indent=indent + " " * hang)


def format_table(report: dict[str, Any]) -> str:
    """The printed table with a key to its columns: max errors per dt and robot."""
    results = report["results"]
    names = list(dict.fromkeys(str(r["robot"]) for r in results))
    width = max([10, *(len(n) for n in names)])
    shown = ", ".join(repr(n) for n in names[:6]) + (", ..." if len(names) > 6 else "")
    lines = [f"{report['scenario']}: {len(names)} robot{'s' if len(names) != 1 else ''} "
             f"({shown}); worst position error over the run, m, per dt:"]
    for header, _, _, meaning in COLUMNS:
        lines += _wrap(f"{header:<12} {meaning}", "  ", 13)
    head = f"{'dt (s)':>9}  {'robot name':<{width}} {'steps':>6}"
    head += "".join(f"  {header:>11}" for header, *_ in COLUMNS)
    lines += ["", head, "-" * len(head)]
    for r in results:
        cells = "".join(f"  {_sci(r[key][metric]):>11}" for _, key, metric, _ in COLUMNS)
        lines.append(f"{r['dt']:9.3g}  {r['robot']:<{width}} {r['steps']:6d}{cells}")
    order = report["convergence_order"]

    def fmt(v: float | None) -> str:
        return "n/a (needs >= 2 dts and nonzero errors)" if v is None else f"{v:.3f}"

    lines.append(f"convergence order vs continuous time: analytic {fmt(order['analytic'])}, "
                 f"engine {fmt(order['engine'])}")
    lines += _wrap(f"({ORDER_MEANING})", "")
    return "\n".join(lines)


def written_listing(directory: Path, files: Sequence[Path], seconds: float) -> str:
    """``wrote DIR in S s:`` and one line per file with what it holds."""
    lines = [f"wrote {directory} in {seconds:.1f} s:"]
    width = max((len(p.name) for p in files), default=0)
    for path in files:
        lines.append(f"  {path.name:<{width}}  {FILE_MEANINGS.get(path.name, '')}".rstrip())
    return "\n".join(lines)

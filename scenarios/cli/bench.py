"""``robotarena bench``: robot-steps per second of the full stack, the engine alone and a
per-robot Python loop, side by side (see :mod:`robotarena.scenarios.bench.suite`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from robotarena.scenarios.errors import UserError


def parse_robots(text: str) -> list[int]:
    """``"1,10,100"`` -> [1, 10, 100]; UserError unless every entry is an integer >= 1."""
    counts = []
    for part in text.split(","):
        item = part.strip()
        try:
            value = int(item)
        except ValueError:
            value = 0
        if value < 1:
            raise UserError(f"--robots {text!r}: {item!r} is not a robot count; "
                            "give integers >= 1 separated by commas, e.g. 1,10,100")
        counts.append(value)
    return counts


def register(app: typer.Typer) -> None:
    """Add the ``bench`` command to ``app``."""

    @app.command("bench")
    def bench(
        robots: Annotated[str, typer.Option(
            help="Robot counts to measure, comma separated.")] = "1,10,100,1000,10000",
        seconds: Annotated[float, typer.Option(
            help="Wall time of each measurement, s (at least one step is run).")] = 0.4,
        repeats: Annotated[int, typer.Option(
            help="Measurements per figure; the table shows their median.")] = 5,
        json_out: Annotated[Path | None, typer.Option(
            "--json", help="Also write the rows as JSON to this file.")] = None,
        render: Annotated[bool, typer.Option(
            help="Measure the renderer (N <= 1000).")] = True,
        stages: Annotated[bool, typer.Option(
            help="Also show where an arena step's time goes, stage by stage.")] = False,
    ) -> None:
        """Measure arena, engine_only, seed_style (robot-steps/s) and render (frames/s)."""
        from robotarena.scenarios.bench.stages import format_stages
        from robotarena.scenarios.bench.suite import format_table, run_bench

        counts = parse_robots(robots)
        if not seconds > 0:
            raise UserError(f"--seconds must be > 0, got {seconds!r}")
        if repeats < 1:
            raise UserError(f"--repeats must be >= 1, got {repeats!r}")
        if json_out is not None and json_out.parent != Path() and not json_out.parent.is_dir():
            raise UserError(f"--json {json_out}: directory {json_out.parent} does not exist")
        rows = run_bench(counts, seconds, repeats, render,
                         log=lambda text: typer.echo(text, err=True), stages=stages)
        typer.echo(format_table(rows, seconds, repeats))
        if stages:
            typer.echo(format_stages([(r.n, r.stages_us) for r in rows if r.stages_us]))
        if json_out is not None:
            try:
                json_out.write_text(json.dumps([r.as_json() for r in rows], indent=2) + "\n",
                                    encoding="utf-8")
            except OSError as exc:
                raise UserError(f"cannot write --json {json_out}: {exc.strerror}") from None
            typer.echo(f"wrote {json_out}", err=True)

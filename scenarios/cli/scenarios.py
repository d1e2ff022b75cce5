"""``robotarena validate | schema | list``: check scenarios, export the format, list built-ins."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from robotarena.scenarios.cli.options import out_path
from robotarena.scenarios.errors import UserError

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario

def summary_line(scenario: Scenario) -> str:
    """``name: N robots, duration D s, dt T s, arena W x H m, K obstacles``."""
    w, h = scenario.arena.size
    robots = len(scenario.robots_resolved())
    obstacles = len(scenario.arena.obstacles)
    return (
        f"{scenario.name}: {_plural(robots, 'robot')}, duration {scenario.duration:g} s, "
        f"dt {scenario.dt:g} s, arena {w:g} x {h:g} m, {_plural(obstacles, 'obstacle')}"
    )


def _plural(count: int, noun: str) -> str:
    return f"{count} {noun}{'' if count == 1 else 's'}"


def _robot_count(raw: dict[str, Any]) -> int:
    entries = raw.get("robots") or []
    return sum(int(e.get("count", 1)) if isinstance(e, dict) else 1 for e in entries)


def register(app: typer.Typer) -> None:
    """Add ``validate``, ``schema`` and ``list`` to ``app``."""

    @app.command("validate")
    def validate(
        scenario: Annotated[str, typer.Argument(help="Built-in name or YAML path.")],
        set_: Annotated[
            list[str] | None,
            typer.Option("--set", help="Override a field: key=value, e.g. defaults.mass=2."),
        ] = None,
    ) -> None:
        """Check SCENARIO (schema and physical checks); print a one-line summary and a
        warning line for each legal but suspicious setup (exit status 0)."""
        from robotarena.scenarios.controllers import python_names
        from robotarena.scenarios.loader import load_scenario
        from robotarena.scenarios.suspicious import warning_lines

        loaded = load_scenario(scenario, list(set_ or []), set_by="--set")
        typer.echo(f"ok: {summary_line(loaded)}")
        for line in warning_lines(loaded):
            typer.echo(line, err=True)
        for name in python_names(loaded):
            typer.echo(f"note: controller {name!r} is a name: only Python can give it "
                       f"(run_scenario(..., controllers={{{name!r}: ...}})); "
                       "`robotarena run` needs 'package.module:ClassName' or "
                       "'path/to/file.py:ClassName'", err=True)

    @app.command("schema")
    def schema(
        out: Annotated[
            Path | None, typer.Option("--out", parser=out_path,
                                        help="Write the JSON Schema (or guide) here.")
        ] = None,
        markdown: Annotated[
            bool, typer.Option("--markdown", help="The format guide (docs/SCENARIOS.md) in "
                               "Markdown instead of the JSON Schema.")
        ] = False,
    ) -> None:
        """Print (or write with --out) the JSON Schema of the scenario format, or its guide."""
        from robotarena.scenarios.format_doc import scenario_json_schema, scenarios_markdown

        if markdown:
            text = scenarios_markdown()
        else:
            text = json.dumps(scenario_json_schema(), indent=2) + "\n"
        if out is None:
            typer.echo(text, nl=False)
            return
        try:
            out.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise UserError(f"--out {out}: cannot write: {exc.strerror}") from None
        typer.echo(f"wrote {out}")

    @app.command("list")
    def list_builtins() -> None:
        """List the built-in scenarios with their robot counts and descriptions."""
        from robotarena.scenarios.loader import builtin_names, builtin_path, read_raw

        names = builtin_names()
        width = max(len(n) for n in names)
        for name in names:
            raw, _ = read_raw(builtin_path(name))
            count = _robot_count(raw)
            description = " ".join(str(raw.get("description", "")).split())
            head = f"{name:<{width}}  {count:>5} robot{'s' if count != 1 else ' '}  "
            lines = textwrap.wrap(description, width=100 - len(head)) or [""]
            typer.echo(head + lines[0])
            for line in lines[1:]:
                typer.echo(" " * len(head) + line)

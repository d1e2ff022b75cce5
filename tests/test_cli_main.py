"""The command line assembles its commands without importing their work: each command
imports what it uses, so ``list`` and ``validate`` start in a fraction of a second."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "pymunk", "pyarrow", "pygame", "scipy", "matplotlib", "PIL", "imageio",
         "robotarena.scenarios.parts.components", "robotarena.scenarios.schema",
         "robotarena.world.arena", "robotarena.robots.engine")
"""Modules a command loads only when it needs them."""

PROBE = """
import json, sys
from robotarena.scenarios.cli.main import main
heavy = set(json.loads(sys.argv[2]))
sys.argv = ["robotarena", *json.loads(sys.argv[1])]
try:
    main()
except SystemExit:
    pass
print(json.dumps(sorted(heavy & set(sys.modules))), file=sys.stderr)
"""


def loaded_by(args: list[str]) -> list[str]:
    """Which of HEAVY a fresh interpreter has imported after ``robotarena ARGS...``."""
    done = subprocess.run([sys.executable, "-c", PROBE, json.dumps(args), json.dumps(HEAVY)],
                          capture_output=True, text=True, timeout=120, check=True)
    return list(json.loads(done.stderr.strip().splitlines()[-1]))


@pytest.mark.parametrize("args", [["--help"], ["run", "--help"], ["render", "--help"],
                                  ["list"]])
def test_help_and_list_import_none_of_the_heavy_modules(args: list[str]) -> None:
    assert loaded_by(args) == []


def test_validate_imports_the_format_but_not_the_engine_or_the_outputs() -> None:
    assert loaded_by(["validate", "crossing"]) == [
        "numpy", "robotarena.scenarios.parts.components", "robotarena.scenarios.schema"]


def test_every_help_text_survives_the_help_renderer() -> None:
    """typer renders help through rich, which eats ``[default: ...]`` as markup and left
    "time ." behind: no help text may hold an unescaped '[' that starts a tag, and no
    rendered --help may show a space before a full stop or comma."""
    import re

    import typer
    from typer.testing import CliRunner

    from robotarena.scenarios.cli.main import app

    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    tag = re.compile(r"(?<!\\)\[[A-Za-z/@#]")
    runner = CliRunner()
    for name, command in group.commands.items():
        texts = [command.help or ""] + [getattr(p, "help", None) or "" for p in command.params]
        assert not [t for t in texts if tag.search(t)], name
        shown = runner.invoke(app, [name, "--help"], env={"COLUMNS": "200"}).output
        assert "Usage:" in shown and not re.search(r"\w \.|\w ,", shown), (name, shown)


def _help(args: list[str], columns: int) -> str:
    from typer.testing import CliRunner

    from robotarena.scenarios.cli.main import app

    return CliRunner().invoke(app, args, env={"COLUMNS": str(columns)}).output


def test_every_command_summary_is_one_whole_sentence() -> None:
    """The command list shows each command's short help: one line ending with '.'."""
    import typer

    from robotarena.scenarios.cli.main import app

    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    for name, command in group.commands.items():
        summary = command.short_help or ""
        assert "\n" not in summary and summary[:1].isupper() and summary.endswith("."), name


def test_the_command_list_wraps_only_at_the_terminal_edge() -> None:
    """A summary row continues on the next line only when its next word did not fit."""
    shown = _help(["--help"], 80).splitlines()
    start = shown.index(next(line for line in shown if "Commands" in line))
    rows = [line[1:-1].rstrip() for line in shown[start + 1:] if line.startswith("│")]
    for before, after in zip(rows, rows[1:], strict=False):
        if after[:10].strip():  # a new command starts here
            continue
        next_word = after.split()[0]
        assert len(before) + 1 + len(next_word) > 77, (before, after)  # 1 + 76 + 1 wide


@pytest.mark.parametrize("command", ["run", "compare", "validate", "schema", "render", "report",
                                     "sweep", "bench"])
def test_no_help_text_is_cut_short_at_80_columns(command: str) -> None:
    assert "…" not in _help([command, "--help"], 80)

"""The ``robotarena`` command line (typer).

Each command lives in the module that owns its work and registers itself
through a ``register(app)`` function; this module only assembles them and
turns :class:`~robotarena.scenarios.errors.UserError` into exit status 2.
"""

from __future__ import annotations

import importlib
import inspect
import sys

import typer

from robotarena.scenarios.errors import StoppedError, UserError
from robotarena.scenarios.gcpause import freeze_at_exit

app = typer.Typer(
    name="robotarena",
    help="Physics-engine-backed multi-robot 2D simulator (pymunk + the slides' controllers).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _root() -> None:
    """Physics-engine-backed multi-robot 2D simulator (pymunk + the slides' controllers)."""


# Modules that define commands, in the order they appear in --help.
COMMAND_MODULES: tuple[str, ...] = ("run", "compare", "scenarios", "render", "export", "sweep",
                                     "bench")

for _name in COMMAND_MODULES:
    importlib.import_module(f"robotarena.scenarios.cli.{_name}").register(app)


def one_line_summary(doc: str | None) -> str:
    """The first paragraph of a command's docstring as one line.

    rich keeps the docstring's hard line breaks in the ``robotarena --help`` command
    list, which then breaks sentences mid-way; joined, rich wraps them to the terminal.
    """
    first = inspect.cleandoc(doc or "").split("\n\n")[0]
    return " ".join(first.split())


for _info in app.registered_commands:
    if _info.short_help is None:
        _info.short_help = one_line_summary(_info.help or inspect.getdoc(_info.callback))


def main() -> None:
    """Console entry point; a :class:`UserError` becomes a message and exit status 2
    (:class:`StoppedError`, work stopped by Ctrl-C, exit status 130).

    Usage errors (unknown option, bad value type) exit 2 through typer itself.
    """
    freeze_at_exit()  # a quick exit: see gcpause.freeze_at_exit
    try:
        app()
    except StoppedError as exc:
        typer.echo(f"interrupted: {exc}", err=True)
        sys.exit(130)
    except UserError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(2)

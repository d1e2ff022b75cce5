"""The ``robotarena`` command line (typer).

Each command lives in the module that owns its work and registers itself
through a ``register(app)`` function; this module only assembles them and
turns :class:`~robotarena.scenarios.errors.UserError` into exit status 2.
"""

from __future__ import annotations

import importlib
import sys

import typer

from robotarena.scenarios.errors import UserError

app = typer.Typer(
    name="robotarena",
    help="Physics-engine-backed multi-robot 2D simulator (pymunk + the slides' controllers).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

# Modules that define commands, in the order they appear in --help.
COMMAND_MODULES: tuple[str, ...] = ()

for _name in COMMAND_MODULES:
    importlib.import_module(f"robotarena.scenarios.{_name}").register(app)


def main() -> None:
    """Console entry point: run the app, map user errors to exit status 2."""
    try:
        app(standalone_mode=False)
    except UserError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except typer.Abort:
        typer.echo("aborted", err=True)
        sys.exit(130)
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)

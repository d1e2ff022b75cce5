"""``robotarena export``: a recorded run in a file robotics viewers open (MCAP for Foxglove)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from robotarena.scenarios.cli.options import out_path


def register(app: typer.Typer) -> None:
    """Add the ``export`` command to ``app``."""

    @app.command("export")
    def export(
        run_dir: Annotated[Path, typer.Argument(help="Run directory written by `robotarena run`.")],
        fmt: Annotated[str, typer.Option(
            "--format", help="mcap: Foxglove schemas (needs pip install 'robotarena\\[export]')."
        )] = "mcap",
        out: Annotated[Path | None, typer.Option(
            "--out", parser=out_path, help="File to write (default: RUN_DIR/run.mcap)."
        )] = None,
    ) -> None:
        """Write RUN_DIR as an MCAP file: arena, robots, poses, lidar scans and events, for
        Foxglove (and other MCAP readers) beside real robot data."""
        from robotarena.scenarios.report.export import check_export_format, export_run

        check_export_format(fmt)
        typer.echo(f"{fmt}: {export_run(run_dir, fmt, out)}")

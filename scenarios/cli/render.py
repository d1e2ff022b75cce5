"""``robotarena render`` and ``robotarena report``: pictures of a recorded run, no re-simulation."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from robotarena.scenarios.cli.options import out_path
from robotarena.scenarios.report.options import (
    FIT_CHOICES,
    FORMATS,
    LABEL_CHOICES,
    check_choice,
    check_format,
    check_fps,
    parse_size,
)


def register(app: typer.Typer) -> None:
    """Add the ``render`` and ``report`` commands to ``app``."""

    @app.command("render")
    def render(
        run_dir: Annotated[Path, typer.Argument(help="Run directory written by `robotarena run`.")],
        fps: Annotated[float | None, typer.Option(
            "--fps", help="Frames per second of simulated time (default: the scenario's)."
        )] = None,
        size: Annotated[str | None, typer.Option(
            "--size", help="Frame size bound WxH in pixels, e.g. 800x600: the frame keeps the "
            "arena's aspect ratio inside it (default: the scenario's render.size)."
        )] = None,
        labels: Annotated[str | None, typer.Option(
            "--labels", help="Robot names: auto (where no two overlap), all or none "
            "(default: the scenario's)."
        )] = None,
        fit: Annotated[str | None, typer.Option(
            "--fit", help="Frame shape: arena (its aspect ratio inside --size) or exact "
            "(--size itself; default: the scenario's)."
        )] = None,
        fmt: Annotated[str, typer.Option(
            "--format", help=f"Output: {' | '.join(FORMATS)} (png writes frames/*.png)."
        )] = "mp4",
        frames: Annotated[bool, typer.Option(
            "--frames", help="Also write frames/*.png with mp4 or gif."
        )] = False,
        t_from: Annotated[float | None, typer.Option(
            "--from", help="Start at this simulated time, s."
        )] = None,
        t_to: Annotated[float | None, typer.Option(
            "--to", help="End at this simulated time, s."
        )] = None,
        out: Annotated[Path | None, typer.Option(
            "--out", parser=out_path, help="Directory for the output (default: RUN_DIR)."
        )] = None,
        progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
    ) -> None:
        """Re-render RUN_DIR from its trajectory, events and scenario into video or frames."""
        from robotarena.scenarios.api import render_run
        from robotarena.scenarios.report.frames import written_lines

        check_format(fmt)
        if fps is not None:
            check_fps(fps)
        if labels is not None:
            check_choice("--labels", labels, LABEL_CHOICES)
        if fit is not None:
            check_choice("--fit", fit, FIT_CHOICES)
        parsed = parse_size(size) if size is not None else None
        written = render_run(run_dir, fps=fps, size=parsed, fmt=fmt, frames=frames,
                             t_from=t_from, t_to=t_to, out_dir=out, progress=progress,
                             labels=labels, fit=fit)  # fmt: skip
        for line in written_lines(written):
            typer.echo(line)

    @app.command("report")
    def report(
        run_dir: Annotated[Path, typer.Argument(
            help="Run directory (or a `robotarena compare` output directory)."
        )],
        out: Annotated[Path | None, typer.Option(
            "--out", parser=out_path, help="HTML file to write (default: RUN_DIR/report.html)."
        )] = None,
    ) -> None:
        """Write report.html for RUN_DIR: plots and frames embedded, its video linked beside."""
        from robotarena.scenarios.api import write_report

        typer.echo(f"report: {write_report(run_dir, out)}")

"""``robotarena run``: run a scenario into a run directory."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from robotarena.scenarios.cli.options import out_path
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.limits import frames_problem

EXIT_CODES = {"failed": 1, "diverged": 3, "interrupted": 130}
"""Exit status of ``run`` per run status (0 for completed, timed_out, stalled and ended)."""


def default_run_dir(name: str) -> Path:
    """``runs/<name>-<YYYYmmdd-HHMMSS>`` under the current directory."""
    return Path("runs") / f"{name}-{time.strftime('%Y%m%d-%H%M%S')}"


def stale_note(folder: Path) -> str:
    """What a stale ``.NAME.partial-PID`` folder holds, judged from its contents.

    With ``summary.json`` the run finished and only its rename onto --out failed (another
    run took the name first); without, its process died mid-run.
    """
    if (folder / "summary.json").is_file():
        what = ("a complete run (summary.json is there) that was not renamed onto its "
                "--out, most likely because another run took that name first")
    else:
        what = ("an unfinished run (no summary.json) whose process is gone (killed or "
                "crashed)")
    return f"{folder} holds the data of {what}; it is kept: look at it, then rename or remove it"


def register(app: typer.Typer) -> None:
    """Add the ``run`` command to ``app``."""

    @app.command("run")
    def run(
        scenario: Annotated[str, typer.Argument(help="Built-in name or YAML path.")],
        out: Annotated[Path | None, typer.Option("--out", parser=out_path,
                                                            help="Run directory to write.")] = None,
        model: Annotated[str, typer.Option(help="engine (pymunk) or analytic (Cart2D).")] = (
            "engine"),
        duration: Annotated[float | None, typer.Option(help="Override the duration, s.")] = None,
        set_: Annotated[list[str] | None, typer.Option(
            "--set", help="Override a field: key=value, e.g. defaults.mass=2.")] = None,
        force: Annotated[bool, typer.Option(
            "--force", help="Replace --out if it is a robotarena output directory.")] = False,
        video: Annotated[bool, typer.Option("--video", help="Write animation.mp4/gif.")] = False,
        frames: Annotated[bool, typer.Option("--frames", help="Write frames/*.png.")] = False,
        fps: Annotated[float | None, typer.Option(help="Frames per second of simulated time.")]
        = None,
        video_format: Annotated[str, typer.Option("--video-format", help="mp4 or gif.")] = "mp4",
        report: Annotated[bool, typer.Option("--report", help="Write report.html.")] = False,
        progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
    ) -> None:
        """Run SCENARIO and write trajectory, events, summary and the resolved scenario."""
        # not through api, which imports the renderer and the report too
        from robotarena.scenarios.cli.options import blame_duration, with_duration
        from robotarena.scenarios.loader import load_scenario
        from robotarena.scenarios.run.runner import run_scenario

        overrides = with_duration(set_ or [], duration)
        if video_format not in ("mp4", "gif"):  # checked with or without --video
            raise UserError(f"--video-format {video_format!r} is not one of mp4, gif")
        if fps is not None:
            from robotarena.scenarios.report.frames import check_fps

            check_fps(fps)
        with blame_duration(duration):
            loaded = load_scenario(scenario, overrides, set_by="--set")
        if video or frames:  # refuse a video of millions of frames before running
            too_many = frames_problem(loaded.duration, fps or loaded.render.fps)
            if too_many:
                raise UserError(f"--video/--frames (--fps or render.fps): {too_many}")
        from robotarena.scenarios.run.outdir import check_target, source_files
        from robotarena.scenarios.suspicious import warning_lines

        target = out if out is not None else default_run_dir(loaded.name)
        check_target(target, force=force, protect=source_files(loaded))  # errors first
        for line in warning_lines(loaded):
            typer.echo(line, err=True)
        result = run_scenario(loaded, target, model=model, force=force, progress=progress)
        run_info = result.summary["run"]
        typer.echo(f"{result.status}: {loaded.name} on {model}, {run_info['sim_time']:.3f} s "
                   f"simulated in {run_info['wall_time']:.2f} s "
                   f"(x{run_info['real_time_factor'] or 0:.2f} real time) -> {result.run_dir}")
        if result.message:
            typer.echo(result.message, err=True)
        for stale in result.stale:
            typer.echo(f"note: {stale_note(stale)}", err=True)
        if video or frames:
            from robotarena.scenarios.api import render_run
            from robotarena.scenarios.report.frames import written_lines

            written = render_run(result.run_dir, fps=fps, size=None,
                                 fmt=video_format if video else "png", frames=frames,
                                 t_from=None, t_to=None, progress=progress)  # fmt: skip
            for line in written_lines(written):
                typer.echo(line)
        if report:
            from robotarena.scenarios.api import write_report

            typer.echo(f"report: {write_report(result.run_dir)}")
        code = EXIT_CODES.get(result.status, 0)
        if code:
            raise typer.Exit(code)

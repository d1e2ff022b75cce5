"""``robotarena sweep``: run a scenario over a grid of parameters, locally or on Dask."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from robotarena.scenarios.cli.options import TRUST_HELP, out_path, trust_flag

if TYPE_CHECKING:
    from robotarena.scenarios.sweep.driver import SweepResult

MAX_LISTED = 10
"""Failed or diverged runs named on stderr after a sweep (the table has them all)."""

GRID_HELP = (
    "A swept field: key=v1,v2,... with key a --set path (defaults.mass, "
    "robots[0].mass) and each value YAML, read like a --set value. "
    "Commas inside [...], {...} or quotes do not split, so lists need no escaping: "
    "arena.size=[2,2],[3,3]. Repeat --grid for more fields; the runs are the cartesian "
    "product."
)


def _report(result: SweepResult) -> None:
    """Print a finished sweep's counts, files and bad runs; raise the exit status (130
    interrupted, 3 a run failed or diverged, 1 unfinished or a table not written)."""
    counts = ", ".join(f"{n} {s}" for s, n in sorted(result.counts.items())) or "none"
    reused = f"; {result.skipped} already finished, reused" if result.skipped else ""
    typer.echo(f"sweep: {len(result.rows)}/{result.total} runs recorded ({counts}){reused}"
               f" -> {result.out}")
    for path in result.files:
        typer.echo(f"  {path}")
    bad = [row for row in result.rows if row["status"] in ("failed", "diverged")]
    for row in bad[:MAX_LISTED]:
        typer.echo(f"{row['status']}: {row['run_id']}: {row['message']}", err=True)
    if len(bad) > MAX_LISTED:
        typer.echo(f"... and {len(bad) - MAX_LISTED} more failed or diverged runs "
                   "(see results.csv)", err=True)
    unfinished = result.total - len(result.rows) + result.counts.get("interrupted", 0)
    if unfinished:
        typer.echo(f"{'interrupted: ' if result.interrupted else ''}{unfinished} run(s) "
                   "not finished; run the same command again to finish the sweep", err=True)
    if result.problem:
        typer.echo(f"error: {result.problem}", err=True)
    if result.interrupted:
        raise typer.Exit(130)
    if bad:
        raise typer.Exit(3)
    if unfinished or result.problem:
        raise typer.Exit(1)


def register(app: typer.Typer) -> None:
    """Add the ``sweep`` command to ``app``."""

    @app.command("sweep")
    def sweep(
        scenario: Annotated[str, typer.Argument(help="Built-in name or YAML path.")],
        grid: Annotated[list[str] | None, typer.Option("--grid", help=GRID_HELP)] = None,
        repeat: Annotated[int, typer.Option(
            help="Runs per grid point; repeat r uses seed = scenario seed + r.")] = 1,
        workers: Annotated[int | None, typer.Option(
            help="Local worker processes (default: one per available core).")] = None,
        scheduler: Annotated[str | None, typer.Option(
            help="Run on the Dask cluster at this scheduler address, tcp://HOST:PORT "
                 "(needs robotarena\\[cluster]; the --out directory must be shared).")] = None,
        scheduler_timeout: Annotated[float, typer.Option(
            help="Seconds to wait for the scheduler before giving up.")] = 10.0,
        out: Annotated[Path | None, typer.Option(
            "--out", parser=out_path,
            help="Sweep directory (default: sweeps/<scenario name>); re-running into the "
                 "same directory resumes.")] = None,
        duration: Annotated[float | None, typer.Option(
            help="Override every run's duration, s.")] = None,
        set_: Annotated[list[str] | None, typer.Option(
            "--set", help="Override a field in every run: key=value.")] = None,
        model: Annotated[str, typer.Option(help="engine (pymunk) or analytic (Cart2D).")] = (
            "engine"),
        video: Annotated[bool, typer.Option(
            "--video", help="Write animation.mp4 in each run directory.")] = False,
        report: Annotated[bool, typer.Option(
            "--report", help="Write report.html in each run directory (sweep.html links "
                             "each run to it; with --video it plays the video).")] = False,
        force: Annotated[bool, typer.Option(
            "--force", help="Rerun runs that are already finished in --out.")] = False,
        progress: Annotated[bool, typer.Option(help="Show a progress bar (on a terminal).")]
        = True,
        trust: Annotated[bool, typer.Option("--trust", help=TRUST_HELP + " Only then do the "
                                            "controller files travel with the tasks.")] = False,
    ) -> None:
        """Run SCENARIO for every combination of the --grid values (x --repeat).

        Each run gets DIR/runs/<run_id>/ (with --report, its report.html,
        which sweep.html links to); DIR/results.parquet, results.csv and
        sweep.html hold one row per run. Failed or diverged runs are
        recorded and the others go on; running the same sweep again reuses
        finished runs; Ctrl-C (or SIGTERM, SIGHUP) keeps what finished. Exit
        status: 0; 3 if a run failed or diverged; 1 if a run is unfinished or
        the tables could not be written; 130 if interrupted; 2 for bad input
        (then nothing is written).
        """
        from robotarena.scenarios.cli.options import blame_duration, with_duration
        from robotarena.scenarios.sweep.driver import SweepConfig, run_sweep

        overrides = with_duration(set_ or [], duration)
        config = SweepConfig(
            scenario=scenario, grid=list(grid or []), out=out, repeat=repeat, workers=workers,
            scheduler=scheduler, scheduler_timeout=scheduler_timeout, overrides=overrides,
            model=model, video=video, report=report, force=force, progress=progress,
            trust=trust_flag(trust))
        with blame_duration(duration):
            result = run_sweep(config)
        _report(result)

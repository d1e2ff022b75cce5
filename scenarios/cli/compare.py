"""``robotarena compare``: analytic vs engine vs continuous time, with a dt convergence study."""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from robotarena.scenarios.cli.options import TRUST_HELP, out_path, trust_flag
from robotarena.scenarios.errors import StoppedError, UserError

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario


def default_compare_dir(name: str) -> Path:
    """``runs/compare-<name>-<YYYYmmdd-HHMMSS>`` under the current directory."""
    return Path("runs") / f"compare-{name}-{time.strftime('%Y%m%d-%H%M%S')}"


def _import_plots() -> None:
    import robotarena.scenarios.compare.plots  # noqa: F401
    import robotarena.scenarios.compare.report  # noqa: F401


def _compare_into(tmp: Path, target: Path, loaded: Scenario, dts: list[float],
                  progress: Callable[[Any], None], workers: int) -> tuple[Any, list[Path]]:
    """Run the comparison and write its files into ``tmp`` (the temporary folder of
    ``target``); SIGTERM and SIGHUP stop it like Ctrl-C, with ``tmp`` removed and a
    :class:`StoppedError` saying so. Returns the result and the files written."""
    from robotarena.scenarios.compare.crosscheck import compare_scenario
    from robotarena.scenarios.guard.safeio import write_file
    from robotarena.scenarios.run.signals import interrupt_on_signals

    try:
        with interrupt_on_signals():
            # the plots' imports (~0.5 s) happen while the workers run the models
            result = compare_scenario(loaded, dts, on_dt=progress, workers=workers,
                                      while_busy=_import_plots)
            from robotarena.scenarios.compare.plots import write_plots
            from robotarena.scenarios.compare.report import write_compare_report

            write_file(tmp / "compare.json", json.dumps(result.report, indent=2) + "\n",
                       "compare file")
            written = [tmp / "compare.json", *write_plots(result, tmp, workers)]
            written.append(write_compare_report(tmp))
    except KeyboardInterrupt as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise StoppedError(f"compare stopped by {exc.args[0] if exc.args else 'SIGINT'}; "
                           f"nothing was written to {target}") from None
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise UserError(f"cannot write --out {target}: {exc.strerror or exc}") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return result, written


def register(app: typer.Typer) -> None:
    """Add the ``compare`` command to ``app``."""

    @app.command("compare")
    def compare(
        scenario: Annotated[str, typer.Argument(help="Built-in name or YAML path.")],
        dt: Annotated[str, typer.Option(
            "--dt", help="Comma-separated physics steps, s.")] = "2e-3,1e-3,5e-4,2.5e-4",
        out: Annotated[Path | None, typer.Option(
            "--out", parser=out_path,
            help="Directory to write (default runs/compare-<scenario>-<time>).")] = None,
        duration: Annotated[float | None, typer.Option(
            help="Override the scenario's duration, s.")] = None,
        force: Annotated[bool, typer.Option(
            "--force", help="Replace --out if it is a robotarena output directory.")] = False,
        workers: Annotated[int | None, typer.Option(
            help="Processes for the dt values (default: one per available core); the "
                 "results are those of one process.")] = None,
        trust: Annotated[bool, typer.Option("--trust", help=TRUST_HELP)] = False,
    ) -> None:
        """Cross-check SCENARIO: analytic and engine closed loops, the engine replaying the
        analytic inputs open loop, and the continuous-time model, at every --dt.

        Prints the errors with a key to the columns; writes compare.json, paths.png,
        error_vs_time.png, convergence.png and report.html.
        """
        from robotarena.scenarios.compare.crosscheck import DtRun, parse_dts
        from robotarena.scenarios.compare.pool import available_cores
        from robotarena.scenarios.compare.table import format_table, written_listing
        from robotarena.scenarios.guard.safeio import output_path
        from robotarena.scenarios.loader import load_scenario
        from robotarena.scenarios.run.outdir import (
            check_target,
            finish_out_dir,
            prepare_out_dir,
            source_files,
        )
        from robotarena.scenarios.run.signals import StopFlag, stop_on_signals

        dts = parse_dts(dt)
        if workers is not None and workers < 1:
            raise UserError(f"--workers must be >= 1, got {workers}")
        from robotarena.scenarios.cli.options import blame_duration, with_duration

        overrides = with_duration([], duration)
        with blame_duration(duration):
            loaded = load_scenario(scenario, overrides, set_by="--set",
                                   trust=trust_flag(trust))
        target = out if out is not None else default_compare_dir(loaded.name)
        protect = source_files(loaded)
        check_target(target, force=force, protect=protect)
        target = output_path(target)  # a controller's os.chdir does not move it

        def progress(run: DtRun) -> None:
            typer.echo(f"dt = {run.dt:g} s: {run.steps} steps done", err=True)

        start = time.perf_counter()
        n_workers = workers if workers is not None else available_cores()
        # --out's folder is made (and so known to be writable) before the work, not after
        tmp = prepare_out_dir(target, force, "compare", protect)
        result, written = _compare_into(tmp, target, loaded, dts, progress, n_workers)
        with stop_on_signals(StopFlag()):  # a signal now waits for the rename
            try:
                finish_out_dir(tmp, target, force)  # UserError: another process took --out
            except OSError as exc:
                shutil.rmtree(tmp, ignore_errors=True)
                raise UserError(f"cannot write --out {target}: {exc.strerror or exc}") from None
        typer.echo(format_table(result.report))
        typer.echo(written_listing(target, [target / p.name for p in written],
                                   time.perf_counter() - start))

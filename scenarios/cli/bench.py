"""``robotarena bench``: robot-steps per second of the full stack, the engine alone and a
per-robot Python loop, side by side (see :mod:`robotarena.scenarios.bench.suite`)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer

from robotarena.scenarios.cli.options import out_path
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.guard.safeio import check_file_target, output_path, write_file
from robotarena.scenarios.limits import MAX_ROBOTS


def parse_robots(text: str) -> list[int]:
    """``"1,10,100"`` -> [1, 10, 100]; UserError unless every entry is an integer from 1 to
    :data:`~robotarena.scenarios.limits.MAX_BENCH_ROBOTS`."""
    from robotarena.scenarios.limits import MAX_BENCH_ROBOTS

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
        if value > MAX_BENCH_ROBOTS:
            raise UserError(f"--robots {text!r}: {value:,} robots is too many; allowed: at "
                            f"most {MAX_BENCH_ROBOTS:,} (a scenario's limit)")
        counts.append(value)
    return counts


BENCH_MARK = "bench"
"""Every entry of a ``bench --json`` file has ``"robotarena": "bench"``: how a later
``--json`` knows it may replace the file."""
OWN_JSON_MAX_BYTES = 64 << 20


def is_own_bench_json(path: Path) -> bool:
    """Whether ``path`` is a regular file that ``bench --json`` wrote (every entry marked)."""
    from robotarena.scenarios.guard.readfile import read_own_json

    data = read_own_json(path, OWN_JSON_MAX_BYTES)
    return (isinstance(data, list) and bool(data)
            and all(isinstance(e, dict) and e.get("robotarena") == BENCH_MARK for e in data))


def check_json_out(path: Path) -> None:
    """``--json`` may name a new file or one ``bench --json`` wrote; else a UserError."""
    if check_file_target(path, "--json file") and not is_own_bench_json(path):
        raise UserError(f"--json {path} exists and is not a file robotarena bench wrote; it "
                        "replaces only its own: choose a new file or remove it first")


def write_bench_json(path: Path, entries: list[dict[str, Any]]) -> None:
    """Write ``entries`` to ``path``, each marked as bench's (:func:`check_json_out` again
    first: the benchmarks took a while)."""
    check_json_out(path)
    marked = [{"robotarena": BENCH_MARK, **entry} for entry in entries]
    write_file(path, json.dumps(marked, indent=2) + "\n", "--json file")


def parse_pairs(text: str | None) -> list[tuple[int, int]] | None:
    """``"1x1,4x64"`` -> [(1, 1), (4, 64)] (None stays None); UserError unless every entry
    is AGENTSxWORLDS with integers >= 1."""
    if text is None:
        return None
    pairs = []
    for part in text.split(","):
        agents, _, worlds = part.strip().partition("x")
        try:
            pair = (int(agents), int(worlds))
        except ValueError:
            pair = (0, 0)
        if min(pair) < 1:
            raise UserError(f"--env-pairs {text!r}: {part.strip()!r} is not AGENTSxWORLDS; "
                            "give pairs of integers >= 1 such as 1x1,4x1024")
        if pair[0] * pair[1] > MAX_ROBOTS:
            raise UserError(f"--env-pairs {text!r}: {part.strip()!r} makes "
                            f"{pair[0] * pair[1]:,} robots; at most {MAX_ROBOTS:,} agents x "
                            "worlds")
        pairs.append(pair)
    return pairs


def _bench_envs(pairs: list[tuple[int, int]] | None, seconds: float, repeats: int,
                say: Callable[[str], None]) -> list[dict[str, Any]]:
    """``--envs``: print the environments' tables; their rows as plain data."""
    from robotarena.scenarios.bench.envs import (
        PAIRS,
        envs_available,
        format_envs,
        run_env_bench,
    )

    if not envs_available():
        raise UserError("bench --envs needs gymnasium: pip install 'robotarena[rl]'")
    rows, layouts = run_env_bench(pairs or PAIRS, seconds=seconds, repeats=repeats, log=say)
    typer.echo(format_envs(rows, layouts, repeats))
    return [r.as_json() for r in rows] + [r.as_json() for r in layouts]


def _check_options(seconds: float, repeats: int, json_out: Path | None) -> Path | None:
    """UserError for a bad ``--seconds``, ``--repeats`` or ``--json`` (checked before the
    benchmarks, not after); the ``--json`` path made absolute, or None."""
    if not seconds > 0:
        raise UserError(f"--seconds must be > 0, got {seconds!r}")
    if repeats < 1:
        raise UserError(f"--repeats must be >= 1, got {repeats!r}")
    if json_out is not None and json_out.parent != Path() and not json_out.parent.is_dir():
        raise UserError(f"--json {json_out}: directory {json_out.parent} does not exist")
    if json_out is not None:
        json_out = output_path(json_out)
        check_json_out(json_out)  # before the benchmarks, not after
    return json_out


def _bench_counts(counts: list[int], seconds: float, repeats: int, render: bool,
                  stages: bool, lidar: bool, controllers: bool,
                  say: Callable[[str], None]) -> list[dict[str, Any]]:
    """The robot-count benchmarks (the stack, lidar, controllers): print their tables;
    one row per count as plain data."""
    from robotarena.scenarios.bench.lidar import format_lidar, run_lidar_bench
    from robotarena.scenarios.bench.stages import format_stages
    from robotarena.scenarios.bench.suite import format_table, run_bench

    rows = run_bench(counts, seconds, repeats, render, log=say, stages=stages)
    scans = run_lidar_bench(counts, seconds, repeats, log=say) if lidar else []
    laws = []
    if controllers:
        from robotarena.scenarios.bench.controllers import run_controller_bench

        laws = run_controller_bench(counts, seconds, repeats, log=say)
    typer.echo(format_table(rows, seconds, repeats))
    if stages:
        typer.echo(format_stages([(r.n, r.stages_us) for r in rows if r.stages_us]))
    if scans:
        typer.echo(format_lidar(scans, repeats))
    if laws:
        from robotarena.scenarios.bench.controllers import format_controllers

        typer.echo(format_controllers(laws, repeats))
    found = [r.as_json() for r in rows]
    for entry, scan in zip(found, scans, strict=False):
        entry["lidar"] = scan.as_json()
    for entry, law in zip(found, laws, strict=False):
        entry["controllers"] = law.as_json()
    return found


def _bench_tasks(counts: list[int], seconds: float, repeats: int, planner: bool, orca: bool,
                 say: Callable[[str], None]) -> list[dict[str, Any]]:
    """``--planner`` / ``--orca``: print their table; its rows as plain data."""
    from robotarena.scenarios.bench.tasks import DEFAULT_ROBOTS as TASK_ROBOTS
    from robotarena.scenarios.bench.tasks import format_tasks, run_task_bench

    plans, orcas = run_task_bench(counts or list(TASK_ROBOTS), seconds, repeats,
                                 planner, orca, log=say)
    typer.echo(format_tasks(plans, orcas, repeats))
    return [r.as_json() for r in plans] + [r.as_json() for r in orcas]


def register(app: typer.Typer) -> None:
    """Add the ``bench`` command to ``app``."""

    @app.command("bench")
    def bench(
        robots: Annotated[str | None, typer.Option(
            help="Robot counts to measure, comma separated (default: 1,10,100,1000,10000; "
                 "none with --commands).")] = None,
        seconds: Annotated[float, typer.Option(
            help="Wall time of each measurement, s (at least one step is run).")] = 0.4,
        repeats: Annotated[int, typer.Option(
            help="Measurements per figure; the table shows their median.")] = 5,
        json_out: Annotated[Path | None, typer.Option(
            "--json", parser=out_path, help="Also write the rows as JSON to this file.")] = None,
        render: Annotated[bool, typer.Option(
            help="Measure the renderer (N <= 1000).")] = True,
        stages: Annotated[bool, typer.Option(
            help="Also show where an arena step's time goes, stage by stage.")] = False,
        commands: Annotated[bool, typer.Option(
            "--commands", help="Time whole commands (list, validate, run, compare), each a "
                               "fresh process, median of --repeats.")] = False,
        lidar: Annotated[bool, typer.Option(
            help="Also time a lidar scan of every robot (32 and 64 rays).")] = True,
        controllers: Annotated[bool, typer.Option(
            "--controllers", help="Also compare the built-in controller with a trivial "
                                  "custom one and time the neighbour query.")] = False,
        planner: Annotated[bool, typer.Option(
            "--planner", help="Time the shortest-path planner for N robots in warehouse "
                              "(default N: 100,1000).")] = False,
        orca: Annotated[bool, typer.Option(
            "--orca", help="Time one control period of the ORCA controller for N robots "
                           "(default N: 100,1000).")] = False,
        envs: Annotated[bool, typer.Option("--envs", help="Time the learning environments "
                    "(env-steps/s, agent-steps/s); needs the rl extra.")] = False,
        env_pairs: Annotated[str | None, typer.Option(help="With --envs: the agents x "
                             "worlds pairs, e.g. 1x1,4x64.")] = None,
    ) -> None:
        """Measure arena, engine_only, seed_style (robot-steps/s), render (frames/s) and a
        lidar scan of every robot (ms); with --controllers, the built-in against a trivial
        custom controller and the neighbour query (us); with --commands, whole commands as
        a user runs them (s); with --planner and --orca, the planner and ORCA (ms)."""
        from robotarena.scenarios.bench.suite import DEFAULT_ROBOTS

        if robots is None:
            counts = [] if commands or planner or orca or envs else list(DEFAULT_ROBOTS)
        else:
            counts = parse_robots(robots)
        json_out = _check_options(seconds, repeats, json_out)

        def say(text: str) -> None:
            typer.echo(text, err=True)

        entries: list[dict[str, Any]] = []
        if counts:
            entries += _bench_counts(counts, seconds, repeats, render, stages, lidar,
                                     controllers, say)
        if planner or orca:
            entries += _bench_tasks(counts, seconds, repeats, planner, orca, say)
        if envs:
            entries += _bench_envs(parse_pairs(env_pairs), seconds, repeats, say)
        if commands:
            from robotarena.scenarios.bench.commands import format_commands, run_commands

            timed = run_commands(repeats, log=say)
            typer.echo(format_commands(timed, repeats))
            entries += [r.as_json() for r in timed]
        if json_out is not None:
            write_bench_json(json_out, entries)
            typer.echo(f"wrote {json_out}", err=True)

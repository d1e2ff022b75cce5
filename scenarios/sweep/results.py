"""The sweep's results table: one row per run, written as Parquet and CSV.

Columns, in order:

- ``run_id``; one column per ``--grid`` key (named by the key, e.g. ``defaults.mass``;
  list or mapping values are stored as JSON text); ``repeat`` (0-based) and ``seed``
  (integer columns hold decimal text when a value does not fit in 64 bits);
- ``status`` (completed, timed_out, stalled, ended, parked, diverged, interrupted, failed);
- ``robots``, ``robots_completed``;
- ``completion_time_mean`` (s, over the robots that completed), ``completion_time_max``
  (s, when the last robot completed; empty unless all completed);
- ``collisions``: contacts begun, summed over robots (a robot-robot contact counts for
  both robots);
- ``tracking_error_rms_mean`` (m, mean over robots of their RMS distance to the target);
- ``path_length_mean`` (m); ``sim_time`` (s simulated); ``wall_time`` (s of wall clock the
  simulation took; for a run that failed before simulating, the time until it failed);
- ``run_dir`` (the run directory relative to the sweep directory, ``runs/<run_id>``);
- ``message``: the error or reason for failed, diverged and interrupted runs.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from robotarena.scenarios.guard.safeio import atomic_target
from robotarena.scenarios.sweep.grid import RunSpec
from robotarena.scenarios.sweep.worker import RunOutcome
from robotarena.world.record.data_dictionary import FieldDoc, field_metadata, schema_metadata

METRIC_COLUMNS: tuple[tuple[str, Any], ...] = (
    ("robots", pa.int64()),
    ("robots_completed", pa.int64()),
    ("completion_time_mean", pa.float64()),
    ("completion_time_max", pa.float64()),
    ("collisions", pa.int64()),
    ("tracking_error_rms_mean", pa.float64()),
    ("path_length_mean", pa.float64()),
    ("sim_time", pa.float64()),
    ("wall_time", pa.float64()),
)
"""Per-run numbers and their Arrow types."""

RESULT_FIELDS: dict[str, FieldDoc] = {doc.name: doc for doc in (
    FieldDoc("run_id", "", "the run's id: its parameters, then a hash of them; the run "
             "directory is runs/<run_id>"),
    FieldDoc("repeat", "", "repeat number, 0-based (--repeat)"),
    FieldDoc("seed", "", "the run's seed: the scenario's seed + repeat"),
    FieldDoc("status", "", "completed, timed_out, stalled, ended, parked, diverged, "
             "interrupted or failed"),
    FieldDoc("robots", "", "number of robots"),
    FieldDoc("robots_completed", "", "robots that reached their last waypoint"),
    FieldDoc("completion_time_mean", "s", "mean completion time over the robots that "
             "completed"),
    FieldDoc("completion_time_max", "s", "when the last robot completed; empty unless all did"),
    FieldDoc("collisions", "", "contacts begun, summed over robots (a robot-robot contact "
             "counts for both robots)"),
    FieldDoc("tracking_error_rms_mean", "m", "mean over robots of the RMS distance from the "
             "robot to its tracked target point"),
    FieldDoc("path_length_mean", "m", "mean distance driven per robot"),
    FieldDoc("sim_time", "s", "simulated time of the run"),
    FieldDoc("wall_time", "s", "wall-clock time the simulation took (for a run that failed "
             "before simulating, the time until it failed)"),
    FieldDoc("run_dir", "", "the run directory, relative to the sweep directory"),
    FieldDoc("message", "", "the error or reason of a failed, diverged or interrupted run"),
)}
"""Meaning and unit of each fixed column of the results table (parameter columns aside)."""


def parameter_doc(key: str) -> FieldDoc:
    """The doc of a swept parameter's column (named by its --grid key)."""
    return FieldDoc(key, "", f"the swept scenario field {key} (--grid); its unit is that "
                    "field's (list and mapping values are JSON text)")


PLOTTED_METRICS = ("completion_time_mean", "completion_time_max", "collisions",
                   "tracking_error_rms_mean", "wall_time")
"""The metrics sweep.html plots against each swept parameter."""


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _finite(value: float | str | None) -> float | None:
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None


def metrics(summary: dict[str, Any] | None) -> dict[str, Any]:
    """The metric columns of one run from its ``summary.json`` (all None without one)."""
    row: dict[str, Any] = {name: None for name, _ in METRIC_COLUMNS}
    if not summary:
        return row
    robots = list(summary.get("robots", {}).values())
    run = summary.get("run", {})
    done = [r for r in robots if r.get("status") == "completed"]
    times = [t for t in (_finite(r.get("completion_time")) for r in done) if t is not None]
    errors = [e for e in (_finite(r.get("tracking_error_rms")) for r in robots) if e is not None]
    lengths = [v for v in (_finite(r.get("path_length")) for r in robots) if v is not None]
    row.update(
        robots=len(robots),
        robots_completed=len(done),
        completion_time_mean=_mean(times),
        completion_time_max=max(times) if robots and len(times) == len(robots) else None,
        collisions=sum(int(r.get("collisions", 0)) for r in robots),
        tracking_error_rms_mean=_mean(errors),
        path_length_mean=_mean(lengths),
        sim_time=_finite(run.get("sim_time")),
        wall_time=_finite(run.get("wall_time")),
    )
    return row


def build_rows(specs: Sequence[RunSpec], outcomes: dict[str, RunOutcome]) -> list[dict[str, Any]]:
    """One row per run that has an outcome, in the sweep's grid order."""
    rows = []
    for spec in specs:
        outcome = outcomes.get(spec.run_id)
        if outcome is None:
            continue
        row: dict[str, Any] = {"run_id": spec.run_id}
        row.update(spec.params)
        row.update(repeat=spec.repeat, seed=spec.seed, status=outcome.status)
        row.update(metrics(outcome.summary))
        if row["wall_time"] is None and outcome.summary is None:
            row["wall_time"] = outcome.task_time
        row.update(run_dir=f"runs/{spec.run_id}", message=outcome.message)
        rows.append(row)
    return rows


def _param_column(values: list[Any]) -> tuple[Any, list[Any]]:
    """The Arrow type of a parameter column and its values (non-scalars as JSON text)."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.bool_(), values
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return _int_column(values)
    if present and all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return pa.float64(), [None if v is None else float(v) for v in values]
    if all(isinstance(v, str) for v in present):
        return pa.string(), values
    return pa.string(), [None if v is None else json.dumps(v, sort_keys=True, default=str)
                         for v in values]


INT64_RANGE = (-(2**63), 2**63 - 1)


def _int_column(values: list[Any]) -> tuple[Any, list[Any]]:
    """int64, or decimal text when a value does not fit (a seed of 2**63, say)."""
    low, high = INT64_RANGE
    if all(v is None or low <= v <= high for v in values):
        return pa.int64(), values
    return pa.string(), [None if v is None else str(v) for v in values]


def to_table(rows: Sequence[dict[str, Any]], param_keys: Sequence[str]) -> pa.Table:
    """The rows as an Arrow table with the documented columns and types."""
    columns: dict[str, Any] = {}
    fields = []

    # Any: a pyarrow DataType (pyarrow ships no stubs) and the column's values
    def add(name: str, kind: Any, values: list[Any]) -> None:
        doc = RESULT_FIELDS.get(name) or parameter_doc(name)
        columns[name] = pa.array(values, type=kind)
        fields.append(pa.field(name, kind, metadata=field_metadata(doc)))

    add("run_id", pa.string(), [r["run_id"] for r in rows])
    for key in param_keys:
        if key == "seed":
            continue  # a swept seed is the seed column itself
        kind, values = _param_column([r[key] for r in rows])
        add(key, kind, values)
    add("repeat", pa.int64(), [r["repeat"] for r in rows])
    add("seed", *_int_column([r["seed"] for r in rows]))
    add("status", pa.string(), [r["status"] for r in rows])
    for name, kind in METRIC_COLUMNS:
        add(name, kind, [r[name] for r in rows])
    add("run_dir", pa.string(), [r["run_dir"] for r in rows])
    add("message", pa.string(), [r["message"] for r in rows])
    docs = {f.name: RESULT_FIELDS.get(f.name) or parameter_doc(f.name) for f in fields}
    what = "robotarena sweep results: one row per run"
    return pa.Table.from_pydict(columns, schema=pa.schema(fields,
                                metadata=schema_metadata(what, docs)))


def _csv_cell(value: object) -> Any:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return value


def write_tables(table: pa.Table, out_dir: Path) -> tuple[Path, Path]:
    """Write ``results.parquet`` and ``results.csv`` (empty cells for missing values)."""
    parquet = out_dir / "results.parquet"
    csv_path = out_dir / "results.csv"
    with atomic_target(parquet, "sweep table") as tmp:  # never half-written, never via a link
        pq.write_table(table, tmp)
    with atomic_target(csv_path, "sweep table") as tmp, tmp.open("w", newline="",
                                                                 encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(table.column_names)
        for row in table.to_pylist():
            writer.writerow([_csv_cell(v) for v in row.values()])
    return parquet, csv_path

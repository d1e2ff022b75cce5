"""The data dictionary: units and meanings in the files, in docs/DATA.md, and event times."""

from __future__ import annotations

import csv
import doctest
import json
import re
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import robotarena.world.record.data_dictionary as dictionary
from robotarena.scenarios.compare.table import COMPARISON_MEANINGS
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario
from robotarena.scenarios.sweep.results import RESULT_FIELDS, to_table
from robotarena.world.record.data_dictionary import (
    EVENT_FIELDS,
    EVENT_KINDS,
    SENSOR_FIELDS,
    SUMMARY_ROBOT_FIELDS,
    SUMMARY_RUN_FIELDS,
    TRAJECTORY_FIELDS,
    FieldDoc,
    format_time,
    time_decimals,
)
from robotarena.world.record.recorder import EVENT_COLUMNS, TRAJECTORY_COLUMNS

DATA_MD = Path(__file__).resolve().parents[1] / "docs" / "DATA.md"


@pytest.fixture(scope="module")
def pileup(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """pileup's first 2.7 s: contacts between robots begin at 2.232 s."""
    out = tmp_path_factory.mktemp("data") / "pileup"
    return run_scenario(load_scenario("pileup", ["duration=2.7"]), out).run_dir


def md_table(heading: str, after: str = "") -> dict[str, tuple[str, str]]:
    """{name: (unit, meaning)} of the first table under ``heading`` (and the line ``after``)."""
    text = DATA_MD.read_text(encoding="utf-8")
    start = text.index(f"\n{heading}\n")
    if after:
        start = text.index(f"\n{after}\n", start)
    rows: dict[str, tuple[str, str]] = {}
    for line in text[start:].splitlines()[1:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not line.startswith("|"):
            if rows:
                break
            continue
        if len(cells) == 3 and cells[0].startswith("`"):
            rows[cells[0].strip("`")] = (cells[1], cells[2])
    return rows


def as_rows(fields: dict[str, FieldDoc]) -> dict[str, tuple[str, str]]:
    return {name: (doc.unit, doc.description) for name, doc in fields.items()}


def test_every_trajectory_column_carries_its_unit_and_meaning(pileup: Path) -> None:
    schema = pq.read_schema(pileup / "trajectory.parquet")
    assert schema.names == list(TRAJECTORY_FIELDS) == ["t", "robot", *TRAJECTORY_COLUMNS[1:]]
    for field in schema:
        doc = TRAJECTORY_FIELDS[field.name]
        assert field.metadata[b"unit"].decode() == doc.unit
        assert field.metadata[b"description"].decode() == doc.description
        assert len(doc.description) > 10
    meta = schema.metadata
    assert json.loads(meta[b"units"]) == {n: d.unit for n, d in TRAJECTORY_FIELDS.items()}
    assert b"lower-left" in meta[b"frame"] and meta[b"documentation"] == b"docs/DATA.md"
    table = pq.read_table(pileup / "trajectory.parquet")  # the units survive a full read
    assert table.schema.field("torque").metadata[b"unit"] == b"N m"


def test_event_times_are_written_rounded_to_the_step(pileup: Path) -> None:
    with (pileup / "events.csv").open(encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == list(EVENT_COLUMNS) == list(EVENT_FIELDS)
    times = [row[0] for row in rows[1:]]
    assert len(times) > 10 and {row[1] for row in rows[1:]} <= set(EVENT_KINDS)
    for text in times:  # dt = 1 ms: at most 3 decimals, and exactly the step's time
        assert re.fullmatch(r"\d+\.\d{1,3}", text), text
        step = round(float(text) / 0.001)
        assert float(text) == float(f"{step * 0.001:.3f}")
    summary = json.loads((pileup / "summary.json").read_text())
    assert summary["run"]["sim_time"] == 2.7
    assert set(summary["run"]) == set(SUMMARY_RUN_FIELDS)
    for robot in summary["robots"].values():
        assert set(robot) == set(SUMMARY_ROBOT_FIELDS)


def test_time_decimals_and_format() -> None:
    assert [time_decimals(dt) for dt in (1e-3, 5e-4, 2.5e-4, 1e-5, 0.01, 1.0)] == \
        [3, 4, 5, 5, 2, 1]  # fmt: skip
    for dt in (1e-3, 2.5e-4, 1e-5, 0.02):
        d = time_decimals(dt)
        for step in (1, 7, 2558, 123457):
            t = step * dt
            assert round(float(format_time(t, d)) / dt) == step
            assert abs(float(format_time(t, d)) - t) < 1e-9 * max(1.0, t)
    assert format_time(2.5580000000000003, 3) == "2.558"
    with pytest.raises(ValueError, match="dt"):
        time_decimals(0.0)


def test_data_md_tables_match_the_dictionary() -> None:
    assert md_table("## trajectory.parquet") == as_rows(TRAJECTORY_FIELDS)
    assert md_table("## events.csv") == as_rows(EVENT_FIELDS)
    assert md_table("## sensors.parquet") == as_rows(SENSOR_FIELDS)
    assert md_table("## summary.json", "`run`:") == as_rows(SUMMARY_RUN_FIELDS)
    assert md_table("## summary.json", "`robots.<name>`:") == as_rows(SUMMARY_ROBOT_FIELDS)
    assert md_table("## Sweeps: results.parquet and results.csv") == as_rows(RESULT_FIELDS)
    text = DATA_MD.read_text(encoding="utf-8")
    for kind, meaning in EVENT_KINDS.items():
        assert f"| `{kind}` | {meaning} |" in text
    for comparison, meaning in COMPARISON_MEANINGS.items():
        assert f"| `{comparison}` | {meaning} |" in text


def test_results_table_carries_units() -> None:
    row = {"run_id": "m1-abc", "defaults.mass": 1.0, "repeat": 0, "seed": 0,
           "status": "completed", "run_dir": "runs/m1-abc", "message": ""}
    row.update({name: None for name in RESULT_FIELDS if name not in row})
    table = to_table([row], ["defaults.mass"])
    schema = table.schema
    assert set(schema.names) == set(RESULT_FIELDS) | {"defaults.mass"}
    assert schema.field("completion_time_mean").metadata[b"unit"] == b"s"
    assert b"defaults.mass" in schema.field("defaults.mass").metadata[b"description"]
    assert json.loads(schema.metadata[b"units"])["tracking_error_rms_mean"] == "m"


def test_data_md_script_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                             capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("pandas")
    text = DATA_MD.read_text(encoding="utf-8")
    match = re.search(r"```python\n(.*?)```", text, re.S)
    assert match is not None
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    exec(compile(match.group(1), "DATA.md", "exec"), namespace)  # noqa: S102 - our own docs
    out = capsys.readouterr().out.splitlines()
    summary = json.loads((tmp_path / "runs" / "pileup" / "summary.json").read_text())
    assert out[0] == "b'N'"
    assert out[1] == f"{summary['robots']['p0']['collisions']} contacts began for p0"
    assert summary["robots"]["p0"]["collisions"] > 0
    events = namespace["events"]
    assert not (events.robot == "p0").any()  # type: ignore[attr-defined]  # p0 is always other


def test_doctests() -> None:
    result = doctest.testmod(dictionary)
    assert result.failed == 0 and result.attempted > 0

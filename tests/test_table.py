"""The compare table as printed: a key to every column, names that read as names, files."""

from __future__ import annotations

from pathlib import Path

from robotarena.scenarios.compare.crosscheck import COMPARISONS
from robotarena.scenarios.compare.table import (
    COLUMNS,
    COMPARISON_MEANINGS,
    FILE_MEANINGS,
    format_table,
    written_listing,
)


def report(names: list[str]) -> dict[str, object]:
    metrics = {"max_position_error": 1e-4, "rms_position_error": 5e-5, "max_heading_error": 2e-4}
    results = [{"dt": 1e-3, "robot": name, "steps": 10, **{k: metrics for k in COMPARISONS}}
               for name in names]  # fmt: skip
    return {"scenario": "demo", "results": results,
            "convergence_order": {"analytic": 1.0, "engine": None}}


def test_every_column_is_explained_and_every_comparison_too() -> None:
    assert set(COMPARISON_MEANINGS) == set(COMPARISONS)
    text = format_table(report(["robot"]))
    lines = text.splitlines()
    assert lines[0] == "demo: 1 robot ('robot'); worst position error over the run, m, per dt:"
    for header, *_ in COLUMNS:
        assert any(line.startswith(f"  {header} ") for line in lines), header
    head = next(line for line in lines if line.lstrip().startswith("dt (s)"))
    assert head.split()[:4] == ["dt", "(s)", "robot", "name"]
    assert "1.000e-04" in text and "engine n/a" in text
    assert all(len(line) <= 100 for line in lines)


def test_long_names_widen_the_column_and_many_are_elided() -> None:
    names = [f"a_very_long_robot_name_{i}" for i in range(8)]
    text = format_table(report(names))
    assert "8 robots ('a_very_long_robot_name_0'," in text and ", ...)" in text
    row = next(line for line in text.splitlines() if "a_very_long_robot_name_7" in line)
    assert row.split()[1] == "a_very_long_robot_name_7"  # not cut short


def test_written_listing_says_what_each_file_holds(tmp_path: Path) -> None:
    files = [tmp_path / name for name in FILE_MEANINGS]
    lines = written_listing(tmp_path, files, 1.25).splitlines()
    assert lines[0] == f"wrote {tmp_path} in 1.2 s:"
    assert [line.split()[0] for line in lines[1:]] == list(FILE_MEANINGS)
    assert lines[-1].endswith(FILE_MEANINGS["report.html"])

"""Every field of the format, set to hostile values (NaN, inf, -1, 0, -0.0, 1e308, 5e-324,
2**63, "1.0", "yes", null, [], {}, unicode, ...) on a scenario that sets every field:
``robotarena validate`` exits 0 or 2 for each, never with a traceback, a hang or an
allocation of more than 1 GB (the loop runs in a child process with that address space)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from fuzz_support import FULL, HOSTILE, PER_PATH_IN_CI, cases, paths, schema_fields

from robotarena.scenarios.format_doc import scenario_json_schema
from robotarena.scenarios.loader import load_scenario

SUPPORT = Path(__file__).with_name("fuzz_support.py")
LIMIT_MB = 1024


def test_the_fuzzed_scenario_is_valid_and_sets_every_field_of_the_schema() -> None:
    load_scenario(FULL)
    written = {path.rpartition(".")[2].partition("[")[0] for path in paths(FULL)}
    assert schema_fields(scenario_json_schema()) - written == set()


def test_every_path_meets_values_and_every_value_meets_paths() -> None:
    todo = cases(all_values=False)
    assert len({p for p, _ in todo}) == len(list(paths(FULL)))
    assert {v for _, v in todo} == set(HOSTILE)
    assert len(todo) == PER_PATH_IN_CI * len(list(paths(FULL)))


@pytest.mark.skipif(sys.platform != "linux", reason="the address-space limit is Linux's")
def test_hostile_values_in_every_field_exit_0_or_2(tmp_path: Path) -> None:
    out = tmp_path / "fuzz.json"
    done = subprocess.run([sys.executable, str(SUPPORT), str(out), "ci", str(LIMIT_MB)],
                          capture_output=True, text=True, timeout=1200, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(out.read_text())
    assert result["bad"] == []
    assert sum(result["codes"].values()) == result["cases"]
    assert result["codes"]["validate 2"] > result["cases"] // 2  # most are refused

"""Every built-in on both models records the same numbers as before (stored digests).

``tests/golden/trajectories.json`` was written by ``tests/golden/record_digests.py`` from the
code before the layout change; refactors, new outputs and new metadata must leave every
recorded number and event where it was. A deliberate change of the numbers rewrites the file
with that script, in the same commit, with the reason in the message.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from trajectory_digest import data_digest, events_digest

from robotarena.scenarios import load_scenario, run_scenario

GOLDEN = json.loads((Path(__file__).parent / "golden" / "trajectories.json").read_text())
DURATIONS = {"swarm": 2.0, "warehouse_lidar": 5.0}  # as in tests/golden/record_digests.py


def test_every_builtin_has_a_stored_digest() -> None:
    from robotarena.scenarios import builtin_names

    assert sorted(GOLDEN) == builtin_names()


@pytest.mark.parametrize("model", ["engine", "analytic"])
@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_builtin_numbers_are_unchanged(name: str, model: str, tmp_path: Path) -> None:
    overrides = [f"duration={DURATIONS[name]!r}"] if name in DURATIONS else []
    scenario = load_scenario(name, overrides)
    result = run_scenario(scenario, tmp_path / "run", model=model)
    assert data_digest(result.run_dir) == GOLDEN[name][model]["data"]
    assert events_digest(result.run_dir, scenario.dt) == GOLDEN[name][model]["events"]

"""Every built-in on both models records the same numbers as before (stored digests).

The digests are stored per kind of machine (``trajectory_digest.machine_kind``): numpy's
float64 arctan2, sin and cos round their last bit differently with Intel's SVML (x86-64 CPUs
with AVX512_SKX) than with the C library, and a pile-up carries that bit into every later
number. ``tests/golden/trajectories-linux-x86_64-simd.json`` was written on an Intel Xeon VM
by ``tests/golden/record_digests.py`` from the code before the layout change (later
built-ins added from the code of their commit); ``trajectories-linux-x86_64-libm.json`` on
an AMD EPYC VM (AVX2, no AVX512; glibc 2.36) from the code at c29840e, the last commit that
recorded digests; that code and the code of the day (d9f8aaf) gave the same digests there,
every one. On a kind of machine with no stored file the comparison skips, saying why. Refactors,
new outputs and new metadata must leave every recorded number and event where it was. A
deliberate change of the numbers rewrites the files with that script, in the same commit,
with the reason in the message.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from trajectory_digest import data_digest, events_digest, golden_path, machine_kind

from robotarena.scenarios import load_scenario, run_scenario

KIND = machine_kind()
STORED = {path.name: json.loads(path.read_text())
          for path in sorted((Path(__file__).parent / "golden").glob("trajectories-*.json"))}
GOLDEN = STORED.get(golden_path(KIND).name, {})
"""This machine's digests (none for a kind without a stored file: those tests skip)."""
DURATIONS = {"swarm": 2.0, "warehouse_lidar": 5.0, "maze": 6.0, "orca_circle": 6.0}
"""As in tests/golden/record_digests.py."""
RECORDED_LATER = {"linux-x86_64-simd.json": {"maze", "orca_circle", "rendezvous"}}
"""Built-ins added after a kind's file was recorded, on a machine of another kind: recorded
only where they were added (``record_digests.py --only``), so their comparison skips on the
kinds named here until a machine of that kind records them."""


def test_every_builtin_has_a_stored_digest_on_every_kind_of_machine() -> None:
    from robotarena.scenarios import builtin_names

    assert sorted(STORED) == ["trajectories-linux-x86_64-libm.json",
                              "trajectories-linux-x86_64-simd.json"]
    for file, digests in STORED.items():
        later = RECORDED_LATER.get(file.removeprefix("trajectories-"), set())
        assert sorted(set(digests) | later) == builtin_names()
        assert not later & set(digests), "recorded now: drop them from RECORDED_LATER"
        assert all(sorted(models) == ["analytic", "engine"] for models in digests.values())


@pytest.mark.parametrize("model", ["engine", "analytic"])
@pytest.mark.parametrize("name", sorted(set().union(*STORED.values())))
def test_builtin_numbers_are_unchanged(name: str, model: str, tmp_path: Path) -> None:
    if not GOLDEN:
        pytest.skip(f"no digests stored for {KIND} machines (tests/golden/record_digests.py "
                    "records them, from the code before a change)")
    if name not in GOLDEN:
        pytest.skip(f"{name} was added on another kind of machine; none of {KIND} has "
                    "recorded it yet (record_digests.py --only)")
    overrides = [f"duration={DURATIONS[name]!r}"] if name in DURATIONS else []
    scenario = load_scenario(name, overrides)
    result = run_scenario(scenario, tmp_path / "run", model=model)
    assert data_digest(result.run_dir) == GOLDEN[name][model]["data"]
    assert events_digest(result.run_dir, scenario.dt) == GOLDEN[name][model]["events"]


@pytest.mark.parametrize("bent", ["arctan2", "sin", "cos"])
def test_machine_kind_tells_numpys_own_rounding_from_the_c_librarys(
        bent: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """numpy's functions replaced by the C library's (via math) read as libm; any one of
    them a bit off in one result of a thousand reads as simd."""
    import math

    import numpy as np
    import trajectory_digest

    def exact(fn):  # type: ignore[no-untyped-def]
        return lambda *args: np.array(list(map(fn, *(a.tolist() for a in args))))

    for name, fn in (("arctan2", math.atan2), ("sin", math.sin), ("cos", math.cos)):
        monkeypatch.setattr(np, name, exact(fn))
    assert trajectory_digest.machine_kind().endswith("-libm")
    libm = getattr(np, bent)

    def off(*args: np.ndarray) -> np.ndarray:
        out = libm(*args)
        out[::1000] = np.nextafter(out[::1000], np.inf)
        return out

    monkeypatch.setattr(np, bent, off)
    assert trajectory_digest.machine_kind().endswith("-simd")

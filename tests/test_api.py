"""The public Python API of ``robotarena.scenarios``: the names a script uses, end to end."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import robotarena.scenarios as ra
from robotarena.scenarios import ScenarioError


def test_every_public_name_resolves_and_says_its_units() -> None:
    for name in ra.__all__:
        value = getattr(ra, name)
        assert value.__doc__, name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        ra.nope  # noqa: B018


def test_importing_the_package_loads_nothing_heavy() -> None:
    code = ("import sys, robotarena.scenarios.loader; "
            "print(sorted(m for m in ('pygame', 'matplotlib', 'pyarrow', "
            "'robotarena.scenarios.api') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_with_overrides_acts_on_the_source_like_set() -> None:
    base = ra.load_scenario("swap_circle")
    changed = ra.with_overrides(base, {"defaults.mass": 2.5, "robots[0].count": 4})
    assert changed == ra.load_scenario("swap_circle", ["defaults.mass=2.5", "robots[0].count=4"])
    assert [r.mass for r in changed.robots_resolved()] == [2.5] * 4
    assert len(base.robots_resolved()) == 8  # the original is untouched
    with pytest.raises(ScenarioError, match="did you mean 'mass'"):
        ra.with_overrides(base, {"defaults.mas": 2})
    with pytest.raises(ScenarioError, match=r"defaults\.mass: .* \(from the override "
                                            r"defaults\.mass=-1\.0\)$"):
        ra.with_overrides(base, {"defaults.mass": -1.0})


def test_load_from_a_mapping_does_not_keep_the_callers_dict() -> None:
    data = {"name": "one", "arena": {"size": [2.0, 2.0]},
            "robots": [{"name": "r", "start": [1.0, 1.0, 0.0], "path": [[1.5, 1.0]]}]}
    scenario = ra.load_scenario(data, {"duration": 1.0})
    data["arena"]["size"] = [9.0, 9.0]  # type: ignore[index]
    again = ra.with_overrides(scenario, {"seed": 3})
    assert again.arena.size == (2.0, 2.0) and again.duration == 1.0 and again.seed == 3


@pytest.fixture(scope="module")
def crossing_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    scenario = ra.load_scenario("crossing", {"duration": 1.0, "render.fps": 5.0})
    return ra.run_scenario(scenario, tmp_path_factory.mktemp("api") / "run").run_dir


def test_read_run_gives_dense_arrays(crossing_run: Path) -> None:
    run = ra.read_run(crossing_run)
    traj = run.trajectory()
    n = len(run.robot_names)
    assert traj["t"][0] == 0.0 and traj["t"][-1] == pytest.approx(1.0)
    assert traj["x"].shape == (traj["t"].size, n) == traj["force"].shape
    pytest.importorskip("pandas")
    frame = run.dataframe()
    assert len(frame) == traj["t"].size * n
    assert np.array_equal(frame["x"].to_numpy(), traj["x"].ravel())


def test_dataframe_without_pandas_says_what_to_install(crossing_run: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now fails
    with pytest.raises(ra.UserError, match="needs pandas"):
        ra.read_run(crossing_run).dataframe()


def test_render_frame_is_the_frame_render_run_writes(crossing_run: Path, tmp_path: Path) -> None:
    written = ra.render_run(crossing_run, fmt="png", out_dir=tmp_path)
    assert len(written) == 5  # 1 s at 5 fps
    run = ra.read_run(crossing_run)
    t_last = float(run.frame_times(5.0)[-1])
    image = ra.render_frame(run, t=t_last)
    assert np.array_equal(image, np.asarray(Image.open(written[-1]).convert("RGB")))
    # size is a bound: the square arena's frame is the largest square inside it
    assert ra.render_frame(crossing_run, size=(120, 90)).shape == (90, 90, 3)


def test_simulation_steps_by_hand() -> None:
    sim = ra.Simulation(ra.load_scenario("seed_trajectory"))
    start = sim.pose.copy()
    for _ in range(100):
        sim.step()
    assert sim.t == pytest.approx(0.1) and sim.pose.shape == (1, 3)
    assert sim.pose[0, 0] > start[0, 0]  # drives toward its target, +x

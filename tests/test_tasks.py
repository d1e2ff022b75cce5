"""Tasks: path | goal | free, success functions, a controller's done, stall rules, end."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest

from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario
from robotarena.scenarios.suspicious import warning_lines

Writer = Callable[..., Path]
CONSENSUS = "robotarena.control.examples:Consensus"
GATHERED = "robotarena.control.examples:gathered"
WALL = {"size": [6.0, 4.0], "obstacles": [{"type": "box", "center": [3.0, 2.0],
                                           "size": [0.4, 2.4]}]}


def base(**more: Any) -> dict[str, Any]:
    return {"name": "t", "duration": 3.0, "arena": {"size": [4.0, 4.0]}, **more}


def error(data: dict[str, Any]) -> str:
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    return str(info.value)


def run(data: dict[str, Any], tmp_path: Path, name: str = "run") -> dict[str, Any]:
    return run_scenario(load_scenario(data), tmp_path / name).summary


def statuses(summary: dict[str, Any]) -> dict[str, str]:
    return {name: r["status"] for name, r in summary["robots"].items()}


def rendezvous(**task: Any) -> dict[str, Any]:
    return base(duration=20.0, arena={"size": [6.0, 6.0]}, defaults={
        "task": {"kind": "free", **task}, "control": {"mode": "custom", "controller": CONSENSUS}},
        robots=[{"group": "g", "count": 5, "layout": {"type": "circle", "center": [3.0, 3.0],
                                                       "radius": 2.0}}])


def test_free_robots_end_at_the_duration_never_completed_nor_stalled(tmp_path: Path) -> None:
    data = base(duration=4.0, defaults={"task": {"kind": "free"}, "control": {
        "mode": "custom", "controller": "robotarena.control.examples:ConstantSpeed",
        "params": {"v": 0.0}}}, robots=[{"name": "a", "start": [1.0, 1.0, 0.0]}])
    summary = run(data, tmp_path)  # a robot that never moves: no stall rule for free ones
    assert statuses(summary) == {"a": "ended"} and summary["run"]["status"] == "ended"
    assert summary["run"]["sim_time"] == 4.0
    assert summary["robots"]["a"]["completion_time"] is None


def test_a_success_function_completes_the_rendezvous(tmp_path: Path) -> None:
    summary = run(rendezvous(success=GATHERED), tmp_path)
    assert summary["run"]["status"] == "completed"
    times = {r["completion_time"] for r in summary["robots"].values()}
    assert len(times) == 1 and 0.0 < times.pop() < summary["run"]["sim_time"] + 1e-9 < 20.0
    rows = pq.read_table(tmp_path / "run" / "trajectory.parquet").to_pandas()
    last = rows[rows.t == rows.t.max()]
    spread = np.hypot(last.x - last.x.mean(), last.y - last.y.mean()).max()
    assert spread <= 1.0 * 2 * 0.15 * np.sqrt(5)  # gathered's own bound, met in the data
    events = (tmp_path / "run" / "events.csv").read_text().splitlines()
    assert sum(",completed," in line for line in events) == 5
    without = run(rendezvous(), tmp_path, "without")  # no success rule: never completed
    assert set(statuses(without).values()) == {"ended"}


def test_success_runs_are_byte_identical(tmp_path: Path) -> None:
    for name in ("a", "b"):
        run(rendezvous(success=GATHERED), tmp_path, name)
    for file in ("trajectory.parquet", "events.csv"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes()


CONTROLLERS = '''
import numpy as np
from helper import SPEED
from robotarena.control.contract import BaseController, SpeedTargets


class Until(BaseController):
    def compute(self, obs):
        return SpeedTargets(np.full(obs.n, SPEED), np.zeros(obs.n),
                            done=np.full(obs.n, obs.t >= 0.5))


class BadDone(BaseController):
    def compute(self, obs):
        return SpeedTargets(np.zeros(obs.n), np.zeros(obs.n), done=np.ones(obs.n))


class BadReset(BaseController):
    def reset(self, names, specs, dt, rng, arena):
        raise RuntimeError("no map of " + str(arena.size))

    def compute(self, obs):
        return SpeedTargets(np.zeros(obs.n), np.zeros(obs.n))


def raises(obs):
    raise KeyError("oops")


def two_per_robot(obs):
    return np.ones((obs.n, 2), dtype=bool)
'''


@pytest.fixture
def user_files(tmp_path: Path) -> Path:
    (tmp_path / "helper.py").write_text("SPEED = 0.2\n", encoding="utf-8")
    (tmp_path / "mine.py").write_text(CONTROLLERS, encoding="utf-8")
    return tmp_path


def custom(controller: str, **task: Any) -> dict[str, Any]:
    return base(defaults={"task": {"kind": "free", **task},
                          "control": {"mode": "custom", "controller": controller}},
                robots=[{"name": "a", "start": [1.0, 1.0, 0.0]}])


def test_a_controllers_done_completes_its_robots(user_files: Path, write_scenario: Writer
                                                 ) -> None:
    path = write_scenario(custom("mine.py:Until"))  # mine.py imports helper.py beside it
    summary = run_scenario(load_scenario(path), user_files / "run").summary
    assert statuses(summary) == {"a": "completed"}
    assert summary["robots"]["a"]["completion_time"] == 0.5


@pytest.mark.parametrize(("spec", "where", "words"), [
    ("mine.py:BadDone", "controller", "float64 of shape (1,)"),
    ("mine.py:Until|mine.py:raises", "success function", "raised KeyError"),
    ("mine.py:Until|mine.py:two_per_robot", "success function", "shape (1, 2)"),
])
def test_a_failing_success_or_done_fails_the_run_naming_it(
        user_files: Path, write_scenario: Writer, spec: str, where: str, words: str) -> None:
    controller, _, success = spec.partition("|")
    task = {"success": success} if success else {}
    path = write_scenario(custom(controller, **task))
    result = run_scenario(load_scenario(path), user_files / "run")
    assert result.status == "failed" and where in result.message and words in result.message
    assert (success or controller).split(":")[1] in result.message
    assert (user_files / "run" / "trajectory.parquet").exists()  # the data is kept


def test_validate_resets_each_custom_controller(user_files: Path, write_scenario: Writer,
                                                monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    path = write_scenario(custom("mine.py:BadReset"))
    code, _, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2 and "BadReset" in err
    assert "RuntimeError in reset(): no map of (4.0, 4.0)" in err
    code, out, _ = run_cli(["validate", str(write_scenario(custom("mine.py:Until")))],
                           monkeypatch, capsys)
    assert code == 0 and out.startswith("ok:")


@pytest.mark.parametrize(("task", "field", "words"), [
    ({"kind": "walk"}, "robots[0].task.kind", "path, goal, free"),
    ({"kind": "goal"}, "robots[0].task.goal", "none is given for robot 'a'"),
    ({"kind": "goal", "goal": [3.0, 3.0]}, "robots[0].path", "does not end at its goal"),
    ({"kind": "path", "goal": [3.0, 3.0]}, "robots[0].task.goal", "only for task kind: goal"),
    ({"kind": "free"}, "robots[0].path", "kind: free has no path (robot 'a')"),
    ({"success": "nowhere_module_xyz:f"}, "robots[0].task.success", "cannot import module"),
    ({"success": "robotarena.control.examples:nothing"}, "robots[0].task.success",
     "has no 'nothing'"),
    ({"success": "not a spec"}, "robots[0].task.success", "package.module:function"),
])
def test_bad_task_input_names_the_field(task: dict[str, Any], field: str, words: str) -> None:
    message = error(base(robots=[{"name": "a", "start": [1.0, 1.0, 0.0], "path": [[2.0, 1.0]],
                                  "task": task}]))
    assert field in message and words in message


def test_parked_robots_hold_and_a_scenario_of_only_parked_robots_is_refused(
        tmp_path: Path) -> None:
    data = base(duration=10.0, robots=[{"name": "p", "start": [1.0, 1.0, 0.0]},
                        {"name": "m", "start": [3.0, 3.0, 0.0], "path": [[3.5, 3.0]]}])
    summary = run(data, tmp_path)
    assert statuses(summary) == {"p": "parked", "m": "completed"}
    assert summary["run"]["status"] == "completed"
    assert summary["robots"]["p"]["completion_time"] is None
    assert summary["robots"]["p"]["path_length"] < 1e-6
    del data["robots"][1]
    assert "robots: no robot has anything to do" in error(data)


def test_goal_behind_a_wall_is_planned_written_and_reached(tmp_path: Path) -> None:
    data = base(duration=20.0, arena=WALL, defaults={"control": {
        "mode": "custom", "controller": "robotarena.control.examples:PurePursuit",
        "params": {"lookahead": 0.3}}},
        robots=[{"name": "r", "start": [1.0, 2.0, 0.0],
                 "task": {"kind": "goal", "goal": [5.0, 2.0]}}])
    scenario = load_scenario(data)
    (robot,) = scenario.robots_resolved()
    assert robot.path[-1] == (5.0, 2.0) and len(robot.path) > 1
    assert all(abs(y - 2.0) > 1.2 + 0.15 for x, y in robot.path if 2.8 < x < 3.2)
    summary = run_scenario(scenario, tmp_path / "a").summary
    assert statuses(summary) == {"r": "completed"}
    assert summary["robots"]["r"]["collisions"] == 0
    again = load_scenario(tmp_path / "a" / "scenario.yaml")  # the planned path, kept
    assert again.robots_resolved()[0].path == robot.path
    run_scenario(again, tmp_path / "b")
    assert ((tmp_path / "a" / "trajectory.parquet").read_bytes()
            == (tmp_path / "b" / "trajectory.parquet").read_bytes())
    data["robots"][0]["task"]["plan"] = "none"  # straight: the controller's business
    assert load_scenario(data).robots_resolved()[0].path == [(5.0, 2.0)]


@pytest.mark.parametrize(("goal", "plan", "words"), [
    ([3.0, 2.0], "shortest", "inside an obstacle"), ([5.95, 2.0], "shortest", "outside the arena"),
    ([3.0, 2.0], "none", "overlaps arena.obstacles[0]"), ([5.95, 2.0], "none", "outside the"),
])
def test_a_goal_that_cannot_be_reached_is_refused_naming_robot_and_goal(
        goal: list[float], plan: str, words: str) -> None:
    message = error(base(arena=WALL, robots=[{"name": "r", "start": [1.0, 2.0, 0.0],
                                              "task": {"kind": "goal", "goal": goal,
                                                       "plan": plan}}]))
    assert "robots[0].task.goal" in message and "'r'" in message and words in message


def test_stall_rules_per_task(tmp_path: Path) -> None:
    blocked = {"name": "b", "start": [1.0, 2.0, 0.0], "path": [[5.0, 2.0]]}
    data = base(duration=6.0, arena=WALL, robots=[blocked])
    assert statuses(run(data, tmp_path, "default")) == {"b": "stalled"}
    blocked["task"] = {"stall": None}
    assert statuses(run(data, tmp_path, "off")) == {"b": "timed_out"}
    blocked["task"] = {"stall": {"timeout": 0.5}}
    early = run(data, tmp_path, "early")
    assert statuses(early) == {"b": "stalled"} and early["run"]["sim_time"] < 4.0


def test_end_duration_runs_on_after_every_robot_is_done(tmp_path: Path) -> None:
    data = base(duration=10.0, end="duration",
                robots=[{"name": "m", "start": [1.0, 1.0, 0.0], "path": [[1.5, 1.0]]}])
    summary = run(data, tmp_path)
    assert summary["run"]["sim_time"] == 10.0 and statuses(summary) == {"m": "completed"}
    data["end"] = "all_done"
    early = run(data, tmp_path, "early")
    assert early["run"]["sim_time"] < 10.0
    assert early["robots"]["m"]["completion_time"] == summary["robots"]["m"]["completion_time"]


def test_warnings_name_segments_through_obstacles_and_skip_free_robots() -> None:
    data = base(arena=WALL, robots=[{"name": "r", "start": [1.0, 2.0, 0.0],
                                     "path": [[2.0, 2.0], [5.0, 2.0]]}])
    (line,) = warning_lines(load_scenario(data))
    assert "robots[0].path[1]" in line and "segment 1" in line
    assert "arena.obstacles[0] (box)" in line and "kind: goal" in line
    free = base(robots=[  # a free robot is not parked: nothing ends where it started
        {"name": "f", "start": [3.0, 3.0, 0.0], "task": {"kind": "free"},
         "control": {"mode": "custom", "controller": CONSENSUS}},
        {"name": "m", "start": [1.0, 1.0, 0.0], "path": [[3.1, 3.0]]}])
    assert warning_lines(load_scenario(free)) == []
    del free["robots"][0]["task"]
    assert "share a resting place" in warning_lines(load_scenario(free))[0]


def test_the_summary_says_each_status(tmp_path: Path) -> None:
    summary = run(base(robots=[{"name": "m", "start": [1.0, 1.0, 0.0], "path": [[1.2, 1.0]]}]),
                  tmp_path)
    text = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert text["robots"] == summary["robots"]


def test_a_groups_goals_become_planned_goal_tasks_deterministically() -> None:
    data = base(duration=20.0, arena=WALL, defaults={"task": {"kind": "goal"}}, robots=[
        {"group": "g", "count": 3, "layout": {"type": "grid", "region": [[0.5, 0.5],
                                                                          [1.5, 3.5]]},
         "goals": {"type": "mirror", "axis": "x"}}])
    scenario = load_scenario(data)
    robots = scenario.robots_resolved()
    for robot in robots:  # each member's own goal, planned round the wall
        assert robot.task.goal == (6.0 - robot.start[0], robot.start[1])
        assert robot.path[-1] == robot.task.goal and len(robot.path) > 1
    assert load_scenario(data).to_yaml() == scenario.to_yaml()  # the same plan, bit for bit
    again = load_scenario(scenario.resolved_dict())
    assert [r.path for r in again.robots_resolved()] == [r.path for r in robots]
    data["defaults"]["task"]["goal"] = [5.0, 2.0]
    assert "give one" in error(data) and "robots[0].goals" in error(data)
    del data["defaults"]["task"]["goal"]
    data["robots"] = [{"name": f"r{i}", "start": [1.0, 0.5 + i, 0.0], "path": [[2.0, 0.5 + i]]}
                      for i in range(3)]
    (line,) = error(data).splitlines()  # one field given to three robots: said once
    assert line.startswith("<scenario>: defaults.task.goal: task kind: goal needs a goal")
    assert "3 robots ('r0', 'r1', 'r2')" in line and "a path is waypoints to follow" in line


def test_a_goal_walled_in_is_unreachable() -> None:
    pen = [{"type": "box", "center": c, "size": s} for c, s in (
        ([3.0, 3.0], [1.4, 0.2]), ([3.0, 1.8], [1.4, 0.2]), ([2.4, 2.4], [0.2, 1.4]),
        ([3.6, 2.4], [0.2, 1.4]))]
    message = error(base(arena={"size": [6.0, 5.0], "obstacles": pen}, robots=[
        {"name": "r", "start": [1.0, 1.0, 0.0], "task": {"kind": "goal", "goal": [3.0, 2.4]}}]))
    assert "robots[0].task.goal" in message and "unreachable" in message and "'r'" in message

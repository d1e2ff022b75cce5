"""The report's reason for each robot's status, from a hand-built run."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from render_support import make_run_dir

from robotarena.scenarios.report.status import robot_reasons
from robotarena.scenarios.run.recording import RunRecording


def stuck_pair(path: Path, run: dict[str, object] | None = None) -> RunRecording:
    """a drives from x = 0.5 towards (3, 1) and stops at x = 1.7 against b, parked at
    x = 2 on a's way; c parks on its own goal; 1 s at 100 Hz, a stalls at 0.6 s."""
    t = np.round(np.arange(0.0, 1.005, 0.01), 9)
    a_x = np.minimum(0.5 + 3.0 * t, 1.7)
    x = np.column_stack((a_x, np.full_like(t, 2.0), np.full_like(t, 3.5)))
    y = np.column_stack((np.full_like(t, 1.0), np.full_like(t, 1.0), np.full_like(t, 3.0)))
    robots = [
        {"name": "a", "color": "#d62728", "radius": 0.15, "start": [0.5, 1.0, 0.0],
         "path": [[1.0, 1.0], [3.0, 1.0]],
         "control": {"stall_timeout": 0.2, "progress_distance": 0.02}},
        {"name": "b", "color": "#1f77b4", "radius": 0.15, "start": [2.0, 1.0, 0.0],
         "path": [[2.0, 3.0]]},
        {"name": "c", "color": "#2ca02c", "radius": 0.15, "start": [3.5, 3.0, 0.0],
         "path": [[3.5, 3.2]]},
    ]  # fmt: skip
    events = [(0.17, "waypoint_reached", "a", "", 0.0), (0.4, "contact_begin", "b", "a", 0.3),
              (0.6, "stalled", "a", "", 0.0)]  # fmt: skip
    run_dir = make_run_dir(path, t=t, x=x, y=y, theta=np.zeros_like(x), robots=robots,
                           events=events)  # fmt: skip
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["robots"]["a"]["status"] = "stalled"
    summary["robots"]["b"]["status"] = "timed_out"
    summary["robots"]["c"]["status"] = "timed_out"
    summary["run"].update(run or {"status": "stalled"})
    (run_dir / "summary.json").write_text(json.dumps(summary))
    return RunRecording(run_dir, verify=False)  # edited after the run


def test_a_stall_says_where_which_rule_and_what_was_in_the_way(tmp_path: Path) -> None:
    reasons = robot_reasons(stuck_pair(tmp_path / "run"))
    assert reasons["a"] == ("stalled at t = 0.6 s, 1.30 m short of waypoint 2 of 2 (3, 1): it "
                            "got less than 0.02 m closer in 0.2 s; touching b")
    assert reasons["b"] == ("still driving when the run ended at t = 1 s (the duration); 0 of 1 "
                            "waypoints reached, 2.00 m from waypoint 1 (2, 3)")


def test_a_stall_next_to_nobody_and_an_interrupted_run(tmp_path: Path) -> None:
    rec = stuck_pair(tmp_path / "run", {"status": "interrupted", "message": "stopped by SIGINT"})
    summary = json.loads((rec.run_dir / "summary.json").read_text())
    summary["robots"]["c"]["status"] = "interrupted"  # under way when the run was cut short
    (rec.run_dir / "summary.json").write_text(json.dumps(summary))
    events = (rec.run_dir / "events.csv").read_text().replace("0.4,contact_begin,b,a,0.3\n", "")
    (rec.run_dir / "events.csv").write_text(events)
    reasons = robot_reasons(RunRecording(rec.run_dir, verify=False))
    assert reasons["a"].endswith("0.2 s; nearest robot b, centres 0.30 m apart")
    assert reasons["c"].startswith("the run was interrupted at t = 1 s (stopped by SIGINT); 0 of 1")


def test_a_robot_on_the_stalled_robots_waypoint_is_named(tmp_path: Path) -> None:
    rec = stuck_pair(tmp_path / "run")
    robots = json.loads(json.dumps(rec.scenario["robots"]))
    robots[0]["path"] = [[1.0, 1.0], [2.0, 1.0]]  # b is parked on a's last waypoint
    import yaml

    scenario = dict(rec.scenario, robots=robots)
    (rec.run_dir / "scenario.yaml").write_text(yaml.safe_dump(scenario, sort_keys=False))
    reason = robot_reasons(RunRecording(rec.run_dir, verify=False))["a"]
    assert "0.30 m short of waypoint 2 of 2 (2, 1)" in reason
    assert reason.endswith("touching b; b stands on that waypoint (two robots cannot share a goal)")


def test_a_time_out_names_the_robot_on_its_waypoint(tmp_path: Path) -> None:
    rec = stuck_pair(tmp_path / "run", {"status": "timed_out"})
    robots = json.loads(json.dumps(rec.scenario["robots"]))
    robots[0]["path"] = [[1.0, 1.0], [2.0, 1.0]]  # b is parked on a's last waypoint
    import yaml

    (rec.run_dir / "scenario.yaml").write_text(
        yaml.safe_dump(dict(rec.scenario, robots=robots), sort_keys=False))
    summary = json.loads((rec.run_dir / "summary.json").read_text())
    summary["robots"]["a"]["status"] = "timed_out"
    (rec.run_dir / "summary.json").write_text(json.dumps(summary))
    reasons = robot_reasons(RunRecording(rec.run_dir, verify=False))
    assert reasons["a"] == ("still driving when the run ended at t = 1 s (the duration); 1 of 2 "
                            "waypoints reached, 0.30 m from waypoint 2 (2, 1); b stands on that "
                            "waypoint (two robots cannot share a goal)")
    assert "stands on" not in reasons["c"]  # c's own goal is clear

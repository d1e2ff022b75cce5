"""docs/TASKS.md, run as a user would: its files and commands in order, then what the text
says they do (files: the blocks after ``<!-- file: NAME -->``; commands: ``$ robotarena``
lines of ``console`` blocks)."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path
from typing import Any

import pytest
from cli_support import run_cli

DOC = Path(__file__).resolve().parents[1] / "docs" / "TASKS.md"
BLOCK = re.compile(r"(?:<!-- file: (?P<name>\S+) -->\n)?```(?P<lang>\w+)\n(?P<body>.*?)```",
                   re.S)


def steps() -> list[tuple[str, str, str]]:
    """``(kind, name, text)`` in document order: kind ``file`` or ``command``."""
    out: list[tuple[str, str, str]] = []
    for match in BLOCK.finditer(DOC.read_text(encoding="utf-8")):
        if match.group("name"):
            out.append(("file", match.group("name"), match.group("body")))
        elif match.group("lang") == "console":
            out += [("command", "", line[2:]) for line in match.group("body").splitlines()
                    if line.startswith("$ ")]
    return out


def summary(folder: Path) -> dict[str, Any]:
    return dict(json.loads((folder / "summary.json").read_text(encoding="utf-8")))


def test_the_guide_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    kinds = []
    for kind, name, text in steps():
        if kind == "file":
            (tmp_path / name).write_text(text, encoding="utf-8")
        else:
            args = shlex.split(text)
            assert args[0] == "robotarena"
            code, _, err = run_cli(args[1:], monkeypatch, capsys)
            assert code == 0, f"{text}: {err}"
        kinds.append(kind)
    assert kinds.count("file") == 4 and kinds.count("command") == 5
    runs = tmp_path / "runs"
    # a goal behind a wall: planned round it, reached, the path kept in scenario.yaml
    behind = summary(runs / "behind")
    assert behind["robots"]["r"]["status"] == "completed"
    assert behind["robots"]["r"]["collisions"] == 0
    assert "[5.0, 2.0]]" in (runs / "behind" / "scenario.yaml").read_text(encoding="utf-8")
    # a rendezvous: all completed at once by the success rule, well before the duration
    meet = summary(runs / "meet")
    assert meet["run"]["status"] == "completed" and meet["run"]["sim_time"] < 30.0
    assert len({r["completion_time"] for r in meet["robots"].values()}) == 1
    # the formation: the leader at its waypoint, the followers in their slots
    formation = summary(runs / "formation")
    assert {n: r["status"] for n, r in formation["robots"].items()} == {
        "leader": "completed", "left": "completed", "right": "completed"}
    assert formation["run"]["sim_time"] < 30.0


def test_a_path_through_the_wall_is_warned_about(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    text = dict((name, body) for kind, name, body in steps() if kind == "file")["behind.yaml"]
    path = tmp_path / "straight.yaml"
    path.write_text(text.replace("task: {kind: goal, goal: [5, 2]}", "path: [[5, 2]]"),
                    encoding="utf-8")
    code, _, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 0 and "robot 'r': segment 0" in err and "arena.obstacles[0] (box)" in err
    assert "kind: goal" in err

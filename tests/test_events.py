"""events.csv read back: one row per contact pair, and every robot's side of it."""

from __future__ import annotations

import doctest
from collections import Counter
from pathlib import Path

import pytest

import robotarena.scenarios.run.events as events_module
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.events import Event, contact_sides, load_events
from robotarena.scenarios.run.recording import RunRecording
from robotarena.scenarios.run.runner import run_scenario


@pytest.fixture(scope="module")
def pileup(tmp_path_factory: pytest.TempPathFactory) -> RunRecording:
    out = tmp_path_factory.mktemp("events") / "pileup"
    return RunRecording(run_scenario(load_scenario("pileup", ["duration=3.5"]), out).run_dir)


def test_a_robot_pair_is_one_row_with_the_later_robot_first(pileup: RunRecording) -> None:
    order = {name: i for i, name in enumerate(pileup.robot_names)}
    pairs = [e for e in pileup.events if e.kind.startswith("contact") and e.other in order]
    assert len(pairs) > 5
    assert all(order[e.robot] > order[e.other] for e in pairs)
    assert not any(e.robot == "p0" for e in pileup.contacts())  # p0 is first: always other


def test_both_sides_count_each_robots_collisions(pileup: RunRecording) -> None:
    both = pileup.events_both_sides()
    begun = Counter(e.robot for e in both if e.kind == "contact_begin")
    collisions = {name: r["collisions"] for name, r in pileup.summary["robots"].items()}
    assert collisions["p0"] > 0
    assert {name: begun.get(name, 0) for name in collisions} == collisions
    mirrored = [e for e in both if e.mirrored]
    robot_pairs = [e for e in pileup.events if e.kind.startswith("contact")
                   and e.other in pileup.robot_names]
    assert len(mirrored) == len(robot_pairs)  # walls and obstacles are not mirrored
    assert [e.t for e in both] == sorted(e.t for e in both)


def test_events_dataframe_both_sides(pileup: RunRecording) -> None:
    pytest.importorskip("pandas")
    plain = pileup.events_dataframe()
    both = pileup.events_dataframe(both_sides=True)
    assert list(plain.columns) == ["t", "kind", "robot", "other", "impulse"]
    assert len(both) == len(plain) + int(both.mirrored.sum())
    p0 = both[(both.robot == "p0") & (both.kind == "contact_begin")]
    assert len(p0) == pileup.summary["robots"]["p0"]["collisions"]
    assert not plain[plain.robot == "p0"].kind.str.startswith("contact").any()


def test_contact_sides_mirrors_robot_pairs_only_once() -> None:
    rows = contact_sides([Event(1.0, "contact_end", "b", "a", 0.0)], {"a", "b"})
    assert [(e.robot, e.other) for e in rows] == [("b", "a"), ("a", "b")]
    assert contact_sides(rows[1:], {"a", "b"}) == rows[1:]  # a mirrored row stays single
    assert contact_sides([Event(1.0, "stalled", "b", "", 0.0)], {"a", "b"})[0].robot == "b"


def test_bad_events_file_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "events.csv"
    path.write_text("t,kind,robot,other,impulse\n0.1,stalled,a,,0\nsoon,stalled,b,,0\n")
    with pytest.raises(UserError, match=r"events.csv:3"):
        load_events(path)
    path.write_text("time,kind\n")
    with pytest.raises(UserError, match="header lacks robot, t"):
        load_events(path)
    with pytest.raises(UserError, match="cannot read"):
        load_events(tmp_path / "missing.csv")


def test_doctests() -> None:
    result = doctest.testmod(events_module)
    assert result.failed == 0 and result.attempted > 0

"""``robotarena export --format mcap``: every message read back with the mcap reader and
decoded by the file's own Foxglove schemas reproduces the recorded run."""

from __future__ import annotations

import math
import os
import re
import shlex
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_support import run_cli
from mcap.reader import make_reader
from mcap_support import read_messages

import robotarena.scenarios as ra
from robotarena.scenarios.report.export import export_run, mcap_library
from robotarena.scenarios.run.outdir import foreign_entries

DATA_MD = Path(__file__).resolve().parents[1] / "docs" / "DATA.md"


@pytest.fixture(scope="module")
def pileup(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("export") / "pileup"
    ra.run_scenario(ra.load_scenario("pileup", ["duration=3.0"]), out)
    return out


def by_topic(messages: list, topic: str) -> list:
    return [m for m in messages if m[0] == topic]


def test_the_poses_reproduce_the_trajectory(pileup: Path) -> None:
    path = export_run(pileup)
    assert path == pileup / "run.mcap" and mcap_library(path).startswith("robotarena")
    messages = read_messages(path)
    rec = ra.read_run(pileup)
    x, y, theta = rec.column("x"), rec.column("y"), rec.column("theta")
    tf = by_topic(messages, "/tf")
    assert [m[1] for m in tf] == ["foxglove.FrameTransforms"] * rec.ticks.size
    for i, (_, _, log_time, message) in enumerate(tf):
        t = float(rec.ticks[i])
        assert log_time == round(t * 1e9)
        transforms = message["transforms"]
        assert [f["child_frame_id"] for f in transforms] == list(rec.robot_names)
        for j, f in enumerate(transforms):
            stamp = f["timestamp"]
            assert stamp.get("seconds", 0) * 10**9 + stamp.get("nanos", 0) == log_time
            assert f["parent_frame_id"] == "world"
            assert f["translation"].get("x", 0.0) == x[i, j]  # the same doubles
            assert f["translation"].get("y", 0.0) == y[i, j]
            q = f["rotation"]
            angle = 2 * math.atan2(q.get("z", 0.0), q.get("w", 0.0))
            assert abs(math.remainder(angle - theta[i, j], 2 * math.pi)) < 1e-12


def test_the_scene_the_events_and_the_metadata(pileup: Path) -> None:
    path = export_run(pileup, out=pileup.parent / "scene.mcap")
    messages = read_messages(path)
    rec = ra.read_run(pileup)
    [(_, schema, t0, arena)] = by_topic(messages, "/arena")
    assert schema == "foxglove.SceneUpdate" and t0 == 0
    ids = [e["id"] for e in arena["entities"]]
    assert ids[0] == "walls" and {f"path/{n}" for n in rec.robot_names} <= set(ids)
    walls = arena["entities"][0]["lines"][0]["points"]
    assert [(p.get("x", 0.0), p.get("y", 0.0)) for p in walls] == [(0, 0), (4, 0), (4, 4), (0, 4)]
    [(_, _, _, robots)] = by_topic(messages, "/robots")
    bodies = {e["frame_id"]: e for e in robots["entities"]}
    assert sorted(bodies) == sorted(rec.robot_names)
    radius = {r.name: r.radius for r in rec.scene().robots}
    for name, entity in bodies.items():
        assert entity["cylinders"][0]["size"]["x"] == pytest.approx(2 * radius[name])
        assert entity["texts"][0]["text"] == name
    logs = by_topic(messages, "/events")
    assert len(logs) == len(rec.events) and len(logs) > 10
    contacts = 0
    for (_, schema, log_time, log), event in zip(logs, rec.events, strict=True):
        assert schema == "foxglove.Log" and log_time == round(event.t * 1e9)
        assert log["name"] == event.robot and log["message"].startswith(event.kind)
        contacts += event.kind == "contact_begin"
        if event.kind == "contact_begin":
            assert f"impulse {event.impulse:.6g} N s" in log["message"]
    assert contacts > 0
    import foxglove.messages as fm

    with open(path, "rb") as stream:
        reader = make_reader(stream)
        schemas = reader.get_summary().schemas.values()  # the SDK's own, byte for byte
        assert {s.name: bytes(s.data) for s in schemas} == {
            f"foxglove.{n}": bytes(getattr(fm, n).get_schema().data)
            for n in ("SceneUpdate", "FrameTransforms", "Log")}
        [meta] = list(reader.iter_metadata())
    assert meta.name == "robotarena" and meta.metadata["scenario"] == "pileup"
    assert meta.metadata["robots"] == "6"


def test_lidar_scans_give_the_recorded_hits(tmp_path: Path) -> None:
    run = ra.run_scenario(ra.load_scenario("warehouse_lidar", ["duration=0.5"]), tmp_path / "w")
    rec = ra.read_run(run.run_dir)
    track = rec.sensors()
    assert track is not None
    messages = read_messages(export_run(run.run_dir))
    scans = [m for m in messages if m[0].startswith("/lidar/")]
    odometry = by_topic(messages, "/odometry")
    assert len(odometry) == rec.ticks.size
    for i, (_, _, _, message) in enumerate(odometry):
        pose = track.odometry(i)
        frames = {f["child_frame_id"]: f for f in message["transforms"]}
        assert sorted(frames) == sorted(f"{n}/odometry" for n in rec.robot_names)
        for j, name in enumerate(rec.robot_names):
            f = frames[f"{name}/odometry"]
            assert f["translation"].get("x", 0.0) == pose[j, 0]
            assert f["translation"].get("y", 0.0) == pose[j, 1]
    names = {f"/lidar/{n}" for n in rec.robot_names}
    assert {m[0] for m in scans} == names and len(scans) == len(names) * rec.ticks.size
    i = rec.tick_at(0.4)
    hx, hy, owner = track.hits(i)
    for j, name in enumerate(rec.robot_names):
        [(_, schema, _, scan)] = [m for m in scans if m[0] == f"/lidar/{name}"
                                  and m[2] == round(float(rec.ticks[i]) * 1e9)]
        assert schema == "foxglove.LaserScan" and scan["frame_id"] == "world"
        ranges = np.array(scan["ranges"])
        step = (scan["end_angle"] - scan.get("start_angle", 0.0)) / (ranges.size - 1)
        q, p = scan["pose"]["orientation"], scan["pose"]["position"]
        heading = 2 * math.atan2(q.get("z", 0.0), q.get("w", 0.0))
        angles = heading + scan.get("start_angle", 0.0) + step * np.arange(ranges.size)
        hit = ranges < ranges.max()  # the readings at range_max hit nothing
        mine = owner == j
        assert np.allclose(p["x"] + ranges[hit] * np.cos(angles[hit]), hx[mine], atol=1e-9)
        assert np.allclose(p["y"] + ranges[hit] * np.sin(angles[hit]), hy[mine], atol=1e-9)


def test_the_output_rules(pileup: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                          capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "out" / "a.mcap"
    code, out, err = run_cli(["export", str(pileup), "--out", str(target)], monkeypatch, capsys)
    assert code == 0 and out.strip() == f"mcap: {target}" and target.is_file()
    first = target.stat().st_ino
    code, _, _ = run_cli(["export", str(pileup), "--out", str(target)], monkeypatch, capsys)
    assert code == 0 and target.stat().st_ino != first  # its own file: replaced by a rename
    foreign = tmp_path / "notes.mcap"
    foreign.write_text("mine")
    link = tmp_path / "link.mcap"
    link.symlink_to(target)
    folder = tmp_path / "folder.mcap"
    folder.mkdir()
    for victim in (foreign, link, folder, pileup / "trajectory.parquet"):
        before = os.lstat(victim)
        code, _, err = run_cli(["export", str(pileup), "--out", str(victim)], monkeypatch, capsys)
        assert code == 2 and "is not an MCAP file robotarena wrote" in err and str(victim) in err
        after = os.lstat(victim)
        assert (after.st_ino, after.st_size, after.st_mtime_ns) == (
            before.st_ino, before.st_size, before.st_mtime_ns)
    assert foreign.read_text() == "mine" and link.is_symlink()
    leftovers = [p.name for p in tmp_path.rglob("*.tmp")] + [p.name for p in pileup.glob(".*tmp")]
    assert leftovers == []
    export_run(pileup)
    assert foreign_entries(pileup, "run") == []  # run.mcap is robotarena's: --force replaces it


def test_bad_format_and_a_missing_extra_exit_2(pileup: Path, monkeypatch: pytest.MonkeyPatch,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["export", str(pileup), "--format", "rrd"], monkeypatch, capsys)
    assert code == 2 and "--format 'rrd' is not allowed; use one of mcap" in err
    code, _, err = run_cli(["export", str(pileup.parent / "nothing")], monkeypatch, capsys)
    assert code == 2 and "not a run directory" in err
    monkeypatch.setitem(sys.modules, "mcap.writer", None)  # as if mcap were not installed
    code, _, err = run_cli(["export", str(pileup), "--out", str(pileup.parent / "x.mcap")],
                           monkeypatch, capsys)
    assert code == 2 and "pip install 'robotarena[export]'" in err
    assert not (pileup.parent / "x.mcap").exists()


def test_data_md_shows_the_export_and_its_code_runs(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    text = DATA_MD.read_text(encoding="utf-8")
    section = text[text.index("## Viewers: run.mcap"):]
    console = re.search(r"```console\n(.*?)```", section, re.S)
    python = re.search(r"<!-- run: mcap -->\n```python\n(.*?)```", section, re.S)
    assert console is not None and python is not None
    monkeypatch.chdir(tmp_path)
    commands = [line[2:] for line in console.group(1).splitlines() if line.startswith("$ ")]
    assert len(commands) == 2
    for command in commands:
        args = shlex.split(command)
        assert args[0] == "robotarena"
        code, _, err = run_cli(args[1:], monkeypatch, capsys)
        assert code == 0, f"{command}: {err}"
    exec(compile(python.group(1), "DATA.md", "exec"), {})  # noqa: S102 - our own docs
    lines = capsys.readouterr().out.splitlines()
    rec = ra.read_run(tmp_path / "runs" / "pileup")
    assert lines == ["/arena foxglove.SceneUpdate 1",
                     f"/events foxglove.Log {len(rec.events)}",
                     "/robots foxglove.SceneUpdate 1",
                     f"/tf foxglove.FrameTransforms {rec.ticks.size}"]

"""``record: {sensors: true}``: sensors.parquet at the record rate, read back, and drawn."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from sensing_support import Probe, scenario

from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.report.frames import render_frame
from robotarena.scenarios.run.recording import RunRecording
from robotarena.scenarios.run.runner import run_scenario
from robotarena.world.record.data_dictionary import SENSOR_FIELDS
from robotarena.world.render.renderer import Renderer


@pytest.fixture(scope="module")
def sensed_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Robots a and c carry a 36-ray lidar scanning at 25 Hz, a and b odometry; 50 Hz
    records for 0.5 s."""
    raw = scenario({}, duration=0.5, record={"rate": 50, "sensors": True},
                   render={"lidar": True, "odometry": True, "trail": 0.0, "size": [300, 200]})
    lidar = {"rays": 36, "range": 2.5, "rate": 25}
    raw["robots"][0]["sensors"] = {"lidar": lidar, "odometry": {"linear_noise": 1.0}}
    raw["robots"][1]["sensors"] = {"odometry": {}}
    raw["robots"][2]["sensors"] = {"lidar": lidar}
    out = tmp_path_factory.mktemp("sensed") / "run"
    run_scenario(load_scenario(raw), out, controllers={"probe": Probe()})
    return out


def test_sensors_parquet_holds_each_sensing_robot_at_every_record_tick(sensed_run: Path) -> None:
    table = pq.read_table(sensed_run / "sensors.parquet")
    trajectory = pq.read_table(sensed_run / "trajectory.parquet")
    ticks = np.unique(trajectory.column("t").to_numpy())
    assert table.schema.names == list(SENSOR_FIELDS)
    assert table.schema.field("ranges").metadata[b"unit"] == b"m"
    assert table.num_rows == 3 * ticks.size
    assert np.array_equal(np.unique(table.column("t").to_numpy()), ticks)
    rows = table.to_pylist()
    a, b, c = rows[-3:]
    assert (a["robot"], b["robot"], c["robot"]) == ("a", "b", "c")
    assert len(a["ranges"]) == 36 and b["ranges"] is None and c["ranges"] is not None
    assert math.isnan(c["odo_x"]) and math.isnan(b["angle_min"]) and a["range_max"] == 2.5
    assert a["angle_step"] == pytest.approx(2 * math.pi / 36)
    scans = {tuple(r["ranges"]) for r in rows if r["robot"] == "a"}
    assert len(scans) == 13  # 25 Hz over 0.5 s, held between scans; 26 ticks of 50 Hz
    summary = json.loads((sensed_run / "summary.json").read_text(encoding="utf-8"))
    assert "sensors.parquet" in summary["files"]  # render and report check it


def test_recorded_hits_lie_on_what_the_rays_met(sensed_run: Path) -> None:
    rec = RunRecording(sensed_run)
    track = rec.sensors()
    assert track is not None
    for tick in (0, 10, rec.ticks.size - 1):
        x, y, robot = track.hits(tick)
        assert x.size > 10 and set(robot.tolist()) <= {0, 2}
        inside = (x > -1e-9) & (x < 6.0 + 1e-9) & (y > -1e-9) & (y < 4.0 + 1e-9)
        assert inside.all()
    odo = track.odometry(rec.ticks.size - 1)
    assert np.isfinite(odo[:2]).all() and np.isnan(odo[2]).all()


def test_frames_draw_the_hits_and_the_odometry_ghost(sensed_run: Path) -> None:
    rec = RunRecording(sensed_run)
    style = rec.style()
    state = rec.frame_state(rec.t_end, style.trail, style.flash)
    pictures = []
    for lidar, odometry in ((True, True), (False, False)):
        renderer = Renderer(rec.scene(), dataclasses.replace(style, lidar=lidar,
                                                              odometry=odometry))
        renderer.draw(state)
        pictures.append(renderer.rgb())
    changed = np.any(pictures[0] != pictures[1], axis=2)
    assert np.array_equal(pictures[0], render_frame(rec))  # what a render writes
    px, py = renderer.transform.to_pixel(state.lidar_x, state.lidar_y)
    h, w = changed.shape
    at_hits = changed[np.clip(np.rint(py).astype(int), 0, h - 1),
                      np.clip(np.rint(px).astype(int), 0, w - 1)]
    assert state.lidar_x.size > 20 and at_hits.mean() > 0.8  # a dot at each hit
    gx, gy = renderer.transform.to_pixel(state.odo_x[0], state.odo_y[0])
    tx, ty = renderer.transform.to_pixel(state.x[0], state.y[0])
    r = renderer._radius_px[0]
    assert math.hypot(gx - tx, gy - ty) > 2.5 * r  # robot a's odometry drifted off
    around = np.linspace(0, 2 * math.pi, 24, endpoint=False)
    near_ring = np.zeros(around.size, dtype=bool)  # within a pixel of the outline
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            near_ring |= changed[np.rint(gy + dy + (r - 0.5) * np.sin(around)).astype(int),
                                 np.rint(gx + dx + (r - 0.5) * np.cos(around)).astype(int)]
    assert near_ring.all()  # its ghost's outline is drawn where the odometry says it is

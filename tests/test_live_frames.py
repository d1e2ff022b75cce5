"""Live frames: a running Simulation drawn without a run directory, pixel for pixel the
frame of the recorded run at the same time."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import robotarena.scenarios as ra
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.run.live import LiveTrack
from robotarena.world.render.renderer import Renderer
from robotarena.world.render.scene import FrameState


def recorded_and_live(name: str, overrides: list[str], tmp_path: Path
                      ) -> tuple[ra.RunRecording, ra.Simulation, ra.Scenario]:
    scenario = ra.load_scenario(name, overrides)
    run = ra.run_scenario(scenario, tmp_path / "run")
    return ra.read_run(run.run_dir), ra.Simulation(scenario), scenario


def step_to(sim: ra.Simulation, t: float, track: LiveTrack | None = None) -> None:
    while sim.t < t - 1e-9:
        sim.step()
        if track is not None:
            track.observe()


def test_a_live_frame_is_the_recorded_frame_at_that_time(tmp_path: Path) -> None:
    # no trail and no flashes: a simulation alone has no past (a LiveTrack keeps one)
    recording, sim, _ = recorded_and_live(
        "pileup", ["duration=3.0", "render.trail=0", "render.flash=0", "render.size=[300,300]"],
        tmp_path)
    seen_contacts = 0
    for t in (0.0, 0.73, 1.6, 2.3, 2.65):
        step_to(sim, t)
        assert sim.t == pytest.approx(t) and recording.ticks[recording.tick_at(t)] == sim.t
        live = ra.render_frame(sim)
        assert live.shape == (300, 300, 3)
        seen_contacts += bool(sim.world.contacts.a.size)
        assert np.array_equal(live, ra.render_frame(recording, t=t))
    assert seen_contacts >= 1  # the pile-up: some of these moments have robots touching


def test_a_live_track_gives_the_recorded_frame_with_trails_and_flashes(tmp_path: Path) -> None:
    recording, sim, _ = recorded_and_live("pileup", ["duration=3.0", "render.size=[300,300]"],
                                          tmp_path)
    track = LiveTrack(sim)
    flashes = 0
    for t in (0.5, 1.2, 2.25, 2.4, 2.66, 3.0):
        step_to(sim, t, track)
        state = track.frame_state()
        flashes += state.flash_x.size
        assert state.trail_age.size >= 2
        assert np.array_equal(ra.render_frame(track), ra.render_frame(recording, t=t))
    assert flashes > 0  # contact flashes were compared, not only empty frames


def test_lidar_and_odometry_of_a_live_simulation_match_the_recording(tmp_path: Path) -> None:
    recording, sim, _ = recorded_and_live(
        "warehouse_lidar", ["duration=1.0", "render.size=[400,320]"], tmp_path)
    track = LiveTrack(sim)
    step_to(sim, 0.8, track)
    state = track.frame_state()
    assert state.lidar_x.size > 100 and np.isfinite(state.odo_x).sum() == 6
    recorded = recording.frame_state(0.8)
    assert np.array_equal(state.lidar_x, recorded.lidar_x)
    assert np.array_equal(state.odo_theta, recorded.odo_theta, equal_nan=True)
    assert np.array_equal(ra.render_frame(track), ra.render_frame(recording, t=0.8))


def test_the_renderer_draws_a_simulation_itself() -> None:
    scenario = ra.load_scenario("crossing", ["render.size=[240,240]"])
    sim = ra.Simulation(scenario)
    for _ in range(300):
        sim.step()
    from robotarena.scenarios.run.live import live_scene, live_style

    renderer = Renderer(live_scene(sim), live_style(sim))
    renderer.draw(sim)
    assert np.array_equal(renderer.rgb(), ra.render_frame(sim))
    before = renderer.rgb()
    for _ in range(300):
        sim.step()
    renderer.draw(sim)
    assert not np.array_equal(renderer.rgb(), before)  # the robots moved on
    state = sim.frame_state()
    assert isinstance(state, FrameState) and state.t == pytest.approx(0.6)
    assert np.array_equal(state.x, sim.pose[:, 0]) and state.trail_age.size == 0


def test_the_analytic_model_is_drawn_live_too() -> None:
    scenario = ra.load_scenario("crossing", ["render.size=[120,120]"])
    sim = ra.Simulation(scenario, model="analytic")
    track = LiveTrack(sim)
    for _ in range(50):
        sim.step()
        track.observe()
    assert ra.render_frame(sim).shape == ra.render_frame(track).shape == (120, 120, 3)
    assert track.frame_state().trail_age.size == 6  # 0, 0.01, ..., 0.05 s at 100 Hz


def test_contacts_touching_now_are_drawn_as_fresh_flashes() -> None:
    sim = ra.Simulation(ra.load_scenario("pileup", ["duration=3.0"]))
    while not sim.world.contacts.a.size:
        sim.step()
    state = sim.frame_state()
    assert state.flash_x.size == sim.world.contacts.a.size
    assert np.all(state.flash_age == 0.0)
    assert sim.frame_state(flash=0.0).flash_x.size == 0


def test_live_frames_refuse_another_time_and_missed_steps() -> None:
    sim = ra.Simulation(ra.load_scenario("crossing"))
    sim.step()
    with pytest.raises(UserError, match="drawn as it is now"):
        ra.render_frame(sim, t=5.0)
    assert ra.render_frame(sim, t=sim.t).shape == (800, 800, 3)
    track = LiveTrack(sim)
    sim.step()
    sim.step()
    with pytest.raises(ValueError, match="were not observed"):
        track.observe()
    with pytest.raises(ValueError, match="no simulation yet"):
        LiveTrack().frame_state()


def test_a_track_follows_a_run_through_on_step(tmp_path: Path) -> None:
    track = LiveTrack()
    scenario = ra.load_scenario("crossing", ["duration=0.5", "render.size=[200,200]"])
    ra.run_scenario(scenario, tmp_path / "run", on_step=track.observe)
    assert track.sim.t == pytest.approx(0.5)
    assert ra.render_frame(track).shape == (200, 200, 3)
    state = track.frame_state()
    assert state.trail_age.size == 50  # the record ticks from the first step on (100 Hz)
    assert state.trail_age.max() == pytest.approx(0.49)


@pytest.mark.parametrize("rate", [100.0, 30.0, 7.0])
def test_the_track_keeps_the_ticks_the_runner_records(rate: float) -> None:
    from robotarena.scenarios.run.runner import record_tick

    sim = ra.Simulation(ra.load_scenario("seed_trajectory", [f"record.rate={rate}"]))
    track = LiveTrack(sim, trail=100.0)
    kept = {0}
    last = 0
    for _ in range(600):
        sim.step()
        track.observe(sim)
        tick = record_tick(sim.steps, rate * sim.dt)
        if tick > last:
            kept.add(sim.steps)
            last = tick
    ages = track.frame_state().trail_age  # the record ticks, then the state now
    assert sorted(np.rint((sim.t - ages) / sim.dt).astype(int).tolist()) == sorted(
        kept | {sim.steps})


@pytest.mark.parametrize("name", ["maze", "orca_circle"])
def test_planned_paths_and_other_controllers_draw_the_same_live(name: str,
                                                                tmp_path: Path) -> None:
    recording, sim, _ = recorded_and_live(name, ["duration=1.2", "render.size=[300,300]"],
                                          tmp_path)
    track = LiveTrack(sim)
    step_to(sim, 1.2, track)
    assert np.array_equal(ra.render_frame(track), ra.render_frame(recording, t=1.2))

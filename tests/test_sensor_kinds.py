"""A sensor kind is one class with ``configure`` and the Sensor methods, listed once."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.control.contract import Observation, Odometry
from robotarena.scenarios import load_scenario
from robotarena.scenarios.run import sensing
from robotarena.scenarios.run.sensor import Period, SensorRows, SensorSetup, SensorView
from robotarena.scenarios.run.simulation import Simulation


class _TruePose:
    """An odometer that reads the true pose: a third-party kind in a few lines."""

    field = "odometry"
    columns: tuple[str, ...] = ("odo_x", "odo_y", "odo_theta")

    @classmethod
    def configure(cls, setup: SensorSetup) -> _TruePose:
        return cls(setup)

    def __init__(self, setup: SensorSetup) -> None:
        self.world, self.n, self.ticks = setup.world, len(setup.robots), []

    def _pose(self, rows: np.ndarray) -> np.ndarray:
        w = self.world
        return np.column_stack((w.x[rows], w.y[rows], w.theta[rows]))

    def update(self, t: float) -> None:
        self.ticks.append(t)

    def observe(self, view: SensorView, obs: Observation, period: Period) -> Odometry:
        return Odometry(self._pose(view.rows))

    def carries(self) -> np.ndarray:
        return np.ones(self.n, dtype=bool)

    def record(self, rows: np.ndarray, out: SensorRows) -> None:
        out.poses[:] = self._pose(rows)


def test_a_new_kind_is_updated_observed_and_recorded(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sensing, "SENSOR_KINDS", (_TruePose.configure,))
    sim = Simulation(load_scenario("seed_path"), "analytic")
    assert sim.sensing is not None
    sensor = sim.sensing.by_field["odometry"]
    assert isinstance(sensor, _TruePose)
    for _ in range(5 * sim.control_every):
        sim.step()
    # t = 0 is read when the simulation is built, then at every control tick
    assert sensor.ticks == pytest.approx([0.0] + [k * sim.control_dt for k in range(5)])
    rows = sim.sensing.carriers()
    assert rows.tolist() == list(range(sim.n))
    poses, origins, scans = sim.sensing.readings(rows)
    np.testing.assert_array_equal(poses, sim.pose)
    assert np.isnan(origins).all() and scans == [None] * sim.n
    builder = sim.bank.observations
    obs = builder.observation(sim.bank.groups[0].view)
    assert obs.odometry is not None
    np.testing.assert_array_equal(obs.odometry.pose, sim.pose[sim.bank.groups[0].view.rows])


def test_no_kind_carried_means_no_sensing() -> None:
    sim = Simulation(load_scenario("seed_path"), "analytic")
    assert sim.sensing is None
    assert sim.bank.observations.sensors == {}

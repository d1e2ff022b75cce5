"""One step's bookkeeping: the divergence check of small and large fleets."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from robotarena.scenarios.bench.suite import bench_scenario
from robotarena.scenarios.run.simulation import SMALL_FLEET, Simulation


@pytest.mark.parametrize("n", [2, SMALL_FLEET + 4])  # Python floats, then numpy
@pytest.mark.parametrize("bad", ["nan_x", "inf_w", "nan_v", "left"])
def test_divergence_names_the_first_bad_robot(n: int, bad: str) -> None:
    sim = Simulation(bench_scenario(n))
    for _ in range(5):
        sim.step()
    assert sim.divergence() is None
    body = sim.world.robots.bodies[1]  # type: ignore[union-attr]
    if bad == "nan_x":
        body.position = (math.nan, body.position.y)
    elif bad == "inf_w":
        body.angular_velocity = math.inf
    elif bad == "nan_v":
        body.velocity = (math.nan, 0.0)
    else:
        body.position = (body.position.x, -1.0)  # below the floor wall, radius 0.15 m
    sim.world.robots.refresh()  # type: ignore[union-attr]
    message = sim.divergence()
    assert message is not None and sim.diverged_index == 1
    assert ("left the arena" in message) == (bad == "left")


def test_a_robot_touching_the_border_is_not_diverged() -> None:
    sim = Simulation(bench_scenario(1))
    body = sim.world.robots.bodies[0]  # type: ignore[union-attr]
    body.position = (-0.15, 0.5)  # its rim on the wall line: still inside
    sim.world.robots.refresh()  # type: ignore[union-attr]
    assert sim.divergence() is None
    assert np.isfinite(sim.pose).all()


@pytest.mark.parametrize(("name", "model", "steps"), [("pileup", "engine", 5000),
                                                      ("seed_path", "analytic", 8000)])
def test_advance_moves_as_step_does(name: str, model: str, steps: int) -> None:
    """advance() (compare's step: no metrics tally, no contact changes) gives bitwise the
    motion, forces, torques and path flags of step(), through collisions (pileup) and
    waypoints (both)."""
    from robotarena.scenarios import load_scenario

    scenario = load_scenario(name)
    stepped, advanced = Simulation(scenario, model), Simulation(scenario, model)
    flags = 0
    for _ in range(steps):
        stepped.step()
        advanced.advance()
        assert advanced.steps == stepped.steps and advanced.t == stepped.t
        for field in ("x", "y", "theta", "v", "w"):
            assert (getattr(advanced.world, field).tolist()
                    == getattr(stepped.world, field).tolist()), field
        assert advanced.force.tolist() == stepped.force.tolist()
        assert advanced.torque.tolist() == stepped.torque.tolist()
        assert advanced.path_events == stepped.path_events
        assert advanced.all_done == stepped.all_done
        flags += stepped.path_events
    assert stepped.status.tolist() == advanced.status.tolist()
    assert flags > 0  # waypoints reached on the way
    if model == "engine":
        assert int(stepped.metrics.collisions.sum()) > 0


_RECORDER = '''
import numpy as np
from robotarena.control.contract import BaseController, SpeedTargets


class ContactRecorder(BaseController):
    """Drives straight on and keeps every contact it was shown."""

    def reset(self, names, specs, dt, rng, arena):
        super().reset(names, specs, dt, rng, arena)
        self.seen = []

    def compute(self, obs):
        c = obs.contacts
        self.seen.append((c.robot.tolist(), c.other.tolist(), c.impulse.tolist()))
        return SpeedTargets(np.full(obs.n, 0.6), np.zeros(obs.n))
'''


@pytest.mark.usefixtures("trusted")
def test_advance_reads_contacts_for_a_controller_that_may_look(tmp_path: Path) -> None:
    """advance() leaves out the contact read only for the built-in controller: a user's
    controller is shown, step by step, the contacts step() shows it."""
    from robotarena.scenarios import load_scenario

    source = tmp_path / "recorder.py"
    source.write_text(_RECORDER, encoding="utf-8")
    scenario = load_scenario("pileup", ["defaults.control.mode=custom",
                                        f"defaults.control.controller={source}:ContactRecorder"])
    stepped, advanced = Simulation(scenario, "engine"), Simulation(scenario, "engine")
    for _ in range(3000):
        stepped.step()
        advanced.advance()
    seen = [sim.bank.groups[0].controller.seen for sim in (stepped, advanced)]
    assert seen[0] == seen[1]
    assert sum(len(robot) for robot, _, _ in seen[0]) > 0  # they did touch

"""``record_to``: an episode written as a normal run directory, the way ``run`` writes one.

The directory (``RECORD_TO/episode_000000``, numbered per environment) holds what
``robotarena run`` writes (``scenario.yaml``, ``trajectory.parquet``, ``events.csv``,
``summary.json`` with the files' digests, written under a temporary name and renamed
when complete), through the runner's own recorders and rules (record ticks, events,
summary), so ``robotarena render`` and ``report`` read it. Its ``scenario.yaml`` names
the agents' controller ``robotarena.scenarios.envs.slot:ActionReplay`` with the episode's
actions as params: ``robotarena run EPISODE/scenario.yaml`` replays the episode.
"""

from __future__ import annotations

import copy
import shutil
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robotarena.scenarios.envs.slot import REPLAY_CONTROLLER, replay_params
from robotarena.scenarios.errors import UserError
from robotarena.scenarios.guard.safeio import write_file
from robotarena.scenarios.loader import scenario_from_dict
from robotarena.scenarios.run.digests import file_digests, text_sha256
from robotarena.scenarios.run.jsontext import dumps_indented
from robotarena.scenarios.run.outdir import finish_out_dir, prepare_out_dir, update_marker
from robotarena.scenarios.run.runner import (
    _close_recorders,
    _events,
    _record,
    _Recorders,
    _summary,
    record_tick,
    robot_statuses,
    run_status,
)
from robotarena.scenarios.run.simulation import Simulation
from robotarena.world.contacts import ContactEvents
from robotarena.world.record.recorder import EventRecorder, TrajectoryRecorder

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario


def replay_scenario(scenario: Scenario, agents: list[int], kind: str, every: int,
                    actions: list[Any]) -> Scenario:
    """``scenario`` with its agents on :class:`ActionReplay` playing ``actions``."""
    data = copy.deepcopy(scenario.resolved_dict())
    names = [data["robots"][i]["name"] for i in agents]
    params = replay_params(kind, every, names, actions)
    # every robot of resolved data carries its whole control; the defaults' params would
    # otherwise merge key by key into the agents' (a non-empty mapping merges)
    data["defaults"].setdefault("control", {})["params"] = {}
    for i in agents:
        control = data["robots"][i]["control"]
        control["controller"] = REPLAY_CONTROLLER
        control["params"] = params
    return scenario_from_dict(data, f"<{scenario.name} episode>")


class EpisodeRecorder:
    """Streams one episode of ``sim`` into ``out`` (a run directory, created exclusively)."""

    def __init__(self, out: Path, sim: Simulation, agents: list[int], kind: str,
                 every: int) -> None:
        self.out = out
        self.sim = sim
        self.agents = agents
        self.kind = kind
        self.every = every
        self.actions: list[Any] = []
        self.tmp = prepare_out_dir(out, False, "run")
        try:
            self.rec = _Recorders(TrajectoryRecorder(self.tmp / "trajectory.parquet", sim.names),
                                  EventRecorder(self.tmp / "events.csv", sim.dt))
        except OSError as exc:
            shutil.rmtree(self.tmp, ignore_errors=True)
            raise UserError(f"cannot write {out}: {exc.strerror or exc}") from None
        self.ticks_per_step = float(sim.scenario.record.rate) * sim.dt
        self.recorded_step = 0
        self.recorded_tick = 0
        self.wall0 = time.perf_counter()
        _record(self.rec, sim)

    def after_step(self, change: ContactEvents) -> None:
        """Events and the trajectory row of a record tick, after one physics step."""
        sim = self.sim
        if change.begin_a.size or change.end_a.size or sim.path_events:
            _events(self.rec.events, sim, change)
        tick = record_tick(sim.steps, self.ticks_per_step)
        if tick > self.recorded_tick:
            _record(self.rec, sim)
            self.recorded_step, self.recorded_tick = sim.steps, tick

    def diverged(self, index: int) -> None:
        """The divergence event, as ``run`` writes it."""
        sim = self.sim
        self.rec.events.add(sim.t, "diverged", sim.names[index], "", 0.0)

    def close(self, stopped: str, message: str) -> Path:
        """Finish the directory (``stopped``: "" when the episode ended normally,
        ``interrupted`` or ``diverged``); returns its path."""
        sim = self.sim
        if self.recorded_step != sim.steps:
            _record(self.rec, sim)
        statuses = sim.status.copy()
        closing, note = _close_recorders(self.rec, sim.t)
        if closing:
            stopped, message = "failed", closing
        message = "; ".join(m for m in (message, note) if m)
        robot_status = robot_statuses(statuses, stopped)
        if stopped == "diverged" and sim.diverged_index >= 0:
            robot_status[sim.diverged_index] = "diverged"
        status = run_status(robot_status, stopped)
        replay = replay_scenario(sim.scenario, self.agents, self.kind, self.every, self.actions)
        summary = _summary(sim, status, time.perf_counter() - self.wall0, robot_status, message)
        try:
            write_file(self.tmp / "scenario.yaml", replay.to_yaml(), "run file")
            summary["files"] = file_digests(self.tmp)
            text = dumps_indented(summary) + "\n"
            write_file(self.tmp / "summary.json", text, "run file")
            update_marker(self.tmp, summary_sha256=text_sha256(text))  # as run does
            finish_out_dir(self.tmp, self.out, False)
        except (OSError, UserError) as exc:
            why = exc.strerror or exc if isinstance(exc, OSError) else exc
            raise UserError(f"finishing {self.out} failed ({why}); the data recorded so far "
                            f"is in {self.tmp}") from None
        return self.out

"""One scenario stepping on one model: world + controllers + statuses + metrics.

:class:`Simulation` owns the fixed order of one step (the arena's step is the
middle of it):

1. every ``control_every``-th step, the sensors that are due read the state
   (:mod:`robotarena.scenarios.run.sensing`), then the control bank (path followers,
   every controller group, speed loops; :mod:`robotarena.scenarios.run.bank`) maps the
   state to force and torque (held constant in between: the control rate may be
   below the physics rate);
2. the world (any :class:`~robotarena.world.models.World`: the engine arena, the analytic
   Cart2D or another registered model) steps by ``dt``;
3. metrics and contact begin/end pairs are updated from the new state;
4. the state is checked for divergence (non-finite, or outside the arena).

Recording and output files are the runner's business (:mod:`robotarena.scenarios.run.runner`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from robotarena.control import SCALAR_MAX, Path2D
from robotarena.control._arrays import FloatArray
from robotarena.robots.spec import RobotSpec
from robotarena.scenarios.checking.robot_errors import check_all_stable
from robotarena.scenarios.gcpause import gc_paused
from robotarena.scenarios.run.assign import controller_groups
from robotarena.scenarios.run.bank import ControlBank
from robotarena.scenarios.run.completion import task_kind
from robotarena.scenarios.run.live import live_state
from robotarena.scenarios.run.metrics import Metrics, MetricsTally
from robotarena.scenarios.run.observe import all_specs, arena_info
from robotarena.scenarios.run.sensing import Sensing
from robotarena.world import World
from robotarena.world.contacts import ContactEvents
from robotarena.world.models import build_world as build_model_world
from robotarena.world.render.scene import FrameState

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario


SMALL_FLEET = SCALAR_MAX
"""Up to this many robots the divergence screen and the metrics read the world's floats."""


def build_world(scenario: Scenario, specs: list[RobotSpec], starts: FloatArray,
                model: str) -> World:
    """The world of ``model`` (see :data:`robotarena.world.models.MODELS`) for a validated
    scenario; ValueError naming the models for an unknown one."""
    size = (float(scenario.arena.size[0]), float(scenario.arena.size[1]))
    return build_model_world(model, size, scenario.arena.shapes(), specs, starts)


class Simulation:
    """A validated scenario on one model, advanced one physics step at a time.

    Args:
        scenario: a validated :class:`robotarena.scenarios.schema.Scenario`.
        model: a name in :data:`robotarena.world.models.MODELS`: ``engine`` (pymunk,
            collisions) or ``analytic`` (Cart2D).
        dt: physics step override, s (default: the scenario's).
        controllers: controllers by name, for robots whose ``control.controller`` is a
            name: an object with ``reset`` and ``compute`` (see
            :mod:`robotarena.control.contract`) used as it is, or a class built with the
            robots' ``control.params``.
        trust: whether code the scenario names (``file.py:Class``) may be imported
            (default: the scenario's, as it was loaded; see
            :func:`robotarena.scenarios.load_scenario`).

    Raises ValueError (naming the robot and field) for a controller that cannot be built.
    """

    @gc_paused()  # 10,000 robots: tens of thousands of engine objects at once
    def __init__(self, scenario: Scenario, model: str = "engine", dt: float | None = None,
                 controllers: Mapping[str, object] | None = None,
                 trust: bool | None = None) -> None:
        self.scenario = scenario
        self.model = model
        self.dt = float(dt if dt is not None else scenario.dt)
        control_dt = scenario.control_dt if dt is None else None
        self.control_every = 1 if control_dt is None else max(1, round(control_dt / self.dt))
        self.control_dt = self.dt * self.control_every
        self.robots = scenario.robots_resolved()
        self.names = [r.name for r in self.robots]
        self.specs = [r.spec() for r in self.robots]
        check_all_stable(self.specs, self.dt)  # one message per reason, with its robots
        self.n = len(self.robots)
        self.starts = np.array([r.start for r in self.robots], dtype=np.float64).reshape(-1, 3)
        self.radius = np.array([s.radius for s in self.specs])
        self.world = build_world(scenario, self.specs, self.starts, model)
        specs = all_specs(self.specs)
        trust = getattr(scenario, "trust", None) if trust is None else trust
        sources = getattr(scenario, "controller_sources", None)
        groups = controller_groups(self.robots, specs, controllers, sources, trust)
        obstacles = scenario.arena.shapes()
        self.bank = ControlBank(self.robots, specs, self.world, groups,
                                arena_info(self.world.size, obstacles), int(scenario.seed),
                                sources, trust)
        self.free = np.array([task_kind(r) == "free" for r in self.robots], dtype=bool)
        """Robots whose task is free: at the end of the run ``ended``, not ``timed_out``."""
        sensing = Sensing(self.robots, self.world, self.radius, obstacles, int(scenario.seed))
        self.sensing = sensing if sensing.any else None
        """The sensors that take readings (None when no robot carries a lidar or odometry)."""
        if self.sensing is not None:
            self.sensing.update(0.0)  # the first readings, before anything is recorded
        self.bank.observations.sensors = sensing.by_field
        self._contacts_observed = not all(group.trusted for group in self.bank.groups)
        """Whether a controller may read the step's contacts (only the user's do)."""
        self.size = self.world.size
        self.steps = 0
        self.diverged_index = -1
        self.t = 0.0
        self.force = np.zeros(self.n)
        self.torque = np.zeros(self.n)
        # the tally keeps path length, tracking and peak speed (a chunk behind until read);
        # collisions and completion times are counted here as they happen
        self._metrics = Metrics(np.zeros(self.n), np.zeros(self.n), 0, np.zeros(self.n),
                                np.zeros(self.n, dtype=np.int64), np.full(self.n, np.nan))
        self._tally = MetricsTally(self._metrics, self.world.x, self.world.y)
        self._no_flags = np.zeros(self.n, dtype=bool)
        self._no_flags.flags.writeable = False
        self.reached = self._no_flags
        self.newly_completed = self._no_flags
        self.newly_stalled = self._no_flags
        self._all_done = not bool((self.bank.status == Path2D.ACTIVE).any())
        self._path_events = False
        # robot i is inside while -r_i <= x_i <= width + r_i (same for y); with the
        # smallest radius these bounds are sufficient for every robot at once
        r_min = float(self.radius.min()) if self.n else 0.0
        self._inside = (-r_min, self.size[0] + r_min, self.size[1] + r_min)

    @property
    def metrics(self) -> Metrics:
        """Per-robot path length, tracking error, peak speed, collisions and completion
        times, up to date with every step taken."""
        return self._tally.metrics

    @property
    def status(self) -> NDArray[np.int8]:
        """Path status per robot (Path2D.ACTIVE / COMPLETED / STALLED / EMPTY)."""
        return self.bank.status

    @property
    def pose(self) -> FloatArray:
        """Every robot's pose now as an (N, 3) array: x (m), y (m), theta (rad), world frame."""
        world = self.world
        return np.stack([world.x, world.y, world.theta], axis=1)

    @property
    def all_done(self) -> bool:
        """True when no robot is still following its path."""
        return self._all_done

    @property
    def path_events(self) -> bool:
        """True when the last step reached a waypoint or stalled a robot (see ``reached``,
        ``newly_completed``, ``newly_stalled``)."""
        return self._path_events

    def step(self) -> ContactEvents:
        """Advance one physics step; return the contacts that began or ended."""
        self.control_phase()
        self.world.step(self.dt, self.force, self.torque)
        return self.finish_step()

    def advance(self) -> None:
        """One physics step for a caller that reads only the motion, the controllers'
        outputs and the path flags (``compare``): :meth:`step` without a run's bookkeeping,
        the metrics' path length, tracking error and peak speed and the contact changes
        with their collision counts (the motion is the same: nothing fed back). Mixed
        with :meth:`step`, those leave out the advanced steps. The step's contacts are
        read only when some controller may look at them (one that is not the built-in
        :class:`~robotarena.scenarios.run.fleet.Fleet`, which never does); when they are
        not, ``world.contacts`` still holds those of the last step that read them."""
        self.control_phase()
        self.world.step(self.dt, self.force, self.torque, contacts=self._contacts_observed)
        self.advance_clock()

    def control_phase(self) -> None:
        """Step 1: on a control tick, new force and torque and the path flags."""
        self._path_events = False
        if self.steps % self.control_every == 0:
            if self.sensing is not None:
                self.sensing.update(self.t)
            self.force, self.torque = self.bank.control(self.control_dt, self.t)
            path = self.bank.path
            self.reached = path.reached
            self.newly_completed = path.newly_completed
            self.newly_stalled = path.newly_stalled
            # completion needs a reached waypoint; status changes only with these flags
            reached = path.any_reached or self.bank.any_finished
            stalled = path.any_stalled
            if reached or stalled:
                self._path_events = True
                if reached and self.newly_completed.any():
                    self.metrics.completion_time[self.newly_completed] = self.t
                self._all_done = not bool(np.count_nonzero(path.active))
        else:
            self.reached = self.newly_completed = self.newly_stalled = self._no_flags

    def finish_step(self) -> ContactEvents:
        """Step 3, after the world stepped: the clock, metrics and contact changes."""
        self.advance_clock()
        self.update_metrics()
        return self.contact_phase()

    def advance_clock(self) -> None:
        """Count the world step just taken (``steps``, ``t`` in s)."""
        self.steps += 1
        self.t = self.steps * self.dt

    def update_metrics(self) -> None:
        """Accumulate path length, tracking error and peak speed from the new state (the
        arithmetic runs a chunk of steps at a time: see :class:`MetricsTally`)."""
        world = self.world
        if self.n <= SMALL_FLEET:  # the floats, not the state arrays (made only when read)
            x, y, _, v, _ = world.floats()
            self._tally.add(x, y, self.bank.target_x, self.bank.target_y, v)
            return
        self._tally.add(world.x, world.y, self.bank.target_x, self.bank.target_y, world.v)

    def contact_phase(self) -> ContactEvents:
        """The contacts that began or ended in the last world step (robot index, partner
        code; see :class:`~robotarena.world.contacts.ContactEvents`); counts collisions."""
        events = self.world.contact_changes()
        if events.begin_a.size:
            np.add.at(self._metrics.collisions, events.begin_a, 1)
            robot_b = events.begin_b[events.begin_b >= 0]
            np.add.at(self._metrics.collisions, robot_b, 1)
        return events

    def divergence(self) -> str | None:
        """A message naming the first diverged robot, or None while the state is sound.

        When it returns a message, :attr:`diverged_index` is that robot's index.
        """
        world = self.world
        if self._all_sound():
            return None
        x, y, th, v, w = world.x, world.y, world.theta, world.v, world.w
        total = x + y + th + v + w
        width, height = self.size
        r = self.radius
        outside = (x < -r) | (x > width + r) | (y < -r) | (y > height + r)
        bad = ~np.isfinite(total) | outside
        if not bad.any():
            return None
        index = int(np.flatnonzero(bad)[0])
        self.diverged_index = index
        name = self.names[index]
        if not np.isfinite(total[index]):
            what = "non-finite state"
        else:
            what = f"left the arena at ({x[index]:.4g}, {y[index]:.4g}) m"
        return f"robot {name!r}: {what} at step {self.steps} (t = {self.t:.6g} s)"

    def _all_sound(self) -> bool:
        """True when every robot is surely finite and inside (robot i is inside while
        -r_i <= x_i <= width + r_i, likewise y; these bounds use the smallest radius);
        False sends :meth:`divergence` to its robot-by-robot check."""
        low, high_x, high_y = self._inside
        if self.n == 0:
            return True
        world = self.world
        if self.n > SMALL_FLEET:  # NaN fails every comparison
            x, y, th, v, w = world.x, world.y, world.theta, world.v, world.w
            return bool(x.min() >= low and x.max() <= high_x and y.min() >= low
                        and y.max() <= high_y and math.isfinite(th.sum() + v.sum() + w.sum()))
        # a few robots: Python floats beat numpy's reductions (about 1.5 us a call); the
        # sum is finite only if every value is, and then min and max are well defined
        xs, ys, ths, vs, ws = world.floats()
        if not math.isfinite(sum(xs) + sum(ys) + sum(ths) + sum(vs) + sum(ws)):
            return False
        return low <= min(xs) and max(xs) <= high_x and low <= min(ys) and max(ys) <= high_y

    def frame_state(self, t: float | None = None, trail: float = 0.0,
                    flash: float = 0.3) -> FrameState:
        """The state now as the renderer's snapshot, so ``Renderer.draw(sim)`` and
        ``render_frame(sim)`` draw a running simulation (see
        :mod:`robotarena.scenarios.run.live`; ``t`` must be None or :attr:`t`; no trail:
        a :class:`~robotarena.scenarios.run.live.LiveTrack` keeps one)."""
        return live_state(self, t, flash)

    def tracking_error_rms(self) -> FloatArray:
        """Root-mean-square distance robot to controller target so far, m."""
        steps = max(1, self.metrics.tracking_steps)
        return np.sqrt(self.metrics.tracking_sq / steps)

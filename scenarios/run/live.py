"""Frames of a running simulation: its state now as the renderer's snapshot, no run directory.

:func:`live_state` reads a :class:`~robotarena.scenarios.run.simulation.Simulation` as it
stands: poses, the controllers' moving targets, stalled robots, the pairs touching now (as
fresh contact flashes, where the recording would place them), the latest lidar hits and
odometry poses. It has no past, so it draws no trail. :class:`LiveTrack` keeps that past:
observed after every step (``run_scenario(..., on_step=track.observe)`` or by hand), it
stores the poses at the record ticks (the first step at or after each ``k / record.rate``,
as the runner records) and the contacts that began, so a frame it gives at a record tick
is the frame ``render`` draws from the run directory at that time, pixel for pixel.

World frame: metres, radians; times in s.
"""

from __future__ import annotations

import math
from collections import deque
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from robotarena.control import Path2D
from robotarena.scenarios.run.contact_points import contact_point
from robotarena.world import World, partner_name
from robotarena.world.obstacles import Obstacle
from robotarena.world.record.data_dictionary import format_time, time_decimals
from robotarena.world.render.scene import FloatArray, FrameState, RenderScene, RobotLook
from robotarena.world.render.style import RenderStyle

if TYPE_CHECKING:
    from numpy.typing import ArrayLike, NDArray

    from robotarena.scenarios.run.bank import ControlBank
    from robotarena.scenarios.run.sensing import Sensing
    from robotarena.scenarios.schema import Scenario

TIME_TOLERANCE = 1e-9  # s: a requested time this close to the simulation's is "now"


class Running(Protocol):
    """What a frame reads of a running simulation (a Simulation has all of it)."""

    scenario: Scenario
    names: list[str]
    robots: list[Any]
    world: World
    bank: ControlBank
    sensing: Sensing | None
    radius: FloatArray
    dt: float
    steps: int
    t: float

    @property
    def status(self) -> NDArray[np.int8]:
        """Path status per robot (Path2D codes)."""


def live_obstacles(sim: Running) -> tuple[Obstacle, ...]:
    """The arena's obstacles of ``sim``'s scenario."""
    return sim.scenario.arena.shapes()


def live_scene(sim: Running) -> RenderScene:
    """The static scene of ``sim``: the same one a run directory of its scenario gives."""
    looks = tuple(RobotLook(r.name, r.color, float(r.radius), (float(r.start[0]),
                            float(r.start[1])), tuple((float(p[0]), float(p[1])) for p in r.path))
                  for r in sim.robots)  # fmt: skip
    size = sim.scenario.arena.size
    return RenderScene((float(size[0]), float(size[1])), live_obstacles(sim), looks)


def live_style(sim: Running, size: tuple[int, int] | None = None) -> RenderStyle:
    """The scenario's render style, ``size`` (px) replacing its bound when given."""
    section = sim.scenario.render.model_dump()
    if size is not None:
        section["size"] = list(size)
    return RenderStyle.from_mapping(section)


def check_now(sim: Running, t: float | None) -> None:
    """A running simulation is drawn at its own time: ``t`` must be None or ``sim.t``."""
    if t is not None and not abs(float(t) - sim.t) <= TIME_TOLERANCE:
        raise ValueError(f"t = {t!r} s: a running simulation is drawn as it is now, at "
                         f"t = {sim.t:.6g} s; step it to the time wanted, or give t=None")


def _join(parts: list[NDArray[Any]], kind: type[np.generic]) -> NDArray[Any]:
    return np.concatenate(parts) if parts else np.zeros(0, kind)


def _sensed(sim: Running) -> dict[str, Any]:
    """The latest lidar hits and odometry poses of ``sim`` (as ``sensors.parquet`` has them)."""
    sensing = sim.sensing
    if sensing is None:
        return {}
    rows = sensing.carriers()
    poses, origins, scans = sensing.readings(rows)
    _, layout = sensing.ray_layout(rows)
    odo = np.full((len(sim.names), 3), np.nan)
    odo[rows] = poses
    xs, ys, owners = [], [], []
    for k, (scan, (angle_min, step, range_max)) in enumerate(zip(scans, layout, strict=True)):
        if scan is None or not math.isfinite(origins[k, 0]):
            continue
        reading = np.asarray(scan, dtype=np.float64)
        index = np.arange(reading.size)
        hit = reading < range_max
        direction = origins[k, 2] + angle_min + index[hit] * step
        xs.append(origins[k, 0] + reading[hit] * np.cos(direction))
        ys.append(origins[k, 1] + reading[hit] * np.sin(direction))
        owners.append(np.full(int(hit.sum()), int(rows[k]), dtype=np.int64))
    return {"lidar_x": _join(xs, np.float64), "lidar_y": _join(ys, np.float64),
            "lidar_robot": _join(owners, np.int64), "odo_x": odo[:, 0], "odo_y": odo[:, 1],
            "odo_theta": odo[:, 2]}


def contact_flash_points(sim: Running, a: ArrayLike, b: ArrayLike, x: FloatArray, y: FloatArray,
                         obstacles: tuple[Obstacle, ...]) -> tuple[FloatArray, FloatArray]:
    """Where each pair (robot ``a[k]``, partner code ``b[k]``) touches, from the positions
    ``x``, ``y`` (m): the point the recording's contact flashes use."""
    size = sim.scenario.arena.size
    arena = (float(size[0]), float(size[1]))
    px, py = [], []
    for i, code in zip(np.asarray(a).tolist(), np.asarray(b).tolist(), strict=True):
        other = partner_name(int(code), sim.names)
        positions = {other: (float(x[code]), float(y[code]))} if code >= 0 else {}
        point = contact_point((float(x[i]), float(y[i])), float(sim.radius[i]), other,
                              positions=positions, obstacles=obstacles, arena_size=arena)
        px.append(point[0])
        py.append(point[1])
    return np.array(px, dtype=np.float64), np.array(py, dtype=np.float64)


def _pose_now(sim: Running) -> tuple[FloatArray, FloatArray, FloatArray]:
    world = sim.world
    return (np.array(world.x, dtype=np.float64), np.array(world.y, dtype=np.float64),
            np.array(world.theta, dtype=np.float64))


def live_state(sim: Running, t: float | None = None, flash: float = 0.3) -> FrameState:
    """The snapshot of ``sim`` now: poses, targets, stalled robots, the latest sensor
    readings and, when ``flash`` > 0, every pair touching now as a fresh contact flash."""
    check_now(sim, t)
    x, y, theta = _pose_now(sim)
    contacts = sim.world.contacts
    fx, fy = (contact_flash_points(sim, contacts.a, contacts.b, x, y, live_obstacles(sim))
              if flash > 0 and contacts.a.size else (np.zeros(0), np.zeros(0)))
    return FrameState(
        t=sim.t, x=x, y=y, theta=theta,
        target_x=np.array(sim.bank.target_x, dtype=np.float64),
        target_y=np.array(sim.bank.target_y, dtype=np.float64),
        flash_x=fx, flash_y=fy, flash_age=np.zeros(fx.size),
        stalled=np.asarray(sim.status) == Path2D.STALLED, **_sensed(sim),
    )  # fmt: skip


class LiveTrack:
    """The recent past of a running simulation ``sim``, for frames with trails and flashes.

    Call :meth:`observe` after every ``sim.step()``; as ``run_scenario(...,
    on_step=track.observe)`` (no ``sim`` given: the run's, from its first step on). It
    keeps the poses of the record ticks within the last ``trail`` s and the contacts
    that began within the last ``flash`` s (``trail``/``flash`` default to the scenario's
    ``render`` section). :meth:`frame_state` is then the recording's frame at this time.
    """

    def __init__(self, sim: Running | None = None, trail: float | None = None,
                 flash: float | None = None) -> None:
        self._trail, self._flash = trail, flash
        self._poses: deque[tuple[float, FloatArray, FloatArray]] = deque()
        self._flashes: deque[tuple[float, float, float]] = deque()
        self._sim: Running | None = None
        if sim is not None:
            self._bind(sim)

    @property
    def sim(self) -> Running:
        """The tracked simulation (ValueError before the first :meth:`observe`)."""
        if self._sim is None:
            raise ValueError("LiveTrack: no simulation yet; give one, or observe(sim) first")
        return self._sim

    def _bind(self, sim: Running) -> None:
        style = live_style(sim)
        self._sim = sim
        self.trail = style.trail if self._trail is None else float(self._trail)
        self.flash = style.flash if self._flash is None else float(self._flash)
        self._ticks_per_step = float(sim.scenario.record.rate) * sim.dt
        self._decimals = time_decimals(sim.dt)
        self._obstacles = live_obstacles(sim)
        self._tick = self._record_tick(sim.steps - 1) if sim.steps > 0 else -1
        self._step = sim.steps - 1
        self._touching = np.zeros(0, dtype=np.int64)
        if sim.steps > 0:  # tracked from the middle of a run: pairs touching now began before
            self._touching = np.asarray(sim.world.contacts.key, dtype=np.int64)
        self.observe()

    def observe(self, sim: Running | None = None) -> None:
        """Take in the step just made. ``sim`` (as ``on_step`` passes it) must be the tracked
        one; a track made without one follows the first it is given, from that step on.
        ValueError if a step was missed: its contacts would be lost."""
        if self._sim is None and sim is not None:
            self._bind(sim)
            return
        tracked = self.sim
        if sim is not None and sim is not tracked:
            raise ValueError("LiveTrack.observe: this is not the simulation it tracks")
        sim = tracked
        if sim.steps == self._step:
            return
        if sim.steps != self._step + 1:
            raise ValueError(f"LiveTrack.observe: steps {self._step + 1} to {sim.steps - 1} "
                             "were not observed; call it after every step")
        self._step = sim.steps
        tick = self._record_tick(sim.steps)
        if tick > self._tick:
            self._tick = tick
            x, y, _ = _pose_now(sim)
            self._poses.append((sim.t, x, y))
            while len(self._poses) > 1 and self._poses[0][0] <= sim.t - self.trail:
                self._poses.popleft()  # the newest stays: contacts are placed from it
        self._take_contacts(sim)

    def _record_tick(self, step: int) -> int:
        """The runner's ``record_tick``: a pose is kept at the first step of each tick."""
        return math.floor(step * self._ticks_per_step + 1e-9)

    def _take_contacts(self, sim: Running) -> None:
        contacts = sim.world.contacts
        if not contacts.a.size:  # most steps of most runs: nothing touches
            self._touching = contacts.a
            self._prune_flashes(sim.t)
            return
        key = np.asarray(contacts.key, dtype=np.int64)
        began = ~np.isin(key, self._touching) if self._touching.size else np.ones(key.size, bool)
        self._touching = key
        if began.any() and self.flash > 0 and self._poses:
            when = float(format_time(sim.t, self._decimals))  # as events.csv has it
            _, x, y = self._poses[-1]  # the positions of the record tick at or before now
            px, py = contact_flash_points(sim, contacts.a[began], contacts.b[began], x, y,
                                          self._obstacles)
            self._flashes.extend((when, float(a), float(b)) for a, b in zip(px, py,
                                                                             strict=True))
        self._prune_flashes(sim.t)

    def _prune_flashes(self, t: float) -> None:
        while self._flashes and self._flashes[0][0] <= t - self.flash:
            self._flashes.popleft()

    def frame_state(self, t: float | None = None, trail: float | None = None,
                    flash: float | None = None) -> FrameState:
        """The snapshot now, with the trail and contact flashes of the recent past."""
        now = live_state(self.sim, t, 0.0)
        trail = self.trail if trail is None else min(float(trail), self.trail)
        flash = self.flash if flash is None else min(float(flash), self.flash)
        kept = [p for p in self._poses if p[0] > now.t - trail] if trail > 0 else []
        if not kept or kept[-1][0] != now.t:
            kept.append((now.t, now.x, now.y))
        shown = [f for f in self._flashes if f[0] > now.t - flash] if flash > 0 else []
        f_t = np.array([f[0] for f in shown], dtype=np.float64)
        return FrameState(
            t=now.t, x=now.x, y=now.y, theta=now.theta, target_x=now.target_x,
            target_y=now.target_y, trail_x=np.array([p[1] for p in kept]),
            trail_y=np.array([p[2] for p in kept]),
            trail_age=now.t - np.array([p[0] for p in kept]),
            flash_x=np.array([f[1] for f in shown], dtype=np.float64),
            flash_y=np.array([f[2] for f in shown], dtype=np.float64),
            flash_age=np.maximum(0.0, now.t - f_t), stalled=now.stalled,
            lidar_x=now.lidar_x, lidar_y=now.lidar_y, lidar_robot=now.lidar_robot,
            odo_x=now.odo_x, odo_y=now.odo_y, odo_theta=now.odo_theta,
        )  # fmt: skip

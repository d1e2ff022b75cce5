"""The control bank: every robot's controller, its path follower and its speed loops.

One control period (:meth:`ControlBank.control`), for all N robots at once:

1. the path follower (Path2D) moves each robot's virtual target along its current
   segment, checks waypoint arrival and stalls (completion and stall detection serve
   every controller, built-in or not);
2. each controller group gets its :class:`~robotarena.control.contract.Observation` and
   returns speed targets or a wrench (user outputs are checked: type, shape, finite);
3. robots that are done get zero speed targets, whatever their controller returned;
4. the PIDSat speed loops turn speed targets into force and torque; wrench robots take
   their controller's force and torque instead;
5. force and torque are clamped to each robot's limits.

Every stage is a few numpy calls over all robots; the only Python loop is over the
controller groups (one when every robot uses the built-in modes).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from robotarena.control import SCALAR_MAX, Path2D, PIDSat, fclamp
from robotarena.control._arrays import FloatArray, Numeric
from robotarena.control.contract import ArenaInfo, RobotSpecs
from robotarena.scenarios.run.completion import (
    Completion,
    TaskError,
    stall_rule,
    task_kind,
)
from robotarena.scenarios.run.lane import lane_for
from robotarena.scenarios.run.observe import ObservationBuilder
from robotarena.scenarios.run.outputs import (
    ControllerError,
    ControllerGroup,
    checked,
    done_of,
    text,
    where,
)

if TYPE_CHECKING:
    from robotarena.scenarios.parts.resolve import ResolvedRobot
    from robotarena.world.models import World


Wrenches = tuple[FloatArray, FloatArray, NDArray[np.bool_] | None]
"""Force (N), torque (N m) and which robots they drive (None: all of them)."""


class _Pid(Protocol):
    kp: float
    ki: float
    kd: float
    saturation: float
    antiwindup: bool


def _arr(values: Sequence[float]) -> FloatArray:
    return np.asarray(values, dtype=np.float64)


def _antiwindup(flags: list[bool]) -> bool:
    if len(set(flags)) > 1:
        raise ValueError("antiwindup must be the same for every robot of a scenario "
                         f"(got {sorted(set(flags))})")
    return flags[0] if flags else True


def speed_loop(configs: Sequence[_Pid]) -> PIDSat:
    """One PIDSat over N robots from their ``linear_speed`` or ``angular_speed`` sections."""
    return PIDSat(_arr([c.kp for c in configs]), _arr([c.ki for c in configs]),
                  _arr([c.kd for c in configs]), _arr([c.saturation for c in configs]),
                  antiwindup=_antiwindup([bool(c.antiwindup) for c in configs]))


class ControlBank:
    """Controllers, path followers and speed loops of N robots (see the module docstring).

    Args:
        robots: the resolved robots, scenario order (their ``control`` sections give the
            path follower's and the speed loops' parameters).
        specs: their :class:`RobotSpecs`.
        world: the world they live in (its state arrays are read each period).
        groups: the controllers, covering every robot exactly once.
        arena: what controllers know of the arena.
        seed: the scenario seed; group i's ``rng`` is ``default_rng([seed, i])``.
        sources: the text of the files that success functions name (path -> text).
        trust: whether those functions may be imported (see robotarena.scenarios.guard.trust).
    """

    def __init__(self, robots: Sequence[ResolvedRobot], specs: RobotSpecs, world: World,
                 groups: Sequence[ControllerGroup], arena: ArenaInfo, seed: int,
                 sources: Mapping[str, str] | None = None, trust: bool | None = None) -> None:
        self.n = n = len(robots)
        ctl = [r.control for r in robots]
        motion = [c.motion for c in ctl]
        stall = [stall_rule(r) for r in robots]
        self.path = Path2D(_arr([m.v_max for m in motion]), _arr([m.accel for m in motion]),
                           _arr([m.decel for m in motion]), _arr([m.threshold for m in motion]),
                           stall_timeout=_arr([s[0] for s in stall]),
                           progress_distance=_arr([s[1] for s in stall]))
        paths = [[tuple(p) for p in r.path] for r in robots]
        self.path.set_paths(paths)
        starts = np.array([r.start for r in robots], dtype=np.float64).reshape(-1, 3)
        self.path.start(starts[:, :2])
        self.path.release(np.array([task_kind(r) == "free" for r in robots], dtype=bool))
        goals = np.array([p[-1] if p else tuple(s[:2]) for p, s in zip(paths, starts,
                                                                       strict=True)],
                         dtype=np.float64).reshape(-1, 2)
        self.linear = speed_loop([c.linear_speed for c in ctl])
        self.angular = speed_loop([c.angular_speed for c in ctl])
        self.max_force = specs.max_force
        self.max_torque = specs.max_torque
        # clamping to +-inf changes nothing (NaN stays NaN), so skip it when unlimited
        self._limit_force = bool(np.isfinite(self.max_force).any())
        self._limit_torque = bool(np.isfinite(self.max_torque).any())
        self._max_force: list[float] = self.max_force.tolist()
        self._max_torque: list[float] = self.max_torque.tolist()
        self.target_x = starts[:, 0].copy()
        self.target_y = starts[:, 1].copy()
        self._speed_targets: tuple[Any, Any] = (np.zeros(n), np.zeros(n))
        self.groups = list(groups)
        rows = [g.view.rows for g in self.groups]
        covered = np.sort(np.concatenate(rows)) if rows else np.zeros(0, dtype=np.int64)
        if not np.array_equal(covered, np.arange(n)):
            raise ValueError("controller groups must cover every robot exactly once")
        whole = len(self.groups) == 1 and self.groups[0].view.whole
        self._single = self.groups[0] if whole else None
        self.observations = ObservationBuilder(world, self.path, paths, goals)
        self.arena = arena
        self.seed = seed
        self._reset_done = False
        self.completion = (Completion(robots, specs, self.path, sources, trust)
                           if Completion.needed(robots) else None)
        """Goals, success functions and controllers' ``done`` (None: paths only)."""
        self.any_finished = False
        """Whether the last period completed a robot other than at its last waypoint."""
        self._lane = lane_for(self) if self.completion is None else None
        """The steady periods' float lane (:mod:`robotarena.scenarios.run.lane`), or None."""

    @property
    def v_target(self) -> FloatArray:
        """The speed loops' last heading-speed targets, m/s, (N,) (0 for done robots)."""
        return np.asarray(self._speed_targets[0], dtype=np.float64)

    @property
    def w_target(self) -> FloatArray:
        """The speed loops' last turn-rate targets, rad/s, (N,) (0 for done robots)."""
        return np.asarray(self._speed_targets[1], dtype=np.float64)

    @property
    def status(self) -> NDArray[np.int8]:
        """Per-robot path status (Path2D.ACTIVE, COMPLETED, STALLED, EMPTY)."""
        return self.path.status

    def reset(self, dt: float) -> None:
        """Call every controller's ``reset`` (once, before the first control period)."""
        self._reset_done = True
        for i, group in enumerate(self.groups):
            rng = np.random.default_rng([self.seed, i])
            view = group.view
            try:
                group.controller.reset(list(view.names), view.spec, dt, rng, self.arena)
            except KeyboardInterrupt:
                raise
            except BaseException as exc:  # SystemExit too: a controller cannot end the run
                raise group.failure(f"raised {type(exc).__name__} in reset(){where(exc)}"
                                    f"{text(exc)}") from exc

    def _compute(self, group: ControllerGroup) -> object:
        obs = self.observations.observation(group.view)
        try:
            return group.controller.compute(obs)
        except (ControllerError, KeyboardInterrupt):
            raise
        except BaseException as exc:  # SystemExit, GeneratorExit: failed, never a success
            raise group.failure(f"raised {type(exc).__name__} in compute(){where(exc)}"
                                f"{text(exc)}") from exc

    def control(self, dt: float, t: float) -> tuple[FloatArray, FloatArray]:
        """Force (N) and torque (N m) for every robot from the world's state at time ``t``
        (s), for the control period ``dt`` (s)."""
        lane = self._lane
        if lane is not None and self._reset_done:
            steady = lane.control(dt)
            if steady is not None:
                return steady
        if not self._reset_done:
            self.reset(dt)
        world = self.observations.world
        v, w = world.v, world.w
        path = self.path
        xt, yt = path.evaluate_arrays(dt, (world.x, world.y, world.theta))
        if path.any_reached or path.any_stalled:
            self.observations.refresh_status()
        self.observations.begin(t, dt, path.target)
        wrench: Wrenches | None = None
        done: NDArray[np.bool_] | None = None
        single = self._single
        if single is not None and single.trusted:
            # Any: what a trusted (built-in) controller returns, read without checks
            out: Any = self._compute(single)
            v_t, w_t = out.v, out.w
            if out.target_x is not None:
                xt, yt = out.target_x, out.target_y
        elif single is not None:
            out = self._compute(single)
            is_wrench, a, b, gx, gy = checked(single, out)
            if gx is not None and gy is not None:
                xt, yt = gx, gy
            if is_wrench:
                wrench = (a, b, None)
                v_t, w_t = v, w  # the speed loops idle (zero error) while unused
            else:
                v_t, w_t = a, b
            done = done_of(single, out)
        else:
            v_t, w_t, xt, yt, wrench, done = self._dispatch(xt, yt, v, w)
        self.any_finished = False
        if self.completion is not None or done is not None:
            self.any_finished = self._settle(done, xt, yt)
        if wrench is None and self.n <= SCALAR_MAX:
            vt = v_t if type(v_t) is list else np.asarray(v_t, dtype=np.float64).tolist()
            wt = w_t if type(w_t) is list else np.asarray(w_t, dtype=np.float64).tolist()
            return self.close_loops(dt, xt, yt, vt, wt, v.tolist(), w.tolist())
        if not path.all_active:  # cached by the path until a status changes
            holding = ~path.active
            v_t = np.where(holding, 0.0, v_t)
            w_t = np.where(holding, 0.0, w_t)
        force = np.asarray(self.linear.evaluate(dt, v_t, v))
        torque = np.asarray(self.angular.evaluate(dt, w_t, w))
        if wrench is not None:  # done robots keep the speed loops' hold
            wrench_force, wrench_torque, mask = wrench
            use = path.active if mask is None else mask & path.active
            force = np.where(use, wrench_force, force)
            torque = np.where(use, wrench_torque, torque)
        self.target_x, self.target_y = xt, yt
        self._speed_targets = (v_t, w_t)
        if self._limit_force:
            force = np.minimum(np.maximum(force, -self.max_force), self.max_force)
        if self._limit_torque:
            torque = np.minimum(np.maximum(torque, -self.max_torque), self.max_torque)
        return force, torque

    def _settle(self, done: NDArray[np.bool_] | None, xt: Numeric, yt: Numeric) -> bool:
        """Complete the robots that are done now (goals, success functions, ``done``)."""
        if self.completion is None:  # plain path tasks: only a controller's done
            assert done is not None
            finished = self.path.finish(done, np.asarray(xt, dtype=np.float64),
                                        np.asarray(yt, dtype=np.float64))
            if finished.any():
                self.observations.refresh_status()
            return bool(finished.any())
        world = self.observations.world
        try:
            return self.completion.settle(self.observations, done, xt, yt, world.x, world.y)
        except TaskError as exc:
            raise ControllerError(str(exc)) from exc

    def close_loops(self, dt: float, xt: FloatArray, yt: FloatArray, vt: list[float],
                    wt: list[float], v: list[float], w: list[float]
                    ) -> tuple[FloatArray, FloatArray]:
        """The hold, both speed loops and the limits of the array path of :meth:`control`,
        on Python floats robot by robot (N <= SCALAR_MAX): bitwise the same force (N) and
        torque (N m) from the targets ``xt``, ``yt`` (m), speed targets ``vt``, ``wt``
        (m/s, rad/s) and measured speeds ``v``, ``w``."""
        path = self.path
        if not path.all_active:
            active = path.active.tolist()
            vt = [a if on else 0.0 for a, on in zip(vt, active, strict=True)]
            wt = [a if on else 0.0 for a, on in zip(wt, active, strict=True)]
        force = self.linear.evaluate_floats(dt, [a - b for a, b in zip(vt, v, strict=True)])
        torque = self.angular.evaluate_floats(dt, [a - b for a, b in zip(wt, w, strict=True)])
        if self._limit_force:
            force = fclamp(force, self._max_force)
        if self._limit_torque:
            torque = fclamp(torque, self._max_torque)
        self.target_x, self.target_y = xt, yt
        self._speed_targets = (vt, wt)  # lists: arrays only when read
        return np.array(force), np.array(torque)

    def _dispatch(self, xt: FloatArray, yt: FloatArray, v: FloatArray, w: FloatArray
                  ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, Wrenches | None,
                             NDArray[np.bool_] | None]:
        """Several groups: gather their outputs (and any ``done``) into (N,) arrays."""
        n = self.n
        v_t, w_t = np.zeros(n), np.zeros(n)
        tx, ty = xt.copy(), yt.copy()
        wrench: tuple[FloatArray, FloatArray, NDArray[np.bool_]] | None = None
        done: NDArray[np.bool_] | None = None
        for group in self.groups:
            out = self._compute(group)
            sel = group.view.select
            if group.trusted:
                is_wrench, a, b = False, out.v, out.w  # type: ignore[attr-defined]
                gx, gy = out.target_x, out.target_y  # type: ignore[attr-defined]
            else:
                is_wrench, a, b, gx, gy = checked(group, out)
                flags = done_of(group, out)
                if flags is not None:
                    if done is None:
                        done = np.zeros(n, dtype=bool)
                    done[sel] = flags
            if is_wrench:
                if wrench is None:
                    wrench = (np.zeros(n), np.zeros(n), np.zeros(n, dtype=bool))
                wrench[0][sel], wrench[1][sel], wrench[2][sel] = a, b, True
                v_t[sel], w_t[sel] = v[sel], w[sel]
            else:
                v_t[sel], w_t[sel] = a, b
            if gx is not None:
                tx[sel], ty[sel] = gx, gy
        return v_t, w_t, tx, ty, wrench, done

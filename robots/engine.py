"""The engine cylinder: pymunk circle bodies that reproduce Cart2D while free.

Each robot is a dynamic pymunk body (mass M, moment ``M r^2 / 2``) with one
circle shape, plus a shapeless kinematic *rail* body joined to it by a
``GrooveJoint`` (anchor at the robot centre, ``max_bias = 0``,
``max_force = grip M g``). Per step:

1. From the state after the previous step (heading ``th0``, velocity vector,
   turn rate ``w0``) compute the heading the engine will reach after its
   position update, ``th1 = th0 + w0 dt``, and the slides' speed updates
   ``v1 = vf (1 - b dt / M) + dt F / M`` (``vf`` = velocity along ``th0``) and
   ``w1 = w0 (1 - beta dt / Iz) + dt T / Iz``.
2. Apply the longitudinal force that brings the speed along ``th1`` to ``v1``,
   and the torque ``Iz (w1 - w0) / dt``; turn each rail to ``th1``.
3. ``space.step(dt)``: the engine moves the body with its old velocity (as the
   slides do), adds the force, and the groove joint removes the lateral
   velocity inside the contact solver, up to the Coulomb limit.

So a robot that touches nothing follows Cart2D to rounding, and a robot
pushed sideways holds until the push exceeds ``grip M g`` and then slides.

The rails live in a space of their own (``EngineCylinders._rail_space``) that is
never stepped: a joint may join bodies of two spaces, the rails need no integration
(their heading is set before every step), and so the robot space's batch read and
force write cover the N robots only, while one batch write sets the N rail headings.
State moves through ``pymunk.batch`` in one read and two writes per step (a lone robot's
state is read from and written to its bodies: :meth:`EngineCylinders.apply`).
Units SI, world frame (x right, y up), theta counter-clockwise from +x.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable, Sequence

import numpy as np
import pymunk
import pymunk.batch as batch
from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray
from robotarena.robots.bodies import ROBOT_COLLISION_TYPE, build_cylinders, place_at_rest
from robotarena.robots.cart2d import SCALAR_MAX
from robotarena.robots.drive import SpeedFactors, drive, heading_speed
from robotarena.robots.spec import RobotSpec

_READ = (batch.BodyFields.ANGLE | batch.BodyFields.POSITION | batch.BodyFields.VELOCITY
         | batch.BodyFields.ANGULAR_VELOCITY)
_WRITE = batch.BodyFields.FORCE | batch.BodyFields.TORQUE
_RAIL_WRITE = batch.BodyFields.ANGLE
_READ_STRIDE = 6   # angle, x, y, vx, vy, w
_WRITE_STRIDE = 3  # fx, fy, torque


# the property setters themselves: pymunk's bodies route ``body.x = ...`` through a
# Python-level __setattr__ first, which doubles the cost of a write (0.45 against 1 us)
_set_force: Callable[[pymunk.Body, tuple[float, float]], None] = pymunk.Body.force.fset  # type: ignore[attr-defined]
_set_torque: Callable[[pymunk.Body, float], None] = pymunk.Body.torque.fset  # type: ignore[attr-defined]
_set_angle: Callable[[pymunk.Body, float], None] = pymunk.Body.angle.fset  # type: ignore[attr-defined]


def _one(value: ArrayLike) -> float:
    """The float of a one-robot input (an array of one value, or a number)."""
    if type(value) is np.ndarray and value.dtype == np.float64:
        return float(value.item())  # ValueError unless it holds exactly one value
    return float(_per_robot(value, 1)[0])


def _per_robot(values: ArrayLike, n: int) -> FloatArray:
    """``values`` as a float array (n,) (a scalar is broadcast)."""
    array = np.asarray(values, dtype=np.float64)
    return array if array.shape == (n,) else np.broadcast_to(array, (n,))


STATE_ROWS = ("theta", "x", "y", "vx", "vy", "w", "cos_theta", "sin_theta", "heading_speed")
"""The state arrays of :class:`EngineCylinders`, in the order of their rows."""


class _StateRow:
    """One state array of the scalar path, made (with the others) from the floats when first
    read after a refresh. A non-data descriptor: on the array path ``refresh`` sets plain
    instance attributes of the same names, which take precedence at no cost."""

    def __init__(self, index: int, doc: str) -> None:
        self.index = index
        self.__doc__ = doc

    def __get__(self, obj: EngineCylinders | None, owner: type | None = None) -> FloatArray:
        if obj is None:
            return self  # type: ignore[return-value]  # the class attribute (docs)
        return obj._arrays()[self.index]


class EngineCylinders:
    """N robots as pymunk cylinders in an existing space.

    The robot bodies must be the first dynamic/kinematic bodies added to ``space``,
    in the given order; static bodies may be added before or after. Construct this
    before adding any other non-static body. The grip joints are added to ``space``;
    their rails to a private space of their own, which nothing else may touch: its batch
    write assumes exactly the N rails (even reading its ``static_body`` would add a row).

    State (after :meth:`refresh`): ``theta``, ``x``, ``y``, ``vx``, ``vy``, ``w``,
    ``cos_theta``, ``sin_theta``, ``heading_speed``, arrays (N,) in rad, m, m/s, rad/s
    (on the scalar path made from the floats when first read; :meth:`floats` gives the
    pose and speeds as lists without making them).
    ``scalar`` (True up to :data:`SCALAR_MAX` robots) says whether the step's arithmetic
    runs on floats, robot by robot, or on arrays; either gives the same numbers, and
    state moves through ``pymunk.batch`` either way (one read, two writes per step).

    Args:
        space: the pymunk space (gravity must be zero: the plane is horizontal).
        specs: one :class:`RobotSpec` per robot.
        starts: array (N, 3) of start poses ``(x, y, theta)`` in m, m, rad.
        contact_friction: Coulomb friction of robot shapes against others.
    """

    def __init__(
        self,
        space: pymunk.Space,
        specs: Sequence[RobotSpec],
        starts: ArrayLike,
        contact_friction: float = 0.3,
    ) -> None:
        pose = np.asarray(starts, dtype=np.float64).reshape(-1, 3)
        if pose.shape[0] != len(specs):
            raise ValueError(f"starts has {pose.shape[0]} poses for {len(specs)} specs")
        self.space = space
        self.specs = list(specs)
        self.n = len(self.specs)
        self.scalar = self.n <= SCALAR_MAX
        self.mass = np.array([s.mass for s in self.specs])
        self.radius = np.array([s.radius for s in self.specs])
        self.b = np.array([s.linear_friction for s in self.specs])
        self.beta = np.array([s.angular_friction for s in self.specs])
        self.moment = 0.5 * self.mass * self.radius * self.radius
        self._rail_space = pymunk.Space()
        self.bodies, self.shapes, self.rails, self.joints = build_cylinders(
            space, self._rail_space, self.specs, pose.tolist(), contact_friction)
        self._ids = [body.id for body in self.bodies]
        self._rail_ids = [rail.id for rail in self.rails]
        self._buf = batch.Buffer()
        self._write_buf = batch.Buffer()
        self._write = np.zeros(0)
        self._write_view = self._write.data
        self._rail_buf = batch.Buffer()
        self._rail_angle = pose[:, 2].copy()  # rail headings; the buffer below views it
        self._rail_buf.set_float_buf(self._rail_angle)
        self._rail_view = self._rail_angle.data
        self._rows = 0
        # the robots' rows of the batch buffers as floats (the scalar path)
        self._unpack = struct.Struct(f"{_READ_STRIDE * self.n}d")
        self._pack_forces = struct.Struct(f"{_WRITE_STRIDE * self.n}d")
        self._pack_rails = struct.Struct(f"{self.n}d")
        self.body_ids = np.array(self._ids, dtype=np.uint64)
        self._factors_dt = 0.0
        self._factors: SpeedFactors | None = None  # all robots' (arrays), set per dt
        self._robot_factors: list[SpeedFactors] = []  # each robot's (floats)
        self._values: list[float] = []  # scalar path: the state, 9 floats per robot
        self._state: tuple[FloatArray, ...] | None = None  # the state arrays, once made
        self._trig_ahead: tuple[FloatArray, FloatArray] | None = None  # cos, sin of th1
        self._check_layout()
        self.refresh()

    def _check_layout(self) -> None:
        """Map batch rows to bodies: robots must occupy rows 0..N-1 of the space, rails
        every row of the rail space."""
        buf = batch.Buffer()
        batch.get_space_bodies(self.space, batch.BodyFields.BODY_ID, buf)
        ids = np.frombuffer(buf.int_buf(), dtype=np.uintp).copy()
        buf.clear()
        batch.get_space_bodies(self._rail_space, batch.BodyFields.BODY_ID, buf)
        rail_ids = np.frombuffer(buf.int_buf(), dtype=np.uintp)
        if ids[: self.n].tolist() != self._ids or rail_ids.tolist() != self._rail_ids:
            raise RuntimeError("EngineCylinders: the robots must be the first non-static "
                               "bodies added to the space, the rails the only ones of "
                               "the rail space")

    def _sync_rows(self) -> None:
        """(Re)build the write buffer when the space's body count changed."""
        raw = np.frombuffer(self._buf.float_buf(), dtype=np.float64)
        rows = raw.size // _READ_STRIDE
        self._check_layout()
        self._write = np.zeros((rows, _WRITE_STRIDE))
        self._write_view = self._write.data
        self._rows = rows
        self._write_buf.set_float_buf(self._write)
        self._trig_ahead = None

    def refresh(self) -> None:
        """Read the state of every robot from the engine into the state arrays.

        One batch read (a lone robot: its body's attributes, which cost less); the state
        arrays are fresh each call (earlier ones stay valid).
        """
        if self.n == 1:  # a lone robot's attributes cost less than the batch read
            body = self.bodies[0]
            th = body.angle
            (x, y), (vx, vy) = body.position, body.velocity
            c, s = math.cos(th), math.sin(th)
            self._values = [th, x, y, vx, vy, body.angular_velocity, c, s,
                            heading_speed(vx, vy, c, s)]
            self._state = None
            return
        buf = self._buf
        buf.clear()
        batch.get_space_bodies(self.space, _READ, buf)
        raw = buf.float_buf()
        if len(raw) != self._rows * _READ_STRIDE * 8:  # bytes of float64
            self._sync_rows()
        if self.scalar:
            self._refresh_scalar(self._unpack.unpack_from(raw))
        else:
            values = np.frombuffer(raw, dtype=np.float64)
            # plain attributes on the array path: they shadow the _StateRow descriptors
            self.__dict__.update(zip(STATE_ROWS, self._refresh_arrays(
                values[: self.n * _READ_STRIDE]), strict=True))

    def place(self, rows: Sequence[int], poses: Sequence[Sequence[float]]) -> None:
        """Put robots ``rows`` at ``poses`` ``(x, y, theta)`` (m, m, rad), at rest, as if
        just built there (see :func:`~robotarena.robots.bodies.place_at_rest`); the state
        is read anew."""
        place_at_rest(self.space, self.specs, self.bodies, self.rails, self.joints, rows, poses)
        for row, pose in zip(rows, poses, strict=True):
            self._rail_angle[row] = pose[2]  # in place: the rail buffer views this array
        self.refresh()

    def _refresh_scalar(self, values: Sequence[float]) -> None:
        """The state as floats (9 per robot) from the read values (6 per robot), robot by
        robot; the state arrays are made from them when first read."""
        out: list[float] = []
        for i in range(self.n):
            th, x, y, vx, vy, w = values[_READ_STRIDE * i:_READ_STRIDE * (i + 1)]
            c, s = math.cos(th), math.sin(th)
            out += (th, x, y, vx, vy, w, c, s, heading_speed(vx, vy, c, s))
        self._values = out
        self._state = None

    theta = _StateRow(0, "Heading, rad, (N,).")
    x = _StateRow(1, "x, m, (N,).")
    y = _StateRow(2, "y, m, (N,).")
    vx = _StateRow(3, "Velocity along x, m/s, (N,).")
    vy = _StateRow(4, "Velocity along y, m/s, (N,).")
    w = _StateRow(5, "Turn rate, rad/s, (N,).")
    cos_theta = _StateRow(6, "cos(theta), (N,).")
    sin_theta = _StateRow(7, "sin(theta), (N,).")
    heading_speed = _StateRow(8, "Speed along the heading, m/s (the slides' v), (N,).")

    def _arrays(self) -> tuple[FloatArray, ...]:
        """The 9 state arrays (N,) of the last refresh (made once from the floats)."""
        state = self._state
        if state is None:
            state = self._state = tuple(np.array(self._values).reshape(self.n, 9).T)
        return state

    def floats(self) -> tuple[list[float], list[float], list[float], list[float], list[float]]:
        """The state of the last refresh as lists of floats (N <= SCALAR_MAX): ``x``, ``y``
        (m), ``theta`` (rad), heading speed (m/s), turn rate (rad/s), one per robot."""
        if not self.scalar:
            return (self.x.tolist(), self.y.tolist(), self.theta.tolist(),
                    self.heading_speed.tolist(), self.w.tolist())
        values = self._values
        return values[1::9], values[2::9], values[0::9], values[8::9], values[5::9]

    def _refresh_arrays(self, raw: FloatArray) -> FloatArray:
        """The state rows (9, N) from the read values, as arrays of all robots."""
        n = self.n
        # one transposing copy: rows angle, x, y, vx, vy, w, then cos, sin, heading speed
        state = np.empty((9, n))
        state[:6] = raw.reshape(n, _READ_STRIDE).T
        theta, vx, vy = state[0], state[3], state[4]
        ahead = self._trig_ahead
        if ahead is not None and (theta == self._rail_angle).all():
            # the engine reached the predicted headings (always so unless a contact's
            # position correction turned a robot): reuse apply()'s cos and sin
            state[6], state[7] = ahead
        else:
            np.cos(theta, out=state[6])
            np.sin(theta, out=state[7])
        self._trig_ahead = None
        state[8] = heading_speed(vx, vy, state[6], state[7])
        return state

    @property
    def lateral_speed(self) -> FloatArray:
        """Speed to the left of the heading, m/s (zero while the grip holds)."""
        return -self.vx * self.sin_theta + self.vy * self.cos_theta

    def _speed_factors(self, dt: float) -> SpeedFactors:
        """Per-robot factors of the speed updates for step ``dt``, computed once per dt.

        Same arithmetic as :func:`linear_speed_update` (``1 - b dt / M``), so ``v1`` and
        ``w1`` stay bitwise equal to Cart2D's speed updates.
        """
        k = self._factors
        if dt != self._factors_dt or k is None:
            k = SpeedFactors(1 - self.b * dt / self.mass, 1 - self.beta * dt / self.moment,
                             self.mass, self.moment, self.mass / dt, self.moment / dt)
            self._factors = k
            columns = zip(k.lin_keep.tolist(), k.ang_keep.tolist(), k.mass.tolist(),
                          k.moment.tolist(), k.mass_dt.tolist(), k.moment_dt.tolist(),
                          strict=True)
            self._robot_factors = [SpeedFactors(*c) for c in columns]
            self._factors_dt = dt
        return k

    def apply(
        self,
        dt: float,
        force: ArrayLike,
        torque: ArrayLike,
        external_force: ArrayLike | None = None,
    ) -> None:
        """Set the engine forces for the next ``space.step(dt)``.

        Args:
            dt: the step the engine will take, s.
            force: driving force along the heading, N, shape (N,).
            torque: driving torque, N m, shape (N,).
            external_force: optional extra world-frame force (N, 2) in N (a push).
        """
        n = self.n
        if n == 1:
            # onto the bodies: 2.4 against 3.8 us for the two batch writes (from two robots
            # the batch wins); its state is read from the body too (see refresh)
            self._apply_one(dt, force, torque, external_force)
            return
        f = _per_robot(force, n)
        t = _per_robot(torque, n)
        ext = (None if external_force is None
               else np.asarray(external_force, dtype=np.float64).reshape(n, 2))
        self._speed_factors(dt)
        if self.scalar:
            self._apply_scalar(dt, f.tolist(), t.tolist(), None if ext is None else ext.tolist())
        else:
            self._apply_arrays(dt, f, t, ext)
        batch.set_space_bodies(self.space, _WRITE, self._write_buf)
        batch.set_space_bodies(self._rail_space, _RAIL_WRITE, self._rail_buf)

    def _apply_arrays(self, dt: float, force: FloatArray, torque: FloatArray,
                      ext: FloatArray | None) -> None:
        """:meth:`apply`'s arithmetic on arrays of all robots, into the write buffers."""
        assert self._factors is not None
        th1, c1, s1, fx, fy, torque_z = drive(self.theta, self.vx, self.vy, self.w,
                                              self.heading_speed, force, torque, dt,
                                              self._factors, np.cos, np.sin)
        n, out = self.n, self._write
        self._rail_angle[:] = th1  # in place: the rail buffer views this array
        self._trig_ahead = (c1, s1)
        out[:n, 0] = fx
        out[:n, 1] = fy
        out[:n, 2] = torque_z
        if ext is not None:
            out[:n, 0] += ext[:, 0]
            out[:n, 1] += ext[:, 1]

    def _apply_one(self, dt: float, force: ArrayLike, torque: ArrayLike,
                   external_force: ArrayLike | None) -> None:
        """:meth:`_apply_scalar` for a lone robot, straight onto its bodies."""
        if dt != self._factors_dt:
            self._speed_factors(dt)
        th, _, _, vx, vy, w, _, _, v = self._values
        th1, _, _, fx, fy, torque_z = drive(th, vx, vy, w, v, _one(force), _one(torque), dt,
                                            self._robot_factors[0], math.cos, math.sin)
        if external_force is not None:
            push = np.asarray(external_force, dtype=np.float64).reshape(2).tolist()
            fx += push[0]
            fy += push[1]
        _set_force(self.bodies[0], (fx, fy))
        _set_torque(self.bodies[0], torque_z)
        _set_angle(self.rails[0], th1)

    def _apply_scalar(self, dt: float, force: list[float], torque: list[float],
                      ext: list[list[float]] | None) -> None:
        """:meth:`apply`'s arithmetic on floats, robot by robot, into the write buffers."""
        values, factors = self._values, self._robot_factors
        rows: list[float] = []
        rails: list[float] = []
        for i in range(self.n):
            th, _, _, vx, vy, w, _, _, v = values[9 * i:9 * (i + 1)]
            th1, _, _, fx, fy, torque_z = drive(th, vx, vy, w, v, force[i], torque[i], dt,
                                                factors[i], math.cos, math.sin)
            if ext is not None:
                fx += ext[i][0]
                fy += ext[i][1]
            rows += (fx, fy, torque_z)
            rails.append(th1)
        self._pack_forces.pack_into(self._write_view, 0, *rows)  # the robots' rows come first
        self._pack_rails.pack_into(self._rail_view, 0, *rails)


__all__ = ["EngineCylinders", "ROBOT_COLLISION_TYPE", "SCALAR_MAX",
           "SpeedFactors", "drive", "heading_speed"]

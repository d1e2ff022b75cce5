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
State moves through ``pymunk.batch`` in one read and two writes per step.
Units SI, world frame (x right, y up), theta counter-clockwise from +x.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pymunk
import pymunk.batch as batch
from numpy.typing import ArrayLike, NDArray

from robotarena.robots.spec import GRAVITY, RobotSpec

FloatArray = NDArray[np.float64]

_READ = (batch.BodyFields.ANGLE | batch.BodyFields.POSITION | batch.BodyFields.VELOCITY
         | batch.BodyFields.ANGULAR_VELOCITY)
_WRITE = batch.BodyFields.FORCE | batch.BodyFields.TORQUE
_RAIL_WRITE = batch.BodyFields.ANGLE
_READ_STRIDE = 6   # angle, x, y, vx, vy, w
_WRITE_STRIDE = 3  # fx, fy, torque
_GROOVE_HALF_LENGTH = 1.0e4  # m; the rail only fixes a direction, its extent must not clamp

ROBOT_COLLISION_TYPE = 1
"""pymunk collision type of robot shapes."""


class EngineCylinders:
    """N robots as pymunk cylinders in an existing space.

    The robot bodies must be the first dynamic/kinematic bodies added to ``space``,
    in the given order; static bodies may be added before or after. Construct this
    before adding any other non-static body. The grip joints are added to ``space``;
    their rails to a private space of their own, which nothing else may touch: its batch
    write assumes exactly the N rails (even reading its ``static_body`` would add a row).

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
        self.mass = np.array([s.mass for s in self.specs])
        self.radius = np.array([s.radius for s in self.specs])
        self.b = np.array([s.linear_friction for s in self.specs])
        self.beta = np.array([s.angular_friction for s in self.specs])
        self.moment = 0.5 * self.mass * self.radius * self.radius
        self.bodies: list[pymunk.Body] = []
        self.shapes: list[pymunk.Circle] = []
        self.rails: list[pymunk.Body] = []
        self.joints: list[pymunk.GrooveJoint] = []
        self._rail_space = pymunk.Space()
        for spec, (x, y, th) in zip(self.specs, pose, strict=True):
            body = pymunk.Body(spec.mass, spec.moment)
            body.position = (float(x), float(y))
            body.angle = float(th)
            shape = pymunk.Circle(body, spec.radius)
            shape.friction = contact_friction
            shape.elasticity = 0.0
            shape.collision_type = ROBOT_COLLISION_TYPE
            space.add(body, shape)
            self.bodies.append(body)
            self.shapes.append(shape)
        for spec, body, th in zip(self.specs, self.bodies, pose[:, 2], strict=True):
            rail = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            rail.angle = float(th)
            joint = pymunk.GrooveJoint(rail, body, (-_GROOVE_HALF_LENGTH, 0.0),
                                       (_GROOVE_HALF_LENGTH, 0.0), (0.0, 0.0))
            joint.max_bias = 0.0
            joint.max_force = spec.grip * spec.mass * GRAVITY
            joint.collide_bodies = False
            self._rail_space.add(rail)
            space.add(joint)
            self.rails.append(rail)
            self.joints.append(joint)
        self._buf = batch.Buffer()
        self._write_buf = batch.Buffer()
        self._write = np.zeros(0)
        self._rail_buf = batch.Buffer()
        self._rail_angle = pose[:, 2].copy()  # rail headings; the buffer below views it
        self._rail_buf.set_float_buf(self._rail_angle)
        self._rows = 0
        self.body_ids = np.array([b.id for b in self.bodies], dtype=np.uint64)
        # hot-path scratch (apply() writes into these instead of allocating temporaries)
        self._scratch = np.zeros((6, self.n))
        self._coef_dt = 0.0
        self._lin_keep = self._ang_keep = self._mass_dt = self._moment_dt = np.zeros(self.n)
        self._trig_ahead = False  # scratch rows 1, 2 hold cos/sin of the rails' headings
        self._check_layout()
        self.refresh()

    def _check_layout(self) -> None:
        """Map batch rows to bodies: robots must occupy rows 0..N-1 of the space, rails
        every row of the rail space."""
        buf = batch.Buffer()
        batch.get_space_bodies(self.space, batch.BodyFields.BODY_ID, buf)
        ids = np.frombuffer(buf.int_buf(), dtype=np.uintp).copy()
        expected = [b.id for b in self.bodies]
        buf.clear()
        batch.get_space_bodies(self._rail_space, batch.BodyFields.BODY_ID, buf)
        rail_ids = np.frombuffer(buf.int_buf(), dtype=np.uintp)
        if list(ids[: self.n]) != expected or list(rail_ids) != [r.id for r in self.rails]:
            raise RuntimeError("EngineCylinders: the robots must be the first non-static "
                               "bodies added to the space, the rails the only ones of "
                               "the rail space")

    def _sync_rows(self) -> None:
        """(Re)build the write buffer when the space's body count changed."""
        raw = np.frombuffer(self._buf.float_buf(), dtype=np.float64)
        rows = raw.size // _READ_STRIDE
        self._check_layout()
        self._write = np.zeros((rows, _WRITE_STRIDE))
        self._rows = rows
        self._write_buf.set_float_buf(self._write)
        self._trig_ahead = False

    def refresh(self) -> None:
        """Read the state of every robot from the engine into the state arrays.

        One batch read; the state arrays are fresh each call (earlier ones stay valid).
        """
        buf = self._buf
        buf.clear()
        batch.get_space_bodies(self.space, _READ, buf)
        raw = np.frombuffer(buf.float_buf(), dtype=np.float64)
        if raw.size != self._rows * _READ_STRIDE:
            self._sync_rows()
        n = self.n
        # one transposing copy: rows angle, x, y, vx, vy, w, then cos, sin, heading speed
        state = np.empty((9, n))
        state[:6] = raw[: n * _READ_STRIDE].reshape(n, _READ_STRIDE).T
        self.theta, self.x, self.y, self.vx, self.vy, self.w = state[:6]
        scratch = self._scratch
        if self._trig_ahead and (self.theta == self._rail_angle).all():
            # the engine reached the predicted headings (always so unless a contact's
            # position correction turned a robot): reuse apply()'s cos and sin
            state[6:8] = scratch[1:3]
        else:
            np.cos(self.theta, out=state[6])
            np.sin(self.theta, out=state[7])
        self._trig_ahead = False
        self.cos_theta, self.sin_theta = state[6], state[7]
        speed = np.multiply(self.vx, self.cos_theta, out=state[8])
        speed += np.multiply(self.vy, self.sin_theta, out=scratch[0])
        self._heading_speed = speed

    @property
    def heading_speed(self) -> FloatArray:
        """Speed along the heading, m/s (the slides' v)."""
        return self._heading_speed

    @property
    def lateral_speed(self) -> FloatArray:
        """Speed to the left of the heading, m/s (zero while the grip holds)."""
        return -self.vx * self.sin_theta + self.vy * self.cos_theta

    def _coefficients(self, dt: float) -> None:
        """Per-robot factors of the speed updates for step ``dt``, computed once per dt.

        Same arithmetic as :func:`linear_speed_update` (``1 - b dt / M``), so ``v1`` and
        ``w1`` stay bitwise equal to Cart2D's speed updates.
        """
        if dt != self._coef_dt:
            self._lin_keep = 1 - self.b * dt / self.mass
            self._ang_keep = 1 - self.beta * dt / self.moment
            self._mass_dt = self.mass / dt
            self._moment_dt = self.moment / dt
            self._coef_dt = dt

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
        f = np.asarray(force, dtype=np.float64)
        t = np.asarray(torque, dtype=np.float64)
        self._coefficients(dt)
        n = self.n
        out = self._write
        c1, s1, v1, w1, tmp = self._scratch[1:]
        # heading after the engine's position update; written straight into the rail rows
        th1 = np.add(self.theta, np.multiply(self.w, dt, out=tmp), out=self._rail_angle)
        np.cos(th1, out=c1)
        np.sin(th1, out=s1)
        self._trig_ahead = True
        # v1 = vf (1 - b dt / M) + dt F / M and w1 likewise (linear_speed_update's order)
        np.multiply(self.heading_speed, self._lin_keep, out=v1)
        v1 += np.divide(np.multiply(f, dt, out=tmp), self.mass, out=tmp)
        np.multiply(self.w, self._ang_keep, out=w1)
        w1 += np.divide(np.multiply(t, dt, out=tmp), self.moment, out=tmp)
        # longitudinal force that makes the speed along th1 equal v1
        f_long = np.multiply(self.vx, c1, out=tmp)
        f_long += np.multiply(self.vy, s1, out=out[:n, 0])
        np.subtract(v1, f_long, out=f_long)
        f_long *= self._mass_dt
        np.multiply(f_long, c1, out=out[:n, 0])
        np.multiply(f_long, s1, out=out[:n, 1])
        np.subtract(w1, self.w, out=w1)
        np.multiply(self._moment_dt, w1, out=out[:n, 2])
        if external_force is not None:
            ext = np.asarray(external_force, dtype=np.float64).reshape(n, 2)
            out[:n, 0] += ext[:, 0]
            out[:n, 1] += ext[:, 1]
        batch.set_space_bodies(self.space, _WRITE, self._write_buf)
        batch.set_space_bodies(self._rail_space, _RAIL_WRITE, self._rail_buf)


class EngineCart:
    """One engine cylinder alone in an empty space, with the Cart2D interface.

    A drop-in replacement for :class:`~robotarena.robots.cart2d.Cart2D` in the
    slides' examples: ``evaluate(dt, force, torque)``, ``x``, ``y``, ``theta``,
    ``v`` (heading speed), ``w``, ``get_pose()``, ``get_speed()``.
    """

    def __init__(self, _mass: float, _radius: float, _lin_friction: float,
                 _ang_friction: float, grip: float = 0.8,
                 pose: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        spec = RobotSpec(float(_mass), float(_radius), float(_lin_friction),
                         float(_ang_friction), grip=float(grip))
        self.robots = EngineCylinders(self.space, [spec], [pose])
        self.M = spec.mass
        self.b = spec.linear_friction
        self.beta = spec.angular_friction
        self.Iz = spec.moment

    def evaluate(self, delta_t: float, _force: float, _torque: float,
                 external_force: tuple[float, float] | None = None) -> None:
        """Advance one step of ``delta_t`` s under force (N) and torque (N m)."""
        ext = None if external_force is None else np.asarray([external_force], dtype=float)
        self.robots.apply(delta_t, np.array([_force], dtype=float),
                          np.array([_torque], dtype=float), ext)
        self.space.step(delta_t)
        self.robots.refresh()

    @property
    def x(self) -> float:
        """Position x, m."""
        return float(self.robots.x[0])

    @property
    def y(self) -> float:
        """Position y, m."""
        return float(self.robots.y[0])

    @property
    def theta(self) -> float:
        """Heading, rad."""
        return float(self.robots.theta[0])

    @property
    def v(self) -> float:
        """Speed along the heading, m/s."""
        return float(self.robots.heading_speed[0])

    @property
    def w(self) -> float:
        """Turn rate, rad/s."""
        return float(self.robots.w[0])

    @property
    def lateral_speed(self) -> float:
        """Sideways speed, m/s."""
        return float(self.robots.lateral_speed[0])

    def get_pose(self) -> tuple[float, float, float]:
        """``(x, y, theta)`` in m, m, rad."""
        return (self.x, self.y, self.theta)

    def get_speed(self) -> tuple[float, float]:
        """``(v, w)`` in m/s, rad/s."""
        return (self.v, self.w)


__all__ = ["EngineCart", "EngineCylinders", "ROBOT_COLLISION_TYPE"]

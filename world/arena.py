"""The arena: a pymunk space with border walls, static obstacles and robots.

Two interchangeable worlds step N robots under force and torque:

- :class:`Arena` runs the engine cylinders (collisions, Coulomb grip);
- :class:`AnalyticWorld` runs the slides' Cart2D (no collisions), so any
  scenario can be run on either model and compared.

Both expose the state as arrays of shape (N,): ``x``, ``y``, ``theta`` (m, m,
rad, world frame), ``v`` (heading speed, m/s), ``w`` (rad/s),
``lateral_speed`` (m/s), and the contacts of the last step.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pymunk
import pymunk.batch as batch
from numpy.typing import ArrayLike

from robotarena.control._arrays import FloatArray, IntArray
from robotarena.robots.cart2d import (
    SCALAR_MAX,
    CartState,
    cart2d_step,
    cart2d_step_floats,
    per_robot_floats,
)
from robotarena.robots.engine import EngineCylinders
from robotarena.robots.spec import RobotSpec
from robotarena.world.contacts import (
    NO_EVENTS,
    ContactEvents,
    ContactTracker,
    group_pairs,
    pair_key,
)
from robotarena.world.obstacles import Obstacle, border_walls

WALL = -1
"""Contact partner code of the border walls; obstacle i has code ``-2 - i``."""

assert struct.calcsize("P") == np.dtype(np.uintp).itemsize  # uintptr_t, read both ways
_FEW_ARBITER_BYTES = 16 * struct.calcsize("P")
"""Up to 8 arbiters, :meth:`Arena.read_arbiters` orders the pairs in plain Python (the
same bytes as numpy's minimum/maximum, fewer calls)."""
_ARBITER_FIELDS = (batch.ArbiterFields.BODY_A_ID | batch.ArbiterFields.BODY_B_ID
                   | batch.ArbiterFields.TOTAL_IMPULSE)


def partner_name(code: int, names: Sequence[str]) -> str:
    """Name of a contact partner: a robot name, ``wall`` or ``obstacle[i]``."""
    if code >= 0:
        return names[code]
    if code == WALL:
        return "wall"
    return f"obstacle[{-2 - code}]"


@dataclass(frozen=True)
class Contacts:
    """Touching pairs after a step: ``a`` is a robot index, ``b`` a robot index or a
    negative partner code (see :data:`WALL`); ``impulse`` is the magnitude of the
    step's total contact impulse, N s. Pairs are sorted by ``key`` and unique (a robot
    touching two shapes of one partner, such as two wall segments in a corner, is one
    pair with the summed impulse).

    A pair counts as touching while the engine keeps its arbiter: from the step the
    shapes first overlap until 2 steps after they part (pymunk's collision persistence
    of 3 steps), so an end event comes 2 steps after the geometric separation. That
    debounces resting contacts that flicker for a step: measured on the 200-robot bench
    crowd over 4 s, counting only arbiters with contact points reported 2.2 times as
    many begin events (1457 against 655) for the same final contacts."""

    a: IntArray
    b: IntArray
    impulse: FloatArray

    @cached_property
    def key(self) -> IntArray:
        """One integer per pair, unique and sortable."""
        return pair_key(self.a, self.b)

    @staticmethod
    def empty() -> Contacts:
        """No contacts."""
        return Contacts(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))


class Arena:
    """Engine world: border walls, static obstacles and N engine cylinders.

    Args:
        size: (width, height) in m; walls lie just outside the border.
        obstacles: static obstacles (see :mod:`robotarena.world.obstacles`).
        specs: the robots, in scenario order (this fixes the engine's add order,
            and so determinism).
        starts: (N, 3) start poses ``(x, y, theta)``.
        iterations: contact solver iterations per step.
        collision_slop: allowed overlap, m (pymunk's default 0.1 is for pixels).
    """

    def __init__(
        self,
        size: tuple[float, float],
        obstacles: Sequence[Obstacle],
        specs: Sequence[RobotSpec],
        starts: ArrayLike,
        iterations: int = 5,
        collision_slop: float = 1e-4,
    ) -> None:
        self.size = (float(size[0]), float(size[1]))
        self.obstacles = list(obstacles)
        self.names = [s.name for s in specs]
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = iterations
        self.space.collision_slop = collision_slop
        self.robots = EngineCylinders(self.space, specs, starts)
        self.n = self.robots.n
        self._static_codes: dict[int, int] = {}
        self._add_walls()
        for index, obstacle in enumerate(self.obstacles):
            self._add_obstacle(index, obstacle)
        ids = self.robots.body_ids.tolist() + list(self._static_codes)
        codes = list(range(self.n)) + list(self._static_codes.values())
        order = np.argsort(np.array(ids, dtype=np.uint64), kind="stable")
        self._id_sorted = np.array(ids, dtype=np.uint64)[order]
        self._code_sorted = np.array(codes, dtype=np.int64)[order]
        self._arb_buf = batch.Buffer()
        self._raw_pairs = b""  # body ids (low, high) per arbiter, engine order (bytes of uintp)
        self._raw_impulses = b""  # their total impulses (x, y), bytes of float64
        self._tracker = ContactTracker(self._id_sorted, self._code_sorted)
        self._contacts: Contacts | None = Contacts.empty()
        self.robots.refresh()

    def _static_body(self, code: int) -> pymunk.Body:
        body = pymunk.Body(body_type=pymunk.Body.STATIC)
        self._static_codes[body.id] = code
        return body

    def _add_walls(self) -> None:
        body = self._static_body(WALL)
        shapes = [pymunk.Segment(body, wall.a, wall.b, wall.radius)
                  for wall in border_walls(self.size)]
        for shape in shapes:
            shape.friction = 0.3
        self.space.add(body, *shapes)

    def _add_obstacle(self, index: int, obstacle: Obstacle) -> None:
        body = self._static_body(-2 - index)
        shapes = obstacle.engine_shapes(body)
        for shape in shapes:
            shape.friction = 0.3
        self.space.add(body, *shapes)

    # -- state -------------------------------------------------------------------------
    @property
    def x(self) -> FloatArray:
        """x of every robot, m."""
        return self.robots.x

    @property
    def y(self) -> FloatArray:
        """y of every robot, m."""
        return self.robots.y

    @property
    def theta(self) -> FloatArray:
        """Heading of every robot, rad."""
        return self.robots.theta

    @property
    def v(self) -> FloatArray:
        """Speed along the heading, m/s."""
        return self.robots.heading_speed

    @property
    def w(self) -> FloatArray:
        """Turn rate, rad/s."""
        return self.robots.w

    @property
    def lateral_speed(self) -> FloatArray:
        """Sideways speed (left of the heading), m/s."""
        return self.robots.lateral_speed

    def floats(self) -> tuple[list[float], list[float], list[float], list[float], list[float]]:
        """``x``, ``y`` (m), ``theta`` (rad), ``v`` (m/s), ``w`` (rad/s) as lists of floats,
        one per robot (N <= SCALAR_MAX: the small-N paths read these, not the arrays)."""
        return self.robots.floats()

    @property
    def contacts(self) -> Contacts:
        """Touching pairs after the last step (see :class:`Contacts`), built on first access."""
        if self._contacts is None:
            self._contacts = self._map_contacts()
        return self._contacts

    # -- stepping ----------------------------------------------------------------------
    def step(self, dt: float, force: ArrayLike, torque: ArrayLike,
             external_force: ArrayLike | None = None, contacts: bool = True) -> None:
        """Advance the world by ``dt`` s.

        Fixed order of work: (1) the engine cylinders turn force (N, along the
        heading) and torque (N m) into engine forces and rail headings from the
        current state; (2) ``space.step(dt)``: position update, collision
        detection, velocity update, contact and grip impulses; (3) the new state is
        read in one batch call; (4) the step's contacts are read in one batch call
        (mapped to :attr:`contacts` on first access; :meth:`contact_changes` tells
        which pairs began and ended). ``contacts=False`` leaves out (4), for a caller
        that never looks at them (``compare``'s open-loop replay): the motion is the
        same, and :attr:`contacts` and :meth:`contact_changes` still describe the
        last step that read them.
        """
        self.robots.apply(dt, force, torque, external_force)
        self.space.step(dt)
        self.robots.refresh()
        if contacts:
            self.read_arbiters()

    def read_arbiters(self) -> None:
        """Keep the step's raw arbiter data (part 4 of :meth:`step`); :attr:`contacts` is
        mapped from it when read."""
        buf = self._arb_buf
        buf.clear()
        batch.get_space_arbiters(self.space, _ARBITER_FIELDS, buf)
        raw_ids = buf.int_buf()
        size = len(raw_ids)
        if size == 0:
            self._raw_pairs = self._raw_impulses = b""
        elif size <= _FEW_ARBITER_BYTES:  # a few pairs: plain Python beats numpy's calls
            few_ids = memoryview(raw_ids).cast("P").tolist()  # uintptr_t
            pairs_few: list[int] = []
            for a, b in zip(few_ids[::2], few_ids[1::2], strict=True):
                pairs_few += (a, b) if a <= b else (b, a)
            self._raw_pairs = struct.pack(f"{len(pairs_few)}P", *pairs_few)
            self._raw_impulses = bytes(buf.float_buf())
        else:
            ids = np.frombuffer(raw_ids, dtype=np.uintp).reshape(-1, 2)
            # the engine may swap a pair's bodies from one step to the next: keep (low, high)
            pairs = np.empty_like(ids)
            np.minimum(ids[:, 0], ids[:, 1], out=pairs[:, 0])
            np.maximum(ids[:, 0], ids[:, 1], out=pairs[:, 1])
            self._raw_pairs = pairs.tobytes()
            self._raw_impulses = bytes(buf.float_buf())
        self._contacts = None

    def contact_changes(self) -> ContactEvents:
        """Pairs that began and that ended touching since the previous call (or since the
        arena was built), sorted by key; a begun pair comes with its impulse, N s."""
        return self._tracker.update(self._raw_pairs, self._raw_impulses)

    def _map_contacts(self) -> Contacts:
        if not self._raw_pairs:
            return Contacts.empty()
        table = self._tracker.table_for(self._raw_pairs)
        impulses = np.frombuffer(self._raw_impulses, dtype=np.float64).reshape(-1, 2)
        a, b, key, impulse = group_pairs(table, impulses)
        contacts = Contacts(a, b, impulse)
        contacts.__dict__["key"] = key  # already computed: prime the cached property
        return contacts


class AnalyticWorld:
    """The slides' Cart2D for N robots with the :class:`Arena` interface (no contacts)."""

    def __init__(self, size: tuple[float, float], specs: Sequence[RobotSpec],
                 starts: ArrayLike) -> None:
        pose = np.asarray(starts, dtype=np.float64).reshape(-1, 3)
        self.size = (float(size[0]), float(size[1]))
        self.names = [s.name for s in specs]
        self.n = len(specs)
        self.mass = np.array([s.mass for s in specs])
        self.b = np.array([s.linear_friction for s in specs])
        self.beta = np.array([s.angular_friction for s in specs])
        self.moment = np.array([s.moment for s in specs])
        zeros = np.zeros(self.n)
        self.contacts = Contacts.empty()
        self.lateral_speed = zeros.copy()
        # up to SCALAR_MAX robots: each robot's (M, b, beta, Iz), and the state kept as
        # lists from step to step, its arrays made only when read (the state arrays are
        # not to be written in place; assigning ``state`` replaces both)
        self._params = list(zip(self.mass.tolist(), self.b.tolist(), self.beta.tolist(),
                                self.moment.tolist(), strict=True))
        self._lists: list[list[float]] | None = None
        self._state: CartState | None = None
        self.state = CartState(pose[:, 0].copy(), pose[:, 1].copy(), pose[:, 2].copy(),
                               zeros.copy(), zeros.copy())

    @property
    def state(self) -> CartState:
        """x, y (m), theta (rad), v (m/s), w (rad/s) of every robot, arrays (N,)."""
        state = self._state
        if state is None:
            assert self._lists is not None
            state = self._state = CartState(*np.array(self._lists))
        return state

    @state.setter
    def state(self, value: CartState) -> None:
        self._state, self._lists = value, None

    @property
    def x(self) -> FloatArray:
        """x of every robot, m."""
        return self.state.x

    @property
    def y(self) -> FloatArray:
        """y of every robot, m."""
        return self.state.y

    @property
    def theta(self) -> FloatArray:
        """Heading, rad."""
        return self.state.theta

    @property
    def v(self) -> FloatArray:
        """Speed along the heading, m/s."""
        return self.state.v

    @property
    def w(self) -> FloatArray:
        """Turn rate, rad/s."""
        return self.state.w

    def floats(self) -> tuple[list[float], list[float], list[float], list[float], list[float]]:
        """``x``, ``y`` (m), ``theta`` (rad), ``v`` (m/s), ``w`` (rad/s) as lists of floats,
        one per robot (as :meth:`Arena.floats`)."""
        lists = self._lists
        if lists is None:
            lists = self._lists = [a.tolist() for a in self.state]
        x, y, theta, v, w = lists
        return x, y, theta, v, w

    def step(self, dt: float, force: ArrayLike, torque: ArrayLike,
             external_force: ArrayLike | None = None, contacts: bool = True) -> None:
        """Advance Cart2D by ``dt`` s (external forces have no meaning here and are refused;
        ``contacts`` is :class:`Arena`'s, with none to read here)."""
        if external_force is not None:
            raise ValueError("AnalyticWorld has no external forces; use the engine Arena")
        n = self.n
        if n > SCALAR_MAX:
            self.state = cart2d_step(self.state, force, torque, dt, self.mass, self.b,
                                     self.beta, self.moment)
            return
        self._lists = cart2d_step_floats(self.floats(), per_robot_floats(force, n),
                                         per_robot_floats(torque, n), dt, self._params)
        self._state = None

    def contact_changes(self) -> ContactEvents:
        """Nothing ever touches in the analytic world."""
        return NO_EVENTS


"""Building the engine cylinders' pymunk objects: robot bodies, circles, rails, grip joints.

:class:`~robotarena.robots.engine.EngineCylinders` describes the model (a dynamic body of
mass M and moment ``M r^2 / 2`` with one circle, joined to a shapeless kinematic rail by a
``GrooveJoint`` with ``max_bias = 0`` and ``max_force = grip M g``); this module creates
those objects for N robots at once, with as little Python work per robot as pymunk allows
(10,000 robots are 40,000 objects). Units SI, world frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import pymunk

from robotarena.robots.spec import GRAVITY, RobotSpec

ROBOT_COLLISION_TYPE = 1
"""pymunk collision type of robot shapes."""

GROOVE_HALF_LENGTH = 1.0e4
"""Half length of a rail's groove, m: the rail only fixes a direction, its extent must not
clamp."""


def build_cylinders(
    space: pymunk.Space, rail_space: pymunk.Space, specs: Sequence[RobotSpec],
    pose: Sequence[Sequence[float]], contact_friction: float,
) -> tuple[list[pymunk.Body], list[pymunk.Circle], list[pymunk.Body], list[pymunk.GrooveJoint]]:
    """The robots' bodies and circles, added to ``space``, their rails, added to
    ``rail_space``, and the grip joints, added to ``space``; ``pose`` holds ``(x, y,
    theta)`` per robot (m, m, rad), ``contact_friction`` is the circles' Coulomb friction.

    Created one robot at a time, the rails after all robots; each space gets one ``add``
    of everything in that order (pymunk adds the bodies before the shapes either way), so
    the engine holds them in the same order as when they were added one by one (the order
    fixes the contact order, so determinism). Elasticity stays pymunk's default 0.
    """
    bodies: list[pymunk.Body] = []
    shapes: list[pymunk.Circle] = []
    for spec, (x, y, th) in zip(specs, pose, strict=True):
        body = pymunk.Body(spec.mass, spec.moment)
        body.position = (x, y)
        body.angle = th
        shape = pymunk.Circle(body, spec.radius)
        shape.friction = contact_friction
        shape.collision_type = ROBOT_COLLISION_TYPE
        bodies.append(body)
        shapes.append(shape)
    space.add(*bodies, *shapes)
    rails: list[pymunk.Body] = []
    joints: list[pymunk.GrooveJoint] = []
    kinematic = pymunk.Body.KINEMATIC
    for spec, body, (_, _, th) in zip(specs, bodies, pose, strict=True):
        rail = pymunk.Body(body_type=kinematic)
        rail.angle = th
        rails.append(rail)
        joints.append(grip_joint(spec, rail, body))
    rail_space.add(*rails)
    space.add(*joints)
    return bodies, shapes, rails, joints


def grip_joint(spec: RobotSpec, rail: pymunk.Body, body: pymunk.Body) -> pymunk.GrooveJoint:
    """The grip of a robot: a groove joint along its rail (no position correction), at most
    ``grip * mass * GRAVITY`` N, with no accumulated impulse yet."""
    groove = (-GROOVE_HALF_LENGTH, 0.0), (GROOVE_HALF_LENGTH, 0.0)
    joint = pymunk.GrooveJoint(rail, body, *groove, (0.0, 0.0))
    joint.max_bias = 0.0
    joint.max_force = spec.grip * spec.mass * GRAVITY
    joint.collide_bodies = False
    return joint


def place_at_rest(space: pymunk.Space, specs: Sequence[RobotSpec], bodies: Sequence[pymunk.Body],
                  rails: Sequence[pymunk.Body], joints: list[pymunk.GrooveJoint],
                  rows: Sequence[int], poses: Sequence[Sequence[float]]) -> None:
    """Put the robots ``rows`` at ``poses`` ``(x, y, theta)`` (m, m, rad) at rest, as if just
    built there: the contact solver's position-correction velocity of the last step (which
    the engine adds to the next step's motion; measured 3e-5 m on a robot that was pressed
    against another) is cleared by a position update of 0 s, and the grip joints are
    replaced in ``joints`` (and ``space``) by fresh ones, without accumulated impulse. The
    joints' order in the space changes, which changes nothing: each joint is the only one
    on its robot."""
    for row, (x, y, th) in zip(rows, poses, strict=True):
        body, rail = bodies[row], rails[row]
        pymunk.Body.update_position(body, 0.0)  # clears the bias velocities (then moved)
        body.position = (x, y)
        body.angle = th
        body.velocity = (0.0, 0.0)
        body.angular_velocity = 0.0
        rail.angle = th
        space.remove(joints[row])
        joints[row] = grip_joint(specs[row], rail, body)
        space.add(joints[row])

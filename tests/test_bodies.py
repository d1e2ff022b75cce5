"""build_cylinders: the pymunk objects of N engine cylinders, as the model describes them."""

from __future__ import annotations

import math

import pymunk
import pytest

from robotarena.robots.bodies import GROOVE_HALF_LENGTH, ROBOT_COLLISION_TYPE, build_cylinders
from robotarena.robots.spec import GRAVITY, RobotSpec


def test_bodies_shapes_rails_and_joints_follow_the_specs() -> None:
    specs = [RobotSpec(1.0, 0.15, 0.8, 0.8, 0.8), RobotSpec(2.5, 0.3, 0.1, 0.2, 0.4)]
    pose = [[1.0, 2.0, 0.5], [3.0, -1.0, -2.0]]
    space, rails_space = pymunk.Space(), pymunk.Space()
    bodies, shapes, rails, joints = build_cylinders(space, rails_space, specs, pose, 0.3)
    assert list(space.bodies) == bodies and list(rails_space.bodies) == rails
    assert list(space.shapes) == shapes and list(space.constraints) == joints
    for spec, (x, y, th), body, shape, rail, joint in zip(specs, pose, bodies, shapes, rails,
                                                          joints, strict=True):
        assert (body.mass, body.moment) == (spec.mass, spec.moment)
        assert tuple(body.position) == (x, y) and body.angle == th == rail.angle
        assert shape.body is body and shape.radius == spec.radius
        assert (shape.friction, shape.elasticity) == (0.3, 0.0)
        assert shape.collision_type == ROBOT_COLLISION_TYPE
        assert rail.body_type == pymunk.Body.KINEMATIC and not rail.shapes
        assert joint.a is rail and joint.b is body and not joint.collide_bodies
        assert joint.max_bias == 0.0
        assert joint.max_force == pytest.approx(spec.grip * spec.mass * GRAVITY, rel=1e-15)
        assert tuple(joint.groove_a) == (-GROOVE_HALF_LENGTH, 0.0)
        assert tuple(joint.groove_b) == (GROOVE_HALF_LENGTH, 0.0)
    assert math.isfinite(sum(j.max_force for j in joints))

"""The slides' three single-robot examples, written as on the slides, on both models."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.control import (
    Path2D,
    PIDSat,
    Polar2DController,
    SpeedProfileGenerator,
    SpeedProfileGenerator2D,
    StraightLine2DMotion,
    normalize_angle,
)
from robotarena.robots import Cart2D, EngineCart, RoboticSystem


def _cart(engine: bool) -> Cart2D | EngineCart:
    return EngineCart(1, 0.15, 0.8, 0.8) if engine else Cart2D(1, 0.15, 0.8, 0.8)


class TrajectoryRobot(RoboticSystem):
    """tests/cart_2d/test_robot_trajectory.py of the slides."""

    def __init__(self, engine: bool) -> None:
        super().__init__(1e-3)
        self.cart = _cart(engine)
        self.linear_speed_controller = PIDSat(10, 3.5, 0, 5)
        self.angular_speed_controller = PIDSat(6, 10, 0, 4)
        self.polar_controller = Polar2DController(0.5, 2, 2.0, 2)
        self.trajectory = StraightLine2DMotion(1.5, 2, 2)
        (x, y, _) = self.get_pose()
        self.trajectory.start_motion((x, y), (0.5, 0.2))
        self.poses: list[tuple[float, float, float]] = []

    def get_pose(self) -> tuple[float, float, float]:
        return self.cart.get_pose()  # type: ignore[return-value]

    def run(self) -> bool:
        (x_target, y_target) = self.trajectory.evaluate(self.delta_t)
        (v_target, w_target) = self.polar_controller.evaluate(
            self.delta_t, x_target, y_target, self.get_pose())
        force = self.linear_speed_controller.evaluate(self.delta_t, v_target, self.cart.v)
        torque = self.angular_speed_controller.evaluate(self.delta_t, w_target, self.cart.w)
        self.cart.evaluate(self.delta_t, force, torque)
        self.poses.append(self.get_pose())
        return True


class PathRobot(RoboticSystem):
    """tests/cart_2d/test_robot_path.py, with the slides' two argument slips fixed:
    the polar controller gets the pose, the speed loops get (target, measured speed)."""

    def __init__(self, engine: bool) -> None:
        super().__init__(1e-3)
        self.cart = _cart(engine)
        self.linear_speed_controller = PIDSat(10, 3.5, 0, 5)
        self.angular_speed_controller = PIDSat(6, 10, 0, 4)
        self.polar_controller = Polar2DController(0.5, 2, 2.0, 2)
        self.path_controller = Path2D(1.5, 2, 2, 0.01)
        self.path_controller.set_path([(0.5, 0.2), (0.5, 0.4), (0.2, 0.2)])
        (x, y, _) = self.get_pose()
        self.path_controller.start((x, y))

    def get_pose(self) -> tuple[float, float, float]:
        return self.cart.get_pose()  # type: ignore[return-value]

    def run(self) -> bool:
        target = self.path_controller.evaluate(self.delta_t, self.get_pose())
        if target is None:
            return False
        (x_target, y_target) = target
        (v_target, w_target) = self.polar_controller.evaluate(
            self.delta_t, x_target, y_target, self.get_pose())
        force = self.linear_speed_controller.evaluate(self.delta_t, v_target, self.cart.v)
        torque = self.angular_speed_controller.evaluate(self.delta_t, w_target, self.cart.w)
        self.cart.evaluate(self.delta_t, force, torque)
        return True


class SpeedProfileRobot(RoboticSystem):
    """tests/cart_2d/test_robot_speed_profile.py: profiles straight from the errors."""

    def __init__(self, engine: bool) -> None:
        super().__init__(1e-3)
        self.cart = _cart(engine)
        self.linear_speed_controller = PIDSat(10, 3.5, 0, 5)
        self.angular_speed_controller = PIDSat(6, 10, 0, 4)
        self.target = (0.8, 0.5)
        self.linear_profile = SpeedProfileGenerator2D(self.target, 0.2, 0.5, 0.5)
        self.angular_profile = SpeedProfileGenerator(0, 2, 4, 4)

    def run(self) -> bool:
        pose = self.cart.get_pose()
        v_target = self.linear_profile.evaluate(self.delta_t, pose)
        theta = float(pose[2])
        heading = self.linear_profile.target_heading
        self.angular_profile.set_target(theta + normalize_angle(heading - theta))
        w_target = self.angular_profile.evaluate(self.delta_t, theta)
        force = self.linear_speed_controller.evaluate(self.delta_t, v_target, self.cart.v)
        torque = self.angular_speed_controller.evaluate(self.delta_t, w_target, self.cart.w)
        self.cart.evaluate(self.delta_t, force, torque)
        x, y = float(pose[0]), float(pose[1])
        return math.hypot(self.target[0] - x, self.target[1] - y) > 0.005


def test_trajectory_example_reaches_its_target_and_engine_matches() -> None:
    analytic, engine = TrajectoryRobot(False), TrajectoryRobot(True)
    analytic.run_until(5.0)
    engine.run_until(5.0)
    diff = np.array(analytic.poses)[:, :2] - np.array(engine.poses)[:, :2]
    assert np.max(np.hypot(diff[:, 0], diff[:, 1])) <= 1e-9
    # The slides' position loop is a P controller with kp = 0.5 1/s: a 2 s time constant.
    analytic.run_until(15.0)
    x, y, _ = analytic.get_pose()
    assert math.hypot(x - 0.5, y - 0.2) < 0.01


@pytest.mark.parametrize("engine", [False, True])
def test_path_example_visits_every_waypoint(engine: bool) -> None:
    robot = PathRobot(engine)
    t = robot.run_until(40.0)
    assert t < 40.0  # ended by the follower, not by the time limit
    x, y, _ = robot.get_pose()
    assert math.hypot(x - 0.2, y - 0.2) < 0.01
    assert int(np.asarray(robot.path_controller.status).reshape(-1)[0]) == Path2D.COMPLETED


@pytest.mark.parametrize("engine", [False, True])
def test_speed_profile_example_reaches_its_target(engine: bool) -> None:
    robot = SpeedProfileRobot(engine)
    t = robot.run_until(20.0)
    assert t < 20.0
    x, y, _ = robot.cart.get_pose()
    assert math.hypot(x - 0.8, y - 0.5) <= 0.005

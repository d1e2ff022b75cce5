"""A recorded run as Foxglove messages (``foxglove-sdk``'s protobuf schemas), for the MCAP
export of :mod:`robotarena.scenarios.report.export`.

Frames: ``world`` is the arena's frame (m, x right, y up, origin at the lower-left corner,
z up out of the floor); each robot has its own frame, named after it, placed in ``world``
by a ``FrameTransform`` at every recorded tick (x, y, and theta as a rotation about z).
Times: simulated seconds since the start, as the time since the epoch (Foxglove shows the
run starting at 1970-01-01 00:00:00). Needs the ``export`` extra; imported only by it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from robotarena.control._arrays import FloatArray
from robotarena.scenarios.run.events import Event
from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment
from robotarena.world.render.scene import RenderScene
from robotarena.world.render.style import parse_color

WORLD = "world"
ROBOT_HEIGHT = 0.1  # m: robots and obstacles are drawn as prisms this tall
WALL_GREY = (0.13, 0.13, 0.13)
OBSTACLE_GREY = (0.62, 0.62, 0.62)
WARNING_KINDS = frozenset({"stalled", "diverged", "timed_out"})


def _messages() -> Any:
    """``foxglove.messages``, imported when first needed (the ``export`` extra)."""
    import foxglove.messages

    return foxglove.messages


def stamp(t: float) -> Any:
    """The Foxglove ``Timestamp`` of simulated time ``t`` (s), to the nanosecond."""
    fm = _messages()
    ns = nanoseconds(t)
    return fm.Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)


def nanoseconds(t: float) -> int:
    """Simulated time ``t`` (s, >= 0) as whole nanoseconds: the MCAP log time."""
    return max(0, round(t * 1e9))


def _color(rgb: tuple[float, float, float], alpha: float = 1.0) -> Any:
    fm = _messages()
    return fm.Color(r=rgb[0], g=rgb[1], b=rgb[2], a=alpha)


def robot_color(text: str) -> Any:
    """A robot's ``#rrggbb`` (or pygame name) as a Foxglove colour."""
    r, g, b = parse_color(text)
    return _color((r / 255, g / 255, b / 255))


def rotation(theta: float) -> Any:
    """The quaternion of a rotation by ``theta`` rad about +z."""
    fm = _messages()
    return fm.Quaternion(x=0.0, y=0.0, z=math.sin(theta / 2), w=math.cos(theta / 2))


def _pose(x: float, y: float, z: float = 0.0, theta: float = 0.0) -> Any:
    fm = _messages()
    return fm.Pose(position=fm.Vector3(x=x, y=y, z=z), orientation=rotation(theta))


def _loop(points: list[tuple[float, float]], rgb: tuple[float, float, float],
          thickness: float) -> Any:
    fm = _messages()
    return fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineLoop, pose=_pose(0.0, 0.0),
                            thickness=thickness, points=[fm.Point3(x=x, y=y, z=0.0)
                                                         for x, y in points],
                            color=_color(rgb))  # fmt: skip


def _obstacle_entity(index: int, obstacle: Obstacle) -> Any:
    """One obstacle as a scene entity in ``world``, a prism ``ROBOT_HEIGHT`` tall."""
    fm = _messages()
    parts: dict[str, list[Any]] = {"cubes": [], "cylinders": [], "lines": []}
    grey = _color(OBSTACLE_GREY)
    half = ROBOT_HEIGHT / 2
    if isinstance(obstacle, Box):
        (cx, cy), (w, h) = obstacle.center, obstacle.size
        parts["cubes"].append(fm.CubePrimitive(
            pose=_pose(cx, cy, half, obstacle.angle),
            size=fm.Vector3(x=w, y=h, z=ROBOT_HEIGHT), color=grey))
    elif isinstance(obstacle, Circle):
        (cx, cy), d = obstacle.center, 2 * obstacle.radius
        parts["cylinders"].append(fm.CylinderPrimitive(
            pose=_pose(cx, cy, half), size=fm.Vector3(x=d, y=d, z=ROBOT_HEIGHT),
            bottom_scale=1.0, top_scale=1.0, color=grey))
    elif isinstance(obstacle, Polygon):
        parts["lines"].append(_loop(list(obstacle.vertices()), OBSTACLE_GREY, 0.02))
    elif isinstance(obstacle, Segment):
        parts["lines"].append(fm.LinePrimitive(
            type=fm.LinePrimitiveLineType.LineStrip, pose=_pose(0.0, 0.0),
            thickness=max(0.01, 2 * obstacle.radius),
            points=[fm.Point3(x=p[0], y=p[1], z=0.0) for p in (obstacle.a, obstacle.b)],
            color=grey))
    return fm.SceneEntity(timestamp=stamp(0.0), frame_id=WORLD, id=f"obstacle[{index}]",
                          **parts)


def arena_update(scene: RenderScene) -> Any:
    """The arena as a ``SceneUpdate``: the walls (a loop on the border), each obstacle, and
    each robot's planned path (a line in its colour); all in ``world``, forever."""
    fm = _messages()
    w, h = scene.arena_size
    walls = fm.SceneEntity(timestamp=stamp(0.0), frame_id=WORLD, id="walls",
                           lines=[_loop([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)],
                                        WALL_GREY, 0.03)])  # fmt: skip
    entities = [walls] + [_obstacle_entity(i, o) for i, o in enumerate(scene.obstacles)]
    for robot in scene.robots:
        points = ([robot.start] if robot.start is not None else []) + list(robot.path)
        if len(points) >= 2:
            entities.append(fm.SceneEntity(
                timestamp=stamp(0.0), frame_id=WORLD, id=f"path/{robot.name}",
                lines=[fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineStrip,
                                        pose=_pose(0.0, 0.0), thickness=0.01,
                                        points=[fm.Point3(x=x, y=y, z=0.0) for x, y in points],
                                        color=robot_color(robot.color))]))  # fmt: skip
    return fm.SceneUpdate(entities=entities)


def robots_update(scene: RenderScene) -> Any:
    """Every robot as a ``SceneEntity`` in its own frame: a cylinder of its radius, an arrow
    along its heading (+x of its frame) and its name; the transforms move them."""
    fm = _messages()
    entities = []
    for robot in scene.robots:
        d = 2 * robot.radius
        color = robot_color(robot.color)
        entities.append(fm.SceneEntity(
            timestamp=stamp(0.0), frame_id=robot.name, id=f"robot/{robot.name}",
            frame_locked=True,
            cylinders=[fm.CylinderPrimitive(pose=_pose(0.0, 0.0, ROBOT_HEIGHT / 2),
                                            size=fm.Vector3(x=d, y=d, z=ROBOT_HEIGHT),
                                            bottom_scale=1.0, top_scale=1.0, color=color)],
            arrows=[fm.ArrowPrimitive(pose=_pose(0.0, 0.0, ROBOT_HEIGHT * 1.05),
                                      shaft_length=0.7 * robot.radius,
                                      shaft_diameter=0.15 * robot.radius,
                                      head_length=0.3 * robot.radius,
                                      head_diameter=0.35 * robot.radius,
                                      color=_color((0.0, 0.0, 0.0)))],
            texts=[fm.TextPrimitive(pose=_pose(0.0, 0.0, 2 * ROBOT_HEIGHT), billboard=True,
                                    font_size=12.0, scale_invariant=True,
                                    color=_color((0.07, 0.07, 0.07)), text=robot.name)]))
    return fm.SceneUpdate(entities=entities)


def transforms(t: float, names: tuple[str, ...], x: FloatArray, y: FloatArray,
               theta: FloatArray) -> Any:
    """``FrameTransforms`` placing each robot's frame in ``world`` at time ``t`` (s); robots
    with a non-finite pose at that tick are left out."""
    fm = _messages()
    when = stamp(t)
    qz, qw = np.sin(theta / 2).tolist(), np.cos(theta / 2).tolist()  # the rotation about z
    frame, vector, quaternion = fm.FrameTransform, fm.Vector3, fm.Quaternion
    out = []
    for k, (xi, yi, ti) in enumerate(zip(x.tolist(), y.tolist(), theta.tolist(), strict=True)):
        if math.isfinite(xi) and math.isfinite(yi) and math.isfinite(ti):
            out.append(frame(timestamp=when, parent_frame_id=WORLD, child_frame_id=names[k],
                             translation=vector(x=xi, y=yi, z=0.0),
                             rotation=quaternion(x=0.0, y=0.0, z=qz[k], w=qw[k])))
    return fm.FrameTransforms(transforms=out)


def laser_scan(t: float, origin: tuple[float, float, float], angle_min: float,
               angle_step: float, ranges: list[float]) -> Any:
    """A ``LaserScan`` in ``world`` from the pose (x m, y m, theta rad) the scan was taken
    at: ray k at ``angle_min + k * angle_step`` rad from the heading, ``ranges`` in m."""
    fm = _messages()
    x, y, theta = origin
    return fm.LaserScan(timestamp=stamp(t), frame_id=WORLD, pose=_pose(x, y, 0.0, theta),
                        start_angle=angle_min,
                        end_angle=angle_min + angle_step * max(0, len(ranges) - 1),
                        ranges=ranges)  # fmt: skip


def event_log(event: Event) -> Any:
    """An ``events.csv`` row as a ``Log`` message: ``name`` the robot, ``message`` the kind
    and partner (and the impulse of a contact's start, N s)."""
    fm = _messages()
    text = event.kind + (f" {event.other}" if event.other else "")
    if event.kind == "contact_begin":
        text += f" impulse {event.impulse:.6g} N s"
    level = fm.LogLevel.Warning if event.kind in WARNING_KINDS else fm.LogLevel.Info
    return fm.Log(timestamp=stamp(event.t), level=level, message=text, name=event.robot,
                  file="events.csv")

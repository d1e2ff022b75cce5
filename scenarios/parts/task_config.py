"""The ``task`` section of a robot (defaults, group or robot entry): what the robot is for.

- ``kind: path`` (the default): follow the robot's ``path``, completed at its last waypoint;
  a robot without waypoints holds its start and is ``parked`` (never ``completed``).
- ``kind: goal``: reach ``goal`` within ``tolerance``; at load time the planner
  (``plan: shortest``) makes the path among the obstacles and walls inflated by the robot's
  radius plus ``clearance``, or ``plan: none`` goes straight; the resolved scenario keeps
  the path made, so re-runs and renders use the same one.
- ``kind: free``: no target, the controller decides; never completed by itself, ``ended``
  at ``duration``.

Any kind may name a ``success`` function (``package.module:function`` or
``path/to/file.py:function``, relative to the scenario file): called every control period
with the Observation of the robots sharing it, it returns one bool per robot; true
completes that robot. ``stall`` sets the stall rule of path and goal tasks (null: none).
Units: m, s. :mod:`robotarena.scenarios.parts.components` re-exports these models.
"""

from __future__ import annotations

import re
from typing import Annotated, Literal

from pydantic import Strict, field_validator

from robotarena.scenarios.parts.fields import NonNegative, Point, Positive, StrictModel, described

TASK_KINDS = ("path", "goal", "free")
PLANS = ("shortest", "none")
END_MODES = ("all_done", "duration")

FUNCTION_SPEC = re.compile(r"^([A-Za-z_]\w*(\.[A-Za-z_]\w*)*|.+\.py):[A-Za-z_]\w*$", re.S)
"""``package.module:function`` or ``path/to/file.py:function``."""


class StallConfig(StrictModel):
    """The stall rule: a robot that gets less than ``progress_distance`` (m) closer to its
    waypoint within ``timeout`` (s) is stalled. A key left out (null) takes the robot's
    ``control.stall_timeout`` / ``control.progress_distance``."""

    timeout: Positive | None = described(
        "Time without progress after which the robot is stalled (null: "
        "control.stall_timeout)", "s", None)
    progress_distance: Positive | None = described(
        "Progress toward the waypoint that resets the stall clock (null: "
        "control.progress_distance)", "m", None)


class TaskConfig(StrictModel):
    """What a robot is for (see the module docstring); keys left out take these defaults,
    and a robot's or group's ``task`` is laid over ``defaults.task`` key by key."""

    kind: Literal["path", "goal", "free"] = described(
        "path: follow the waypoints; goal: reach goal (a planner makes the path); free: no "
        "target, the controller decides (never completed by itself)", "", "path")
    goal: Point | None = described(
        "With kind goal: the point (x, y) to reach, world frame (a group's members left "
        "without one take their goals' last waypoint)", "m", None)
    tolerance: Positive = described(
        "With kind goal: distance to the goal at which the robot is completed", "m", 0.05)
    plan: Literal["shortest", "none"] = described(
        "With kind goal: shortest (the shortest path among the obstacles and walls "
        "inflated by the radius plus clearance) or none (straight to the goal)", "",
        "shortest")
    clearance: NonNegative = described(
        "With plan shortest: room kept from obstacles and walls beyond the robot's radius",
        "m", 0.05)
    success: Annotated[str, Strict()] | None = described(
        "'package.module:function' or 'path/to/file.py:function' called every control "
        "period with the Observation of the robots sharing it; returns one bool per robot, "
        "true completes it (null: none)", "", None)
    stall: StallConfig | None = described(
        "The stall rule of path and goal tasks (null: no stall rule; free robots never "
        "stall)", "", default_factory=StallConfig)

    @field_validator("success")
    @classmethod
    def _success_text(cls, value: str | None) -> str | None:
        if value is not None and not FUNCTION_SPEC.match(value):
            raise ValueError(f"must be 'package.module:function' or 'path/to/file.py:function', "
                             f"got {value!r}")
        return value


"""The Gymnasium ids: ``gymnasium.make("robotarena/Navigation-v0")`` and the others.

============================  ==========================================================
id                            what
============================  ==========================================================
``robotarena/Navigation-v0``  one robot, an empty 4 x 4 m arena, a start and a goal drawn
                              per episode (``randomize=True``), dt 0.01 s, 10 s
``robotarena/Crossing-v0``    the ``crossing`` built-in at dt 0.01 s, the robot ``west``
                              the agent, the three others on their own controllers (a
                              gentler turn-rate loop, :data:`GENTLE`)
``robotarena/Warehouse-v0``   the ``warehouse_lidar`` built-in's first robot as the agent
                              (its 72-ray lidar in the observation), dt 0.01 s
============================  ==========================================================

Keyword arguments of ``gymnasium.make`` reach :class:`ArenaEnv` (``action_dt``,
``action``, ``randomize``, ``render_mode``, ...).
"""

from __future__ import annotations

from typing import Any

GENTLE = {"kp": 0.8, "ki": 1.0, "kd": 0.0, "saturation": 4.0}
"""The turn-rate loop at a 10 ms control period: the slides' gains (tuned for 1 ms)
overshoot the robot's small moment of inertia there (as in ``warehouse_lidar``)."""

NAVIGATION: dict[str, Any] = {
    "name": "navigation",
    "description": "One robot drives to a goal in an empty 4 x 4 m arena.",
    "dt": 0.01,
    "duration": 10.0,
    "seed": 0,
    "arena": {"size": [4.0, 4.0]},
    "defaults": {"radius": 0.15, "mass": 1.0, "control": {"angular_speed": GENTLE}},
    "robots": [{"name": "robot", "start": [1.0, 1.0, 0.0], "path": [[3.0, 3.0]]}],
    "record": {"rate": 20},
    "render": {"fps": 10, "size": [400, 400]},
}
"""The scenario of ``robotarena/Navigation-v0`` (plain data, as a YAML file would hold)."""

IDS: dict[str, dict[str, Any]] = {
    "robotarena/Navigation-v0": {"scenario": NAVIGATION, "randomize": True},
    "robotarena/Crossing-v0": {"scenario": "crossing", "agent": "west",
                               "overrides": {"dt": 0.01, "defaults.control.angular_speed": GENTLE}},
    "robotarena/Warehouse-v0": {"scenario": "warehouse_lidar", "agent": 0,
                                "overrides": {"dt": 0.01, "control_dt": None}},
}
STEPS = {"robotarena/Navigation-v0": 100, "robotarena/Crossing-v0": 100,
         "robotarena/Warehouse-v0": 600}
"""Episode length in action steps of 0.1 s (the scenario's duration)."""


def register_all() -> None:
    """Register every id of :data:`IDS` with Gymnasium (once)."""
    import gymnasium

    for env_id, kwargs in IDS.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(env_id, entry_point="robotarena.scenarios.envs.single:ArenaEnv",
                           kwargs=kwargs, disable_env_checker=False)

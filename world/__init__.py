"""The arena: pymunk space, walls, obstacles, contacts, stepping, recording, rendering.

The names below load on first use (PEP 562), so importing one module of the package (the
scenario format reads ``world.render.style`` for its defaults) does not import the engine.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robotarena.robots._lazy import lazy_exports

if TYPE_CHECKING:
    from robotarena.world.arena import (
        WALL,
        AnalyticWorld,
        Arena,
        Contacts,
        partner_name,
    )
    from robotarena.world.models import World
    from robotarena.world.obstacles import (
        Box,
        Circle,
        Obstacle,
        Polygon,
        Segment,
        obstacle_from_dict,
    )

_HOME = {"WALL": "arena", "AnalyticWorld": "arena", "Arena": "arena", "Contacts": "arena",
         "World": "models", "partner_name": "arena", "Box": "obstacles", "Circle": "obstacles",
         "Obstacle": "obstacles", "Polygon": "obstacles", "Segment": "obstacles",
         "obstacle_from_dict": "obstacles"}

__all__ = ["WALL", "AnalyticWorld", "Arena", "Box", "Circle", "Contacts", "Obstacle", "Polygon",
           "Segment", "World", "obstacle_from_dict", "partner_name"]

__getattr__ = lazy_exports(__name__, _HOME)

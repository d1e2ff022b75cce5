"""The arena: pymunk space, walls, obstacles, contacts, stepping, recording, rendering."""

from robotarena.world.arena import WALL, AnalyticWorld, Arena, Contacts, World, partner_name
from robotarena.world.obstacles import Box, Circle, Obstacle, Polygon, Segment, obstacle_from_dict

__all__ = ["WALL", "AnalyticWorld", "Arena", "Box", "Circle", "Contacts", "Obstacle", "Polygon",
           "Segment", "World", "obstacle_from_dict", "partner_name"]

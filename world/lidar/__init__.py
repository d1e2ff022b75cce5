"""The lidar: readings (sensor), every ray at once (cast), ray directions (rays), the static
scene (scene), the engine's segment queries (raycast).
"""

"""Bounds on every scenario input that could exhaust memory or time, checked before the work.

Each limit is generous for real use (50,000 robots, 600 s simulated at dt = 1e-4 s, an 8K
frame) and small enough that nothing runs for hours or fills memory before the first line of
output. Field bounds also appear in the JSON Schema (``robotarena schema``); the others are
checked by the reader (file size, nesting, aliases) or the schema's cross-checks (robots,
steps, frames), and each message names the limit.
"""

from __future__ import annotations

MAX_FILE_BYTES = 64 * 1024 * 1024
"""Largest scenario file, bytes (64 MiB: a resolved 50,000-robot scenario.yaml is ~36 MB)."""

MAX_YAML_DEPTH = 100
"""Deepest nesting of lists and mappings in a YAML document (a scenario needs about 6)."""

MAX_YAML_NODES = 8_000_000
"""Most values (scalars, lists, mappings) a YAML document may hold, each use of an alias
counted again with everything under its anchor (a resolved 50,000-robot file has ~5M)."""

MAX_ROBOTS = 50_000
"""Most robots in one scenario, group members counted (checked before groups expand)."""

MAX_WAYPOINTS = 10_000
"""Most waypoints in one robot's path."""

MAX_OBSTACLES = 10_000
"""Most static obstacles in one arena."""

MAX_POLYGON_POINTS = 1_000
"""Most vertices of one polygon obstacle."""

MIN_DT = 1e-6
"""Smallest physics step, s."""

MAX_DT = 0.1
"""Largest physics step, s."""

MAX_STEPS = 10_000_000
"""Most physics steps in one run (``duration / dt``: 600 s at dt = 6e-5 s)."""

MAX_LIDAR_RAYS = 4096
"""Most rays of one lidar (a 0.09 degree step all round)."""

MAX_SCAN_RAYS = 2_000_000
"""Most rays of all robots' lidars together: one scan's readings are 16 MB and its
working arrays several times that (10,000 robots x 200 rays)."""

MIN_FPS = 0.1
"""Fewest frames per simulated second (one frame per 10 s)."""

MAX_FPS = 1000.0
"""Most frames per simulated second."""

MAX_FRAMES = 1_000_000
"""Most frames in one video or frame sequence (``duration * fps``: 600 s at 1000 fps)."""

MAX_FRAME_SIDE = 8192
"""Largest frame width or height, px (an 8192 x 8192 frame is 256 MiB of pixels)."""

MAX_NAME_LENGTH = 64
"""Longest robot or group name, characters; a group's members are ``<group>_000``...,
so a group name leaves room for ``_`` and the member number."""


def member_number_width(count: int) -> int:
    """Digits of a group member's number: 3 (``_000``), more when ``count`` exceeds 1000."""
    return max(3, len(str(max(count, 1) - 1)))


def max_group_name_length(count: int) -> int:
    """Longest group name whose ``count`` members' names fit in :data:`MAX_NAME_LENGTH`."""
    return MAX_NAME_LENGTH - 1 - member_number_width(count)


def group_name_problem(group: str, count: int) -> str | None:
    """Why ``count`` members of ``group`` would get names too long, or None."""
    longest = max_group_name_length(count)
    if len(group) <= longest:
        return None
    number = "0" * member_number_width(count)
    return (f"group name {group!r} has {len(group)} characters, too long for {count} members "
            f"named '<group>_{number}', ... (a name has at most {MAX_NAME_LENGTH} characters); "
            f"allowed: at most {longest} characters for this count")


def steps_problem(duration: float, dt: float) -> str | None:
    """Why ``duration / dt`` is too many steps, or None."""
    steps = duration / dt
    if steps <= MAX_STEPS:
        return None
    return (f"{duration:g} s at dt = {dt:g} s is {steps:.4g} steps; allowed: at most "
            f"{MAX_STEPS:,} steps (duration <= {MAX_STEPS * dt:g} s at this dt)")


def frames_problem(duration: float, fps: float) -> str | None:
    """Why ``duration`` s at ``fps`` is too many frames, or None."""
    frames = duration * fps
    if frames <= MAX_FRAMES:
        return None
    return (f"{duration:g} s at {fps:g} frames per second is {frames:.4g} frames; allowed: at "
            f"most {MAX_FRAMES:,} frames (fps <= {MAX_FRAMES / duration:.4g} for this duration)")


def frame_size_problem(size: tuple[int, int]) -> str | None:
    """Why a (width, height) frame size in px is out of bounds, or None."""
    if all(1 <= side <= MAX_FRAME_SIDE for side in size):
        return None
    return (f"a {size[0]} x {size[1]} px frame is not allowed; allowed: 1 to "
            f"{MAX_FRAME_SIDE} px per side")


def limits_text() -> str:
    """The limits that are not bounds of a single field, in one sentence (for the schema)."""
    return (f"Limits beyond the field bounds: the file at most {MAX_FILE_BYTES // 2**20} MiB, "
            f"YAML nested at most {MAX_YAML_DEPTH} levels and at most {MAX_YAML_NODES:,} values "
            f"(each use of an alias counted in full); at most {MAX_ROBOTS:,} robots with group "
            f"members counted; duration / dt at most {MAX_STEPS:,} steps; a video or frame "
            f"sequence at most {MAX_FRAMES:,} frames (duration * fps); a group name short "
            f"enough that '<group>_000' ... (more digits past 1000 members) has at most "
            f"{MAX_NAME_LENGTH} characters.")

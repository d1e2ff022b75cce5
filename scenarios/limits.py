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

MAX_MAGNITUDE = 1e6
"""Largest magnitude of any number in a scenario: sizes and coordinates at most 1e6 m
(1,000 km), times 1e6 s, gains, masses and forces 1e6 in their SI units; together with
finiteness this keeps every product of two of them far from overflow."""

MAX_COUNT = 1_000_000
"""Largest value of a count field without a bound of its own (a sensor's ``k``: at most
the robot count anyway)."""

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

MAX_SWEEP_RUNS = 100_000
"""Most runs in one sweep (grid points times ``--repeat``)."""

MAX_BENCH_ROBOTS = MAX_ROBOTS
"""Largest robot count ``robotarena bench --robots`` takes (a scenario's limit)."""

RUN_BASE_BYTES = 200 * 2**20
"""Memory of a run before its robots: Python, numpy, pymunk, pyarrow, the recorder buffers."""

ROBOT_BYTES = 16 * 2**10
"""Memory per robot of a run (engine bodies, rails, controllers, state; ~13 KB measured at
10,000 robots)."""

NEIGHBOUR_BYTES = 64
"""Memory per (robot, sensed neighbour) slot: the (N, k) arrays of the query and the
observation."""

RAY_BYTES = 128
"""Memory per lidar ray of one scan: the readings and the culling's working arrays."""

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


def machine_memory_bytes() -> int | None:
    """What this process may use, bytes: the machine's physical memory, or less when a
    soft ``RLIMIT_AS`` / ``RLIMIT_DATA`` (``ulimit -v``, ``ulimit -d``) says so; None when
    it cannot be told."""
    import contextlib
    import os

    known: list[int] = []
    with contextlib.suppress(AttributeError, OSError, ValueError):
        known.append(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    try:
        import resource
    except ImportError:  # not on Windows
        return min(known) if known else None
    for which in ("RLIMIT_AS", "RLIMIT_DATA"):
        if hasattr(resource, which):
            soft = resource.getrlimit(getattr(resource, which))[0]
            if soft != resource.RLIM_INFINITY and soft > 0:
                known.append(int(soft))
    return min(known) if known else None


def run_memory_bytes(robots: int, neighbour_slots: int, lidar_rays: int) -> int:
    """A lower estimate of a run's memory, bytes: :data:`RUN_BASE_BYTES` plus
    :data:`ROBOT_BYTES` per robot, :data:`NEIGHBOUR_BYTES` per neighbour slot (the sum of
    the robots' ``k``) and :data:`RAY_BYTES` per lidar ray."""
    return (RUN_BASE_BYTES + robots * ROBOT_BYTES + neighbour_slots * NEIGHBOUR_BYTES
            + lidar_rays * RAY_BYTES)


def memory_problem(robots: int, neighbour_slots: int, lidar_rays: int,
                   available: int | None) -> str | None:
    """Why a run of this size cannot fit in ``available`` bytes, or None."""
    need = run_memory_bytes(robots, neighbour_slots, lidar_rays)
    if available is None or need <= available:
        return None
    return (f"{robots:,} robots with {neighbour_slots:,} neighbour slots (sum of k) and "
            f"{lidar_rays:,} lidar rays need at least {need / 2**30:.3g} GiB, more than the "
            f"{available / 2**30:.3g} GiB this machine (or its ulimit) gives a process; "
            "allowed: fewer robots, a smaller neighbours.k or fewer lidar rays")


def count_problem(what: str, count: int, limit: int) -> str | None:
    """Why ``count`` of ``what`` exceeds ``limit``, or None."""
    if count <= limit:
        return None
    return f"{count:,} {what} is too many; allowed: at most {limit:,}"


def limits_text() -> str:
    """The limits that are not bounds of a single field, in one sentence (for the schema)."""
    return (f"Limits beyond the field bounds: the file at most {MAX_FILE_BYTES // 2**20} MiB, "
            f"YAML nested at most {MAX_YAML_DEPTH} levels and at most {MAX_YAML_NODES:,} values "
            f"(each use of an alias counted in full); every number finite and at most "
            f"{MAX_MAGNITUDE:g} in magnitude (sizes and coordinates in m); at most "
            f"{MAX_ROBOTS:,} robots with group members counted; a lidar's range beyond its "
            f"robot's radius; control_dt at most the duration; the run's memory estimate "
            f"({RUN_BASE_BYTES // 2**20} MiB + {ROBOT_BYTES // 2**10} KiB per robot + "
            f"{NEIGHBOUR_BYTES} B per neighbour slot + {RAY_BYTES} B per lidar ray) within "
            f"what the machine gives a process; duration / dt at most {MAX_STEPS:,} steps; a "
            f"video or frame sequence at most {MAX_FRAMES:,} frames (duration * fps); a group "
            f"name short enough that '<group>_000' ... (more digits past 1000 members) has at most "
            f"{MAX_NAME_LENGTH} characters.")

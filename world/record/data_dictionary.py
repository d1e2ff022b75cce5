"""What every recorded column means and its unit: the data dictionary of a run directory.

The same text goes into the files (Parquet field and schema metadata, read with
``pyarrow.parquet.read_schema(path).field("x").metadata``) and into ``docs/DATA.md``; a
test keeps the two in step. Units are SI; positions are in the world frame (m, x right,
y up, origin at the arena's lower-left corner), angles counter-clockwise from +x (rad).

>>> TRAJECTORY_FIELDS["v"].unit, EVENT_FIELDS["impulse"].unit
('m/s', 'N s')
>>> field_metadata(TRAJECTORY_FIELDS["x"])[b"unit"]
b'm'
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from decimal import Decimal

WORLD_FRAME = ("world frame: x right, y up, origin at the arena's lower-left corner, m; "
               "angles counter-clockwise from +x, rad")  # fmt: skip
MAX_TIME_DECIMALS = 12
"""Event times keep at most this many decimals (a dt that is no short decimal, e.g. 1/3 ms)."""


@dataclass(frozen=True)
class FieldDoc:
    """One column: its ``unit`` ("" for names and labels) and a one-line ``description``."""

    name: str
    unit: str
    description: str


def _fields(*docs: FieldDoc) -> dict[str, FieldDoc]:
    return {doc.name: doc for doc in docs}


TRAJECTORY_FIELDS = _fields(
    FieldDoc("t", "s", "simulated time of the record tick: step * dt (float64; round(t / dt) "
             "is the step number)"),
    FieldDoc("robot", "", "robot name; within a tick the rows follow the scenario's robot order"),
    FieldDoc("x", "m", "x of the robot's centre, world frame"),
    FieldDoc("y", "m", "y of the robot's centre, world frame"),
    FieldDoc("theta", "rad", "heading, counter-clockwise from +x; continuous (not wrapped to "
             "[-pi, pi]: a robot that turns twice reaches 4 pi)"),
    FieldDoc("v", "m/s", "speed along the heading (negative when reversing); the sideways "
             "slide of a pushed robot is not included"),
    FieldDoc("w", "rad/s", "turn rate, counter-clockwise positive"),
    FieldDoc("force", "N", "commanded force along the heading after the max_force limit, the "
             "input F of the slides' model M dv/dt = F - b v (contact forces not included); "
             "held for the control period"),
    FieldDoc("torque", "N m", "commanded torque about the vertical axis after the max_torque "
             "limit, the input of Iz dw/dt = torque - beta w; held for the control period"),
    FieldDoc("target_x", "m", "x of the point the controller tracks: the virtual robot on the "
             "current path segment (mode trajectory, and mode custom when compute() returns "
             "no target), the current waypoint (speed_profile), or the target_x a custom "
             "controller returned; a finished robot keeps its last target"),
    FieldDoc("target_y", "m", "y of the tracked point (see target_x)"),
)
"""Columns of ``trajectory.parquet``: one row per robot per record tick."""

SENSOR_FIELDS = _fields(
    FieldDoc("t", "s", "simulated time of the record tick (the ticks of trajectory.parquet)"),
    FieldDoc("robot", "", "robot name; only robots that carry a lidar or odometry have rows, "
             "in the scenario's robot order within a tick"),
    FieldDoc("odo_x", "m", "x of the dead-reckoned pose (sensors.odometry), world frame; "
             "NaN for a robot without odometry"),
    FieldDoc("odo_y", "m", "y of the dead-reckoned pose, world frame; NaN without odometry"),
    FieldDoc("odo_theta", "rad", "heading of the dead-reckoned pose, counter-clockwise from "
             "+x, not wrapped; NaN without odometry"),
    FieldDoc("scan_x", "m", "x of the robot's centre when the latest scan was taken (it "
             "may be older than t: a lidar scans at its own rate); NaN without a lidar"),
    FieldDoc("scan_y", "m", "y of the robot's centre when the latest scan was taken"),
    FieldDoc("scan_theta", "rad", "the robot's heading when the latest scan was taken: ray k "
             "points at scan_theta + angle_min + k * angle_step (world frame)"),
    FieldDoc("angle_min", "rad", "direction of the first lidar ray, counter-clockwise from "
             "the robot's heading; NaN without a lidar"),
    FieldDoc("angle_step", "rad", "angle between consecutive rays (ray k points at angle_min "
             "+ k * angle_step from the heading); 0 for a single ray, NaN without a lidar"),
    FieldDoc("range_max", "m", "the lidar's range: a ray that hits nothing reads it; NaN "
             "without a lidar"),
    FieldDoc("ranges", "m", "the latest lidar scan (list of float64, one per ray): distance "
             "from the robot's centre along each ray; the lidar's range where nothing was "
             "hit; null without a lidar"),
)
"""Columns of ``sensors.parquet`` (``record: {sensors: true}``): one row per robot that
carries a sensor per record tick."""

EVENT_FIELDS = _fields(
    FieldDoc("t", "s", "simulated time at the end of the physics step in which the event was "
             "seen: a multiple of dt, written rounded to dt's decimals"),
    FieldDoc("kind", "", "what happened: contact_begin, contact_end, waypoint_reached, "
             "completed, stalled or diverged"),
    FieldDoc("robot", "", "the robot the event is about; for a contact between two robots, "
             "the one later in the scenario's robot order"),
    FieldDoc("other", "", "contacts only: what the robot touches: a robot name (earlier in "
             "scenario order), 'wall' or 'obstacle[i]' (index into arena.obstacles); empty "
             "for other kinds"),
    FieldDoc("impulse", "N s", "contact_begin: magnitude of the total contact impulse of the "
             "step the contact began in; 0 for every other kind"),
)
"""Columns of ``events.csv``: one row per event, in time order."""

EVENT_KINDS = {
    "contact_begin": "two bodies started touching (one row per pair: see the robot column)",
    "contact_end": "they stopped touching; the engine keeps a pair 2 steps after the shapes "
                   "part, so this comes 2 steps after the geometric separation",
    "waypoint_reached": "the robot came within motion.threshold of its current waypoint",
    "completed": "the robot is done: its last waypoint (also a waypoint_reached row), its "
                 "goal within tolerance, its success function or its controller's done",
    "stalled": "the distance to the current waypoint shrank by less than progress_distance "
               "within stall_timeout s; the robot stops and holds its target",
    "diverged": "the robot's state became non-finite or left the arena; the run stops",
}
"""The values of ``events.csv``'s ``kind`` column and what each means."""


SUMMARY_RUN_FIELDS = _fields(
    FieldDoc("status", "", "completed, timed_out, stalled, ended, parked, diverged, "
             "interrupted or failed"),
    FieldDoc("message", "", "why the run stopped early (divergence, error, signal); empty "
             "otherwise"),
    FieldDoc("sim_time", "s", "simulated time when the run ended: steps * dt"),
    FieldDoc("wall_time", "s", "wall-clock time of the simulation loop"),
    FieldDoc("steps", "", "physics steps taken"),
    FieldDoc("real_time_factor", "", "sim_time / wall_time (above 1: faster than real time)"),
    FieldDoc("seed", "", "the scenario's seed"),
    FieldDoc("model", "", "engine (pymunk) or analytic (the slides' Cart2D)"),
    FieldDoc("dt", "s", "physics step"),
    FieldDoc("control_dt", "s", "control period (a multiple of dt)"),
    FieldDoc("robots", "", "number of robots"),
    FieldDoc("versions", "", "versions of Python and of the packages that decide the numbers"),
)
"""Keys of ``summary.json``'s ``run`` mapping."""

SUMMARY_ROBOT_FIELDS = _fields(
    FieldDoc("status", "", "completed (last waypoint, goal within tolerance, success "
             "function or controller's done), stalled, timed_out (a path or goal task still "
             "driving at the end), ended (a free task at the end), parked (a path task "
             "without waypoints: nothing to do), diverged, or interrupted / failed (still "
             "driving when the run was)"),
    FieldDoc("completion_time", "s", "when the robot completed; null unless completed"),
    FieldDoc("path_length", "m", "distance driven (sum of the per-step displacements)"),
    FieldDoc("collisions", "", "contacts begun with robots, walls and obstacles (a contact "
             "between two robots counts for both)"),
    FieldDoc("tracking_error_rms", "m", "RMS over the physics steps of the distance from the "
             "robot to its tracked target point"),
    FieldDoc("max_speed", "m/s", "peak absolute speed along the heading"),
)
"""Keys of each robot's mapping in ``summary.json``'s ``robots``."""


def field_metadata(doc: FieldDoc) -> dict[bytes, bytes]:
    """Arrow field metadata for ``doc``: ``unit`` and ``description`` (UTF-8 bytes)."""
    return {b"unit": doc.unit.encode(), b"description": doc.description.encode()}


def schema_metadata(what: str, fields: dict[str, FieldDoc]) -> dict[bytes, bytes]:
    """Arrow schema metadata: a ``description`` of the table, the ``frame`` conventions and
    ``units`` (JSON: column -> unit), for readers that drop per-field metadata (pandas)."""
    units = {name: doc.unit for name, doc in fields.items()}
    return {b"description": what.encode(), b"frame": WORLD_FRAME.encode(),
            b"units": json.dumps(units).encode(), b"documentation": b"docs/DATA.md"}


def time_decimals(dt: float) -> int:
    """Decimals that write every multiple of ``dt`` (s) exactly: those of dt's shortest repr.

    >>> time_decimals(0.001), time_decimals(2.5e-4), time_decimals(0.5), time_decimals(1 / 3)
    (3, 5, 1, 12)
    """
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt: {dt!r} is not allowed; use a finite step > 0 s")
    exponent = Decimal(repr(float(dt))).normalize().as_tuple().exponent
    decimals = -exponent if isinstance(exponent, int) else MAX_TIME_DECIMALS
    return min(MAX_TIME_DECIMALS, max(1, decimals))


def format_time(t: float, decimals: int) -> str:
    """``t`` (s) in fixed point with at most ``decimals`` decimals, trailing zeros dropped.

    >>> format_time(2.5580000000000003, 3), format_time(3.0, 3), format_time(5e-05, 5)
    ('2.558', '3.0', '0.00005')
    """
    text = f"{t:.{decimals}f}".rstrip("0")
    return text + "0" if text.endswith(".") else text

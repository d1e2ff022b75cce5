"""``robotarena export``: a recorded run as an MCAP file with Foxglove schemas.

Channels (message encoding protobuf, schemas from ``foxglove-sdk``; frames and times as in
:mod:`robotarena.scenarios.report.foxglove_scene`):

- ``/arena`` (``foxglove.SceneUpdate``, once at t = 0): walls, obstacles, planned paths;
- ``/robots`` (``foxglove.SceneUpdate``, once): each robot's body in its own frame;
- ``/tf`` (``foxglove.FrameTransforms``, every recorded tick): each robot's pose in ``world``;
- ``/lidar/<robot>`` (``foxglove.LaserScan``, every recorded tick of a robot with a lidar,
  from ``sensors.parquet``): its latest scan, from the pose it was taken at;
- ``/odometry`` (``foxglove.FrameTransforms``, with ``sensors.parquet``): each robot's
  odometry pose as the frame ``<robot>/odometry`` in ``world``;
- ``/events`` (``foxglove.Log``): every row of ``events.csv`` (contacts, waypoints,
  completions, stalls).

The run's summary goes into a metadata record named ``robotarena``. The file is written
under a temporary name beside the target and renamed; an existing target is replaced only
if robotarena wrote it (its MCAP header names robotarena as the writing library), never a
symbolic link or anything else.
"""

from __future__ import annotations

import json
import math
import os
import stat
import struct
from pathlib import Path
from types import ModuleType
from typing import IO, TYPE_CHECKING, Protocol

import numpy as np
import pyarrow.parquet as pq

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.guard.safeio import AtomicFile, output_dir
from robotarena.scenarios.run.outdir import lstat_or_none
from robotarena.scenarios.run.recording import RunRecording

if TYPE_CHECKING:  # the mcap extra
    from mcap.writer import Writer

EXPORT_FORMATS = ("mcap",)
"""Formats of ``robotarena export``."""
EXTRA_HINT = "pip install 'robotarena[export]'"
DEFAULT_NAME = "run.mcap"
LIBRARY = "robotarena"
"""The MCAP header's library field starts with this: how robotarena knows its own files."""
MCAP_MAGIC = b"\x89MCAP0\r\n"
HEADER_OPCODE = 0x01


def check_export_format(fmt: str) -> str:
    """``fmt`` if robotarena exports it, else a UserError naming the formats."""
    if fmt not in EXPORT_FORMATS:
        extra = " (Rerun's .rrd is not written: its SDK is a 190 MB download; Rerun opens " \
                "MCAP files)" if fmt == "rrd" else ""
        raise UserError(f"--format {fmt!r} is not allowed; use one of "
                        f"{', '.join(EXPORT_FORMATS)}{extra}")
    return fmt


def _libraries() -> tuple[ModuleType, ModuleType]:
    """The ``mcap`` writer and ``foxglove-sdk``'s messages, or a UserError naming the extra."""
    try:
        import foxglove.messages  # noqa: F401
        import mcap.writer
    except ImportError as exc:
        raise UserError(f"export --format mcap needs the mcap and foxglove-sdk packages "
                        f"({exc.name} is missing): {EXTRA_HINT}") from None
    from robotarena.scenarios.report import foxglove_scene

    return mcap.writer, foxglove_scene


def mcap_library(path: Path) -> str | None:
    """The library field of the MCAP header of the file at ``path``, or None if it is not
    an MCAP file (read without following the format further than the header)."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(4096)
    except OSError:
        return None
    if not head.startswith(MCAP_MAGIC) or len(head) < len(MCAP_MAGIC) + 13:
        return None
    at = len(MCAP_MAGIC)
    if head[at] != HEADER_OPCODE:
        return None
    at += 9  # opcode, record length
    try:
        (profile_len,) = struct.unpack_from("<I", head, at)
        at += 4 + profile_len
        (library_len,) = struct.unpack_from("<I", head, at)
        return head[at + 4:at + 4 + library_len].decode("utf-8")
    except (struct.error, UnicodeDecodeError):
        return None


def _check_target(target: Path) -> None:
    info = lstat_or_none(target, f"cannot write the export to {target}")
    if info is None:
        return
    library = mcap_library(target) if stat.S_ISREG(info.st_mode) else None
    if library is None or not library.startswith(LIBRARY):
        raise UserError(f"--out {target} exists and is not an MCAP file robotarena wrote; "
                        "export replaces only its own files: choose a new file or remove "
                        "it first")


def export_run(run_dir: Path | str, fmt: str = "mcap", out: Path | str | None = None) -> Path:
    """Write the recording in ``run_dir`` as ``out`` (default ``run_dir/run.mcap``); returns
    the path written. UserError for a bad format, a missing extra, a target robotarena did
    not write, or a failed write (nothing is left half-written)."""
    check_export_format(fmt)
    writer_module, scene = _libraries()
    recording = RunRecording(run_dir)
    target = Path(out) if out is not None else Path(run_dir) / DEFAULT_NAME
    _check_target(target)
    output_dir(target.parent)
    file = AtomicFile(target, "export")  # a temporary name, renamed: never via a link
    with file.writing():
        fd, file.fd = file.fd, None
        assert fd is not None
        with os.fdopen(fd, "wb") as stream:
            _write(stream, recording, writer_module, scene)
    return target


class _Schema(Protocol):
    name: str
    encoding: str
    data: bytes


class _Message(Protocol):
    """A foxglove-sdk message: its schema and its protobuf encoding."""

    @classmethod
    def get_schema(cls) -> _Schema: ...

    def encode(self) -> bytes: ...


class _Channels:
    """The MCAP writer with one channel per topic, its schema registered once."""

    def __init__(self, writer: Writer) -> None:
        self.writer = writer
        self._schemas: dict[str, int] = {}
        self._topics: dict[str, int] = {}

    def log(self, topic: str, message: _Message, t_ns: int) -> None:
        channel = self._topics.get(topic)
        if channel is None:
            schema = type(message).get_schema()
            if schema.name not in self._schemas:
                self._schemas[schema.name] = self.writer.register_schema(
                    name=schema.name, encoding=schema.encoding, data=bytes(schema.data))
            channel = self.writer.register_channel(
                topic=topic, message_encoding="protobuf", schema_id=self._schemas[schema.name])
            self._topics[topic] = channel
        self.writer.add_message(channel_id=channel, log_time=t_ns, data=message.encode(),
                                publish_time=t_ns)


def _write(stream: IO[bytes], rec: RunRecording, writer_module: ModuleType,
           scene: ModuleType) -> None:
    from robotarena.scenarios.run.versions import versions

    writer = writer_module.Writer(stream)
    writer.start(profile="", library=f"{LIBRARY} {versions().get('robotarena', '')}".strip())
    channels = _Channels(writer)
    looks = rec.scene()
    channels.log("/arena", scene.arena_update(looks), 0)
    channels.log("/robots", scene.robots_update(looks), 0)
    x, y, theta = rec.column("x"), rec.column("y"), rec.column("theta")
    names = rec.robot_names
    for i, t in enumerate(rec.ticks.tolist()):
        channels.log("/tf", scene.transforms(t, names, x[i], y[i], theta[i]),
                     scene.nanoseconds(t))
    if (rec.run_dir / "sensors.parquet").is_file():
        _write_scans(channels, rec.run_dir / "sensors.parquet", scene)
    for event in rec.events:
        channels.log("/events", scene.event_log(event), scene.nanoseconds(event.t))
    writer.add_metadata("robotarena", _metadata(rec))
    writer.finish()


def _write_scans(channels: _Channels, path: Path, scene: ModuleType) -> None:
    """Each recorded lidar scan of ``sensors.parquet`` on ``/lidar/<robot>``, and the
    odometry poses of each tick on ``/odometry`` (frames ``<robot>/odometry`` in world)."""
    columns = ("t", "robot", "scan_x", "scan_y", "scan_theta", "angle_min", "angle_step",
               "ranges", "odo_x", "odo_y", "odo_theta")
    try:
        table = pq.read_table(path, columns=list(columns))
    except Exception as exc:  # pyarrow raises several kinds; say which file
        raise UserError(f"cannot read {path}: {exc}") from None
    poses: dict[float, list[tuple[str, float, float, float]]] = {}
    rows = zip(*(table.column(c).to_pylist() for c in columns), strict=True)
    for t, robot, sx, sy, st, angle_min, angle_step, ranges, ox, oy, ot in rows:
        if ox is not None and oy is not None and ot is not None:
            poses.setdefault(t, []).append((f"{robot}/odometry", ox, oy, ot))
        if not ranges or not all(math.isfinite(v) for v in (sx, sy, st, angle_min)):
            continue
        channels.log(f"/lidar/{robot}", scene.laser_scan(t, (sx, sy, st), angle_min,
                                                         angle_step, list(ranges)),
                     scene.nanoseconds(t))  # fmt: skip
    for t, found in sorted(poses.items()):
        names, ox, oy, ot = zip(*found, strict=True)
        channels.log("/odometry", scene.transforms(t, names, np.array(ox), np.array(oy),
                                                   np.array(ot)), scene.nanoseconds(t))


def _metadata(rec: RunRecording) -> dict[str, str]:
    run = rec.summary.get("run") or {}
    statuses = [r.get("status") for r in (rec.summary.get("robots") or {}).values()
                if isinstance(r, dict)]
    counts = {s: statuses.count(s) for s in sorted({str(s) for s in statuses})}
    return {"scenario": str(rec.summary.get("scenario", "")),
            "status": str(run.get("status", "")), "sim_time_s": str(run.get("sim_time", "")),
            "robots": str(len(rec.robot_names)), "robot_status": json.dumps(counts),
            "ticks": str(int(np.asarray(rec.ticks).size))}

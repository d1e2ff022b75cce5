"""Read a run directory back: scenario, summary, trajectory, events; frame snapshots from them.

A run directory (written by ``robotarena run``) holds ``scenario.yaml``,
``summary.json``, ``trajectory.parquet`` and ``events.csv`` (and, with ``record:
{sensors: true}``, ``sensors.parquet``); a missing or unreadable one is a
:class:`~robotarena.scenarios.errors.UserError` that names the file.

Frame sampling rule (simulated time, s): frame ``k`` shows the recorded tick
at or before ``t_k = t0 + k / fps``, for every ``t_k < t_end``. ``t0`` is the
first recorded tick (or ``--from``), ``t_end`` the end of the run (the
summary's ``sim_time``, at least the last tick; or ``--to``). So a span of
``D`` seconds gives ``ceil(D * fps)`` frames, exactly ``D * fps`` when that
is a whole number, and the video plays for ``D`` seconds.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq
import yaml

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.run.contact_points import contact_point
from robotarena.scenarios.run.digests import verify_digests, verify_summary
from robotarena.scenarios.run.events import Event, contact_sides, events_dataframe, load_events
from robotarena.scenarios.run.integrity import (
    check_poses,
    check_robot_sets,
    check_run_files,
    check_summary,
    check_times,
    read_bytes,
)
from robotarena.scenarios.run.outdir import read_marker
from robotarena.scenarios.run.sensor_recording import SensorTrack
from robotarena.scenarios.text.reader import parse_yaml
from robotarena.world.obstacles import Obstacle, obstacle_from_dict
from robotarena.world.render.scene import FloatArray, FrameState, RenderScene, RobotLook
from robotarena.world.render.style import DEFAULT_PALETTE, RenderStyle, parse_color

RUN_FILES = ("scenario.yaml", "summary.json", "trajectory.parquet", "events.csv")
POSE_COLUMNS = ("t", "robot", "x", "y", "theta")
TIME_TOLERANCE = 1e-9  # s: a frame time this close below a tick still shows that tick
FRAME_TOLERANCE = 1e-6  # frames: D * fps within this of a whole number counts as whole
DEFAULT_RADIUS = 0.15  # m, when neither the robot entry nor the defaults give one


def frame_count(duration: float, fps: float) -> int:
    """Frames for ``duration`` s at ``fps``: ``ceil(duration * fps)``, at least 1.

    >>> frame_count(2.0, 30.0), frame_count(0.1, 30.0), frame_count(0.0, 30.0)
    (60, 3, 1)
    """
    return max(1, math.ceil(duration * fps - FRAME_TOLERANCE))


class RunRecording:
    """A finished (or interrupted) run, read from its directory ``run_dir``.

    Trajectory columns come as dense (T, N) float64 arrays over the recorded
    ticks (``ticks``, s) and the robots (``robot_names``, scenario order);
    a robot missing at a tick is NaN there. The files are checked against their digests
    (:mod:`~robotarena.scenarios.run.digests`; not with ``verify=False``) and against each
    other (:mod:`~robotarena.scenarios.run.integrity`; always).
    """

    def __init__(self, run_dir: Path | str, verify: bool = True) -> None:
        self.run_dir = Path(run_dir)
        check_run_files(self.run_dir, RUN_FILES)
        summary_bytes = read_bytes(self.run_dir / "summary.json")
        if verify:
            verify_summary(self.run_dir, summary_bytes, read_marker(self.run_dir))
        self.summary = self._load_mapping("summary.json", summary_bytes)
        check_summary(self.run_dir / "summary.json", self.summary)
        if verify:
            verify_digests(self.run_dir, self.summary)
        self.scenario = self._load_mapping("scenario.yaml")
        self._trajectory_path = self.run_dir / "trajectory.parquet"
        self._columns: dict[str, FloatArray] = {}
        self._load_index()
        self.events = load_events(self.run_dir / "events.csv", self.robot_names)
        self._scene: RenderScene | None = None
        self._flashes: tuple[FloatArray, FloatArray, FloatArray] | None = None
        self._stall_times: FloatArray | None = None
        self._sensors: SensorTrack | None = None

    # ------------------------------------------------------------------ loading
    def _load_mapping(self, name: str, raw: bytes | None = None) -> dict[str, Any]:
        path = self.run_dir / name
        raw = read_bytes(path) if raw is None else raw
        try:
            text = raw.decode("utf-8")
            data = json.loads(text) if name.endswith(".json") else parse_yaml(text)
        except (ValueError, yaml.YAMLError) as exc:
            raise UserError(f"cannot parse {path}: {exc}") from None
        if not isinstance(data, dict):
            raise UserError(f"{path}: expected a mapping at the top, got {type(data).__name__}")
        return data

    def _load_index(self) -> None:
        path = self._trajectory_path
        try:
            schema = pq.read_schema(path)
            missing = [c for c in POSE_COLUMNS if c not in schema.names]
            if missing:
                raise UserError(f"{path} has no column {', '.join(missing)}")
            table = pq.read_table(path, columns=list(POSE_COLUMNS))
        except (OSError, pa.ArrowException) as exc:
            raise UserError(f"cannot read {path}: {exc}") from None
        if table.num_rows == 0:
            raise UserError(f"{path} has no rows: the run recorded nothing")
        self.column_names: tuple[str, ...] = tuple(schema.names)
        t = np.asarray(table.column("t").to_numpy(), dtype=np.float64)
        encoded = pc.dictionary_encode(table.column("robot")).combine_chunks()
        recorded = [str(v) for v in encoded.dictionary.to_pylist()]
        names = [r["name"] for r in self._robot_entries()]
        check_robot_sets(self.run_dir, names, recorded, self.summary["robots"])
        self.robot_names: tuple[str, ...] = tuple(names)
        lookup = np.array([names.index(n) for n in recorded], dtype=np.int64)
        self.ticks: FloatArray = np.unique(t)
        self._row_tick = np.searchsorted(self.ticks, t)
        self._row_robot = lookup[np.asarray(encoded.indices.to_numpy(zero_copy_only=False))]
        check_times(path, t, self._row_robot, names)
        poses = {c: np.asarray(table.column(c).to_numpy(), dtype=np.float64)
                 for c in POSE_COLUMNS[2:]}
        diverged = self.summary["run"].get("status") == "diverged"
        check_poses(path, poses, t, self._row_robot, names, diverged)
        for name, flat in poses.items():
            self._columns[name] = self._dense(flat)

    def _robot_entries(self) -> list[dict[str, Any]]:
        robots = self.scenario.get("robots") or []
        if not isinstance(robots, list):
            return []
        return [r for r in robots if isinstance(r, dict) and isinstance(r.get("name"), str)]

    def has_column(self, name: str) -> bool:
        """Whether ``trajectory.parquet`` has the column ``name``."""
        return name in self.column_names

    def column(self, name: str) -> FloatArray:
        """The trajectory column ``name`` as a (T, N) array (NaN where not recorded); cached."""
        if name in self._columns:
            return self._columns[name]
        if name not in self.column_names or name == "robot":
            raise UserError(f"{self._trajectory_path} has no numeric column {name!r}")
        values = pq.read_table(self._trajectory_path, columns=[name]).column(name)
        dense = self._dense(np.asarray(values.to_numpy(), dtype=np.float64))
        self._columns[name] = dense
        return dense

    def _dense(self, flat: FloatArray) -> FloatArray:
        dense = np.full((self.ticks.size, len(self.robot_names)), np.nan)
        dense[self._row_tick, self._row_robot] = flat
        return dense

    def trajectory(self) -> dict[str, FloatArray]:
        """Every numeric column as a (T, N) array, plus ``"t"``: the (T,) tick times, s.

        Rows are the recorded ticks, columns the robots of :attr:`robot_names`; units as in
        ``trajectory.parquet`` (m, rad, m/s, rad/s, N, N m; world frame).
        """
        arrays = {"t": self.ticks.copy()}
        for name in self.column_names:
            if name not in ("t", "robot"):
                arrays[name] = self.column(name).copy()
        return arrays

    def dataframe(self) -> Any:
        """``trajectory.parquet`` as a pandas DataFrame (one row per robot per tick).

        Needs pandas, which robotarena does not install; a UserError says so when it is
        missing.
        """
        try:
            import pandas  # noqa: F401
        except ImportError:
            raise UserError("RunRecording.dataframe() needs pandas (pip install pandas); "
                            "trajectory() gives the same numbers as numpy arrays") from None
        return pq.read_table(self._trajectory_path).to_pandas()

    # ------------------------------------------------------------------ time
    @property
    def t_start(self) -> float:
        """Time of the first recorded tick, s."""
        return float(self.ticks[0])

    @property
    def t_end(self) -> float:
        """End of the run, s: the summary's ``sim_time`` or the last tick, whichever is later."""
        end = float(self.ticks[-1])
        run = self.summary.get("run")
        sim_time = run.get("sim_time") if isinstance(run, dict) else None
        if isinstance(sim_time, int | float) and math.isfinite(sim_time):
            end = max(end, float(sim_time))
        return end

    def tick_at(self, t: float) -> int:
        """Index of the recorded tick at or before ``t`` (the first tick for earlier times)."""
        index = int(np.searchsorted(self.ticks, t + TIME_TOLERANCE, side="right")) - 1
        return max(0, index)

    def frame_times(
        self, fps: float, t_from: float | None = None, t_to: float | None = None
    ) -> FloatArray:
        """Frame times ``t0 + k / fps`` (s), per the module's sampling rule.

        ``t_from``/``t_to`` narrow the span; ``t_to`` past the end is clamped to it.
        """
        if not (math.isfinite(fps) and fps > 0):
            raise UserError(f"fps must be a number > 0, got {fps!r}")
        start, end = self.t_start, self.t_end
        t0 = start if t_from is None else float(t_from)
        t1 = end if t_to is None else min(float(t_to), end)
        if not (math.isfinite(t0) and math.isfinite(t1)):
            raise UserError(f"--from/--to must be finite numbers, got {t_from!r}, {t_to!r}")
        if t0 < start - TIME_TOLERANCE or t0 >= end:
            raise UserError(f"--from {t0:g} s is outside the run, which spans "
                            f"{start:g} to {end:g} s")  # fmt: skip
        if t1 <= t0:
            raise UserError(f"--to {t1:g} s must be later than --from {t0:g} s")
        n = frame_count(t1 - t0, fps)
        return t0 + np.arange(n, dtype=np.float64) / fps

    # ------------------------------------------------------------------ scene
    def obstacles(self) -> tuple[Obstacle, ...]:
        """The arena's obstacles from ``scenario.yaml``."""
        arena = self.scenario.get("arena") or {}
        found: list[Obstacle] = []
        for i, spec in enumerate(arena.get("obstacles") or []):
            try:
                found.append(obstacle_from_dict(spec))
            except (ValueError, TypeError, KeyError) as exc:
                where = f"{self.run_dir / 'scenario.yaml'} arena.obstacles[{i}]"
                raise UserError(f"{where}: {exc}") from None
        return tuple(found)

    def arena_size(self) -> tuple[float, float]:
        """Arena (width, height) in m from ``scenario.yaml``."""
        size = (self.scenario.get("arena") or {}).get("size")
        try:
            w, h = float(size[0]), float(size[1])  # type: ignore[index]
        except (TypeError, ValueError, IndexError):
            raise UserError(f"{self.run_dir / 'scenario.yaml'} arena.size: {size!r} is not "
                            "[width, height]") from None  # fmt: skip
        if not (w > 0 and h > 0 and math.isfinite(w) and math.isfinite(h)):
            raise UserError(f"{self.run_dir / 'scenario.yaml'} arena.size: {size!r} must be > 0")
        return (w, h)

    def robot_looks(self) -> tuple[RobotLook, ...]:
        """Name, colour, radius, start and planned path of every robot, in ``robot_names`` order."""
        defaults = self.scenario.get("defaults") or {}
        default_radius = float(defaults.get("radius") or DEFAULT_RADIUS)
        entries = {r["name"]: (i, r) for i, r in enumerate(self._robot_entries())}
        looks: list[RobotLook] = []
        for k, name in enumerate(self.robot_names):
            index, entry = entries.get(name, (k, {}))
            color = entry.get("color")
            if not isinstance(color, str) or color in ("", "auto"):
                color = DEFAULT_PALETTE[k % len(DEFAULT_PALETTE)]
            try:
                parse_color(color, f"robots[{index}].color")
                start = entry.get("start")
                start_xy = (float(start[0]), float(start[1])) if start else None
                path = tuple((float(p[0]), float(p[1])) for p in entry.get("path") or [])
                radius = float(entry.get("radius") or default_radius)
            except (TypeError, ValueError, IndexError) as exc:
                where = f"{self.run_dir / 'scenario.yaml'} robots[{index}]"
                raise UserError(f"{where}: {exc}") from None
            looks.append(RobotLook(name, color, radius, start_xy, path))
        return tuple(looks)

    def scene(self) -> RenderScene:
        """The static scene for the renderer (cached)."""
        if self._scene is None:
            self._scene = RenderScene(self.arena_size(), self.obstacles(), self.robot_looks())
        return self._scene

    def style(
        self, fps: float | None = None, size: tuple[int, int] | None = None
    ) -> RenderStyle:
        """The scenario's render style, with ``fps`` and ``size`` replaced when given."""
        render = self.scenario.get("render")
        section: dict[str, Any] = dict(render) if isinstance(render, Mapping) else {}
        if fps is not None:
            section["fps"] = fps
        if size is not None:
            section["size"] = list(size)
        try:
            return RenderStyle.from_mapping(section)
        except (TypeError, ValueError) as exc:
            raise UserError(str(exc)) from None

    # ------------------------------------------------------------------ frames
    def contacts(self) -> list[Event]:
        """The ``contact_begin`` events (one per touching pair), in time order."""
        return [e for e in self.events if e.kind == "contact_begin"]

    def events_both_sides(self) -> list[Event]:
        """The events with each robot-robot contact also from its other robot's side
        (see :func:`robotarena.scenarios.run.events.contact_sides`)."""
        return contact_sides(self.events, set(self.robot_names))

    def events_dataframe(self, both_sides: bool = False) -> Any:
        """``events.csv`` as a pandas DataFrame; ``both_sides`` adds the mirrored row of
        each robot-robot contact (and a ``mirrored`` column), so ``robot == name`` selects
        every contact of that robot. Needs pandas."""
        return events_dataframe(self.events, set(self.robot_names) if both_sides else None)

    def _flash_points(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        if self._flashes is not None:
            return self._flashes
        scene = self.scene()
        x, y = self.column("x"), self.column("y")
        radius = {r.name: r.radius for r in scene.robots}
        index = {n: j for j, n in enumerate(self.robot_names)}
        times, xs, ys = [], [], []
        for event in self.contacts():
            j = index.get(event.robot)
            if j is None:
                continue
            i = self.tick_at(event.t)
            here = (float(x[i, j]), float(y[i, j]))
            if not (math.isfinite(here[0]) and math.isfinite(here[1])):
                continue
            positions = {}
            if event.other in index:
                k = index[event.other]
                positions[event.other] = (float(x[i, k]), float(y[i, k]))
            px, py = contact_point(here, radius[event.robot], event.other, positions=positions,
                                   obstacles=scene.obstacles, arena_size=scene.arena_size)
            times.append(event.t)
            xs.append(px)
            ys.append(py)
        self._flashes = (np.array(times, dtype=np.float64), np.array(xs, dtype=np.float64),
                         np.array(ys, dtype=np.float64))  # fmt: skip
        return self._flashes

    def stall_times(self) -> FloatArray:
        """When each robot stalled (s, from its ``stalled`` event), inf if it never did; (N,)."""
        if self._stall_times is None:
            index = {n: j for j, n in enumerate(self.robot_names)}
            times = np.full(len(self.robot_names), np.inf)
            for event in self.events:
                j = index.get(event.robot)
                if event.kind == "stalled" and j is not None:
                    times[j] = min(times[j], event.t)
            self._stall_times = times
        return self._stall_times

    def sensors(self) -> SensorTrack | None:
        """``sensors.parquet`` read back (cached), or None when the run did not record it."""
        path = self.run_dir / "sensors.parquet"
        if self._sensors is None and path.exists():
            self._sensors = SensorTrack(path, self.robot_names, self.ticks)
        return self._sensors

    def frame_state(self, t: float | None = None, trail: float = 2.0,
                    flash: float = 0.3) -> FrameState:
        """The snapshot at ``t`` (s; None: the end): the tick at or before ``t``, its last
        ``trail`` s of positions, the contacts that began within ``flash`` s before it, the
        robots stalled by then, and the sensors recorded at that tick (if recorded)."""
        i = self.tick_at(self.t_end if t is None else t)
        ti = float(self.ticks[i])
        x, y, theta = self.column("x"), self.column("y"), self.column("theta")
        lo = int(np.searchsorted(self.ticks, ti - trail, side="right")) if trail > 0 else i + 1
        lo = min(lo, i)  # the current tick is always the newest trail point
        n = len(self.robot_names)
        tx = self.column("target_x")[i] if self.has_column("target_x") else np.full(n, np.nan)
        ty = self.column("target_y")[i] if self.has_column("target_y") else np.full(n, np.nan)
        f_t, f_x, f_y = self._flash_points()
        a = int(np.searchsorted(f_t, ti - flash, side="right"))
        b = int(np.searchsorted(f_t, ti + TIME_TOLERANCE, side="right"))
        if flash <= 0:
            a = b
        sensed: dict[str, Any] = {}
        track = self.sensors()
        if track is not None:
            hx, hy, robot = track.hits(i)
            odo = track.odometry(i)
            sensed = {"lidar_x": hx, "lidar_y": hy, "lidar_robot": robot,
                      "odo_x": odo[:, 0], "odo_y": odo[:, 1], "odo_theta": odo[:, 2]}
        return FrameState(
            t=ti, x=x[i], y=y[i], theta=theta[i], target_x=tx, target_y=ty,
            trail_x=x[lo:i + 1], trail_y=y[lo:i + 1], trail_age=ti - self.ticks[lo:i + 1],
            flash_x=f_x[a:b], flash_y=f_y[a:b], flash_age=np.maximum(0.0, ti - f_t[a:b]),
            stalled=self.stall_times() <= ti + TIME_TOLERANCE, **sensed,
        )  # fmt: skip

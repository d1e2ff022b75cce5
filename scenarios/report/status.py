"""Why each robot ended as it did, in words, from the recorded run alone.

``completed`` says when; ``stalled`` says where (which waypoint, how far short), the rule
that fired (less than ``progress_distance`` m of progress in ``stall_timeout`` s) and what
was in the way at that moment (robots or walls it touched, a robot standing on its
waypoint, or the nearest robot); ``timed_out`` (and ``interrupted`` or ``failed``, a robot
still under way when the run was cut short) says how far along the path the robot was
when the run ended and why it ended (the duration, a signal, an error, a divergence).
Times in s, distances in m. Each sentence comes with a short kind (``"blocked by other
robots"``, ``"still driving at the end"``, ...) that the report's summary counts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotarena.scenarios.run.events import contact_intervals
from robotarena.scenarios.run.recording import RunRecording

NEAR = 1.0  # m: a robot this close (centre to centre, beyond touching) is named as nearest
WAYPOINT_TAKEN = "another robot stands on its waypoint"


@dataclass(frozen=True)
class Reason:
    """Why a robot ended as it did: a short ``kind`` shared by robots alike, and a ``text``."""

    kind: str
    text: str


def _entry(rec: RunRecording, name: str) -> dict[str, Any]:
    for entry in rec.scenario.get("robots") or []:
        if isinstance(entry, dict) and entry.get("name") == name:
            return entry
    return {}


def _control(rec: RunRecording, entry: dict[str, Any], key: str, default: float) -> float:
    for section in (entry.get("control"), (rec.scenario.get("defaults") or {}).get("control")):
        if isinstance(section, dict) and isinstance(section.get(key), int | float):
            return float(section[key])
    return default


def _xy(point: Sequence[float]) -> str:
    return f"({float(point[0]):.3g}, {float(point[1]):.3g})"


class _Scene:
    """Positions and contacts of one recording, looked up by robot name and time."""

    def __init__(self, rec: RunRecording) -> None:
        self.rec = rec
        self.index = {n: j for j, n in enumerate(rec.robot_names)}
        self.x, self.y = rec.column("x"), rec.column("y")
        self.radius = {look.name: look.radius for look in rec.scene().robots}
        self.spans = contact_intervals(rec.events_both_sides(), rec.t_end)

    def position(self, name: str, t: float) -> tuple[float, float]:
        i, j = self.rec.tick_at(t), self.index[name]
        return float(self.x[i, j]), float(self.y[i, j])

    def touching(self, name: str, t: float) -> list[str]:
        return sorted({other for begin, end, other in self.spans.get(name, [])
                       if begin <= t + 1e-9 and end >= t - 1e-9})  # fmt: skip

    def others_near(self, name: str, point: tuple[float, float], t: float,
                    reach: float) -> list[tuple[float, str]]:  # fmt: skip
        """(distance, robot) of the other robots within ``reach`` m of ``point`` at ``t``."""
        i = self.rec.tick_at(t)
        d = np.hypot(self.x[i] - point[0], self.y[i] - point[1])
        found = [(float(d[j]), other) for other, j in self.index.items()
                 if other != name and math.isfinite(d[j]) and d[j] <= reach]  # fmt: skip
        return sorted(found)


def _progress(rec: RunRecording, name: str, t: float) -> int:
    return sum(1 for e in rec.events if e.robot == name and e.kind == "waypoint_reached"
               and e.t <= t + 1e-9)  # fmt: skip


def _on_goal(scene: _Scene, name: str, goal: tuple[float, float], t: float) -> str:
    """``; X stands on that waypoint (...)`` when other robots block ``goal`` at ``t``."""
    r = scene.radius.get(name, 0.15)
    on_goal = [o for _, o in scene.others_near(name, goal, t, 2 * r)]
    if not on_goal:
        return ""
    return f"; {', '.join(on_goal)} stand{'s' if len(on_goal) == 1 else ''} on " \
           "that waypoint (two robots cannot share a goal)"  # fmt: skip


def _stall_reason(scene: _Scene, name: str, t: float) -> Reason:
    rec = scene.rec
    entry = _entry(rec, name)
    path = entry.get("path") or []
    k = _progress(rec, name, t)
    here = scene.position(name, t)
    timeout = _control(rec, entry, "stall_timeout", 3.0)
    progress = _control(rec, entry, "progress_distance", 0.01)
    text = f"stalled at t = {t:g} s"
    if k < len(path):
        goal = (float(path[k][0]), float(path[k][1]))
        gap = math.hypot(here[0] - goal[0], here[1] - goal[1])
        text += f", {gap:.2f} m short of waypoint {k + 1} of {len(path)} {_xy(goal)}"
    text += f": it got less than {progress:g} m closer in {timeout:g} s"
    touching = scene.touching(name, t)
    if touching:
        text += "; touching " + ", ".join(touching)
    if k < len(path):
        on_goal = _on_goal(scene, name, goal, t)
        if on_goal:
            return Reason(WAYPOINT_TAKEN, text + on_goal)
    if touching:
        fixed = any(o == "wall" or o.startswith("obstacle") for o in touching)
        return Reason("against a wall or an obstacle" if fixed else "blocked by other robots",
                      text)  # fmt: skip
    near = scene.others_near(name, here, t, NEAR)
    if near:
        text += f"; nearest robot {near[0][1]}, centres {near[0][0]:.2f} m apart"
        return Reason("stopped near another robot, not touching", text)
    text += "; no robot within 1 m (an obstacle or an unreachable target?)"
    return Reason("stopped with no robot near", text)


def _timeout_reason(scene: _Scene, name: str, run: dict[str, Any]) -> Reason:
    rec = scene.rec
    end = rec.t_end
    path = _entry(rec, name).get("path") or []
    k = _progress(rec, name, end)
    status, message = run.get("status"), str(run.get("message") or "")
    if status == "interrupted":
        kind, why = "the run was interrupted", (
            f"the run was interrupted at t = {end:g} s ({message or 'a signal'})")
    elif status in ("failed", "diverged"):
        kind, why = f"the run {status}", f"the run stopped at t = {end:g} s: {message}"
    else:
        kind, why = "still driving at the end", (
            f"still driving when the run ended at t = {end:g} s (the duration)")
    if k < len(path):
        goal = path[k]
        here = scene.position(name, end)
        gap = math.hypot(here[0] - float(goal[0]), here[1] - float(goal[1]))
        why += f"; {k} of {len(path)} waypoints reached, {gap:.2f} m from waypoint {k + 1} " \
               f"{_xy(goal)}"  # fmt: skip
        taken = _on_goal(scene, name, (float(goal[0]), float(goal[1])), end)
        if taken:
            kind, why = f"{kind}; {WAYPOINT_TAKEN}", why + taken
    return Reason(kind, why)


def _completed_reason(entry: dict[str, Any], done: object) -> Reason:
    """Why a completed robot completed: its last waypoint, its goal, or a success rule."""
    task = entry.get("task")
    if not isinstance(task, dict):
        task = {}
    if not entry.get("path") and task.get("kind", "path") == "path" and not task.get("success"):
        # a run written before robots could be parked
        return Reason("holds its start (no path)", "no path: it holds its start")
    if not isinstance(done, int | float):
        return Reason("completed", "completed")
    if task.get("success"):
        return Reason("met its success rule or reached its goal",
                      f"completed at t = {done:g} s (success rule {task['success']}, or its goal)")
    if task.get("kind") == "goal":
        return Reason("reached its goal",
                      f"reached its goal {_xy(task.get('goal') or (0, 0))} at t = {done:g} s")
    if task.get("kind") == "free":
        return Reason("completed by its controller",
                      f"completed by its controller at t = {done:g} s")
    return Reason("reached its last waypoint", f"reached its last waypoint at t = {done:g} s")


def robot_reasons(rec: RunRecording) -> dict[str, str]:
    """A sentence per robot (by name) saying why it ended with its status."""
    return {name: reason.text for name, reason in robot_explanations(rec).items()}


def robot_explanations(rec: RunRecording) -> dict[str, Reason]:
    """The :class:`Reason` of each robot (by name, scenario order) for its status."""
    robots = rec.summary.get("robots") or {}
    run = rec.summary.get("run") or {}
    scene = _Scene(rec)
    stalls = dict(zip(rec.robot_names, rec.stall_times().tolist(), strict=True))
    reasons: dict[str, Reason] = {}
    for name in rec.robot_names:
        entry = robots.get(name) if isinstance(robots, dict) else None
        entry = entry if isinstance(entry, dict) else {}
        status = entry.get("status")
        if status == "completed":
            reasons[name] = _completed_reason(_entry(rec, name), entry.get("completion_time"))
        elif status == "parked":
            reasons[name] = Reason("parked: nothing to do, it held its start",
                                   "no path: it had nothing to do and held its start")
        elif status == "ended":
            reasons[name] = Reason("a free task ran to the end",
                                   f"a free task (no target): it ran to the end, t = "
                                   f"{run.get('sim_time')} s, and no success rule completed it")
        elif status == "stalled" and math.isfinite(stalls[name]):
            reasons[name] = _stall_reason(scene, name, stalls[name])
        elif status in ("timed_out", "interrupted", "failed"):
            reasons[name] = _timeout_reason(scene, name, run)
        elif status == "diverged":
            reasons[name] = Reason("its state diverged",
                                   str(run.get("message") or "its state diverged"))
        else:
            text = str(status or "not in summary.json")
            reasons[name] = Reason(text, text)
    return reasons

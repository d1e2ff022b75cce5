"""The report's interactive replay: the recorded run on a canvas, played in the page.

Self-contained and offline: the data sits in the page as JSON (a ``<script
type="application/json">`` element) and :file:`replay.js` draws it, with play/pause, a
time slider, the robot under the pointer named with its status, speed and contacts at
that moment, and a click to highlight a robot (its track so far and its planned path are
drawn, the others dimmed);
on the focused canvas, space plays or pauses and the arrow keys step a sample.

To keep the page small the trajectory is downsampled and quantised:

- samples: every k-th recorded tick (and always the last one), with k the smallest whole
  number that keeps at most :data:`MAX_SAMPLES` samples per robot and at most
  :data:`MAX_VALUES` samples over all robots (200 robots: 600 samples each; 2,000 robots:
  60 each); the page interpolates positions between samples while it plays;
- x and y: whole multiples of :func:`quantum` (1 cm, coarser only in arenas over 320 m),
  heading theta to 1e-4 rad, speed v to 1 mm/s, as little-endian 16-bit integers in
  base64 (eight bytes per robot per sample; 200 robots x 600 samples: 1.3 MB of text);
- contacts: each robot's intervals (begin and end to 0.01 s, and whom it touched).

Units in the data: m, rad, m/s and s; world frame (x right, y up, origin lower-left).
"""

from __future__ import annotations

import base64
import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from robotarena.scenarios.report.robot_table import script
from robotarena.scenarios.report.styles import Styling
from robotarena.scenarios.run.events import contact_intervals
from robotarena.scenarios.run.recording import RunRecording

MAX_SAMPLES = 600
"""At most this many samples per robot."""
MAX_VALUES = 120_000
"""At most this many samples (robots x samples) in all."""
MISSING = -32768  # x of a robot not recorded at a sample
HEADING_STEP = 1e-4  # rad
SPEED_STEP = 1e-3  # m/s
REPLAY_CSS = """
#replay canvas { display: block; max-width: 100%; border: 1px solid #ddd; cursor: crosshair;
                 touch-action: none; }
#replay .bar { display: flex; align-items: center; gap: 0.8em; margin: 0.4em 0;
               font-size: 0.9em; }
#replay input[type=range] { flex: 1; }
#replay .stage { position: relative; display: inline-block; max-width: 100%; }
#replay .tip { position: absolute; pointer-events: none; background: rgba(255,255,255,0.95);
               border: 1px solid #999; padding: 0.3em 0.5em; font-size: 0.8em;
               white-space: nowrap; }
"""


def quantum(arena: tuple[float, float]) -> float:
    """The position step (m): 1 cm, or the arena's longer side / 32,000 when coarser.

    >>> quantum((24.0, 14.0)), quantum((640.0, 10.0))
    (0.01, 0.02)
    """
    return max(0.01, max(arena) / 32000.0)


def sample_ticks(ticks: int, robots: int) -> np.ndarray:
    """Indices of the recorded ticks the replay keeps (see the module docstring).

    >>> sample_ticks(4501, 200)[:3].tolist(), sample_ticks(4501, 200).size
    ([0, 8, 16], 564)
    """
    cap = max(2, min(MAX_SAMPLES, MAX_VALUES // max(1, robots)))
    step = max(1, math.ceil(ticks / cap))
    kept = np.arange(0, ticks, step)
    if kept[-1] != ticks - 1:
        kept = np.append(kept, ticks - 1)
    return kept


def _int16(values: np.ndarray, step: float) -> np.ndarray:
    scaled = np.round(np.nan_to_num(values, nan=0.0) / step)
    return np.clip(scaled, -32767, 32767).astype("<i2")


def encode_poses(rec: RunRecording, kept: np.ndarray, q: float) -> str:
    """Base64 of the (samples, robots, 4) int16 array x/q, y/q, theta/1e-4, v/1e-3."""
    x, y = rec.column("x")[kept], rec.column("y")[kept]
    theta = np.angle(np.exp(1j * rec.column("theta")[kept]))  # wrapped to [-pi, pi]
    v = rec.column("v")[kept] if rec.has_column("v") else np.zeros_like(x)
    packed = np.stack([_int16(x, q), _int16(y, q), _int16(theta, HEADING_STEP),
                       _int16(v, SPEED_STEP)], axis=-1)  # fmt: skip
    packed[..., 0][~(np.isfinite(x) & np.isfinite(y))] = MISSING
    return base64.b64encode(np.ascontiguousarray(packed).tobytes()).decode("ascii")


# Any: an obstacle of any kind, read by the attributes it has
def _obstacle(obstacle: Any) -> dict[str, Any]:
    """An obstacle as the page draws it: a polygon, a circle or a thick segment (m)."""
    if hasattr(obstacle, "vertices"):
        return {"poly": [[round(float(a), 4), round(float(b), 4)] for a, b in
                         obstacle.vertices()]}  # fmt: skip
    if hasattr(obstacle, "center") and hasattr(obstacle, "radius"):
        return {"circle": [round(float(c), 4) for c in obstacle.center],
                "r": round(float(obstacle.radius), 4)}
    return {"segment": [[round(float(c), 4) for c in p] for p in (obstacle.a, obstacle.b)],
            "r": round(float(getattr(obstacle, "radius", 0.01)), 4)}


def _contacts(rec: RunRecording, others: dict[str, int]) -> list[list[list[float]]]:
    """Per robot: [begin, end, index of the other in ``others``] of each contact (s)."""
    spans = contact_intervals(rec.events_both_sides(), rec.t_end)
    found: list[list[list[float]]] = []
    for name in rec.robot_names:
        rows = []
        for begin, end, other in spans.get(name, []):
            index = others.setdefault(other, len(others))
            rows.append([round(begin, 2), round(end, 2), index])
        found.append(rows)
    return found


def _final_times(rec: RunRecording, status: Mapping[str, str]) -> list[float]:
    """When each robot's final status began (s): completion, stall, else the run's end."""
    robots = rec.summary.get("robots") or {}
    stalls = rec.stall_times().tolist()
    times = []
    for j, name in enumerate(rec.robot_names):
        entry = robots.get(name) if isinstance(robots, dict) else None
        done = entry.get("completion_time") if isinstance(entry, dict) else None
        if status.get(name) == "stalled" and math.isfinite(stalls[j]):
            times.append(round(float(stalls[j]), 3))
        elif isinstance(done, int | float) and math.isfinite(done):
            times.append(round(float(done), 3))
        else:
            times.append(round(rec.t_end, 3))
    return times


def replay_data(rec: RunRecording, colouring: Styling, status: Mapping[str, str]
                ) -> dict[str, Any]:  # fmt: skip
    """Everything the replay draws, as JSON-ready data (see the module docstring)."""
    scene = rec.scene()
    kept = sample_ticks(rec.ticks.size, len(rec.robot_names))
    q = quantum(scene.arena_size)
    others: dict[str, int] = {}
    contacts = _contacts(rec, others)
    finals = _final_times(rec, status)
    robots = [{"name": look.name, "group": colouring.groups[style.group].name,
               "color": style.color, "r": round(look.radius, 4),
               "status": status.get(look.name, ""), "final": final,
               "path": [[round(px, 2), round(py, 2)] for px, py in look.path]}
              for look, style, final in zip(scene.robots, colouring.styles, finals, strict=True)]
    step = int(kept[1] - kept[0]) if kept.size > 1 else 1
    return {"arena": list(scene.arena_size), "q": q, "headingStep": HEADING_STEP,
            "speedStep": SPEED_STEP, "missing": MISSING,
            "t": [round(float(t), 4) for t in rec.ticks[kept]],
            "end": round(rec.t_end, 4), "robots": robots,
            "obstacles": [_obstacle(o) for o in scene.obstacles],
            "pose": encode_poses(rec, kept, q), "others": list(others), "contacts": contacts,
            "rule": f"every {step} of {rec.ticks.size} recorded ticks" if step > 1
            else f"all {rec.ticks.size} recorded ticks"}


def replay_html(rec: RunRecording, colouring: Styling, status: Mapping[str, str]) -> str:
    """The replay section: canvas, controls, the embedded data and the script."""
    data = replay_data(rec, colouring, status)
    text = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    note = (f"The recorded run ({len(data['t'])} samples per robot: {data['rule']}; positions "
            f"to {data['q'] * 100:g} cm). Play it (or press space on it; arrows step), drag the "
            "slider, point at a robot for its "
            "name, status, speed and contacts, click one (or its row in the table of robots) to "
            "highlight its track and planned path.")
    return ('<div id="replay"><div class="bar"><button type="button" name="play">play</button>'
            '<input type="range" name="time" min="0" value="0" step="1" aria-label="time">'
            '<span class="clock"></span><label>speed <select name="speed">'
            '<option value="0.5">0.5x</option><option value="1" selected>1x</option>'
            '<option value="2">2x</option><option value="5">5x</option>'
            '<option value="10">10x</option></select></label></div>'
            '<div class="stage"><canvas width="900" height="500" role="img" '
            'aria-label="the recorded run: robots over the arena"></canvas>'
            '<div class="tip" hidden></div></div>'
            f'<p class="note">{note}</p>'
            f'<script type="application/json" class="replay-data">{text}</script>'
            f"</div><script>{script('replay.js')}</script>")

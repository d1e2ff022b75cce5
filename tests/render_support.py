"""Hand-built run directories for the render, video and report tests (no runner needed)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import yaml

from robotarena.scenarios.run.digests import file_digests, text_sha256
from robotarena.scenarios.run.outdir import write_marker

RED = "#d62728"
BLUE = "#1f77b4"


def make_run_dir(
    path: Path,
    *,
    t: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    theta: np.ndarray,
    robots: Sequence[dict[str, Any]],
    arena: tuple[float, float] = (4.0, 4.0),
    obstacles: Sequence[dict[str, Any]] = (),
    events: Sequence[tuple[float, str, str, str, float]] = (),
    render: dict[str, Any] | None = None,
    extra_columns: dict[str, np.ndarray] | None = None,
    seal: bool = True,
) -> Path:
    """Write scenario.yaml, summary.json, trajectory.parquet and events.csv; x, y, theta (T, N).

    ``seal`` records their digests as ``robotarena run`` does (``files`` in summary.json, the
    summary's own in the ``.robotarena`` marker), so render and report read it."""
    path.mkdir(parents=True, exist_ok=True)
    n_ticks, n = x.shape
    names = [r["name"] for r in robots]
    scenario = {
        "name": "handmade", "description": "A run written by the test itself.",
        "dt": 0.001, "duration": float(t[-1]), "seed": 0,
        "arena": {"size": list(arena), "obstacles": list(obstacles)},
        "defaults": {"radius": 0.15, "mass": 1.0, "max_force": 5.0, "max_torque": None},
        "robots": list(robots), "record": {"rate": 100},
        "render": render or {"fps": 10, "size": [200, 200], "background": "#ffffff", "trail": 0.5},
    }  # fmt: skip
    (path / "scenario.yaml").write_text(yaml.safe_dump(scenario, sort_keys=False))
    summary = {
        "run": {"status": "completed", "sim_time": float(t[-1]), "wall_time": 0.5, "steps": 1000,
                "real_time_factor": 2.0, "seed": 0, "model": "engine", "versions": {}},
        "robots": {name: {"status": "completed", "completion_time": 0.8 + 0.1 * i,
                          "path_length": 1.0 + i, "collisions": i, "tracking_error_rms": 0.01,
                          "max_speed": 0.5} for i, name in enumerate(names)},
    }  # fmt: skip
    columns: dict[str, Any] = {
        "t": np.repeat(t, n),
        "robot": pa.array(names * n_ticks, type=pa.string()),
        "x": x.reshape(-1), "y": y.reshape(-1), "theta": theta.reshape(-1),
        "v": np.full(n_ticks * n, 0.3), "w": np.zeros(n_ticks * n),
        "force": np.linspace(0, 1, n_ticks * n), "torque": np.zeros(n_ticks * n),
        "target_x": x.reshape(-1) + 0.05, "target_y": y.reshape(-1),
    }  # fmt: skip
    for name, values in (extra_columns or {}).items():
        columns[name] = values.reshape(-1)
    pq.write_table(pa.table(columns), path / "trajectory.parquet")
    lines = ["t,kind,robot,other,impulse"]
    lines += [f"{te!r},{kind},{robot},{other},{imp!r}" for te, kind, robot, other, imp in events]
    (path / "events.csv").write_text("\n".join(lines) + "\n")
    (path / "summary.json").write_text(json.dumps(summary, indent=2))
    return reseal(path) if seal else path


def moving_pair(path: Path, duration: float = 1.0, rate: float = 100.0, **kwargs: Any) -> Path:
    """Two robots: ``red`` drives along +x at y = 1 m from x = 0.5 to 2.5; ``blue`` parks at
    (3, 3) facing +y. Arena 4 x 4 m, record ``rate`` Hz for ``duration`` s."""
    t = np.round(np.arange(0.0, duration + 0.5 / rate, 1.0 / rate), 9)
    red_x = 0.5 + 2.0 * t / duration
    x = np.column_stack((red_x, np.full_like(t, 3.0)))
    y = np.column_stack((np.full_like(t, 1.0), np.full_like(t, 3.0)))
    theta = np.column_stack((np.zeros_like(t), np.full_like(t, np.pi / 2)))
    robots = [
        {"name": "red", "color": RED, "radius": 0.2, "start": [0.5, 1.0, 0.0],
         "path": [[2.5, 1.0]]},
        {"name": "blue", "color": BLUE, "radius": 0.2, "start": [3.0, 3.0, 1.5707963],
         "path": []},
    ]  # fmt: skip
    return make_run_dir(path, t=t, x=x, y=y, theta=theta, robots=robots, **kwargs)


def hex_rgb(color: str) -> tuple[int, int, int]:
    """``"#rrggbb"`` as an (r, g, b) tuple."""
    return (int(color[1:3], 16), int(color[3:5], 16), int(color[5:7], 16))


def reseal(run_dir: Path) -> Path:
    """Record the digests of ``run_dir``'s files again, as ``robotarena run`` does (``files``
    in summary.json, the summary's own in the ``.robotarena`` marker), after a test wrote or
    edited them."""
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["files"] = file_digests(run_dir)
    text = json.dumps(summary, indent=2)
    (run_dir / "summary.json").write_text(text)
    write_marker(run_dir, "run", summary_sha256=text_sha256(text))
    return run_dir

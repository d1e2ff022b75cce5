"""Helpers for the fault tests: a run that never ends, the CLI as a subprocess, process states."""

from __future__ import annotations

import glob
import math
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import yaml

ROBOTARENA = [sys.executable, "-c", "from robotarena.scenarios.cli.main import main; main()"]

FOREVER: dict[str, Any] = {
    # a robot that never finishes (its waypoint is behind a parked robot, no stall limit),
    # at a coarse step so that simulated time runs fast
    "name": "forever", "duration": 600.0, "dt": 0.005, "record": {"rate": 20},
    "arena": {"size": [4.0, 2.0]},
    "defaults": {"control": {"stall_timeout": 1.0e6}},
    "robots": [{"name": "mover", "start": [0.5, 1.0, 0.0], "path": [[3.0, 1.0]]},
               {"name": "parked", "start": [3.0, 1.0, math.pi / 2], "path": []}],
}


def forever(tmp_path: Path) -> Path:
    """Write the never-ending scenario and return its path."""
    path = tmp_path / "forever.yaml"
    path.write_text(yaml.safe_dump(FOREVER, sort_keys=False), encoding="utf-8")
    return path


def start(*args: str, **kwargs: Any) -> subprocess.Popen[str]:
    """``robotarena ARGS...`` as a subprocess, output captured."""
    return subprocess.Popen([*ROBOTARENA, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kwargs)


def wait_for(pattern: str, count: int = 1, timeout: float = 60.0) -> list[str]:
    """Paths matching the glob ``pattern`` once there are ``count`` of them."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = sorted(glob.glob(pattern))
        if len(found) >= count:
            return found
        time.sleep(0.05)
    raise AssertionError(f"no {count} x {pattern} within {timeout} s")


def running(pid: int) -> bool:
    """Whether ``pid`` is a live process (not gone, not a zombie)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rpartition(")")[2].split()[0] != "Z"


def children(pid: int) -> list[int]:
    """The child processes of ``pid`` (Linux /proc)."""
    found = []
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            fields = Path(stat).read_text().rpartition(")")[2].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(Path(stat).parent.name))
    return found

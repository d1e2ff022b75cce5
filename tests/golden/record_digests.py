"""Record the stored digests of every built-in on both models (run once, before a change).

    python tests/golden/record_digests.py [--only NAME,NAME] [FILE]

Runs ``robotarena run`` as a user would (so it works on any layout of the package, and on
the code of an older commit installed in its own environment) and writes ``{scenario:
{model: {"data": ..., "events": ...}}}`` with the digests of ``tests/trajectory_digest.py``
to FILE, by default this kind of machine's file (``tests/golden/trajectories-<kind>.json``,
see ``machine_kind``). The regression test reruns the same commands.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from trajectory_digest import (  # noqa: E402
    data_digest,
    events_digest,
    golden_path,
    machine_kind,
)

DURATIONS = {"swarm": 2.0, "warehouse_lidar": 5.0, "maze": 6.0, "orca_circle": 6.0}
"""Built-ins run shorter than their own duration (s), to keep the test quick."""

DT = 0.001


def builtin_names() -> list[str]:
    out = subprocess.run(["robotarena", "list", "--names"], capture_output=True, text=True,
                         check=False)
    if out.returncode == 0:
        return out.stdout.split()
    from robotarena.scenarios.loader import builtin_names as names  # the old layout

    return names()


def main(target: str, only: list[str] | None = None) -> None:
    """Record every built-in into ``target``; with ``only``, just those built-ins, keeping
    the file's other entries (a built-in added later, recorded from the code of its commit)."""
    digests: dict[str, dict[str, dict[str, str]]] = {}
    if only and Path(target).exists():
        digests = json.loads(Path(target).read_text())
    with tempfile.TemporaryDirectory() as tmp:
        for name in only or builtin_names():
            for model in ("engine", "analytic"):
                out = Path(tmp) / f"{name}-{model}"
                cmd = ["robotarena", "run", name, "--model", model, "--out", str(out),
                       "--no-progress"]
                if name in DURATIONS:
                    cmd += ["--duration", str(DURATIONS[name])]
                subprocess.run(cmd, check=True, capture_output=True)
                digests.setdefault(name, {})[model] = {
                    "data": data_digest(out), "events": events_digest(out, DT)}
                print(name, model, digests[name][model]["data"][:12], flush=True)
    Path(target).write_text(json.dumps(digests, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    args = sys.argv[1:]
    names = None
    if args and args[0] == "--only":
        names, args = args[1].split(","), args[2:]
    main(args[0] if args else str(golden_path(machine_kind())), names)

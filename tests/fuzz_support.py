"""The schema fuzz: a scenario that sets every field, each field's paths, hostile values,
and a bounded in-process loop over ``robotarena validate FILE --set PATH=VALUE``.

``python tests/fuzz_support.py [--values all|ci] [--limit-mb N]`` runs it by hand (the
larger sweep); ``tests/test_schema_fuzz.py`` runs it in a child process with an address
space limit, so an allocation of more than the limit fails the test instead of the machine.
"""

from __future__ import annotations

import json
import resource
import signal
import sys
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

FULL: dict[str, Any] = {
    "name": "everything",
    "description": "Sets every field of the format once.",
    "dt": 0.001, "control_dt": 0.002, "duration": 2.0, "seed": 3, "end": "all_done",
    "arena": {"size": [12.0, 10.0], "obstacles": [
        {"type": "box", "center": [6.0, 8.0], "size": [1.0, 0.5], "angle": 0.3},
        {"type": "circle", "center": [9.0, 8.5], "radius": 0.4},
        {"type": "polygon", "points": [[1.0, 8.0], [2.0, 8.0], [1.5, 9.0]]},
        {"type": "segment", "a": [3.0, 9.5], "b": [5.0, 9.5], "radius": 0.05}]},
    "defaults": {
        "mass": 1.2, "radius": 0.15, "linear_friction": 0.8, "angular_friction": 0.8,
        "grip": 0.8, "max_force": 6.0, "max_torque": 4.0,
        "control": {
            "mode": "trajectory", "controller": "robotarena.control.examples:ConstantSpeed",
            "params": {"v": 0.2},
            "linear_speed": {"kp": 10.0, "ki": 3.5, "kd": 0.0, "saturation": 5.0,
                             "antiwindup": True},
            "angular_speed": {"kp": 6.0, "ki": 10.0, "kd": 0.0, "saturation": 4.0,
                              "antiwindup": True},
            "polar": {"kp_linear": 0.5, "v_max": 2.0, "kp_heading": 2.0, "w_max": 2.0},
            "motion": {"v_max": 1.0, "accel": 2.0, "decel": 2.0, "threshold": 0.01},
            "speed_profile": {"v_max": 0.2, "accel": 0.5, "decel": 0.5, "w_max": 2.0,
                              "w_accel": 4.0, "w_decel": 4.0},
            "stall_timeout": 3.0, "progress_distance": 0.01},
        "task": {"kind": "path", "stall": {"timeout": 3.0, "progress_distance": 0.01}},
        "sensors": {
            "neighbours": {"range": 2.0, "k": 3},
            "lidar": {"rays": 16, "fov": 6.0, "range": 3.0, "min_range": 0.05,
                      "noise_std": 0.01, "rate": 100.0},
            "odometry": {"linear_noise": 0.01, "angular_noise": 0.01, "noise_per": "sqrt_s",
                         "rate": 100.0}}},
    "robots": [
        {"name": "solo", "start": [1.0, 1.0, 0.0], "path": [[2.0, 1.0], [2.0, 2.0]],
         "color": "#1f77b4", "mass": 1.0, "radius": 0.15, "linear_friction": 0.8,
         "angular_friction": 0.8, "grip": 0.8, "max_force": 5.0, "max_torque": 4.0,
         "control": {"mode": "speed_profile"}, "sensors": {"neighbours": {"k": 2}}},
        {"name": "seeker", "start": [10.5, 1.0, 0.0],
         "task": {"kind": "goal", "goal": [11.0, 3.0], "tolerance": 0.05, "plan": "shortest",
                  "clearance": 0.05, "success": "robotarena.control.examples:gathered",
                  "stall": {"timeout": 5.0, "progress_distance": 0.02}}},
        {"group": "grid", "count": 4, "color": "#ff7f0e",
         "layout": {"type": "grid", "region": [[4.0, 1.0], [6.0, 3.0]], "heading": 0.5},
         "goals": {"type": "random", "region": [[4.0, 4.0], [6.0, 6.0]]},
         "mass": 1.0, "radius": 0.15, "linear_friction": 0.8, "angular_friction": 0.8,
         "grip": 0.8, "max_force": 5.0, "max_torque": 4.0,
         "control": {"mode": "custom", "controller": "robotarena.control.examples:ConstantSpeed",
                     "params": {"v": 0.3}},
         "sensors": {"lidar": {"rays": 16}}},
        {"group": "ring", "count": 3,
         "layout": {"type": "circle", "center": [9.0, 3.0], "radius": 1.0, "start_angle": 0.2},
         "goals": {"type": "antipodal", "via_angle": 0.0}},
        {"group": "mirrored", "count": 2,
         "layout": {"type": "grid", "region": [[1.0, 5.0], [2.0, 6.0]]},
         "goals": {"type": "mirror", "axis": "x"}},
        {"group": "shifted", "count": 2,
         "layout": {"type": "grid", "region": [[8.0, 5.5], [9.0, 6.0]]},
         "goals": {"type": "offset", "offset": [1.0, 0.0]}}],
    "record": {"rate": 100.0, "sensors": True},
    "render": {"fps": 30.0, "size": [400, 300], "fit": "arena", "background": "#ffffff",
               "trail": 1.0,
               "flash": 0.3, "border_color": "#000000", "obstacle_color": "#888888",
               "text_color": "#111111", "flash_color": "#ff0000", "labels": "auto",
               "paths": True, "targets": True, "legend": True, "lidar": True,
               "odometry": True},
}
"""A valid scenario that writes every field of the format at least once."""

HOSTILE = [".nan", ".inf", "-.inf", "-1", "0", "-0.0", "1e308", "-1e308", "5e-324", "1e-300",
           "9223372036854775808", "-9223372036854775809", "2147483648", "'1.0'", "yes", "on",
           "1", "true", "null", "[]", "{}", "'\u00e9\u2713\U0001f680'", "[[1, 2], [3, 4]]",
           "{a: 1}", "'" + "x" * 5000 + "'"]
"""What every field is set to, as ``--set`` YAML texts (about 20 hostile values)."""

PER_PATH_IN_CI = 8
"""Values per path in CI: a rotating share of :data:`HOSTILE`, so every value meets ~80
paths and every path 8 values (the full product is the sweep run by hand)."""


def cases(all_values: bool) -> list[tuple[str, str]]:
    """The (path, value) cases: every pair, or for CI :data:`PER_PATH_IN_CI` per path."""
    out = []
    for i, path in enumerate(paths(FULL)):
        if all_values:
            chosen = HOSTILE
        else:
            chosen = [HOSTILE[(i * PER_PATH_IN_CI + j) % len(HOSTILE)]
                      for j in range(PER_PATH_IN_CI)]
        out += [(path, value) for value in chosen]
    return out


def paths(data: Any, prefix: str = "") -> Iterator[str]:
    """Every field path of ``data`` as ``--set`` writes it (``robots[1].layout.region``),
    containers before their contents; of a list, every item."""
    if isinstance(data, dict):
        for key, value in data.items():
            path = f"{prefix}.{key}" if prefix else key
            yield path
            yield from paths(value, path)
    elif isinstance(data, list):
        for i, value in enumerate(data):
            path = f"{prefix}[{i}]"
            yield path
            yield from paths(value, path)


def schema_fields(schema: dict[str, Any]) -> set[str]:
    """The names of every property of the JSON Schema (top level and every $defs model)."""
    names = set(schema.get("properties", {}))
    for model in schema.get("$defs", {}).values():
        names |= set(model.get("properties", {}))
    return names


class HangError(KeyboardInterrupt):
    """A case ran longer than its alarm (a KeyboardInterrupt: nothing converts it)."""


def _alarm(_signum: int, _frame: Any) -> None:
    raise HangError


def _call(args: list[str], seconds: int) -> tuple[int | None, str]:
    """``robotarena ARGS`` in this process: its exit code, or None and what went wrong."""
    from robotarena.scenarios.cli.main import main

    sys.argv = ["robotarena", *args]
    signal.alarm(seconds)
    try:
        main()
    except SystemExit as exc:
        return (0 if exc.code is None else int(exc.code)), ""
    except HangError:
        return None, f"still running after {seconds} s"
    except BaseException as exc:  # noqa: BLE001 - what the fuzz is for
        return None, f"{type(exc).__name__}: {exc}"[:300]
    finally:
        signal.alarm(0)
    return 0, ""


def fuzz(scenario: Path, todo: list[tuple[str, str]], run: bool = False,
         seconds: int = 20) -> dict[str, Any]:
    """Every (path, value) case through the CLI's validate, in this process (with ``run``,
    each case that validates is also run for 20 ms): the exit codes counted, and the cases
    that raised, hung or exited otherwise listed."""
    import yaml

    scenario.write_text(yaml.safe_dump(FULL, sort_keys=False), encoding="utf-8")
    codes: Counter[str] = Counter()
    bad: list[str] = []
    signal.signal(signal.SIGALRM, _alarm)
    for path, value in [("", ""), *todo]:
        sets = ["--set", f"{path}={value}"] if path else []
        code, problem = _call(["validate", str(scenario), *sets], seconds)
        codes[f"validate {code}"] += 1
        if code is None or code not in (0, 2) or (not path and code != 0):
            bad.append(f"validate {path}={value[:40]}: {problem or f'exit {code}'}")
            continue
        if run and code == 0:
            out = scenario.with_name("run")
            code, problem = _call(["run", str(scenario), *sets, "--duration", "0.02",
                                   "--out", str(out), "--force", "--no-progress"], seconds)
            codes[f"run {code}"] += 1
            if code is None or code not in (0, 1, 2, 3):
                bad.append(f"run {path}={value[:40]}: {problem or f'exit {code}'}")
    return {"cases": len(todo) + 1, "codes": dict(codes), "bad": bad}


def _vm_peak() -> int:
    """This process's peak virtual memory, bytes (0 where /proc does not say)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmPeak:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def main_cli() -> None:
    """``python tests/fuzz_support.py OUT.json [all|ci] [LIMIT_MB] [run]``: the fuzz with
    at most LIMIT_MB of address space beyond what the imports took; JSON in OUT.json."""
    import contextlib
    import io

    import robotarena.scenarios.cli.main  # noqa: F401 - the imports, before the limit
    import robotarena.scenarios.schema  # noqa: F401

    out = Path(sys.argv[1])
    todo = cases((sys.argv[2:3] or ["ci"])[0] == "all")
    limit = int((sys.argv[3:4] or ["0"])[0]) * 2**20
    if limit:
        room = _vm_peak() + limit
        resource.setrlimit(resource.RLIMIT_AS, (room, room))
    start = time.perf_counter()
    sink = io.StringIO()
    with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
        result = fuzz(out.with_suffix(".yaml"), todo, run="run" in sys.argv[4:5])
    result["seconds"] = time.perf_counter() - start
    result["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out.write_text(json.dumps(result, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main_cli()

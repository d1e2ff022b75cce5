"""``robotarena bench --envs``: the learning environments' throughput and memory.

For each (agents per world, worlds) pair and each physics dt, an
:class:`~robotarena.scenarios.envs.ArenaVectorEnv` of :func:`env_scenario` (every robot an
agent, starts and goals drawn per episode) is stepped with uniform random actions held for
``action_dt`` s: env-steps per second (one world advancing one action step) and
agent-steps per second (that times the agents per world), autoresets included.
``memory_per_world`` is the growth of a fresh process's resident memory while MEMORY_MIN
to MEMORY_WORLDS worlds are built and reset, divided by their number (MB): measured in a
child process, because memory freed by earlier measurements is reused without growing
this one's.

The ``layout`` rows time the choice behind the vector env: its worlds side by side in one
engine space, stepped as one batch (``batched``, the default where the scenario allows
it), against one Simulation (one space) per world (``batched=False``): agent-steps per
second of the same vector env on the same random actions.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

PAIRS = ((1, 1), (1, 1024), (4, 1024), (16, 256))
"""(agents per world, worlds) measured by default."""
DTS = (0.01, 0.05)
ACTION_DT = 0.1
SPACING = 1.0
"""Distance between robots' start places, m (a world is ceil(sqrt(A)) places wide, plus
one)."""
MEMORY_WORLDS = 256
MEMORY_MIN = 64
"""Memory is measured over MEMORY_MIN to MEMORY_WORLDS worlds (a few are below the
resident memory's page granularity)."""
LAYOUT_WORLDS = 64
"""Worlds in the layout comparison."""
CONTROL = {"angular_speed": {"kp": 0.2, "ki": 0.5, "kd": 0.0, "saturation": 4.0}}
"""A turn-rate loop stable at dt 0.05 s for the 1 kg, 0.15 m robot."""
DEFAULTS = {"radius": 0.15, "mass": 1.0, "angular_friction": 0.1, "control": CONTROL}
"""beta dt / Iz < 1 at dt 0.05 s needs a smaller angular friction than the default."""


@dataclass(frozen=True)
class EnvRow:
    """One measurement: ``agents`` per world, ``worlds``, ``dt`` s; rates per s (medians)."""

    agents: int
    worlds: int
    dt: float
    env_steps_per_s: float
    agent_steps_per_s: float
    memory_per_world_mb: float
    agent_steps_per_cpu_s: float
    """Per second of the process's processor time: the rate on one free core."""

    def as_json(self) -> dict[str, Any]:
        """The row as plain data."""
        return {"kind": "envs", **asdict(self)}


@dataclass(frozen=True)
class LayoutRow:
    """Agent-steps per second (medians) of the vector env batched in one engine space vs
    one Simulation per world."""

    agents: int
    worlds: int
    dt: float
    one_space: float
    space_each: float

    def as_json(self) -> dict[str, Any]:
        """The row as plain data."""
        return {"kind": "envs_layout", **asdict(self)}


def env_scenario(agents: int, dt: float) -> dict[str, Any]:
    """``agents`` robots on a grid of start places SPACING m apart, goals mirrored across
    the arena."""
    cols = math.ceil(math.sqrt(agents))
    side = (cols + 1) * SPACING
    robots = []
    for a in range(agents):
        x, y = (a % cols + 1) * SPACING, (a // cols + 1) * SPACING
        robots.append({"name": f"r{a}", "start": [x, y, 0.0], "path": [[side - x, side - y]]})
    return {"name": "bench_envs", "dt": dt, "duration": 10.0, "seed": 0,
            "arena": {"size": [side, side]}, "defaults": DEFAULTS,
            "robots": robots, "record": {"rate": 10}}


def rss_mb() -> float:
    """The process's resident memory now, MB (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            pages = int(f.read().split()[1])
    except (OSError, ValueError, IndexError):
        return 0.0
    import os

    return pages * os.sysconf("SC_PAGE_SIZE") / 1e6


def memory_per_world(agents: int, worlds: int, dt: float) -> float:
    """MB of resident memory per world of a vector env built and reset in a fresh process
    (0 where /proc is missing or the child fails)."""
    import subprocess
    import sys

    code = ("from robotarena.scenarios.bench.envs import rss_mb, env_scenario, ACTION_DT\n"
            "from robotarena.scenarios.envs import ArenaVectorEnv\n"
            f"ArenaVectorEnv(env_scenario({agents}, {dt!r}), 1, randomize=True).reset(seed=0)\n"
            "before = rss_mb()\n"
            f"env = ArenaVectorEnv(env_scenario({agents}, {dt!r}), {worlds}, "
            "action_dt=ACTION_DT, randomize=True)\n"
            "env.reset(seed=0)\n"
            "print(rss_mb() - before)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=False)
    try:
        return max(0.0, float(done.stdout.strip().splitlines()[-1])) / worlds
    except (ValueError, IndexError):
        return 0.0


def _rate(step: Callable[[], object], seconds: float) -> tuple[float, float]:
    """Calls per second of wall time and per second of this process's processor time
    (about ``seconds`` of wall time, at least one call)."""
    calls = 0
    start, cpu = time.perf_counter(), time.process_time()
    while True:
        step()
        calls += 1
        now = time.perf_counter()
        if now - start >= seconds:
            used = max(time.process_time() - cpu, 1e-9)
            return calls / (now - start), calls / used


def bench_env(agents: int, worlds: int, dt: float, seconds: float, repeats: int,
              memory: bool = True, batched: bool | None = None) -> EnvRow:
    """Env-steps/s and agent-steps/s of one vector env (median of ``repeats``); with
    ``memory``, the memory per world too (else 0); ``batched`` as the env takes it."""
    from robotarena.scenarios.envs import ArenaVectorEnv

    env = ArenaVectorEnv(env_scenario(agents, dt), worlds, action_dt=ACTION_DT, randomize=True,
                         batched=batched)
    env.reset(seed=0)
    mb = memory_per_world(agents, min(max(worlds, MEMORY_MIN), MEMORY_WORLDS), dt) if (
        memory) else 0.0
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(8)]
    k = [0]

    def step() -> None:
        env.step(actions[k[0] % len(actions)])
        k[0] += 1

    step()  # warm up
    rates = [_rate(step, seconds) for _ in range(repeats)]
    env.close()
    per_s = statistics.median(r[0] for r in rates) * worlds
    per_cpu_s = statistics.median(r[1] for r in rates) * worlds
    return EnvRow(agents, worlds, dt, per_s, per_s * agents, mb, per_cpu_s * agents)


def bench_layout(agents: int, worlds: int, dt: float, seconds: float,
                 repeats: int) -> LayoutRow:
    """Agent-steps/s of the vector env batched in one space vs one Simulation per world."""
    one = bench_env(agents, worlds, dt, seconds, repeats, memory=False, batched=True)
    each = bench_env(agents, worlds, dt, seconds, repeats, memory=False, batched=False)
    return LayoutRow(agents, worlds, dt, one.agent_steps_per_s, each.agent_steps_per_s)


def run_env_bench(pairs: Sequence[tuple[int, int]] = PAIRS, dts: Sequence[float] = DTS,
                  seconds: float = 1.0, repeats: int = 3,
                  log: Callable[[str], None] | None = None
                  ) -> tuple[list[EnvRow], list[LayoutRow]]:
    """Every pair at every dt, then the layout comparison at each pair's agent count."""
    bench_env(1, 1, dts[0], 0.0, 1, memory=False)  # imports and first allocations
    rows: list[EnvRow] = []
    for dt in dts:
        for agents, worlds in pairs:
            if log is not None:
                log(f"envs: {agents} agents x {worlds} worlds, dt {dt:g} s ...")
            rows.append(bench_env(agents, worlds, dt, seconds, repeats))
    layouts = []
    for agents in sorted({a for a, _ in pairs}):
        if log is not None:
            log(f"envs layout: {agents} agents x {LAYOUT_WORLDS} worlds ...")
        layouts.append(bench_layout(agents, LAYOUT_WORLDS, dts[0], seconds, repeats))
    return rows, layouts


def format_envs(rows: Sequence[EnvRow], layouts: Sequence[LayoutRow], repeats: int) -> str:
    """The printed tables."""
    lines = [f"learning environments: ArenaVectorEnv, random actions held {ACTION_DT:g} s, "
             f"median of {repeats}",
             f"{'agents':>6} {'worlds':>6} {'dt s':>6} {'env-steps/s':>12} "
             f"{'agent-steps/s':>14} {'per CPU s':>10} {'MB/world':>9}"]
    for r in rows:
        lines.append(f"{r.agents:>6} {r.worlds:>6} {r.dt:>6g} {r.env_steps_per_s:>12,.0f} "
                     f"{r.agent_steps_per_s:>14,.0f} {r.agent_steps_per_cpu_s:>10,.0f} "
                     f"{r.memory_per_world_mb:>9.3f}")
    if layouts:
        lines.append("")
        lines.append("layout: agent-steps/s of the vector env, every world in one engine "
                     "space (batched) vs one Simulation per world (batched=False)")
        lines.append(f"{'agents':>6} {'worlds':>6} {'dt s':>6} {'one space':>12} "
                     f"{'space each':>12} {'ratio':>6}")
        for lr in layouts:
            ratio = lr.one_space / lr.space_each if lr.space_each > 0 else float("nan")
            lines.append(f"{lr.agents:>6} {lr.worlds:>6} {lr.dt:>6g} {lr.one_space:>12,.0f} "
                         f"{lr.space_each:>12,.0f} {ratio:>6.1f}")
    return "\n".join(lines)


def envs_available() -> bool:
    """Whether Gymnasium is installed (the vector env needs it)."""
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        return False
    return bool(np.__version__)

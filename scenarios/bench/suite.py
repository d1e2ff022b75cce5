"""``robotarena bench``: how fast the full stack runs, next to the engine alone and a per-robot
Python loop.

For each robot count N, in one process:

- ``arena``: :meth:`Simulation.step` of a swarm-like scenario (:func:`bench_scenario`):
  trajectory mode (Path2D, polar controller, both PI speed loops), engine cylinders with
  their Coulomb grip rails, border walls, robot-robot contacts happening, and the contact
  begin/end bookkeeping. Robot-steps per second.
- ``engine_only``: the same pymunk bodies and shapes, no grip rails or joints, put in the
  arena's state (poses, velocities, so the same crowd and contacts) after each arena
  measurement and stepped as many times as the arena was (reset to that state every
  ENGINE_CHUNK steps so the contacts stay), with no controllers and no forces: the
  physical limit of the engine.
- ``seed_style``: one Python object per robot running the slides' controllers and Cart2D
  in plain Python floats (:mod:`robotarena.scenarios.bench.seed_baseline`), no physics: what a
  student has today.
- ``render_fps``: frames per second drawing and encoding (MP4) 800 x 800 frames of N
  robots (N <= :data:`RENDER_MAX_ROBOTS`), from
  :func:`robotarena.scenarios.report.frames.render_benchmark`.

Every figure is the median of ``repeats`` measurements of about ``seconds`` of wall time
each (at least one step; a seed_style step is one pass over all N robots).
"""

from __future__ import annotations

import gc
import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from robotarena.scenarios.bench.seed_baseline import SeedStyleRobot
from robotarena.scenarios.loader import scenario_from_dict
from robotarena.scenarios.run.simulation import Simulation
from robotarena.scenarios.schema import ResolvedRobot, Scenario
from robotarena.world import Arena

DEFAULT_ROBOTS = (1, 10, 100, 1000, 10000)
BENCH_DT = 1e-3
"""Physics and control step of the benchmark, s."""
RADIUS = 0.15
"""Robot radius, m."""
GAP = 0.01
"""Clearance between neighbours on the start grid, m: contacts begin within half a second."""
WARMUP_STEPS = 500
"""Steps run before measuring, so robots are moving and touching (0.5 s at BENCH_DT)."""
GOAL_DISTANCE = (1.0, 3.0)
"""Each goal lies this far (m) from its start in a random direction: paths cross."""
ENGINE_CHUNK = 50
"""engine_only steps between two resets to the arena's state (see :func:`engine_rate`)."""
RENDER_MAX_ROBOTS = 1000
RENDER_SIZE = (800, 800)
RENDER_FPS = 30.0


@dataclass(frozen=True)
class BenchRow:
    """One robot count: robot-steps per second (``render_fps``: frames per second, None when
    not measured); ``contacts_per_robot``: touching pairs per robot in the arena run."""

    n: int
    arena: float
    engine_only: float
    seed_style: float
    render_fps: float | None
    contacts_per_robot: float
    stages_us: dict[str, float] | None = None
    """Mean us per arena step of each stage (:mod:`robotarena.scenarios.bench.stages`), or
    None when not measured."""

    def as_json(self) -> dict[str, Any]:
        """The row as plain data (the JSON list entry; ``stages_us`` only when measured)."""
        row = asdict(self)
        if self.stages_us is None:
            del row["stages_us"]
        return row


def bench_scenario(n: int, seed: int = 0) -> Scenario:
    """N robots on a square grid, GAP apart, in an arena just large enough, each driving to a
    random goal 1-3 m away (seeded), facing it: neighbours head different ways and collide."""
    if n < 1:
        raise ValueError(f"n must be >= 1 robot, got {n}")
    spacing = 2.0 * RADIUS + GAP
    cols = math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    margin = 2.0 * RADIUS
    width, height = cols * spacing + 2 * margin, rows * spacing + 2 * margin
    index = np.arange(n)
    x = margin + (index % cols + 0.5) * spacing
    y = margin + (index // cols + 0.5) * spacing
    rng = np.random.default_rng(seed)
    angle = rng.uniform(-math.pi, math.pi, n)
    dist = rng.uniform(*GOAL_DISTANCE, n)
    inset = RADIUS + 0.05
    gx = np.clip(x + dist * np.cos(angle), inset, width - inset)
    gy = np.clip(y + dist * np.sin(angle), inset, height - inset)
    heading = np.arctan2(gy - y, gx - x)
    robots = [{"name": f"r{i:05d}", "start": [float(x[i]), float(y[i]), float(heading[i])],
               "path": [[float(gx[i]), float(gy[i])]]} for i in range(n)]
    raw = {"name": "bench", "description": "robotarena bench: dense grid, crossing goals",
           "dt": BENCH_DT, "duration": 3600.0, "seed": seed,
           "arena": {"size": [width, height]}, "defaults": {"radius": RADIUS},
           "robots": robots}
    return scenario_from_dict(raw, "<bench>")


def timed_rate(step: Callable[[], object], robots: int, seconds: float) -> tuple[float, int]:
    """Robot-steps per second of ``step`` (one call = one step of ``robots`` robots), calling
    it for about ``seconds`` of wall time and at least once; also the number of calls."""
    steps = 0
    start = time.perf_counter()
    deadline = start + seconds
    while True:
        step()
        steps += 1
        now = time.perf_counter()
        if now >= deadline:
            break
    return robots * steps / (now - start), steps


def engine_rate(sim: Simulation, bare: Arena, steps: int) -> float:
    """Robot-steps per second of ``bare.space.step`` from ``sim``'s current state.

    Without forces the crowd would drift apart and lose its contacts, so every
    ENGINE_CHUNK steps the bodies are put back into ``sim``'s state (not timed): the engine
    sees the arena's contacts throughout.
    """
    space, dt = bare.space, sim.dt
    elapsed, done = 0.0, 0
    while done < steps:
        chunk = min(ENGINE_CHUNK, steps - done)
        copy_state(sim, bare)
        start = time.perf_counter()
        for _ in range(chunk):
            space.step(dt)
        elapsed += time.perf_counter() - start
        done += chunk
    return sim.n * done / elapsed


def seed_robot(robot: ResolvedRobot, dt: float) -> SeedStyleRobot:
    """The plain-Python slides robot with ``robot``'s parameters (the seed_style baseline)."""
    ctl = robot.control
    lin, ang, p, m = ctl.linear_speed, ctl.angular_speed, ctl.polar, ctl.motion
    return SeedStyleRobot(robot.start, robot.path, dt, mass=robot.mass, radius=robot.radius,
                          b=robot.linear_friction, beta=robot.angular_friction,
                          linear=(lin.kp, lin.ki, lin.kd, lin.saturation),
                          angular=(ang.kp, ang.ki, ang.kd, ang.saturation),
                          polar=(p.kp_linear, p.v_max, p.kp_heading, p.w_max),
                          motion=(m.v_max, m.accel, m.decel, m.threshold))


def engine_only_arena(sim: Simulation) -> Arena:
    """An arena with the same bodies and shapes as ``sim``'s, in its current state, with the
    grip rails and joints removed: only the engine is left (see :func:`copy_state`)."""
    world = sim.world
    if not isinstance(world, Arena):
        raise TypeError("engine_only_arena needs a simulation on the engine model")
    starts = np.column_stack([world.x, world.y, world.theta])
    arena = Arena(world.size, world.obstacles, sim.specs, starts,
                  iterations=world.space.iterations,
                  collision_slop=world.space.collision_slop)
    cyl = arena.robots
    arena.space.remove(*cyl.joints)
    copy_state(sim, arena)
    return arena


def copy_state(sim: Simulation, bare: Arena) -> None:
    """Put ``bare``'s robots at the poses and velocities of ``sim``'s robots (one by one)."""
    world = sim.world
    if not isinstance(world, Arena):
        raise TypeError("copy_state needs a simulation on the engine model")
    state = zip(bare.robots.bodies, world.x, world.y, world.theta, world.robots.vx,
                world.robots.vy, world.w, strict=True)
    for body, x, y, theta, vx, vy, w in state:
        body.position = (float(x), float(y))
        body.angle = float(theta)
        body.velocity = (float(vx), float(vy))
        body.angular_velocity = float(w)


def _median(values: Sequence[float]) -> float:
    return float(statistics.median(values))


def bench_one(n: int, seconds: float, repeats: int, render: bool = True,
              log: Callable[[str], None] | None = None, stages: bool = False) -> BenchRow:
    """Measure one robot count (see the module docstring); with ``stages``, also where an
    arena step's time goes (as many staged steps as one arena measurement ran)."""
    say = log or (lambda _text: None)
    gc.collect()  # garbage of earlier robot counts must not be collected inside a measurement
    scenario = bench_scenario(n)
    sim = Simulation(scenario)
    for _ in range(WARMUP_STEPS):
        sim.step()
    bare = engine_only_arena(sim)
    arena_rates, engine_rates, contacts = [], [], []
    for _ in range(repeats):
        gc.collect()
        rate, steps = timed_rate(sim.step, n, seconds)
        arena_rates.append(rate)
        contacts.append(sim.world.contacts.a.size / n)
        engine_rates.append(engine_rate(sim, bare, max(steps, ENGINE_CHUNK)))
    say(f"N={n}: arena {_median(arena_rates):,.0f}, engine_only {_median(engine_rates):,.0f} "
        f"robot-steps/s ({_median(contacts):.2f} contacts per robot)")
    stages_us = None
    if stages:
        from robotarena.scenarios.bench.stages import stage_times

        gc.collect()
        stages_us = stage_times(sim, steps)
    seeds = [seed_robot(robot, sim.dt) for robot in sim.robots]

    def seed_step() -> None:
        for robot in seeds:
            robot.step()

    seed_rates = [timed_rate(seed_step, n, seconds)[0] for _ in range(repeats)]
    say(f"N={n}: seed_style {_median(seed_rates):,.0f} robot-steps/s")
    render_fps: float | None = None
    if render and n <= RENDER_MAX_ROBOTS:
        from robotarena.scenarios.report.frames import render_benchmark

        frames = max(15, math.ceil(RENDER_FPS * seconds))
        render_fps = _median([render_benchmark(n, frames, RENDER_SIZE)
                              for _ in range(repeats)])
        say(f"N={n}: render {render_fps:.1f} frames/s")
    return BenchRow(n, _median(arena_rates), _median(engine_rates), _median(seed_rates),
                    render_fps, _median(contacts), stages_us)


def run_bench(robots: Sequence[int], seconds: float, repeats: int, render: bool = True,
              log: Callable[[str], None] | None = None, stages: bool = False
              ) -> list[BenchRow]:
    """:func:`bench_one` for every robot count; rows in the order given.

    The largest counts are measured first: the engine allocates every body, shape and
    joint separately, and a heap already fragmented by an earlier large run scatters them
    (measured: N = 10000 about 20 % slower after an N = 1000 run in the same process),
    which a user's own run in a fresh process does not see.
    """
    if not robots or any(int(n) < 1 for n in robots):
        raise ValueError(f"robots must be robot counts >= 1, got {list(robots)}")
    if not seconds > 0:
        raise ValueError(f"seconds must be > 0, got {seconds!r}")
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats!r}")
    counts = [int(n) for n in robots]
    measured = {n: bench_one(n, seconds, repeats, render, log, stages)
                for n in sorted(set(counts), reverse=True)}
    return [measured[n] for n in counts]


def format_table(rows: Sequence[BenchRow], seconds: float, repeats: int) -> str:
    """The bench table: rates, the two ratios and the contact density, one line per N."""
    head = (f"robotarena bench: dt = {BENCH_DT:g} s, one process; median of {repeats} runs "
            f"of ~{seconds:g} s each; robot-steps/s (render: frames/s at "
            f"{RENDER_SIZE[0]}x{RENDER_SIZE[1]})")
    cols = (f"{'N':>6} {'arena':>12} {'engine_only':>12} {'seed_style':>11} {'render':>7} "
            f"{'arena/engine':>12} {'arena/seed':>10} {'contacts/robot':>14}")
    lines = [head, cols]
    for r in rows:
        render = "-" if r.render_fps is None else f"{r.render_fps:.1f}"
        lines.append(f"{r.n:>6} {r.arena:>12,.0f} {r.engine_only:>12,.0f} {r.seed_style:>11,.0f} "
                     f"{render:>7} {r.arena / r.engine_only:>12.2f} "
                     f"{r.arena / r.seed_style:>10.1f} {r.contacts_per_robot:>14.2f}")
    return "\n".join(lines)

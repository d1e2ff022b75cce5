"""The lidar rows of ``robotarena bench``: milliseconds per scan of every robot's lidar.

The scene is the built-in ``warehouse`` (10 x 8 m, three 6 m shelves) at 100 robots per
warehouse: N robots fill ceil(N / 100) copies of its layout side by side in one arena (a
near-square block of tiles, walls round the block), so the density of robots and shelves is
the same at every N and the cost of a scan should grow with N x rays, not N^2. Robots of the
warehouse's radius stand at seeded random free places (none overlapping a shelf or another
robot) with random headings; every robot carries a lidar of ``rays`` rays over the full
turn and :data:`RANGE` m range, and one scan (:meth:`Lidar.distances`: all rays of all robots,
the exact geometry, no noise) is timed as a whole, one process, one core.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from robotarena.control._arrays import FloatArray
from robotarena.scenarios.loader import load_scenario
from robotarena.world import Box, Obstacle
from robotarena.world.lidar.sensor import Lidar

ROBOTS_PER_TILE = 100
RANGE = 5.0
"""Lidar range of the bench, m (half the warehouse's width)."""
RAYS = (32, 64)
"""Ray counts measured for every robot count."""
_SPACING = 0.5  # m between candidate robot places; jitter keeps neighbours >= 2 r apart


@dataclass(frozen=True)
class LidarScene:
    """Robots at (x, y) with headings ``theta`` and ``radius`` (N,) in an arena of ``size``
    (m) with ``obstacles``, made of ``tiles`` warehouses."""

    size: tuple[float, float]
    obstacles: list[Obstacle]
    x: FloatArray
    y: FloatArray
    theta: FloatArray
    radius: FloatArray
    tiles: int


def lidar_scene(n: int, seed: int = 0) -> LidarScene:
    """N robots in ceil(N / 100) warehouses (see the module docstring)."""
    if n < 1:
        raise ValueError(f"n must be >= 1 robot, got {n}")
    warehouse = load_scenario("warehouse")
    (w, h), radius = warehouse.arena.size, warehouse.robots_resolved()[0].radius
    shelves = warehouse.arena.shapes()
    tiles = math.ceil(n / ROBOTS_PER_TILE)
    cols = math.ceil(math.sqrt(tiles))
    rows = math.ceil(tiles / cols)
    obstacles = [o.shifted(w * (t % cols), h * (t // cols)) for t in range(tiles)
                 for o in shelves]
    size = (w * cols, h * rows)
    # free places: a lattice over the tiles used, minus anything within reach of a shelf
    gx, gy = np.meshgrid(np.arange(_SPACING / 2, size[0], _SPACING),
                         np.arange(_SPACING / 2, size[1], _SPACING))
    px, py = gx.ravel(), gy.ravel()
    used = (px // w + (py // h) * cols) < tiles
    clear = 2 * radius
    for box in (o for o in obstacles if isinstance(o, Box)):
        near = ((np.abs(px - box.center[0]) < box.size[0] / 2 + clear)
                & (np.abs(py - box.center[1]) < box.size[1] / 2 + clear))
        used &= ~near
    places = np.flatnonzero(used)
    if places.size < n:
        raise ValueError(f"the layout has room for {places.size} robots, not {n}")
    rng = np.random.default_rng(seed)
    pick = rng.choice(places, n, replace=False)
    jitter = (_SPACING / 2 - radius) * 0.9
    x = px[pick] + rng.uniform(-jitter, jitter, n)
    y = py[pick] + rng.uniform(-jitter, jitter, n)
    return LidarScene(size, obstacles, x, y, rng.uniform(-math.pi, math.pi, n),
                      np.full(n, radius), tiles)


def scan_ms(scene: LidarScene, rays: int, seconds: float, repeats: int
            ) -> tuple[float, float]:
    """Medians (over ``repeats`` measurements of about ``seconds`` each, at least one scan)
    of one scan of every robot's lidar, ms: the processor time of the (single) thread, and
    the wall time (which counts the time other processes take the core too)."""
    lidar = Lidar(scene.size, scene.obstacles, np.arange(scene.x.size), rays,
                  max_range=RANGE)
    lidar.distances(scene.x, scene.y, scene.theta, scene.radius)  # warm up
    cpu, wall = [], []
    for _ in range(repeats):
        scans, start, start_cpu = 0, time.perf_counter(), time.thread_time()
        while True:
            lidar.distances(scene.x, scene.y, scene.theta, scene.radius)
            scans += 1
            elapsed = time.perf_counter() - start
            if elapsed >= seconds:
                break
        cpu.append((time.thread_time() - start_cpu) / scans * 1e3)
        wall.append(elapsed / scans * 1e3)
    return float(statistics.median(cpu)), float(statistics.median(wall))


@dataclass(frozen=True)
class LidarRow:
    """One robot count: ``tiles`` warehouses, and ms per scan (processor time of the thread,
    and wall time) for each ray count."""

    n: int
    tiles: int
    cpu_ms: dict[int, float]
    wall_ms: dict[int, float]

    def ns_per_ray(self, rays: int) -> float:
        """Processor nanoseconds per robot and ray: flat when the cost grows as N x rays."""
        return self.cpu_ms[rays] * 1e6 / (self.n * rays)

    def as_json(self) -> dict[str, object]:
        """The row as plain data (ray counts as string keys)."""
        return {"n": self.n, "tiles": self.tiles,
                "cpu_ms": {str(r): t for r, t in self.cpu_ms.items()},
                "wall_ms": {str(r): t for r, t in self.wall_ms.items()}}


def run_lidar_bench(robots: Sequence[int], seconds: float, repeats: int,
                    log: Callable[[str], None] | None = None) -> list[LidarRow]:
    """:func:`scan_ms` for every robot count and each of :data:`RAYS`."""
    say = log or (lambda _text: None)
    rows = []
    for n in robots:
        scene = lidar_scene(int(n))
        times = {rays: scan_ms(scene, rays, seconds, repeats) for rays in RAYS}
        say(f"N={n}: lidar " + ", ".join(f"{r} rays {cpu:.2f} ms cpu, {wall:.2f} ms wall"
                                          for r, (cpu, wall) in times.items()))
        rows.append(LidarRow(int(n), scene.tiles, {r: t[0] for r, t in times.items()},
                             {r: t[1] for r, t in times.items()}))
    return rows


def format_lidar(rows: Sequence[LidarRow], repeats: int) -> str:
    """The lidar table: per ray count, ms per scan (processor time of the thread and wall
    time) and processor ns per robot-ray, one line per N."""
    head = (f"lidar: one scan of every robot's lidar, ms (median of {repeats}; cpu = the "
            f"thread's processor time, wall = elapsed), warehouse layout at "
            f"{ROBOTS_PER_TILE} robots per 10 x 8 m tile, range {RANGE:g} m, full turn; "
            "ns/ray = cpu per robot and ray, flat when the cost grows as N x rays")
    cols = f"{'N':>6} {'tiles':>5} " + " ".join(
        f"{f'{r} rays cpu':>12} {'wall':>8} {'ns/ray':>7}" for r in RAYS)
    lines = [head, cols]
    for row in rows:
        cells = " ".join(f"{row.cpu_ms[r]:>12.2f} {row.wall_ms[r]:>8.2f} "
                         f"{row.ns_per_ray(r):>7.0f}" for r in RAYS)
        lines.append(f"{row.n:>6} {row.tiles:>5} {cells}")
    return "\n".join(lines)

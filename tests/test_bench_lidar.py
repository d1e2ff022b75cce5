"""The lidar rows of ``robotarena bench``: the tiled warehouse scene, and the table."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.scenarios.bench.lidar import (
    RAYS,
    format_lidar,
    lidar_scene,
    run_lidar_bench,
)
from robotarena.world.obstacles import Box


@pytest.mark.parametrize("n, tiles, size", [(100, 1, (10.0, 8.0)), (250, 3, (20.0, 16.0))])
def test_the_scene_keeps_the_warehouse_density(n: int, tiles: int,
                                               size: tuple[float, float]) -> None:
    scene = lidar_scene(n)
    assert scene.tiles == tiles and scene.size == size and scene.x.size == n
    assert len(scene.obstacles) == 3 * tiles  # three shelves per warehouse
    r = scene.radius[0]
    assert ((scene.x > r) & (scene.x < size[0] - r) & (scene.y > r)
            & (scene.y < size[1] - r)).all()
    gaps = np.hypot(scene.x[:, None] - scene.x, scene.y[:, None] - scene.y)
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() >= 2 * r  # nobody overlaps
    for box in scene.obstacles:
        assert isinstance(box, Box)
        clear_x = np.abs(scene.x - box.center[0]) >= box.size[0] / 2 + r
        clear_y = np.abs(scene.y - box.center[1]) >= box.size[1] / 2 + r
        assert (clear_x | clear_y).all()  # nobody stands in a shelf


def test_rows_and_table() -> None:
    rows = run_lidar_bench([3], seconds=0.01, repeats=1)
    assert rows[0].n == 3 and set(rows[0].cpu_ms) == set(RAYS)
    assert all(t > 0 for t in (*rows[0].cpu_ms.values(), *rows[0].wall_ms.values()))
    lines = format_lidar(rows, 1).splitlines()
    cells = lines[2].split()
    assert cells[0] == "3" and float(cells[2]) == pytest.approx(rows[0].cpu_ms[32], abs=0.01)
    assert float(cells[4]) == pytest.approx(rows[0].ns_per_ray(32), abs=1)

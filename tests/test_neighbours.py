"""The neighbour query against a brute-force search, and its padding, ranges and frames."""

from __future__ import annotations

import math

import numpy as np

from robotarena.control.neighbours import nearest_neighbours, position_tree


def _brute(x: np.ndarray, y: np.ndarray, i: int, k: int, rng: float) -> list[int]:
    d = np.hypot(x - x[i], y - y[i])
    order = [j for j in np.argsort(d, kind="stable") if j != i and d[j] <= rng]
    return order[:k]


def test_the_k_nearest_within_range_match_a_brute_force_search() -> None:
    gen = np.random.default_rng(3)
    n = 400
    x, y = gen.uniform(0, 20, n), gen.uniform(0, 20, n)
    theta = gen.uniform(-np.pi, np.pi, n)
    vx, vy = gen.normal(size=n), gen.normal(size=n)
    rows = np.arange(0, n, 3)
    k = np.full(rows.size, 6)
    reach = np.where(rows % 2 == 0, 1.5, 3.0)  # per-robot ranges
    nb = nearest_neighbours(position_tree(x, y), rows, theta[rows], vx, vy, k, reach)
    assert nb.index.shape == (rows.size, 6) and nb.k == 6
    for r, i in enumerate(rows):
        want = _brute(x, y, int(i), 6, float(reach[r]))
        got = nb.index[r, : nb.count[r]].tolist()
        assert got == want
        assert (nb.index[r, nb.count[r]:] == -1).all()
        assert np.isnan(nb.range[r, nb.count[r]:]).all()
        for c, j in enumerate(got):
            assert nb.dx[r, c] == x[j] - x[i] and nb.dy[r, c] == y[j] - y[i]
            assert abs(nb.range[r, c] - math.hypot(x[j] - x[i], y[j] - y[i])) < 1e-12
            assert nb.vx[r, c] == vx[j] and nb.vy[r, c] == vy[j]
            # bearing in the robot frame: rotate the offset by -theta
            c_, s_ = math.cos(theta[i]), math.sin(theta[i])
            fx, fy = c_ * nb.dx[r, c] + s_ * nb.dy[r, c], -s_ * nb.dx[r, c] + c_ * nb.dy[r, c]
            assert abs(nb.bearing[r, c] - math.atan2(fy, fx)) < 1e-9
            assert -math.pi <= nb.bearing[r, c] < math.pi


def test_per_robot_k_and_robots_that_sense_nobody() -> None:
    x = np.array([0.0, 1.0, 2.0, 3.0])
    y = np.zeros(4)
    z = np.zeros(4)
    nb = nearest_neighbours(position_tree(x, y), np.array([0, 3]), np.zeros(2), z, z,
                            np.array([3, 0]), np.array([10.0, 10.0]))
    assert nb.index.tolist() == [[1, 2, 3], [-1, -1, -1]]
    assert nb.count.tolist() == [3, 0]


def test_coincident_robots_see_each_other_and_never_themselves() -> None:
    x = np.array([1.0, 1.0, 1.0, 5.0])
    y = np.array([1.0, 1.0, 1.0, 5.0])
    z = np.zeros(4)
    rows = np.arange(4)
    nb = nearest_neighbours(position_tree(x, y), rows, z, z, z, np.full(4, 3), np.full(4, 1.0))
    for i in range(3):
        seen = nb.index[i, : nb.count[i]].tolist()
        assert i not in seen and sorted(seen) == sorted({0, 1, 2} - {i})
    assert nb.count[3] == 0


def test_more_neighbours_asked_than_robots_exist_pads_the_rows() -> None:
    x, y, z = np.array([0.0, 1.0]), np.zeros(2), np.zeros(2)
    nb = nearest_neighbours(position_tree(x, y), np.arange(2), z, z, z, np.full(2, 5),
                            np.full(2, 9.0))
    assert nb.index.tolist() == [[1, -1, -1, -1, -1], [0, -1, -1, -1, -1]]
    alone = nearest_neighbours(position_tree([0.0], [0.0]), np.arange(1), np.zeros(1),
                               np.zeros(1), np.zeros(1), np.full(1, 2), np.full(1, 1.0))
    assert alone.index.tolist() == [[-1, -1]] and alone.count.tolist() == [0]


def test_the_all_pairs_path_for_few_robots_agrees_with_the_tree() -> None:
    from scipy.spatial import cKDTree

    from robotarena.control.neighbours import BRUTE_FORCE_MAX, PointSet

    gen = np.random.default_rng(5)
    n = BRUTE_FORCE_MAX
    x, y = gen.uniform(0, 6, n), gen.uniform(0, 6, n)
    z = np.zeros(n)
    assert isinstance(position_tree(x, y), PointSet)
    assert isinstance(position_tree(np.zeros(n + 1), np.zeros(n + 1)), cKDTree)
    rows, k, reach = np.arange(n), np.full(n, 5), np.full(n, 1.5)
    fast = nearest_neighbours(position_tree(x, y), rows, z, z, z, k, reach)
    tree = nearest_neighbours(cKDTree(np.column_stack((x, y))), rows, z, z, z, k, reach)
    assert np.array_equal(fast.index, tree.index) and np.array_equal(fast.count, tree.count)
    assert np.allclose(fast.range, tree.range, rtol=0, atol=1e-12, equal_nan=True)


def test_the_tracker_gives_the_fresh_answer_while_robots_move() -> None:
    """A random walk of 300 robots for 300 periods: every period the tracker's neighbours
    are those of a fresh k-d tree query, with far fewer tree queries than periods."""
    from robotarena.control.neighbours import NeighbourTracker

    gen = np.random.default_rng(11)
    n = 300
    x, y = gen.uniform(0, 12, n), gen.uniform(0, 12, n)
    rows = np.arange(0, n, 2)
    k, reach = np.full(rows.size, 8), np.full(rows.size, 1.2)
    tracker = NeighbourTracker()
    for _ in range(300):
        x = x + gen.normal(0, 0.01, n)
        y = y + gen.normal(0, 0.01, n)
        theta = gen.uniform(-np.pi, np.pi, rows.size)
        vx, vy = gen.normal(size=n), gen.normal(size=n)
        got = tracker.query(x, y, rows, theta, vx, vy, k, reach)
        want = nearest_neighbours(position_tree(x, y), rows, theta, vx, vy, k, reach)
        assert np.array_equal(got.index, want.index) and np.array_equal(got.count, want.count)
        assert np.allclose(got.range, want.range, rtol=0, atol=1e-12, equal_nan=True)
        assert np.array_equal(got.bearing, want.bearing, equal_nan=True)
    assert 2 <= tracker.rebuilds < 150

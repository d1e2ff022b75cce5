"""Path2D: the slides' path example, repeated waypoints, empty paths, stalls, vectorisation."""

import math

import numpy as np
import pytest

from robotarena.control import Path2D, PIDSat, Polar2DController


def cart_step(state: list[float], dt: float, force: float, torque: float) -> None:
    """The slides' discrete Cart2D (M=1, r=0.15, b=beta=0.8), state [x, y, theta, v, w]."""
    x, y, th, v, w = state
    iz = 0.5 * 1.0 * 0.15**2
    state[:] = [x + v * dt * math.cos(th), y + v * dt * math.sin(th), th + dt * w,
                v * (1 - 0.8 * dt) + dt * force, w * (1 - 0.8 * dt / iz) + dt * torque / iz]

SLIDES_PATH = [(0.5, 0.2), (0.5, 0.4), (0.2, 0.2)]


def test_slides_path_example_completes_in_order() -> None:
    dt = 1e-3
    state = [0.0, 0.0, 0.0, 0.0, 0.0]
    lin, ang = PIDSat(10, 3.5, 0, 5), PIDSat(6, 10, 0, 4)
    polar = Polar2DController(0.5, 2, 2.0, 2)
    path = Path2D(1.5, 2, 2, 0.01)
    path.set_path(list(SLIDES_PATH))
    path.start((0.0, 0.0))
    visited = []
    for _ in range(30_000):
        target = path.evaluate(dt, tuple(state[:3]))
        if path.reached[0]:
            visited.append(tuple(state[:2]))
        if target is None:
            break
        v_t, w_t = polar.evaluate(dt, target[0], target[1], tuple(state[:3]))
        cart_step(state, dt, lin.evaluate(dt, v_t, state[3]),  # type: ignore[arg-type]
                  ang.evaluate(dt, w_t, state[4]))  # type: ignore[arg-type]
    assert target is None and path.status[0] == Path2D.COMPLETED
    assert len(visited) == 3
    for (x, y), (wx, wy) in zip(visited, SLIDES_PATH, strict=True):
        assert math.hypot(x - wx, y - wy) < 0.01
    assert path.evaluate(dt, tuple(state[:3])) is None  # stays finished


def follow(path: Path2D, pose: np.ndarray, steps: int, dt: float = 1e-3
           ) -> tuple[np.ndarray, np.ndarray]:
    """A perfect tracker: the robot stands on the previous target (one-step lag)."""
    x, y = pose[:, 0].copy(), pose[:, 1].copy()
    for _ in range(steps):
        xt, yt = path.evaluate(dt, (x, y, np.zeros_like(x)))
        assert np.isfinite(xt).all() and np.isfinite(yt).all()  # type: ignore[union-attr]
        x, y = np.asarray(xt).copy(), np.asarray(yt).copy()
    return x, y


def test_repeated_waypoints_and_zero_length_segments_pass() -> None:
    path = Path2D(1.0, 2.0, 2.0, 0.01)
    path.set_paths([[(0.0, 0.0), (0.0, 0.0), (0.3, 0.0), (0.3, 0.0), (0.3, 0.2)]])
    path.start(np.zeros((1, 2)))
    x, y = follow(path, np.zeros((1, 2)), 3000)
    assert path.status.tolist() == [Path2D.COMPLETED]
    assert path.waypoint_index.tolist() == [4]
    assert (x[0], y[0]) == (0.3, 0.2)


def test_empty_path_holds_start_and_completed_keeps_waypoint() -> None:
    path = Path2D(1.0, 2.0, 2.0, 0.01)
    path.set_paths([[], [(0.2, 0.0)]])
    start = np.array([[1.0, 1.0], [0.0, 0.0]])
    path.start(start)
    assert path.status.tolist() == [Path2D.EMPTY, Path2D.ACTIVE]
    assert path.active.tolist() == [False, True] and not path.all_active
    completions = 0
    x, y = start[:, 0].copy(), start[:, 1].copy()
    for _ in range(2000):
        xt, yt = path.evaluate(1e-3, (x, y, 0.0))
        completions += int(path.newly_completed.sum())
        x, y = np.asarray(xt), np.asarray(yt)
    assert completions == 1
    assert path.status.tolist() == [Path2D.EMPTY, Path2D.COMPLETED]
    assert path.active.tolist() == [False, False]
    assert x.tolist() == [1.0, 0.2] and y.tolist() == [1.0, 0.0]
    assert path.goal.tolist() == [[1.0, 1.0], [0.2, 0.0]]


def test_blocked_robot_is_reported_stalled_instead_of_hanging() -> None:
    dt = 0.01
    path = Path2D(1.0, 2.0, 2.0, 0.01, stall_timeout=0.5)
    path.set_path([(1.0, 0.0), (2.0, 0.0)])
    path.start((0.0, 0.0))
    results = []
    for _ in range(200):
        results.append(path.evaluate(dt, (0.0, 0.0, 0.0)))  # never moves
        if results[-1] is None:
            break
    assert results[-1] is None and path.status[0] == Path2D.STALLED
    assert len(results) * dt == pytest.approx(0.5, abs=2 * dt)
    assert path.newly_stalled.tolist() == [True]
    path.evaluate(dt, (0.0, 0.0, 0.0))
    assert path.newly_stalled.tolist() == [False]


def test_stalled_target_is_held_and_slow_progress_is_not_a_stall() -> None:
    dt = 0.01
    path = Path2D(np.array([1.0, 1.0]), 2.0, 2.0, 0.01, stall_timeout=0.5,
                  progress_distance=0.01)
    path.set_paths([[(1.0, 0.0)], [(1.0, 0.0)]])
    path.start((0.0, 0.0))
    creep = 0.0
    held = None
    for _ in range(300):
        creep += 0.03 * dt  # robot 1 creeps at 3 cm/s: progress of 1 cm every 0.33 s
        xt, yt = path.evaluate(dt, (np.array([0.0, creep]), 0.0, 0.0))
        if held is None and path.newly_stalled[0]:
            held = (xt[0], yt[0])  # type: ignore[index]
    assert path.status.tolist() == [Path2D.STALLED, Path2D.ACTIVE]
    assert held is not None and (xt[0], yt[0]) == held  # type: ignore[index]


def test_creeping_slower_than_progress_distance_per_timeout_is_a_stall() -> None:
    # 1 cm/s toward the goal: every step is closer, but 1 cm (progress_distance) takes
    # 1 s, longer than stall_timeout = 0.5 s, so the robot stalls; it must not count each
    # 0.1 mm gain as progress
    dt = 0.01
    path = Path2D(1.0, 2.0, 2.0, 0.01, stall_timeout=0.5, progress_distance=0.01)
    path.set_paths([[(1.0, 0.0)]])
    path.start((0.0, 0.0))
    stalled_at = None
    for k in range(100):
        path.evaluate(dt, (np.array([0.01 * dt * k]), np.zeros(1), 0.0))
        if stalled_at is None and path.newly_stalled[0]:
            stalled_at = k
    assert path.status.tolist() == [Path2D.STALLED]
    assert stalled_at is not None and 0.5 <= stalled_at * dt <= 0.52


def test_progress_resets_on_new_waypoint() -> None:
    path = Path2D(1.0, 2.0, 2.0, 0.05, stall_timeout=0.3)
    path.set_paths([[(0.0, 0.0), (0.0, 0.0), (0.0, 0.0)]])
    path.start((0.0, 0.0))
    for _ in range(3):
        path.evaluate(0.2, (np.zeros(1), np.zeros(1), 0.0))
    assert path.status.tolist() == [Path2D.COMPLETED]


@pytest.mark.parametrize("copies", [1, 2])  # 6 robots on floats, 12 on arrays
def test_vectorised_equals_scalar_instances_exactly(copies: int) -> None:
    rng = np.random.default_rng(7)
    n = 6 * copies
    paths = [[tuple(p) for p in rng.uniform(-0.5, 0.5, (k, 2))]
             for k in (1, 2, 3, 4, 2, 3) * copies]
    paths[1][1] = paths[1][0]  # a repeated waypoint
    starts = rng.uniform(-0.5, 0.5, (n, 2))
    vm = rng.uniform(0.5, 1.5, n)
    vec = Path2D(vm, 2.0, 2.0, 0.01, stall_timeout=0.4)
    vec.set_paths(paths)
    vec.start(starts)
    singles = []
    for i in range(n):
        p = Path2D(float(vm[i]), 2.0, 2.0, 0.01, stall_timeout=0.4)
        p.set_path(paths[i])
        p.start(tuple(starts[i]))
        singles.append(p)
    x, y = starts[:, 0].copy(), starts[:, 1].copy()
    frozen = np.arange(n) == 3  # robot 3 is blocked where it started: it stalls
    for _ in range(4000):
        xt, yt = vec.evaluate(1e-3, (x, y, 0.0))
        for i, p in enumerate(singles):
            out = p.evaluate(1e-3, (float(x[i]), float(y[i]), 0.0))
            if out is None:
                assert p.status[0] in (Path2D.COMPLETED, Path2D.STALLED)
            else:
                assert out == (xt[i], yt[i])  # type: ignore[index]
        assert vec.status.tolist() == [int(p.status[0]) for p in singles]
        x = np.where(frozen, x, xt)
        y = np.where(frozen, y, yt)
    assert vec.status[3] == Path2D.STALLED
    assert (vec.status[np.arange(n) != 3] == Path2D.COMPLETED).all()


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"threshold": 0.0}, "threshold"),
    ({"stall_timeout": -1.0}, "stall_timeout"),
    ({"progress_distance": float("nan")}, "progress_distance"),
    ({"v_max": -1.0}, "v_max"),
])
def test_bad_values_name_the_parameter(kwargs: dict[str, float], name: str) -> None:
    args = {"v_max": 1.0, "accel": 1.0, "decel": 1.0, "threshold": 0.01}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        Path2D(**args)


def test_misuse_raises() -> None:
    path = Path2D(1.0, 1.0, 1.0, 0.01)
    with pytest.raises(RuntimeError, match="set_path"):
        path.start((0.0, 0.0))
    path.set_paths([[(1.0, 1.0)], [(2.0, 2.0)]])
    with pytest.raises(ValueError, match="start_pos"):
        path.start(np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"paths\[0\]"):
        path.set_paths([[(1.0, float("nan"))]])


def test_any_flags_follow_the_per_step_arrays() -> None:
    path = Path2D(1.0, 2.0, 2.0, 0.05, stall_timeout=0.01)
    path.set_paths([[(0.0, 0.0), (1.0, 0.0)], [(3.0, 3.0)]])
    path.start(np.zeros((2, 2)))
    seen = []
    for _ in range(20):
        path.evaluate(1e-3, (np.zeros(2), np.zeros(2), np.zeros(2)))
        assert path.any_reached == bool(path.reached.any())
        assert path.any_stalled == bool(path.newly_stalled.any())
        seen.append((path.any_reached, path.any_stalled))
    assert seen[0] == (True, False)  # robot 0 starts on its first waypoint
    assert (False, True) in seen  # both stall: neither moves
    assert path.status.tolist() == [Path2D.STALLED, Path2D.STALLED]

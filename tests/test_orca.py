"""ORCA against RVO2 (``pyrvo``, the C++ library's bindings; a test-only oracle).

RVO2 computes in float32 (its ``Vector2`` holds floats); robotarena's ORCA in float64. The
half-planes agree to 1e-6 m/s everywhere. The velocities agree to 1e-6 m/s wherever the
linear program is feasible, up to RVO2's own float32 noise, measured: how far its answer
moves when every input moves by one float32 step. Where no velocity satisfies every
half-plane (robots packed too densely), RVO2 minimises the largest violation by a further
program in float32 whose rounding can move its answer by 1e-4 m/s on near-parallel
constraints: nearly all still agree to 1e-6 m/s, all to 1e-3 m/s.
"""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.control.orca import feasible, orca_lines, orca_velocity

pyrvo = pytest.importorskip("pyrvo")

DT = 0.1


def _f32(a: object) -> np.ndarray:
    """The values rounded to float32 (what RVO2 holds), back in float64."""
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def _crowd(seed: int, overlap: bool) -> dict[str, object]:
    """Random robots in a 4 x 4 m square (apart by 1 cm unless ``overlap``)."""
    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(2, 25)), int(rng.integers(1, 10))
    radius = _f32(rng.uniform(0.1, 0.25, n))
    points: list[np.ndarray] = []
    while len(points) < n:
        q = rng.uniform(0.0, 4.0 if not overlap else 2.5, 2)
        if overlap or all(np.hypot(*(q - p)) > radius[len(points)] + radius[j] + 0.01
                          for j, p in enumerate(points)):
            points.append(q)
    return {"pos": _f32(points), "vel": _f32(rng.uniform(-1, 1, (n, 2))),
            "pref": _f32(rng.uniform(-1.5, 1.5, (n, 2))), "radius": radius,
            "tau": float(_f32(rng.uniform(0.5, 3.0))), "max_speed": _f32(rng.uniform(0.5, 1.5, n)),
            "range": float(_f32(rng.uniform(0.5, 3.0))), "k": k}


def _rvo2(c: dict, pos: np.ndarray, vel: np.ndarray) -> tuple[np.ndarray, object]:
    """RVO2's new velocities after one step (and the simulator, for its ORCA lines)."""
    sim = pyrvo.RVOSimulator(DT, c["range"], c["k"], c["tau"], c["tau"], 0.2, 1.0)
    for i in range(len(pos)):
        sim.add_agent(tuple(pos[i]))
        sim.set_agent_velocity(i, tuple(vel[i]))
        sim.set_agent_pref_velocity(i, tuple(c["pref"][i]))
        sim.set_agent_radius(i, float(c["radius"][i]))
        sim.set_agent_max_speed(i, float(c["max_speed"][i]))
    sim.do_step()
    return np.array([sim.get_agent_velocity(i).to_tuple() for i in range(len(pos))]), sim


def _neighbours(c: dict) -> tuple[np.ndarray, ...]:
    """The k nearest within range, nearest first (as the neighbour sensor gives them)."""
    pos, vel, radius = c["pos"], c["vel"], c["radius"]
    d = pos[None, :, :] - pos[:, None, :]
    d2 = (d**2).sum(-1)
    np.fill_diagonal(d2, np.inf)
    order = np.argsort(d2, axis=1)[:, :min(c["k"], len(pos) - 1)]
    valid = np.take_along_axis(d2, order, 1) < c["range"] ** 2
    rel = np.take_along_axis(d, order[..., None], 1)
    return order, valid, rel, vel[order], radius[:, None] + radius[order]


@pytest.mark.parametrize("overlap", [False, True])
def test_the_half_planes_are_rvo2s(overlap: bool) -> None:
    for seed in range(40):
        c = _crowd(seed, overlap)
        _, sim = _rvo2(c, c["pos"], c["vel"])
        _, valid, rel, other, combined = _neighbours(c)
        point, direction = orca_lines(c["vel"], rel, other, combined, c["tau"], DT)
        for i in range(len(valid)):
            assert sim.get_agent_num_orca_lines(i) == valid[i].sum()
            for j in np.flatnonzero(valid[i]):
                (dx, dy), (px, py) = sim.get_agent_orca_line(i, int(j))
                np.testing.assert_allclose(direction[i, j], (dx, dy), rtol=0, atol=1e-6)
                np.testing.assert_allclose(point[i, j], (px, py), rtol=0, atol=1e-6)


def test_the_velocities_are_rvo2s() -> None:
    solvable, infeasible = [], []
    for seed in range(120):
        c = _crowd(seed, overlap=False)
        reference, _ = _rvo2(c, c["pos"], c["vel"])
        up = [np.nextafter(a.astype(np.float32), np.float32(np.inf)).astype(np.float64)
              for a in (c["pos"], c["vel"])]
        noise = np.abs(_rvo2(c, *up)[0] - reference).max(axis=1)
        _, valid, rel, other, combined = _neighbours(c)
        mine = orca_velocity(c["vel"], c["pref"], rel, other, valid, combined, c["tau"],
                             c["max_speed"], DT)
        point, direction = orca_lines(c["vel"], rel, other, combined, c["tau"], DT)
        ok = feasible(point, direction, valid, c["max_speed"], c["pref"])
        error = np.abs(mine - reference).max(axis=1)
        solvable += list(zip(error[ok], noise[ok], strict=True))
        infeasible += error[~ok].tolist()
    assert len(solvable) > 1000 and len(infeasible) > 50
    assert all(e <= 1e-6 + n for e, n in solvable), max(e - n for e, n in solvable)
    assert sum(e <= 1e-6 for e, _ in solvable) >= 0.999 * len(solvable)
    assert sum(e <= 1e-6 for e in infeasible) >= 0.9 * len(infeasible)
    assert max(infeasible) <= 1e-3


def test_without_neighbours_the_velocity_is_the_preferred_one_capped() -> None:
    pref = np.array([[3.0, 4.0], [0.3, 0.0]])
    out = orca_velocity(np.zeros((2, 2)), pref, np.zeros((2, 0, 2)), np.zeros((2, 0, 2)),
                        np.zeros((2, 0), dtype=bool), np.zeros((2, 0)), 2.0,
                        np.array([1.0, 1.0]), DT)
    np.testing.assert_allclose(out, [[0.6, 0.8], [0.3, 0.0]])


def test_two_robots_head_on_each_take_half_the_avoidance() -> None:
    """Closed form: two discs 2 m apart closing at 2 m/s, horizon 2 s: the velocity obstacle
    of the relative velocity; each robot's new velocity is mirrored by the other's."""
    pos = np.array([[0.0, 0.0], [2.0, 0.0]])
    vel = np.array([[1.0, 0.0], [-1.0, 0.0]])
    rel = (pos[::-1] - pos)[:, None, :]
    out = orca_velocity(vel, vel, rel, vel[::-1][:, None, :], np.ones((2, 1), dtype=bool),
                        np.full((2, 1), 0.5), 2.0, np.array([2.0, 2.0]), DT)
    np.testing.assert_allclose(out[0], -out[1], atol=1e-12)
    # the new relative velocity lies on the velocity obstacle's leg: it grazes at R
    rv = out[0] - out[1]
    t = np.clip(-(rel[0, 0] @ -rv) / (rv @ rv), 0, None)
    closest = np.hypot(*(rel[0, 0] + (-rv) * t))
    assert closest == pytest.approx(0.5, abs=1e-9)

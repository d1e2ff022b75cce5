"""Contact pairs and their begin/end events, from the engine's arbiter lists."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.robots import RobotSpec
from robotarena.world import WALL, Arena
from robotarena.world.contacts import (
    KEY_OFFSET,
    KEY_STRIDE,
    ContactTracker,
    PairTable,
    group_pairs,
    pair_key,
)

N_ROBOTS = 12
WALL_ID = 7_000_000


def _tracker(n: int = N_ROBOTS) -> ContactTracker:
    """Robots with body ids 1000 + 64 i (codes i) and one wall body (code -1)."""
    ids = np.array([1000 + 64 * i for i in range(n)] + [WALL_ID], dtype=np.uint64)
    codes = np.array(list(range(n)) + [WALL], dtype=np.int64)
    order = np.argsort(ids)
    return ContactTracker(ids[order], codes[order])


def _rid(i: int) -> int:
    return 1000 + 64 * i


def _reference(pairs: list[tuple[int, int]], n: int = N_ROBOTS) -> set[int]:
    """Key set of (id, id) arbiters, computed the slow, obvious way."""
    code = {_rid(i): i for i in range(n)} | {WALL_ID: WALL}
    keys = set()
    for p, q in pairs:
        a, b = max(code[p], code[q]), min(code[p], code[q])
        keys.add(a * KEY_STRIDE + (b + KEY_OFFSET))
    return keys


def _raw(pairs: list[tuple[int, int]]) -> tuple[bytes, bytes, np.ndarray]:
    ids = np.array(pairs, dtype=np.uint64).reshape(-1, 2)
    canon = np.sort(ids, axis=1)
    impulses = np.arange(2 * len(pairs), dtype=np.float64).reshape(-1, 2) * 0.25 + 0.5
    return canon.tobytes(), impulses.tobytes(), impulses


def _decode(keys: set[int]) -> list[tuple[int, int]]:
    return sorted((k // KEY_STRIDE, k % KEY_STRIDE - KEY_OFFSET) for k in keys)


def test_tracker_matches_a_brute_force_diff_under_random_edits() -> None:
    rng = np.random.default_rng(7)
    pool = [(_rid(i), _rid(j)) for i in range(N_ROBOTS) for j in range(i)]
    pool += [(_rid(i), WALL_ID) for i in range(N_ROBOTS)] * 2  # a corner: two arbiters, one pair
    tracker = _tracker()
    current: list[tuple[int, int]] = []
    old_keys: set[int] = set()
    for update in range(400):
        kind = rng.integers(10)
        if kind == 0:  # a rehash: everything in a new order
            current = [current[i] for i in rng.permutation(len(current))]
        elif kind == 1:  # the engine swapped the bodies of some arbiters
            current = [(q, p) if rng.random() < 0.3 else (p, q) for p, q in current]
        else:
            for _ in range(int(rng.integers(0, 3))):
                if current:
                    current.pop(int(rng.integers(len(current))))
            for _ in range(int(rng.integers(0, 4))):
                current.insert(int(rng.integers(len(current) + 1)),
                               pool[int(rng.integers(len(pool)))])
        raw, raw_imp, impulses = _raw(current)
        events = tracker.update(raw, raw_imp)
        keys = _reference(current)
        began, ended = keys - old_keys, old_keys - keys
        got_begin = list(zip(events.begin_a.tolist(), events.begin_b.tolist(), strict=True))
        got_end = list(zip(events.end_a.tolist(), events.end_b.tolist(), strict=True))
        assert got_begin == _decode(began), update
        assert got_end == _decode(ended), update
        # a begun pair's impulse: |sum of its arbiters' impulse vectors|
        table = tracker.table_for(raw)
        for a, b, j in zip(events.begin_a, events.begin_b, events.begin_impulse, strict=True):
            rows = table.key == pair_key(a, b)
            assert j == pytest.approx(float(np.hypot(*impulses[rows].sum(axis=0))))
        assert sorted(set(table.key.tolist())) == sorted(keys)
        old_keys = keys


def test_tracker_matches_a_brute_force_diff_with_thousands_of_arbiters() -> None:
    # ~2000 arbiters and up to 80 edits an update: both sides of the line-up's limit
    # (2000 // EDITS_PER_MISMATCH mismatches), so the edit path and the remap both run
    n = 120
    rng = np.random.default_rng(11)
    pool = [(_rid(i), _rid(j)) for i in range(n) for j in range(i)]
    pool += [(_rid(i), WALL_ID) for i in range(n)]
    current = [pool[int(k)] for k in rng.choice(len(pool), 2000, replace=False)]
    tracker = _tracker(n)
    old_keys: set[int] = set()
    for update in range(60):
        if update:
            for _ in range(int(rng.integers(0, 41))):
                current.pop(int(rng.integers(len(current))))
            for _ in range(int(rng.integers(0, 41))):
                current.insert(int(rng.integers(len(current) + 1)),
                               pool[int(rng.integers(len(pool)))])
        events = tracker.update(*_raw(current)[:2])
        keys = _reference(current, n)
        got_begin = list(zip(events.begin_a.tolist(), events.begin_b.tolist(), strict=True))
        got_end = list(zip(events.end_a.tolist(), events.end_b.tolist(), strict=True))
        assert got_begin == _decode(keys - old_keys), update
        assert got_end == _decode(old_keys - keys), update
        assert sorted(set(tracker.table.key.tolist())) == sorted(keys)
        old_keys = keys


def test_unchanged_and_swapped_arbiters_report_nothing() -> None:
    tracker = _tracker()
    pairs = [(_rid(1), _rid(0)), (_rid(2), WALL_ID), (_rid(3), _rid(2))]
    first = tracker.update(*_raw(pairs)[:2])
    assert sorted(first.begin_a.tolist()) == [1, 2, 3]
    assert tracker.update(*_raw(pairs)[:2]).empty
    swapped = [(q, p) for p, q in reversed(pairs)]
    assert tracker.update(*_raw(swapped)[:2]).empty
    assert tracker.update(b"", b"").end_a.tolist() == [1, 2, 3]


def test_group_pairs_merges_arbiters_of_one_pair() -> None:
    table = PairTable(np.array([2, 0, 2]), np.array([-1, -1, -1]),
                      pair_key(np.array([2, 0, 2]), np.array([-1, -1, -1])))
    impulses = np.array([[3.0, 0.0], [1.0, 1.0], [0.0, 4.0]])
    a, b, key, impulse = group_pairs(table, impulses)
    assert a.tolist() == [0, 2] and b.tolist() == [-1, -1]
    assert impulse.tolist() == pytest.approx([np.sqrt(2.0), 5.0])
    assert key.tolist() == sorted(key.tolist())


def test_a_robot_in_a_corner_touches_the_wall_once() -> None:
    spec = RobotSpec(1.0, 0.15, 0.8, 0.8, name="r")
    arena = Arena((2.0, 2.0), [], [spec], [[1.7, 1.7, np.pi / 4]])
    began = []
    for _ in range(1500):
        arena.step(1e-3, np.array([3.0]), np.array([0.0]))
        events = arena.contact_changes()
        began += list(zip(events.begin_a.tolist(), events.begin_b.tolist(), strict=True))
    contacts = arena.contacts
    assert contacts.a.tolist() == [0] and contacts.b.tolist() == [WALL]  # two segments, one pair
    assert contacts.key.tolist() == pair_key(contacts.a, contacts.b).tolist()
    assert began == [(0, WALL)]
    assert float(arena.x[0]) == pytest.approx(2.0 - 0.15, abs=2e-3)
    assert float(arena.y[0]) == pytest.approx(2.0 - 0.15, abs=2e-3)


def test_contact_changes_of_two_robots_meeting_and_parting() -> None:
    specs = [RobotSpec(1.0, 0.15, 0.8, 0.8, grip=0.0, name=n) for n in ("a", "b")]
    arena = Arena((10.0, 10.0), [], specs, [[4.0, 5.0, 0.0], [4.5, 5.0, np.pi]])
    log = []
    for k in range(3000):
        force = np.array([2.0, 2.0]) if k < 300 else np.array([-2.0, -2.0])
        arena.step(1e-3, force, np.zeros(2))
        events = arena.contact_changes()
        if not events.empty:
            log.append((k, events.begin_a.tolist(), events.begin_b.tolist(),
                        events.end_a.tolist(), events.end_b.tolist()))
    assert len(log) == 2
    (k_begin, ba, bb, ea, eb), (k_end, ba2, bb2, ea2, eb2) = log
    assert (ba, bb, ea, eb) == ([1], [0], [], [])
    assert (ba2, bb2, ea2, eb2) == ([], [], [1], [0])
    assert 0 < k_begin < k_end


def test_pair_keys_stay_unique_with_thousands_of_obstacles_and_robots() -> None:
    a = np.repeat(np.arange(3000, dtype=np.int64), 3)
    b = np.tile(np.array([-5001, -1, 2999], dtype=np.int64), 3000)
    keys = pair_key(a, b)
    assert np.unique(keys).size == keys.size
    assert np.all(np.diff(keys) > 0)  # sorted by robot, then partner


def test_few_arbiters_are_ordered_in_python_to_the_bytes_of_the_array_path(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Arena.read_arbiters orders a few arbiters' body ids (low, high) in plain Python: the
    same bytes as numpy's minimum/maximum on every step of a pile-up, swapped pairs and
    walls included."""
    from robotarena.scenarios import load_scenario
    from robotarena.scenarios.run.simulation import Simulation
    from robotarena.world import arena as arena_module

    sim = Simulation(load_scenario("pileup", ["duration=3"]), "engine")
    arena = sim.world
    swapped = 0
    while sim.steps < 3000 and swapped < 100:  # the engine swaps bodies after ~2.2 s
        sim.step()
        monkeypatch.setattr(arena_module, "_FEW_ARBITER_BYTES", 1 << 30)  # Python for all
        arena.read_arbiters()
        few = (arena._raw_pairs, arena._raw_impulses)
        monkeypatch.setattr(arena_module, "_FEW_ARBITER_BYTES", -1)  # numpy for all
        arena.read_arbiters()
        assert few == (arena._raw_pairs, arena._raw_impulses)
        raw = np.frombuffer(arena._arb_buf.int_buf(), dtype=np.uintp).reshape(-1, 2)
        swapped += int(np.count_nonzero(raw[:, 0] > raw[:, 1]))
    assert swapped >= 100  # the ordering was exercised

"""Disk overlaps found without comparing every pair: the same pairs as brute force when there
are few (small crowds test every pair, larger ones use a k-d tree: they agree), the first
ones quickly when there are very many."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.scenarios.checking import geometry
from robotarena.scenarios.checking.geometry import TOUCH_TOLERANCE, overlapping_pairs
from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import load_scenario


def _brute(x: np.ndarray, y: np.ndarray, r: np.ndarray) -> list[tuple[int, int]]:
    return [(i, j) for i in range(len(x)) for j in range(i + 1, len(x))
            if np.hypot(x[i] - x[j], y[i] - y[j]) - (r[i] + r[j]) < -TOUCH_TOLERANCE]


@pytest.mark.parametrize("small", [False, True])
def test_pairs_are_those_of_brute_force(small: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    # small=True forces the k-d tree path, in chunks of 7 disks, on these small sets
    if small:
        monkeypatch.setattr(geometry, "SMALL_CROWD", 1)
        monkeypatch.setattr(geometry, "_CHUNK", 7)
    rng = np.random.default_rng(7)
    for trial in range(60):
        n = int(rng.integers(2, 90))
        side = rng.uniform(0.3, 8.0)
        x, y = rng.uniform(0, side, n), rng.uniform(0, side, n)
        r = [np.full(n, 0.15), rng.choice([0.05, 0.5, 1.0], n), rng.uniform(0.01, 0.6, n)][
            trial % 3]
        expected = _brute(x, y, r)
        pairs, found, complete = overlapping_pairs(x, y, r, 25)
        got = [(i, j) for i, j, _ in pairs]
        if complete:
            assert (got, found) == (expected[:25], len(expected))
        else:  # stopped early: 25 true pairs, and at least as many exist as were found
            assert len(got) == 25 and set(got) <= set(expected) and len(expected) >= found


def test_a_packed_group_reports_its_first_pairs_and_stops() -> None:
    n = 10_000
    side = np.arange(100) * 0.016  # 10,000 disks of radius 0.15 m within 1.6 m
    x, y = np.tile(side, 100), np.repeat(side, 100)
    pairs, found, complete = overlapping_pairs(x, y, np.full(n, 0.15), 25)
    assert not complete and len(pairs) == 25 and found >= 25
    assert all(i < j for i, j, _ in pairs)


def test_validate_lists_25_overlapping_pairs_then_says_it_stopped() -> None:
    data = {"name": "packed", "arena": {"size": [4.0, 4.0]}, "robots": [
        {"group": "g", "count": 10_000, "layout": {"type": "grid",
                                                   "region": [[1.2, 1.2], [2.8, 2.8]]}}]}
    with pytest.raises(ScenarioError) as info:
        load_scenario(data)
    lines = str(info.value).splitlines()
    assert len(lines) == 26 and all("overlap at the start" in line for line in lines[:25])
    assert lines[25].startswith("<scenario>: ...: and at least ")
    assert lines[25].endswith("more overlapping robots (the check stops once 25 overlapping "
                              "pairs are found)")


def test_an_overlap_hidden_behind_many_near_neighbours_is_found(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # two 1 m disks 1.9 m apart, each with 60 tiny disks on a half ring behind it, nearer to
    # it than the other big disk: each big disk's 26 nearest neighbours are tiny ones it
    # does not touch, so only the search past them finds the pair
    monkeypatch.setattr(geometry, "SMALL_CROWD", 1)
    back = np.linspace(np.pi / 2, 3 * np.pi / 2, 60)
    x = np.concatenate([[5.0, 6.9], 5.0 + 1.05 * np.cos(back), 6.9 - 1.05 * np.cos(back)])
    y = np.concatenate([[5.0, 5.0], 5.0 + 1.05 * np.sin(back), 5.0 + 1.05 * np.sin(back)])
    r = np.concatenate([[1.0, 1.0], np.full(120, 0.01)])
    assert _brute(x, y, r) == [(0, 1)]
    pairs, found, complete = overlapping_pairs(x, y, r, 25)
    assert [(i, j) for i, j, _ in pairs] == [(0, 1)] and (found, complete) == (1, True)


def crowd(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` disks of radius 0.1-0.3 m packed into a square so that many overlap."""
    rng = np.random.default_rng(seed)
    side = 0.4 * np.sqrt(n)
    return rng.uniform(0, side, n), rng.uniform(0, side, n), rng.uniform(0.1, 0.3, n)


@pytest.mark.parametrize("n", [2, 3, 17, 64])
def test_small_crowds_test_every_pair_with_the_k_d_trees_answer(
        n: int, monkeypatch: pytest.MonkeyPatch) -> None:
    found = 0
    for seed in range(8):
        x, y, r = crowd(n, seed)
        every_pair = overlapping_pairs(x, y, r, 10**9)
        monkeypatch.setattr(geometry, "SMALL_CROWD", 1)  # the k-d tree path
        tree = overlapping_pairs(x, y, r, 10**9)
        monkeypatch.undo()
        assert every_pair == tree and every_pair[2]
        found += every_pair[1]
    assert found, "the crowds are dense enough to overlap"


def test_overlap_is_deeper_than_touching() -> None:
    x, y, r = np.array([0.0, 0.2, 1.0]), np.zeros(3), np.array([0.1, 0.1, 0.1])
    assert overlapping_pairs(x, y, r, 25) == ([], 0, True)  # touching at 0.2 m is not overlapping
    x[1] = 0.19
    assert overlapping_pairs(x, y, r, 25) == ([(0, 1, pytest.approx(0.19))], 1, True)

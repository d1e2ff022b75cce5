"""Disk geometry of the scenario checks: the overlap test of small and large crowds agree."""

from __future__ import annotations

import numpy as np
import pytest

import robotarena.scenarios.geometry as geometry
from robotarena.scenarios.geometry import overlapping_pairs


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
        every_pair = overlapping_pairs(x, y, r)
        monkeypatch.setattr(geometry, "SMALL_CROWD", 1)  # the k-d tree path
        tree = overlapping_pairs(x, y, r)
        monkeypatch.undo()
        assert every_pair == tree
        found += len(every_pair)
    assert found, "the crowds are dense enough to overlap"


def test_overlap_is_deeper_than_touching() -> None:
    x, y, r = np.array([0.0, 0.2, 1.0]), np.zeros(3), np.array([0.1, 0.1, 0.1])
    assert overlapping_pairs(x, y, r) == []  # touching at 0.2 m is not overlapping
    x[1] = 0.19
    assert overlapping_pairs(x, y, r) == [(0, 1, pytest.approx(0.19))]

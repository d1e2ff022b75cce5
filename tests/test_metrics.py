"""Run metrics tallied a chunk of steps at a time equal those updated after every step."""

from __future__ import annotations

import numpy as np
import pytest

import robotarena.scenarios.run.metrics as metrics_module
from robotarena.scenarios.run.metrics import Metrics, MetricsTally


def fresh(n: int) -> Metrics:
    return Metrics(np.zeros(n), np.zeros(n), 0, np.zeros(n), np.zeros(n, dtype=np.int64),
                   np.full(n, np.nan))


def step_by_step(metrics: Metrics, states: list[tuple[np.ndarray, ...]],
                 start: tuple[np.ndarray, np.ndarray]) -> None:
    """The reference: every step's updates, one after the other."""
    px, py = start
    for x, y, tx, ty, v in states:
        metrics.path_length += np.hypot(x - px, y - py)
        px, py = x, y
        ex, ey = x - tx, y - ty
        metrics.tracking_sq += ex * ex + ey * ey
        metrics.tracking_steps += 1
        metrics.max_speed = np.maximum(metrics.max_speed, np.abs(v))


@pytest.mark.parametrize("n", [1, 3, 40, 100])  # buffered, then step by step
def test_chunked_tally_is_bitwise_the_step_by_step_sums(n: int,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(metrics_module, "CHUNK_STEPS", 7)
    rng = np.random.default_rng(n)
    start = (rng.uniform(0, 5, n), rng.uniform(0, 5, n))
    states, (x, y) = [], start
    for _ in range(100):
        x, y = x + rng.normal(0, 0.01, n), y + rng.normal(0, 0.01, n)
        states.append((x, y, x + rng.normal(0, 0.1, n), y + rng.normal(0, 0.1, n),
                       rng.normal(0, 1, n)))
    reference = fresh(n)
    step_by_step(reference, states, start)
    tally = MetricsTally(fresh(n), *start)
    for k, state in enumerate(states):
        tally.add(*[a.copy() for a in state])
        if k in (3, 50):  # reading between chunks brings the tally up to date
            partial = fresh(n)
            step_by_step(partial, states[:k + 1], start)
            assert np.array_equal(tally.metrics.path_length, partial.path_length)
    got = tally.metrics
    for name in ("path_length", "tracking_sq", "max_speed"):
        assert np.array_equal(getattr(got, name), getattr(reference, name)), name
    assert got.tracking_steps == reference.tracking_steps == 100


def test_a_state_the_caller_reuses_is_copied() -> None:
    x, y = np.zeros(2), np.zeros(2)
    tally = MetricsTally(fresh(2), x, y)
    x += 3.0  # the start, then one step of 3 m and another of 4 m
    tally.add(x, y, x, y, x)
    y += 4.0
    tally.add(x, y, x, y, x)
    assert tally.metrics.path_length.tolist() == [7.0, 7.0]
    assert tally.metrics.max_speed.tolist() == [3.0, 3.0]


def test_a_non_finite_speed_stays_in_the_peak() -> None:
    tally = MetricsTally(fresh(1), np.zeros(1), np.zeros(1))
    for v in (1.0, np.nan, 2.0):
        tally.add(np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1), np.array([v]))
    assert np.isnan(tally.metrics.max_speed[0])

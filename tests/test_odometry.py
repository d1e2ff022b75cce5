"""Dead reckoning: the exact integral of the measured speeds without noise, and a random walk
whose spread grows as documented with it."""

from __future__ import annotations

import numpy as np
import pytest

from robotarena.control.odometry import DeadReckoning


def test_without_noise_it_integrates_constant_speeds_exactly() -> None:
    """Constant v and w: the pose follows the circle (and the line for w = 0) in closed form,
    however many updates it takes."""
    start = np.array([[1.0, 2.0, 0.3], [0.0, 0.0, -1.0], [5.0, 5.0, 2.0]])
    v, w = np.array([0.8, 1.5, 0.4]), np.array([0.7, 0.0, -2.5])
    for updates in (1, 7, 1000):
        odometry = DeadReckoning(start)
        for _ in range(updates):
            pose = odometry.update(v, w, 4.0 / updates)
        th = start[:, 2] + w * 4.0
        turning = w != 0
        x = np.where(turning, start[:, 0] + v / np.where(turning, w, 1) * (
            np.sin(th) - np.sin(start[:, 2])), start[:, 0] + v * 4.0 * np.cos(th))
        y = np.where(turning, start[:, 1] - v / np.where(turning, w, 1) * (
            np.cos(th) - np.cos(start[:, 2])), start[:, 1] + v * 4.0 * np.sin(th))
        assert np.abs(pose - np.column_stack([x, y, th])).max() < 1e-12


def test_noise_per_sqrt_second_spreads_as_sqrt_of_time_whatever_the_rate() -> None:
    """Standing still, with 0.02 m/sqrt(s) and 0.01 rad/sqrt(s): after 4 s the x and heading
    errors have std 0.04 m and 0.02 rad at 10 and at 100 updates per second."""
    n = 4000
    for rate in (10, 100):
        odometry = DeadReckoning(np.zeros((n, 3)), 0.02, 0.01, "sqrt_s",
                                 np.random.default_rng(rate))
        for _ in range(4 * rate):
            pose = odometry.update(0.0, 0.0, 1.0 / rate)
        assert pose[:, 0].std() == pytest.approx(0.04, rel=0.06)
        assert pose[:, 2].std() == pytest.approx(0.02, rel=0.06)


def test_noise_per_step_spreads_as_sqrt_of_updates() -> None:
    n = 4000
    odometry = DeadReckoning(np.zeros((n, 3)), 0.0, 0.003, "step", np.random.default_rng(0))
    for _ in range(100):
        pose = odometry.update(np.ones(n), 0.0, 0.5)
    assert pose[:, 2].std() == pytest.approx(0.03, rel=0.06)  # 0.003 * sqrt(100)
    assert pose[:, 0].mean() == pytest.approx(50.0, rel=1e-3)  # 1 m/s for 50 s


def test_deterministic_with_a_seed() -> None:
    def run(seed: int) -> np.ndarray:
        odometry = DeadReckoning(np.zeros((5, 3)), 0.1, 0.1, rng=np.random.default_rng(seed))
        for _ in range(50):
            pose = odometry.update(1.0, 0.5, 0.01)
        return pose

    assert np.array_equal(run(1), run(1)) and not np.array_equal(run(1), run(2))


@pytest.mark.parametrize("kwargs, message", [
    ({"linear_std": -0.1}, "linear_std must be finite and >= 0"),
    ({"angular_std": np.nan}, "angular_std must be finite and >= 0"),
    ({"per": "minute"}, "per must be one of sqrt_s, step"),
    ({"linear_std": 0.1}, "needs rng"),
])
def test_bad_configuration_is_refused(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        DeadReckoning(np.zeros((2, 3)), **kwargs)  # type: ignore[arg-type]

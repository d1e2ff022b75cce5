"""What a lidar reports: exact misses, Gaussian noise on hits from a seeded generator, the
blind zone below min_range, and its configuration checked."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotarena.world.lidar.sensor import Lidar
from robotarena.world.obstacles import Box, Circle

SIZE = (10.0, 10.0)
RADIUS = np.array([0.1, 0.1])


def walled_in() -> tuple[Lidar, np.ndarray, np.ndarray, np.ndarray]:
    """Robot 0 at the centre of a box-shaped room of 2 m half-width; robot 1 far off."""
    x, y, theta = np.array([5.0, 9.0]), np.array([5.0, 9.0]), np.array([0.3, 0.0])
    room = [Box((5.0, 7.5), (6.0, 1.0)), Box((5.0, 2.5), (6.0, 1.0)),
            Box((2.5, 5.0), (1.0, 6.0)), Box((7.5, 5.0), (1.0, 6.0))]
    lidar = Lidar(SIZE, room, [0, 1], 2000, max_range=[3.5, 0.5], noise_std=[0.05, 0.05])
    return lidar, x, y, theta


def test_noise_is_gaussian_with_the_std_given_and_misses_stay_exact() -> None:
    lidar, x, y, theta = walled_in()
    exact = lidar.distances(x, y, theta, RADIUS)
    reading = lidar.scan(x, y, theta, RADIUS, np.random.default_rng(7))
    error = reading[0] - exact[0]
    assert (exact[0] < 3.0).all() and (exact[1] == 0.5).all()  # robot 1 sees nothing
    assert abs(error.mean()) < 0.005 and abs(error.std() - 0.05) < 0.004
    assert (reading[1] == 0.5).all()  # a miss reads max_range exactly, noise or not


def test_scans_are_deterministic_with_a_seed() -> None:
    lidar, x, y, theta = walled_in()
    first = lidar.scan(x, y, theta, RADIUS, np.random.default_rng(3))
    again = lidar.scan(x, y, theta, RADIUS, np.random.default_rng(3))
    other = lidar.scan(x, y, theta, RADIUS, np.random.default_rng(4))
    assert np.array_equal(first, again) and not np.array_equal(first, other)


def test_readings_below_min_range_read_min_range() -> None:
    """An obstacle 0.2 m ahead of a lidar with min_range 0.5 m reads 0.5; beyond it, exact."""
    obstacles = [Circle((5.5, 5.0), 0.3)]
    lidar = Lidar(SIZE, obstacles, [0], 3, 0.2, max_range=4.0, min_range=0.5)
    x, y, theta = np.array([5.0]), np.array([5.0]), np.array([0.0])
    assert lidar.distances(x, y, theta, RADIUS[:1])[0, 1] == pytest.approx(0.2, abs=1e-12)
    assert (lidar.scan(x, y, theta, RADIUS[:1], np.random.default_rng(0)) == 0.5).all()
    far = Lidar(SIZE, obstacles, [0], 1, max_range=4.0, min_range=0.1)
    assert far.scan(x - 1.0, y, theta, RADIUS[:1], np.random.default_rng(0))[0, 0] == \
        pytest.approx(1.2, abs=1e-12)


@pytest.mark.parametrize("field, kwargs, message", [
    ("rays", {"rays": 0}, "rays must be an integer >= 1"),
    ("fov", {"fov": 0.0 - 1e-3}, "fov must be in"),
    ("fov", {"fov": 2 * math.pi + 0.01}, "fov must be in"),
    ("max_range", {"max_range": 0.5, "min_range": 0.5}, "max_range must be > min_range"),
    ("min_range", {"min_range": -0.1}, "min_range must be >= 0"),
    ("noise_std", {"noise_std": -1.0}, "noise_std must be >= 0"),
    ("max_range", {"max_range": math.inf}, "max_range must be finite"),
])
def test_bad_configuration_is_refused(field: str, kwargs: dict[str, float],
                                      message: str) -> None:
    args: dict[str, float] = {"rays": 8, **kwargs}
    with pytest.raises(ValueError, match=message):
        Lidar(SIZE, [], [0], **args)  # type: ignore[arg-type]

"""A group of robots in one time-series panel: its median, its 10-90 % band, its outliers.

Used by :mod:`robotarena.scenarios.report.plots` beyond
:data:`~robotarena.scenarios.report.styles.PER_ROBOT_MAX` robots, where a line per robot
would fill the panel: at each recorded tick the group's median and the band between its
10th and 90th percentiles (robots without a value there left out), and the
:data:`WORST_NAMED` robots whose curves lie farthest from the median (root mean square
of the distance over the run) drawn and named.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from robotarena.scenarios.report.styles import Group

LOW, HIGH = 10.0, 90.0  # percent: the band
WORST_NAMED = 2
WORST_STYLES = (("#000000", "--"), ("#000000", ":"))
BAND_ALPHA = 0.28


@dataclass(frozen=True)
class Spread:
    """A group's spread over time: ``median``, ``low`` and ``high`` percentiles, (T,) each,
    NaN where no robot has a value; ``worst`` robot indices, farthest from the median first."""

    median: np.ndarray
    low: np.ndarray
    high: np.ndarray
    worst: tuple[int, ...]


def quantiles(data: np.ndarray, percents: Sequence[float]) -> list[np.ndarray]:
    """Each row's percentiles of ``data`` (T, K), NaN left out (numpy's linear method), as
    one (T,) array per percent; NaN for a row without values. Vectorised: numpy's
    ``nanpercentile`` loops over rows in Python.

    >>> [q.tolist() for q in quantiles(np.array([[1.0, np.nan, 3.0], [np.nan] * 3]), [50])]
    [[2.0, nan]]
    """
    ordered = np.sort(data, axis=1)  # NaN sorts last
    count = np.isfinite(ordered).sum(axis=1)
    found = []
    for percent in percents:
        position = np.maximum(count - 1, 0) * (percent / 100.0)
        low = np.floor(position).astype(np.int64)
        high = np.minimum(low + 1, np.maximum(count - 1, 0))
        a = np.take_along_axis(ordered, low[:, None], axis=1)[:, 0]
        b = np.take_along_axis(ordered, high[:, None], axis=1)[:, 0]
        value = a + (b - a) * (position - low)
        found.append(np.where(count > 0, value, np.nan))
    return found


def spread(values: np.ndarray, robots: Sequence[int], named: int = WORST_NAMED) -> Spread:
    """The spread of ``values`` (T, N) over the columns ``robots``.

    >>> s = spread(np.array([[0.0, 1.0, 2.0, 9.0]] * 3), [0, 1, 2, 3], named=1)
    >>> s.median.tolist(), s.worst
    ([1.5, 1.5, 1.5], (3,))
    """
    data = values[:, list(robots)]
    low, median, high = quantiles(data, [LOW, 50.0, HIGH])
    with warnings.catch_warnings():  # a robot never recorded gives NaN, as wanted
        warnings.simplefilter("ignore", RuntimeWarning)
        distance = np.sqrt(np.nanmean((data - median[:, None]) ** 2, axis=0))
    order = [int(k) for k in np.argsort(-np.nan_to_num(distance, nan=-1.0), kind="stable")
             if math.isfinite(distance[k]) and distance[k] > 0]  # fmt: skip
    return Spread(median, low, high, tuple(robots[k] for k in order[:named]))


def draw_group(ax: Axes, t: np.ndarray, values: np.ndarray, group: Group,
               names: Sequence[str], step: int) -> list[Line2D | Patch]:  # fmt: skip
    """Draw ``group``'s band, median and worst robots of ``values`` (T, N) against ``t`` (s),
    at every ``step``-th tick (the spread is taken over those ticks); returns the legend
    handles."""
    s = spread(values[::step], group.robots)
    ticks = t[::step]
    ax.fill_between(ticks, s.low, s.high, color=group.color, alpha=BAND_ALPHA, linewidth=0)
    ax.plot(ticks, s.median, color=group.color, linewidth=1.6)
    handles: list[Line2D | Patch] = [
        Line2D([], [], color=group.color, linewidth=1.6, label="median"),
        Patch(color=group.color, alpha=BAND_ALPHA, label=f"{LOW:g}-{HIGH:g} % of the group")]
    for j, (color, dash) in zip(s.worst, WORST_STYLES, strict=False):
        ax.plot(ticks, values[::step, j], color=color, linestyle=dash, linewidth=0.9)
        # Any: matplotlib types line styles as a Literal, a dash tuple is one too
        style: Any = dash
        handles.append(Line2D([], [], color=color, linestyle=style, linewidth=0.9,
                              label=f"{names[j]} (farthest from median)"))
    return handles

"""The versions recorded with a run's or a comparison's numbers (summary.json, compare.json)."""

from __future__ import annotations

import platform
from importlib.metadata import PackageNotFoundError, version


def versions(*dists: str) -> dict[str, str]:
    """Python's version and those of the distributions that decide a run's numbers
    (robotarena, pymunk, numpy, pyarrow), then of ``dists``; "unknown" for one not
    installed."""
    out = {"python": platform.python_version()}
    for dist in ("robotarena", "pymunk", "numpy", "pyarrow", *dists):
        try:
            out[dist] = version(dist)
        except PackageNotFoundError:
            out[dist] = "unknown"
    return out

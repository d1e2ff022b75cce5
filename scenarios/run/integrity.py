"""A run directory's files checked against each other before anything is drawn from them.

The digests (:mod:`~robotarena.scenarios.run.digests`) say that the files are the ones the
run wrote; these checks say that they describe one run, so a report never shows a robot
that was not in it nor a frame from times out of order:

- the robots of ``trajectory.parquet``, of ``scenario.yaml`` and of ``summary.json``'s
  ``robots`` are the same names (each once in the scenario);
- each robot's ``t`` is finite and strictly increasing down the file (s);
- ``x``, ``y`` and ``theta`` are finite (m, rad), except at the last tick of a run whose
  status is ``diverged`` (the state that made it stop);
- each event's kind is one of :data:`robotarena.world.record.data_dictionary.EVENT_KINDS` and its
  ``t`` finite (checked as ``events.csv`` is read, with the line).

Each problem is a :class:`~robotarena.scenarios.errors.UserError` naming the file.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.run.outdir import PARTIAL_RE

LISTED = 5
"""Robot names a mismatch lists (then how many more)."""


def _listed(names: Collection[str]) -> str:
    ordered = sorted(names)
    more = len(ordered) - LISTED
    return ", ".join(ordered[:LISTED]) + (f" and {more} more" if more > 0 else "")


def check_robot_sets(run_dir: Path, scenario: Sequence[str], recorded: Collection[str],
                     summary: Collection[str]) -> None:
    """The same robots in ``scenario.yaml`` (``scenario``, in order), the trajectory
    (``recorded``) and ``summary.json`` (``summary``); a UserError naming the file that
    differs and the robots."""
    twice = sorted({n for n in scenario if list(scenario).count(n) > 1})
    if twice:
        raise UserError(f"{run_dir / 'scenario.yaml'}: robots named twice: {_listed(twice)}")
    names = set(scenario)
    for label, found in (("trajectory.parquet", set(recorded)),
                         ("summary.json", set(summary))):
        extra, missing = found - names, names - found
        if extra or missing:
            said = "; ".join(
                part for part in (f"has {_listed(extra)}, not in scenario.yaml" if extra else "",
                                  f"lacks {_listed(missing)} of scenario.yaml" if missing else "")
                if part)
            raise UserError(f"{run_dir / label}: its robots are not the run's: {said}; the files "
                            "come from different runs or were changed")


def check_times(path: Path, t: NDArray[np.float64], robot: NDArray[np.int64],
                names: Sequence[str]) -> None:
    """Each robot's times ``t`` (rows of ``path``, robot index ``robot`` into ``names``)
    finite and strictly increasing in row order."""
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        row = int(bad[0])
        raise UserError(f"{path}: row {row} (robot {names[robot[row]]}) has t = "
                        f"{float(t[row])!r}, not a finite time")
    small = robot.astype(np.uint16) if len(names) <= 1 << 16 else robot
    order = np.argsort(small, kind="stable")  # 16-bit keys: numpy's radix sort, O(rows)
    ts, rs = t[order], robot[order]
    back = np.flatnonzero((rs[1:] == rs[:-1]) & (ts[1:] <= ts[:-1]))
    if back.size:
        row = int(order[back[0] + 1])
        before = float(ts[back[0]])
        raise UserError(f"{path}: row {row}: robot {names[robot[row]]}'s t = "
                        f"{float(t[row])!r} s does not come after its previous t = {before!r} "
                        "s; times must increase down the file")


def check_poses(path: Path, columns: dict[str, NDArray[np.float64]], t: NDArray[np.float64],
                robot: NDArray[np.int64], names: Sequence[str], diverged: bool) -> None:
    """``x``, ``y``, ``theta`` finite on every row of ``path``, except at the last tick of a
    diverged run."""
    last = float(t.max()) if t.size else 0.0
    for name, values in columns.items():
        bad = ~np.isfinite(values)
        if diverged:
            bad &= t != last
        rows = np.flatnonzero(bad)
        if rows.size:
            row = int(rows[0])
            raise UserError(f"{path}: row {row} (robot {names[robot[row]]}, t = "
                            f"{float(t[row])!r} s) has {name} = {float(values[row])!r}, not a "
                            "finite number; only a "
                            "diverged run's last tick may")


def read_bytes(path: Path) -> bytes:
    """The bytes of ``path``; a UserError naming it if it cannot be read."""
    try:
        return path.read_bytes()
    except OSError as exc:
        raise UserError(f"cannot read {path}: {exc.strerror or exc}") from None


def not_a_run(run_dir: Path, name: str) -> UserError:
    """The error for ``run_dir`` lacking the run file ``name``, with what it is instead."""
    hint = ""
    if (run_dir / "compare.json").is_file():
        hint = " (this is a compare output directory; `robotarena report` reads it)"
    if PARTIAL_RE.match(run_dir.name) is not None:
        hint = (f" ({run_dir.name} is the temporary folder of a run still going, or of one "
                "killed before it could finish: summary.json is written last, when the run "
                "ends; its trajectory.parquet, a folder of parts, reads with "
                "pyarrow.parquet.read_table)")
    return UserError(f"not a run directory: missing {name} in {run_dir}{hint}")


def check_run_files(run_dir: Path, names: Sequence[str]) -> None:
    """``run_dir`` a directory holding each of ``names`` as a file (and its trajectory not
    left as a folder of parts); else a UserError saying what it is instead."""
    if not run_dir.is_dir():
        raise UserError(f"not a run directory: {run_dir} does not exist or is not a directory")
    if PARTIAL_RE.match(run_dir.name) and not (run_dir / "summary.json").is_file():
        raise not_a_run(run_dir, "summary.json")
    if (run_dir / "trajectory.parquet").is_dir():
        raise UserError(f"{run_dir / 'trajectory.parquet'} is a folder of Parquet parts: the "
                        "run could not write its final file (see summary.json 'message'); "
                        "pyarrow.parquet.read_table reads the parts")
    for name in names:
        if not (run_dir / name).is_file():
            raise not_a_run(run_dir, name)


def check_summary(path: Path, summary: Mapping[str, object]) -> None:
    """``summary.json`` (at ``path``) with ``run`` and ``robots`` mappings."""
    for key in ("run", "robots"):
        value = summary.get(key)
        if not isinstance(value, dict):
            raise UserError(f"{path}: {key!r} is {value!r}, expected a mapping (as robotarena "
                            "run writes it)")

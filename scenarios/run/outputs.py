"""What a controller hands back, checked: its group, its failures and its outputs.

A user's controller returns :class:`~robotarena.control.contract.SpeedTargets` or
:class:`~robotarena.control.contract.Wrench`; :func:`checked` turns them into finite
float64 arrays of the group's shape or a :class:`ControllerError` naming the controller,
its robots and what was wrong (the wrong type or shape, NaN or inf, and booleans,
complex numbers or objects, whose float would be a guess).
"""

from __future__ import annotations

import traceback
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotarena.control.contract import SpeedTargets, Wrench
from robotarena.scenarios.run.completion import TaskError, bools
from robotarena.scenarios.run.observe import GroupView

FloatArray = NDArray[np.float64]

MAX_NAMED = 5
"""Robots named in a controller's error message before the rest are counted."""


class ControllerError(RuntimeError):
    """A controller failed during a run: it raised, or returned something unusable."""


def robots_text(names: Sequence[str]) -> str:
    """``robot 'a'`` / ``robots 'a', 'b' and 3 more``."""
    shown = ", ".join(repr(n) for n in names[:MAX_NAMED])
    more = len(names) - MAX_NAMED
    tail = f" and {more} more" if more > 0 else ""
    return f"robot{'s' if len(names) > 1 else ''} {shown}{tail}"


@dataclass
class ControllerGroup:
    """One controller and the robots it drives; ``trusted`` outputs are not checked."""

    label: str
    # Any: a user's controller, duck-typed (compute; reset and done when it has them)
    controller: Any
    view: GroupView
    trusted: bool = False

    def failure(self, what: str) -> ControllerError:
        """A ControllerError naming this controller and its robots."""
        return ControllerError(f"controller {self.label} ({robots_text(self.view.names)}) "
                               f"{what}")


def where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    if not frames:
        return ""
    last = frames[-1]
    return f" at {last.filename}:{last.lineno}"


def text(exc: BaseException) -> str:
    """``: text`` of an exception, or "" when it carries none (``SystemExit()``)."""
    return f": {exc}" if str(exc) else ""


REAL_KINDS = frozenset("fiu")
"""numpy dtype kinds a controller output may have: float, signed and unsigned int (not
bool, complex, object, strings or dates)."""


def column(group: ControllerGroup, name: str, value: object) -> FloatArray:
    """``value`` as a finite float64 array of the group's shape (N,); ControllerError else
    (also for booleans, complex numbers or objects: their float would be a guess)."""
    m = group.view.rows.shape[0]
    try:
        raw = np.asarray(value)
        if raw.dtype.kind not in REAL_KINDS:
            raise group.failure(f"returned {name} of dtype {raw.dtype} ({value!r:.60}); "
                                "expected real numbers (float or int), one per robot")
        arr = raw.astype(np.float64, copy=False)
    except (TypeError, ValueError, OverflowError):
        raise group.failure(f"returned {name} = {value!r:.80}, which is not numeric") from None
    if arr.shape != (m,):
        raise group.failure(f"returned {name} of shape {arr.shape}; expected ({m},), one "
                            "value per robot of the group") from None
    if not np.isfinite(arr).all():
        bad = np.flatnonzero(~np.isfinite(arr))
        names = [group.view.names[i] for i in bad]
        kind = "NaN" if np.isnan(arr[bad[0]]) else "inf"
        raise group.failure(f"returned {name} = {kind} for {robots_text(names)}")
    return arr


def done_of(group: ControllerGroup, out: object) -> NDArray[np.bool_] | None:
    """The ``done`` flags a controller returned (one bool per robot of the group), checked;
    None when it returned none."""
    done = getattr(out, "done", None)
    if done is None:
        return None
    try:
        return bools(done, group.view.rows.shape[0], "done")
    except TaskError as exc:
        raise group.failure(f"returned {str(exc).removeprefix('done returned ')} for done"
                            ) from None


def checked(group: ControllerGroup, out: object
            ) -> tuple[bool, FloatArray, FloatArray, FloatArray | None, FloatArray | None]:
    """``(is_wrench, a, b, target_x, target_y)`` from a controller's output, checked."""
    if isinstance(out, SpeedTargets):
        wrench, a, b = False, column(group, "v", out.v), column(group, "w", out.w)
    elif isinstance(out, Wrench):
        wrench = True
        a, b = column(group, "force", out.force), column(group, "torque", out.torque)
    else:
        raise group.failure(f"returned {type(out).__name__}; compute(obs) must return "
                            "SpeedTargets(v, w) or Wrench(force, torque)")
    if (out.target_x is None) != (out.target_y is None):
        raise group.failure("returned only one of target_x and target_y; give both or neither")
    if out.target_x is None:
        return wrench, a, b, None, None
    return (wrench, a, b, column(group, "target_x", out.target_x),
            column(group, "target_y", out.target_y))

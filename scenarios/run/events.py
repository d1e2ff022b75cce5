"""``events.csv`` read back, and contact events seen from either robot's side.

``events.csv`` has one row per event (columns and kinds:
:mod:`robotarena.world.record.data_dictionary`, ``docs/DATA.md``). A contact between two robots is
one physical event, so it is one row: ``robot`` is the robot later in the scenario's
order, ``other`` the earlier one. Counting rows therefore counts contacts, while every
robot's own view (``robot == name``, as in ``summary.json``'s per-robot ``collisions``)
comes from :func:`contact_sides`, which adds the mirrored row of each robot-robot contact.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Collection, Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from robotarena.scenarios.errors import UserError
from robotarena.world.record.data_dictionary import EVENT_KINDS
from robotarena.world.record.recorder import EVENT_COLUMNS

CONTACT_KINDS = frozenset({"contact_begin", "contact_end"})
OBSTACLE_RE = re.compile(r"obstacle\[\d+\]")


@dataclass(frozen=True)
class Event:
    """One row of ``events.csv``: time (s), kind, robot, other party, impulse (N s).

    ``mirrored`` is True for a row made by :func:`contact_sides` (not in the file).
    """

    t: float
    kind: str
    robot: str
    other: str
    impulse: float
    mirrored: bool = False


def _known_party(name: str, robots: Collection[str]) -> bool:
    return name in robots or name in ("", "wall") or OBSTACLE_RE.fullmatch(name) is not None


def load_events(path: Path, robots: Collection[str] | None = None) -> list[Event]:
    """The rows of ``events.csv`` at ``path`` in time order.

    A UserError names the file (and line) when it is not UTF-8 text, its last line is cut
    (a file ends with a line end), a row does not read, its ``t`` is not finite, its kind is
    not one of :data:`~robotarena.world.record.data_dictionary.EVENT_KINDS`, or, given the run's
    ``robots``, an event names a robot (or partner) that is none of them, ``wall`` or
    ``obstacle[i]``.
    """
    events: list[Event] = []
    try:
        data = path.read_bytes()
        text = data.decode("utf-8")
    except OSError as exc:
        raise UserError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise UserError(f"{path}:{line}: not UTF-8 text (byte {exc.start}); robotarena writes "
                        "events.csv as UTF-8, so the file was changed or is not one") from None
    if text and not text.endswith("\n"):
        line = text.count("\n") + 1
        raise UserError(f"{path}:{line}: the last line is cut (no line end): the file is "
                        "incomplete")
    reader = csv.DictReader(io.StringIO(text, newline=""))
    missing = {"t", "kind", "robot"} - set(reader.fieldnames or ())
    if missing:
        raise UserError(f"{path}: header lacks {', '.join(sorted(missing))}; "
                        f"expected {','.join(EVENT_COLUMNS)}")  # fmt: skip
    for line, row in enumerate(reader, start=2):
        try:
            impulse = float(row.get("impulse") or 0.0)
            event = Event(float(row["t"]), row["kind"], row["robot"] or "",
                          row.get("other") or "", impulse)  # fmt: skip
        except (TypeError, ValueError):
            raise UserError(f"{path}:{line}: cannot read the event {row!r}") from None
        if not math.isfinite(event.t):
            raise UserError(f"{path}:{line}: the event's t is {event.t!r}, not a finite time")
        if event.kind not in EVENT_KINDS:
            raise UserError(f"{path}:{line}: {event.kind!r} is not a kind of event robotarena "
                            f"writes ({', '.join(EVENT_KINDS)})")
        if robots is not None:
            for name in (event.robot, event.other):
                if not _known_party(name, robots):
                    raise UserError(f"{path}:{line}: {name!r} is not a robot of this run "
                                    "(nor wall or obstacle[i]): the events come from "
                                    "another run")
        events.append(event)
    events.sort(key=lambda e: e.t)
    return events


def contact_sides(events: Iterable[Event], robots: Collection[str]) -> list[Event]:
    """Every event, plus the mirrored row of each contact between two robots (``robots``).

    Afterwards each robot's contacts are exactly the rows with ``robot`` equal to its name,
    so ``sum(e.kind == "contact_begin" and e.robot == r)`` is ``summary.json``'s
    ``collisions`` of robot ``r``. Time order is kept (a mirrored row follows its original).

    >>> rows = [Event(0.5, "contact_begin", "b", "a", 0.2), Event(0.5, "contact_begin", "b",
    ...         "wall", 0.1)]
    >>> [(e.robot, e.other, e.mirrored) for e in contact_sides(rows, {"a", "b"})]
    [('b', 'a', False), ('a', 'b', True), ('b', 'wall', False)]
    """
    out: list[Event] = []
    for event in events:
        out.append(event)
        if event.kind in CONTACT_KINDS and event.other in robots and not event.mirrored:
            out.append(replace(event, robot=event.other, other=event.robot, mirrored=True))
    return out


def contact_intervals(events: Iterable[Event], t_end: float
                      ) -> dict[str, list[tuple[float, float, str]]]:
    """Per robot, ``(begin, end, other)`` of each contact in ``events`` (times in s), each
    robot from its own side when the events come from :func:`contact_sides`; a contact
    still open at the end lasts to ``t_end``.

    >>> rows = [Event(1.0, "contact_begin", "b", "a", 0.1), Event(1.5, "contact_end", "b", "a",
    ...         0.0), Event(2.0, "contact_begin", "a", "wall", 0.1)]
    >>> contact_intervals(contact_sides(rows, {"a", "b"}), 3.0)
    {'b': [(1.0, 1.5, 'a')], 'a': [(1.0, 1.5, 'b'), (2.0, 3.0, 'wall')]}
    """
    open_: dict[tuple[str, str], float] = {}
    spans: dict[str, list[tuple[float, float, str]]] = {}
    for event in events:
        key = (event.robot, event.other)
        if event.kind == "contact_begin":
            open_.setdefault(key, event.t)
        elif event.kind == "contact_end" and key in open_:
            spans.setdefault(event.robot, []).append((open_.pop(key), event.t, event.other))
    for (robot, other), begin in open_.items():
        spans.setdefault(robot, []).append((begin, t_end, other))
    return spans


def events_dataframe(events: Iterable[Event], robots: Collection[str] | None = None) -> Any:
    """The events as a pandas DataFrame (columns t, kind, robot, other, impulse).

    With ``robots`` (the robot names), robot-robot contacts appear from both sides and a
    ``mirrored`` column marks the added rows; pandas must be installed (UserError if not).
    """
    try:
        import pandas as pd
    except ImportError:
        raise UserError("events as a DataFrame need pandas (pip install pandas); "
                        "RunRecording.events gives the same rows as Python objects") from None
    rows = list(events) if robots is None else contact_sides(events, robots)
    columns = list(EVENT_COLUMNS) + ([] if robots is None else ["mirrored"])
    data = {name: [getattr(e, name) for e in rows] for name in columns}
    frame = pd.DataFrame(data, columns=columns)
    return frame.astype({"t": "float64", "impulse": "float64"})

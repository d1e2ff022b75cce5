"""An error common to many robots, said once with the list of robots it concerns.

An unstable ``dt`` makes the same friction-update message true of every robot with the
same mass, radius and friction: twelve warehouse robots used to get twelve copies of one
long line. :func:`stability_groups` gathers the robots behind each distinct reason and
:func:`robots_text` names them compactly.

>>> robots_text(["west"]), robots_text(["a", "b"])
("robot 'west'", "2 robots ('a', 'b')")
>>> robots_text([f"bot{i:02d}" for i in range(1, 13)])
"12 robots ('bot01', 'bot02', 'bot03', 'bot04', 'bot05', 'bot06', ... 'bot12')"
"""

from __future__ import annotations

from collections.abc import Sequence

from robotarena.robots.spec import RobotSpec

MAX_NAMED = 6
"""At most this many robots are named before the last one (the rest are elided)."""


def robots_text(names: Sequence[str]) -> str:
    """``robot 'a'`` or ``N robots ('a', 'b', ...)``, naming at most MAX_NAMED + 1."""
    if len(names) == 1:
        return f"robot {names[0]!r}"
    shown = [repr(n) for n in names]
    if len(shown) > MAX_NAMED + 1:
        shown = [*shown[:MAX_NAMED], "... " + shown[-1]]
    return f"{len(names)} robots ({', '.join(shown)})"


def _reasons(spec: RobotSpec, dt: float) -> list[str]:
    """The spec's stability problems without the ``robot 'name': `` each one starts with."""
    prefix = f"robot {spec.name!r}: "
    return [text.removeprefix(prefix) for text in spec.stability_problems(dt)]


def stability_groups(specs: Sequence[RobotSpec], dt: float) -> list[tuple[list[int], str]]:
    """Each distinct reason the friction update is unstable at ``dt`` (s), with the indices
    of the robots it holds for, in order of first appearance. Robots with the same mass,
    radius and frictions are checked once."""
    seen: dict[tuple[float, float, float, float], list[str]] = {}
    groups: dict[str, list[int]] = {}
    for i, spec in enumerate(specs):
        key = (spec.mass, spec.radius, spec.linear_friction, spec.angular_friction)
        if key not in seen:
            seen[key] = _reasons(spec, dt)
        for reason in seen[key]:
            groups.setdefault(reason, []).append(i)
    return [(members, reason) for reason, members in groups.items()]


def check_all_stable(specs: Sequence[RobotSpec], dt: float) -> None:
    """ValueError naming each reason once with its robots when the update is unstable."""
    groups = stability_groups(specs, dt)
    if groups:
        raise ValueError("; ".join(f"{robots_text([specs[i].name for i in members])}: {reason}"
                                   for members, reason in groups))

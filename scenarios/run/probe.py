"""``validate``'s trial of each custom controller: built and reset with the scenario's robots.

A controller whose ``reset(names, specs, dt, rng, arena)`` raises would fail a run at its
first step; :func:`reset_problems` calls it exactly as a run does (the same groups, the
same arguments: the group's names and specs, the control period, the group's rng, the
arena) on a fresh instance, and names the controller and the error. Controllers given
from Python by a bare name cannot be tried here and are skipped.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robotarena.scenarios.controllers import (
    ControllerSetupError,
    build_spec,
    canonical_params,
)
from robotarena.scenarios.parts.components import controller_kind

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario



def reset_problems(scenario: Scenario) -> list[str]:
    """One line per custom controller of ``scenario`` that cannot be built or whose
    ``reset`` raises: ``controller 'spec' (robots ...): reset() raised Error: message``."""
    robots = scenario.robots_resolved()
    keys: dict[tuple[str, str], list[int]] = {}
    for i, robot in enumerate(robots):
        ctl = robot.control
        if ctl.mode == "custom" and ctl.controller is not None:
            keys.setdefault((ctl.controller, canonical_params(ctl.params)), []).append(i)
    if not any(controller_kind(spec) != "name" for spec, _ in keys):
        return []
    from robotarena.scenarios.run.observe import all_specs, arena_info, group_view
    from robotarena.scenarios.run.outputs import ControllerGroup

    specs = all_specs([r.spec() for r in robots])
    names = [r.name for r in robots]
    arena = arena_info(scenario.arena.size, scenario.arena.shapes())
    sources = getattr(scenario, "controller_sources", None)
    builtin = [i for i, r in enumerate(robots) if r.control.mode != "custom"]
    order = ([("", "")] if builtin else []) + list(keys)  # group i's rng, as in a run
    firsts = {key: rows[0] for key, rows in keys.items()}
    if builtin:
        firsts[("", "")] = builtin[0]
    order.sort(key=lambda key: firsts[key])
    problems = []
    for number, key in enumerate(order):
        spec = key[0]
        if not spec or controller_kind(spec) == "name":
            continue
        rows = keys[key]
        view = group_view(rows, len(robots), names, specs, [None] * len(robots))
        try:
            controller = build_spec(spec, robots[rows[0]].control.params, sources,
                                    getattr(scenario, "trust", None))
        except ControllerSetupError as exc:
            problems.append(f"controller {spec!r}: {exc.message}")
            continue
        group = ControllerGroup(repr(spec), controller, view)
        rng = np.random.default_rng([int(scenario.seed), number])
        try:
            controller.reset(list(view.names), view.spec,  # type: ignore[attr-defined]
                             scenario.control_period, rng, arena)
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - SystemExit too: validate reports it
            problems.append(str(group.failure(f"raised {type(exc).__name__} in reset(): "
                                              f"{exc}")))
    return problems

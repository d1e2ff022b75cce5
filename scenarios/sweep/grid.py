"""The runs of a sweep: ``--grid`` axes, their cartesian product times ``--repeat``, run ids.

A grid option reads ``key=v1,v2,...``. ``key`` is a ``--set`` path (``defaults.mass``,
``robots[0].control.polar.kp_linear``); each value is YAML, parsed exactly like a
``--set`` value. Commas split values only outside brackets, braces and quotes, so a list
value needs no escaping: ``arena.size=[2,2],[3,3]`` has the two values ``[2, 2]`` and
``[3, 3]``; ``name='a,b',c`` has ``a,b`` and ``c``.

Repeats vary the scenario seed: repeat ``r`` runs with ``seed = base seed + r``, where the
base seed is the scenario's (after the grid's own overrides).

A run id reads like its parameters and ends with a short hash of them, e.g.
``grip-0.5_mass-2_r0-3fa2b1c9``; it does not depend on the order of the ``--grid``
options, so the same sweep finds its runs again.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from robotarena.scenarios.checking.diagnostics import format_path
from robotarena.scenarios.errors import ScenarioError, UserError
from robotarena.scenarios.limits import MAX_SWEEP_RUNS
from robotarena.scenarios.loader import scenario_from_dict
from robotarena.scenarios.overrides import apply_overrides, key_problem, parse_key, parse_override

MAX_LISTED_PROBLEMS = 10
"""How many invalid runs a validation error lists before summarising the rest."""


@dataclass(frozen=True)
class GridAxis:
    """One ``--grid`` option: a field path and its values (parsed YAML and the text given)."""

    key: str
    parts: tuple[str | int, ...]
    values: tuple[Any, ...]
    texts: tuple[str, ...]


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep, validated.

    ``params`` pairs each grid key with its value in ``--grid`` order; ``overrides`` is the
    full ``key=value`` list that turns the scenario file into this run's scenario;
    ``scenario_sha`` is the SHA-256 of the run's resolved ``scenario.yaml``.
    """

    run_id: str
    params: tuple[tuple[str, Any], ...]
    repeat: int
    seed: int
    overrides: tuple[str, ...]
    scenario_sha: str


def split_values(text: str) -> list[str]:
    """Split ``v1,v2,...`` at commas outside ``[]``, ``{}`` and quotes; ValueError if unbalanced."""
    items: list[str] = []
    buf: list[str] = []
    depth = 0
    quote = ""
    escaped = False
    for ch in text:
        if quote:
            buf.append(ch)
            if escaped:
                escaped = False
            elif ch == "\\" and quote == '"':
                escaped = True
            elif ch == quote:
                quote = ""
            continue
        if ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
            if depth < 0:
                raise ValueError(f"unbalanced {ch!r} in {text!r}")
        elif ch == "," and depth == 0:
            items.append("".join(buf))
            buf = []
            continue
        buf.append(ch)
    if quote:
        raise ValueError(f"unclosed quote {quote} in {text!r}")
    if depth:
        raise ValueError(f"unclosed bracket in {text!r}")
    items.append("".join(buf))
    return items


def canonical(value: object) -> str:
    """A stable text for a parsed value (JSON, keys sorted), used for hashing and comparing."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), default=str)


def parse_grid(text: str) -> GridAxis:
    """Parse one ``--grid key=v1,v2,...``; UserError names the option and what is wrong."""
    key, sep, values = text.partition("=")
    if not sep:
        raise UserError(f"--grid {text!r} has no '='; expected key=v1,v2,..., "
                        "e.g. --grid defaults.mass=1,2")
    try:
        parts = tuple(parse_key(key))
    except ValueError as exc:
        raise UserError(f"--grid {text!r}: {exc}") from None
    if not values.strip():
        raise UserError(f"--grid {text!r}: no values; expected key=v1,v2,...")
    try:
        items = [item.strip() for item in split_values(values)]
    except ValueError as exc:
        raise UserError(f"--grid {text!r}: {exc}") from None
    parsed: list[Any] = []
    seen: dict[str, str] = {}
    for item in items:
        if not item:
            raise UserError(f"--grid {text!r}: empty value (two commas in a row or a trailing "
                            "comma); write null to clear a field")
        try:
            _, value = parse_override(f"{key}={item}")
        except ValueError as exc:
            raise UserError(f"--grid {text!r}: {exc}") from None
        token = canonical(value)
        if token in seen:
            raise UserError(f"--grid {text!r}: value {item!r} is given twice "
                            f"(same as {seen[token]!r})")
        seen[token] = item
        parsed.append(value)
    return GridAxis(format_path(parts), parts, tuple(parsed), tuple(items))


def parse_grids(texts: Sequence[str]) -> list[GridAxis]:
    """Parse every ``--grid``; an empty list or a key given twice is a UserError."""
    if not texts:
        raise UserError("a sweep needs at least one --grid key=v1,v2,..., "
                        "e.g. --grid defaults.mass=1,2")
    axes = [parse_grid(text) for text in texts]
    keys = [axis.key for axis in axes]
    for key in keys:
        if keys.count(key) > 1:
            raise UserError(f"--grid {key} is given twice; put all its values in one option")
    for outer in axes:
        for inner in axes:
            if inner is not outer and _inside(inner.parts, outer.parts):
                raise UserError(f"--grid {outer.key} and --grid {inner.key} set the same "
                                f"field ({inner.key} is inside {outer.key}): one would "
                                "overwrite the other and runs labelled apart would be the "
                                "same; sweep the field in one --grid")
    return axes


def _inside(inner: Sequence[str | int], outer: Sequence[str | int]) -> bool:
    """Whether field path ``inner`` lies strictly inside ``outer`` (``a.b.c`` in ``a.b``)."""
    return len(inner) > len(outer) and tuple(inner[:len(outer)]) == tuple(outer)


def check_run_count(axes: Sequence[GridAxis], repeat: int) -> int:
    """The number of runs (grid points x ``repeat``); UserError above MAX_SWEEP_RUNS."""
    total = repeat
    for axis in axes:
        total *= len(axis.values)
    if total > MAX_SWEEP_RUNS:
        sizes = " x ".join(str(len(axis.values)) for axis in axes)
        raise UserError(f"the sweep has {sizes} grid points x {repeat:,} repeats = {total:,} "
                        f"runs; allowed: at most {MAX_SWEEP_RUNS:,} runs (fewer values or "
                        "repeats, or several sweeps)")
    return total


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.+-]+", "-", text).strip("-") or "x"


def short_names(axes: Sequence[GridAxis]) -> list[str]:
    """Readable names for run ids: the last field name, or the whole path when ambiguous."""
    last = [next(str(p) for p in reversed(a.parts) if isinstance(p, str)) for a in axes]
    return [
        name if last.count(name) == 1 else _slug("".join(
            f"{p}" if isinstance(p, int) else (f".{p}" if i else p)
            for i, p in enumerate(axis.parts)))
        for name, axis in zip(last, axes, strict=True)
    ]


def run_id(names: Sequence[str], axes: Sequence[GridAxis], choice: Sequence[int],
           repeat: int) -> str:
    """``<name>-<value>_..._r<repeat>-<hash8>``; the same parameters give the same id."""
    order = sorted(range(len(axes)), key=lambda i: axes[i].key)
    readable = "_".join(f"{names[i]}-{_slug(axes[i].texts[choice[i]])}" for i in order)
    if len(readable) > 64:
        readable = readable[:64].rstrip("-_.")
    identity = canonical({"params": [[axes[i].key, axes[i].values[choice[i]]] for i in order],
                          "repeat": repeat})
    digest = hashlib.sha256(identity.encode()).hexdigest()[:8]
    return f"{readable}_r{repeat}-{digest}"


def check_grid_keys(raw: dict[str, Any], axes: Sequence[GridAxis], label: str) -> None:
    """Each grid key must name a field of the scenario; UserError with "did you mean"."""
    for axis in axes:
        problem = key_problem(raw, list(axis.parts))
        if problem is not None:
            raise UserError(f"{label}: --grid {axis.key}: {problem}")


def _indented(exc: ScenarioError) -> str:
    """The loader's message, indented under its run; the grid's overrides are not --set."""
    return "  " + str(exc).replace(" (from --set ", " (from ").replace("\n", "\n  ")


def plan_runs(raw: dict[str, Any], label: str, axes: Sequence[GridAxis], repeat: int,
              fixed: Sequence[str] = (), sources: dict[str, str] | None = None,
              *, trust: bool | None = None) -> list[RunSpec]:
    """Validate every run of the sweep and return them in grid order (last axis fastest).

    ``raw`` is the scenario file's data, ``fixed`` the overrides every run gets
    (``--set``, ``--duration``); ``sources``, when given, collects the text of every
    controller file a run uses (path -> text); ``trust`` as for
    :func:`~robotarena.scenarios.loader.load_scenario`. Raises UserError before anything
    runs: a bad fixed override, an unknown grid key, a key set both ways, ``seed`` swept
    with repeats, or any run whose scenario fails validation (each named with its
    parameters).
    """
    if repeat < 1:
        raise UserError(f"--repeat must be >= 1, got {repeat}")
    check_run_count(axes, repeat)  # before a billion scenarios are validated
    try:
        base = apply_overrides(raw, fixed, label=label)
        keep = scenario_from_dict(base, label, fixed, trust=trust).controller_sources
    except ScenarioError as exc:
        raise UserError(f"before the grid is applied: {exc}") from None
    check_grid_keys(base, axes, label)
    fixed_keys = {format_path(parse_key(text.partition("=")[0])): text for text in fixed}
    fixed_parts = {key: parse_key(key) for key in fixed_keys}
    for axis in axes:
        for key, parts in fixed_parts.items():
            # a --set inside a swept field would be overwritten (one around it is fine)
            if key == axis.key or _inside(parts, axis.parts):
                raise UserError(f"--grid {axis.key} and {fixed_keys[key]!r} set the same "
                                "field; drop one")
    if repeat > 1 and any(axis.key == "seed" for axis in axes):
        raise UserError("--grid seed=... and --repeat both vary the seed; use one of them")
    names = short_names(axes)
    specs: list[RunSpec] = []
    problems: list[str] = []
    for choice in itertools.product(*(range(len(axis.values)) for axis in axes)):
        params = tuple((axis.key, axis.values[i]) for axis, i in zip(axes, choice, strict=True))
        grid = [f"{axis.key}={axis.texts[i]}" for axis, i in zip(axes, choice, strict=True)]
        overrides = [*fixed, *grid]
        where = ", ".join(grid)
        try:
            scenario = scenario_from_dict(apply_overrides(raw, overrides, label), label,
                                          overrides, trust=trust)
        except ScenarioError as exc:
            problems.append(f"run {where}:\n{_indented(exc)}")
            continue
        keep.update(scenario.controller_sources)
        for r in range(repeat):
            seed = int(scenario.seed) + r
            run_overrides = [*overrides, f"seed={seed}"] if r else overrides
            resolved = scenario
            if r:
                try:
                    resolved = scenario_from_dict(apply_overrides(raw, run_overrides, label),
                                                  label, run_overrides, trust=trust)
                except ScenarioError as exc:
                    problems.append(
                        f"run {where}, repeat {r} (seed {seed}):\n{_indented(exc)}")
                    continue
            sha = hashlib.sha256(resolved.to_yaml().encode()).hexdigest()
            specs.append(RunSpec(run_id(names, axes, choice, r), params, r, seed,
                                 tuple(run_overrides), sha))
    if sources is not None:
        sources.update(keep)
    if problems:
        more = len(problems) - MAX_LISTED_PROBLEMS
        listed = problems[:MAX_LISTED_PROBLEMS] + ([f"... and {more} more"] if more > 0 else [])
        raise UserError(f"{len(problems)} run(s) of the sweep fail validation; nothing was "
                        "run:\n" + "\n".join(listed))
    return specs

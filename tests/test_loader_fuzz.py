"""Fuzzing the scenario loader: random data is a valid scenario or a ScenarioError naming a
field; ~100 broken files are exit 2 on the command line with no traceback and nothing
written."""

from __future__ import annotations

import random
import re
from pathlib import Path
from typing import Any

import pytest
import yaml
from cli_support import run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import builtin_names, builtin_path, load_scenario
from robotarena.scenarios.schema import Scenario

BASE: dict[str, Any] = {
    "name": "fuzz", "dt": 0.001, "duration": 1.0,
    "arena": {"size": [4.0, 4.0], "obstacles": [{"type": "circle", "center": [2.0, 2.0],
                                                  "radius": 0.3}]},
    "defaults": {"mass": 1.0, "control": {"polar": {"kp_linear": 0.5}}},
    "robots": [{"name": "a", "start": [0.5, 0.5, 0.0], "path": [[3.5, 0.5]]},
               {"group": "g", "count": 3, "layout": {"type": "grid",
                                                     "region": [[0.5, 3.0], [3.5, 3.8]]},
                "goals": {"type": "mirror", "axis": "y"}}],
    "record": {"rate": 50.0}, "render": {"fps": 10.0},
}

KEYS = ["name", "dt", "control_dt", "duration", "seed", "arena", "size", "obstacles", "type",
        "center", "radius", "points", "defaults", "mass", "grip", "max_force", "control",
        "mode", "polar", "kp_linear", "motion", "robots", "start", "path", "group", "count",
        "layout", "region", "goals", "axis", "record", "rate", "render", "fps", "color", "x"]

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**30, 10**30),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=6),
    st.sampled_from([0, 1, -1, 0.001, 1e-300, 1e300, 5e-324, "circle", "grid", "#ff0000"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(st.one_of(st.sampled_from(KEYS), st.text(max_size=4)), inner,
                        max_size=4)),
    max_leaves=12,
)
places = st.lists(st.one_of(st.sampled_from(KEYS), st.integers(0, 3)), min_size=1, max_size=4)
LINE = re.compile(r"^<scenario>: (?P<path>.+?): \S")
"""A problem's line: the label, the field path (a key may be any text), the message."""


def _mutated(data: dict[str, Any], place: list[Any], value: Any) -> dict[str, Any]:
    """``data`` with ``value`` put at ``place`` as far as the path exists (else added)."""
    node: Any = data
    for part in place[:-1]:
        child = node.get(part) if isinstance(node, dict) else (
            node[part] if isinstance(node, list) and isinstance(part, int) and part < len(node)
            else None)
        if not isinstance(child, dict | list):
            break
        node = child
    last = place[-1]
    if isinstance(node, dict):
        node[str(last) if isinstance(last, int) else last] = value
    elif isinstance(last, int) and last < len(node):
        node[last] = value
    else:
        node.append(value)
    return data


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(places, values), min_size=1, max_size=3))
def test_random_data_is_a_scenario_or_a_scenario_error_naming_a_field(
        changes: list[tuple[list[Any], Any]]) -> None:
    data = yaml.safe_load(yaml.safe_dump(BASE))  # a deep copy
    for place, value in changes:
        data = _mutated(data, place, value)
    try:
        scenario = load_scenario(data)
    except ScenarioError as exc:
        lines = str(exc).splitlines()
        assert lines and all(LINE.match(line) for line in lines), str(exc)
        return
    assert isinstance(scenario, Scenario)
    assert scenario.resolved() == Scenario.model_validate(scenario.resolved_dict())


# ---------------------------------------------------------------- the command line


def _bad_files(count: int) -> list[tuple[str, bytes]]:
    """``count`` (label, file bytes) pairs, each broken for certain: the built-ins with one
    corruption each, at a place drawn from a fixed seed."""
    rng = random.Random(15)
    texts = [builtin_path(name).read_text(encoding="utf-8") for name in builtin_names()]
    number = re.compile(r"(?<=[\s\[,:])-?\d+\.?\d*(?:e-?\d+)?(?=[\s,\]])")
    junk = ["abc", "[1, 2", "{a: 1}", ".nan", ".inf", "1e999", "*nowhere",
            "!!python/object:os.system x", "[" * 300, "'x' 'y'", "{", "]", "&a [*a]"]
    limits = ["dt: 1e-300", "dt: 0.5", "duration: 1.0e12", "render: {fps: 1.0e9}",
              "render: {size: [100000, 100000]}", "seed: -1", "name: 'bad name'"]
    made: list[tuple[str, bytes]] = []
    while len(made) < count:
        k = len(made)
        text = rng.choice(texts)
        lines = text.split("\n")
        keyed = [i for i, line in enumerate(lines) if re.match(r"^ *(- )?[a-z_]+:", line)]
        kind = k % 8
        # places in values of keys (not in descriptions or comments), as text offsets
        starts = [sum(len(line) + 1 for line in lines[:i]) for i in range(len(lines))]
        spans = [(starts[i], starts[i] + len(lines[i].split(" #")[0])) for i in keyed
                 if not lines[i].lstrip("- ").startswith("description")]
        if kind == 0:  # a number replaced by something no numeric field takes
            spots = [m for m in number.finditer(text)
                     if any(a <= m.start() < b for a, b in spans)]
            spot = rng.choice(spots)
            bad = text[: spot.start()] + rng.choice(junk) + text[spot.end():]
        elif kind == 1:  # cut inside a flow list
            cuts = [m.end() for m in re.finditer(r"\[[^\]\n]*?, ", text)
                    if any(a <= m.start() < b for a, b in spans)]
            bad = text[: rng.choice(cuts)]
        elif kind == 2:  # an unknown key next to a known one
            i = rng.choice(keyed)
            indent = re.match(r"^ *(- )?", lines[i]).group(0).replace("-", " ")  # type: ignore[union-attr]
            bad = "\n".join([*lines[: i + 1], f"{indent}bogus_key: 1", *lines[i + 1:]])
        elif kind == 3:  # a top-level key repeated
            tops = [i for i in keyed if not lines[i].startswith((" ", "-"))]
            i = rng.choice(tops)
            bad = "\n".join([*lines, lines[i]])
        elif kind == 4:  # a tab where indentation is
            i = rng.choice([i for i in keyed if lines[i].startswith(" ")])
            bad = "\n".join([*lines[:i], "\t" + lines[i], *lines[i + 1:]])
        elif kind == 5:  # a limit passed, said last (a repeated key) or instead of the line
            entry = rng.choice(limits)
            key = entry.split(":")[0]
            kept = [line for line in lines if not line.startswith(key + ":")]
            bad = "\n".join([*kept, entry, ""])
        elif kind == 6:  # bytes that are not UTF-8 or not allowed in YAML
            cut = rng.randrange(len(text))
            made.append((f"{k}: bytes", text[:cut].encode() + rng.choice([b"\xff\xfe", b"\x01",
                                                                          b"\x00"])
                         + text[cut:].encode()))
            continue
        else:  # structure: a mapping where a list is, nesting, aliases
            bad = rng.choice([
                text.replace("robots:", "robots: {a: 1}\nrobots_:", 1),
                text + "\n" + "".join(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]\n"
                                      for i in range(1, 9)).replace("*l0", "1"),
                text + "\nextra: " + "[" * 2000 + "]" * 2000 + "\n",
                "- " + text.replace("\n", "\n  "),
                text.replace("name:", "{[a, b]: 1}:", 1),
            ])
        made.append((f"{k}: kind {kind}", bad.encode("utf-8")))
    return made


def test_broken_files_exit_2_without_traceback_and_write_nothing(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    files = _bad_files(104)
    for k, (label, data) in enumerate(files):
        path = tmp_path / f"bad_{k:03d}.yaml"
        path.write_bytes(data)
        command = ["run", str(path), "--out", str(tmp_path / "out")] if k % 4 == 0 else [
            "validate", str(path)]
        code, out, err = run_cli(command, monkeypatch, capsys)
        assert code == 2, (label, err)
        assert out == "" and err.startswith(f"error: {path}: "), (label, err)
        assert "Traceback" not in err and len(err) < 6000, (label, err)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"bad_{k:03d}.yaml"
                                                          for k in range(len(files))]

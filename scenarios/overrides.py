"""``--set key=value`` overrides, applied to the raw scenario data before validation.

``key`` is a field path: ``defaults.mass``, ``robots[0].path``, ``arena.size``,
``control_dt``, ``robots[2].control.polar.kp_linear``. ``value`` is YAML, so
``robots[0].path=[[1, 1]]`` sets a list and ``control_dt=null`` clears a field.
Keys are checked against the schema (with "did you mean") before anything is set.
"""

from __future__ import annotations

import copy
import re
import typing
from collections.abc import Mapping, Sequence
from typing import Any

import yaml

from robotarena.scenarios.checking.diagnostics import (
    PathPart,
    descend,
    did_you_mean,
    field_names,
    format_path,
    is_union,
    short,
    strip_type,
    union_members,
)
from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.parts.components import entry_kind
from robotarena.scenarios.schema import Scenario
from robotarena.scenarios.text.reader import parse_yaml

_KEY_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")


def parse_key(key: str) -> list[PathPart]:
    """``robots[2].control.mode`` -> ``['robots', 2, 'control', 'mode']``; ValueError if bad."""
    parts: list[PathPart] = []
    pos = 0
    text = key.strip()
    while pos < len(text):
        match = _KEY_TOKEN.match(text, pos)
        if match is None or (match.group(0).startswith(".") and not parts):
            raise ValueError(
                f"bad key {key!r} at character {pos + 1}: a key is field names joined by '.' "
                "with list indices in brackets, e.g. robots[0].control.polar.kp_linear"
            )
        name, index = match.groups()
        if name is not None and parts and not match.group(0).startswith("."):
            raise ValueError(f"bad key {key!r}: missing '.' before {name!r}")
        parts.append(name if name is not None else int(index))
        pos = match.end()
    if not parts or not isinstance(parts[0], str):
        raise ValueError(f"bad key {key!r}: it must start with a field name, e.g. defaults.mass")
    return parts


def parse_override(text: str) -> tuple[list[PathPart], Any]:
    """Split ``key=value``; the value is parsed as YAML. ValueError names what is wrong."""
    key, sep, value = text.partition("=")
    if not sep:
        raise ValueError(f"override {text!r} has no '='; expected key=value, e.g. defaults.mass=2")
    parts = parse_key(key)
    try:
        parsed = parse_yaml(value) if value.strip() else None
    except yaml.YAMLError as exc:
        detail = " ".join(str(exc).split())
        raise ValueError(f"override {text!r}: the value is not valid YAML: {detail}") from None
    return parts, parsed


def normalized_key(text: str) -> str:
    """The override's key in canonical form (``robots[0].path``), or the raw text if malformed."""
    key = text.partition("=")[0]
    try:
        return format_path(parse_key(key))
    except ValueError:
        return key.strip()


def _pick_member(tp: object, node: object) -> object:
    """For a union type, the member that the raw data ``node`` selects (or the union)."""
    stripped = strip_type(tp)
    if not is_union(stripped):
        return tp
    members = union_members(stripped)
    tags = {tag for tag, _ in members}
    if isinstance(node, dict):
        tag = entry_kind(node) if "group" in tags else node.get("type")
        for member_tag, member in members:
            if member_tag == tag:
                return member
    return stripped


def _open_mapping(tp: object) -> bool:
    """True for a field of free-form keys, such as ``control.params`` (dict[str, Any])."""
    stripped = strip_type(tp)
    return stripped is Any or typing.get_origin(stripped) is dict


def _type_name(tp: object) -> str:
    origin = typing.get_origin(strip_type(tp))
    if origin in (list, tuple):
        return "a list"
    return "a single value"


def key_problem(raw: dict[str, Any], parts: Sequence[PathPart]) -> str | None:
    """Why ``parts`` is not a settable field path of the scenario ``raw``, or None if it is."""
    tp: object = Scenario
    # Any: the walk goes down types (typing forms) and raw YAML data alike
    node: Any = raw
    for i, part in enumerate(parts):
        here = format_path(parts[:i]) or "the top level"
        tp = _pick_member(tp, node)
        if _open_mapping(tp):
            return None  # free-form data (control.params): its owner validates it
        if isinstance(part, int):
            origin = typing.get_origin(strip_type(tp))
            if origin not in (list, tuple):
                return f"{here} is {_type_name(tp)}, not a list; [{part}] cannot index it"
            args = typing.get_args(strip_type(tp))
            if origin is tuple and args and args[-1] is not Ellipsis and part >= len(args):
                return f"index [{part}] is out of range: {here} has {len(args)} items"
            if isinstance(node, list) and part >= len(node):
                return f"index [{part}] is out of range: {here} has {len(node)} entries"
            if origin is list and not isinstance(node, list):
                return f"{here} has no entry [{part}] in this scenario"
        else:
            allowed = field_names(tp)
            if not allowed:
                return f"{here} is {_type_name(tp)}; it has no key {part!r}"
            if part not in allowed:
                return (
                    f"unknown key {part!r} in {here}{did_you_mean(part, allowed)}; "
                    f"allowed keys: {', '.join(allowed)}"
                )
        step = descend(tp, part)
        if step is None:
            return f"{format_path(parts[: i + 1])} does not exist"
        tp = step[0]
        if isinstance(node, dict):
            node = node.get(part) if isinstance(part, str) else None
        elif isinstance(node, list) and isinstance(part, int) and part < len(node):
            node = node[part]
        else:
            node = None
    return None


def check_key(raw: dict[str, Any], key: str, label: str = "<scenario>") -> list[PathPart]:
    """Parse ``key`` and check it names a field of ``raw``; ScenarioError otherwise."""
    try:
        parts = parse_key(key)
    except ValueError as exc:
        raise ScenarioError(f"{label}: --set: {exc}") from None
    problem = key_problem(raw, parts)
    if problem is not None:
        raise ScenarioError(f"{label}: --set {key}: {problem}")
    return parts


# Any: the override's value and the raw data it walks are YAML values of any type
def _assign(data: dict[str, Any], parts: Sequence[PathPart], value: Any, text: str,
            own: set[int]) -> None:
    """Set ``parts`` of ``data`` to ``value``; every list or mapping on the way whose id is
    not in ``own`` (the containers ``data`` owns) is copied first and its copy owned."""
    # Any: the walk goes down YAML data of any type
    node: Any = data
    for i, part in enumerate(parts[:-1]):
        nxt = parts[i + 1]
        if isinstance(node, dict):
            child = node.get(part) if isinstance(part, str) else None
            if child is None:
                if isinstance(nxt, int):
                    where = format_path(parts[: i + 1])
                    raise ValueError(f"{where} is not set, so it has no [{nxt}]")
                child = node[part] = {}
                own.add(id(child))
        elif isinstance(node, list) and isinstance(part, int):
            child = node[part]
        else:
            raise ValueError(f"cannot set {text!r}: {format_path(parts[:i])} is {short(node)}")
        if not isinstance(child, dict | list):
            raise ValueError(
                f"cannot set {text!r}: {format_path(parts[: i + 1])} is {short(child)}, "
                "not a mapping or list"
            )
        if id(child) not in own:  # shared with the caller's data: copy before changing
            child = node[part] = dict(child) if isinstance(child, dict) else list(child)
            own.add(id(child))
        node = child
    last = parts[-1]
    if isinstance(node, dict) and isinstance(last, str):
        node[last] = value
    elif isinstance(node, list) and isinstance(last, int):
        node[last] = value  # noqa: SIM114 - separate branches keep the index types apart
    else:
        raise ValueError(f"cannot set {text!r}: {format_path(parts[:-1])} is {short(node)}")


def apply_overrides(
    raw: dict[str, Any], overrides: Sequence[str], label: str = "<scenario>"
) -> dict[str, Any]:
    """A copy of ``raw`` with each ``key=value`` override set in order; ``raw`` is untouched.

    Raises ScenarioError naming the override for bad syntax, an unknown key (with "did you
    mean") or a path that cannot be set. Values are validated later, with the whole file.
    """
    if isinstance(overrides, str):
        raise TypeError("overrides must be a sequence of 'key=value' strings, not one string")
    parsed: list[tuple[str, list[PathPart], Any]] = []
    for text in overrides:
        try:
            parts, value = parse_override(text)
        except ValueError as exc:
            raise ScenarioError(f"{label}: --set: {exc}") from None
        parsed.append((text, parts, value))
    return _set_all(raw, parsed, label, "--set ")


def apply_values(
    raw: dict[str, Any], values: Mapping[str, Any], label: str = "<scenario>"
) -> dict[str, Any]:
    """A copy of ``raw`` with ``{key: value}`` set in order (the Python form of ``--set``).

    ``key`` is a field path as for :func:`apply_overrides` (``defaults.mass``,
    ``robots[0].path``); ``value`` is plain data (numbers, strings, lists, mappings).

    >>> apply_values({"dt": 0.001}, {"duration": 5.0})
    {'dt': 0.001, 'duration': 5.0}
    """
    parsed: list[tuple[str, list[PathPart], Any]] = []
    for key, value in values.items():
        try:
            parts = parse_key(key)
        except ValueError as exc:
            raise ScenarioError(f"{label}: override: {exc}") from None
        parsed.append((f"{key}={value!r}", parts, copy.deepcopy(value)))
    return _set_all(raw, parsed, label, "override ")


def _set_all(raw: dict[str, Any], parsed: Sequence[tuple[str, list[PathPart], Any]],
             label: str, origin: str) -> dict[str, Any]:
    # copy on write: only the lists and mappings on an override's path are copied, the
    # rest is shared with ``raw`` (a deep copy of a 10,000-robot file took 0.5-0.7 s)
    data = dict(raw)
    own = {id(data)}
    for text, parts, value in parsed:
        problem = key_problem(data, parts)
        if problem is not None:
            raise ScenarioError(f"{label}: {origin}{text}: {problem}")
        try:
            _assign(data, parts, value, text, own)
        except ValueError as exc:
            raise ScenarioError(f"{label}: {origin}{text}: {exc}") from None
    return data

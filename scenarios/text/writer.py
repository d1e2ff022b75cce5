"""Writing a resolved scenario as YAML: PyYAML's output, byte for byte, fast for 10^4 robots.

:func:`dump_yaml` is ``yaml.dump`` with the scenario's style (lists of numbers and mappings
of scalars on one line, keys in order, width 120). PyYAML represents every value in Python,
about 1.2 ms per resolved robot; :func:`dump_scenario` writes the ``robots`` list itself
when an entry is simple enough for its output to be certain (names, numbers, colours, flat
lists, and nested mappings whose text it takes from PyYAML once per distinct mapping) and
hands any other entry to PyYAML, so the text is identical either way (tested against
:func:`dump_yaml` for every built-in and for entries that need quoting or line wrapping).
"""

from __future__ import annotations

import re
from typing import Any

import yaml

_SafeDumper: type[yaml.SafeDumper] = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
"""libyaml's emitter when PyYAML has it."""

WIDTH = 120
"""Line width PyYAML wraps flow lists and long scalars at."""


class _FlowDumper(_SafeDumper):  # type: ignore[valid-type,misc]
    """Writes lists of numbers (poses, points) and mappings of scalars (gains) on one line."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flat = all(isinstance(v, int | float | str | bool) or v is None for v in data)
    points = all(
        isinstance(v, list) and all(isinstance(c, int | float) for c in v) for v in data
    )
    return dumper.represent_sequence(
        "tag:yaml.org,2002:seq", data, flow_style=bool(data) and (flat or points)
    )


def _represent_dict(dumper: yaml.SafeDumper, data: dict[str, Any]) -> yaml.Node:
    flat = all(isinstance(v, int | float | str | bool) or v is None for v in data.values())
    return dumper.represent_mapping(
        "tag:yaml.org,2002:map", data, flow_style=bool(data) and flat and len(data) <= 8
    )


_FlowDumper.add_representer(list, _represent_list)
_FlowDumper.add_representer(dict, _represent_dict)


def dump_yaml(data: object) -> str:
    """``data`` as YAML in the scenario style (PyYAML, no shortcuts)."""
    return yaml.dump(data, Dumper=_FlowDumper, sort_keys=False, allow_unicode=True, width=WIDTH)


def dump_scenario(data: dict[str, Any]) -> str:
    """A scenario mapping as YAML, equal to ``dump_yaml(data)``; fast for many robots."""
    robots = data.get("robots")
    if not isinstance(robots, list) or not robots:
        return dump_yaml(data)
    # the keys around the robots, written with an empty robots list in its place (so the
    # mapping keeps its block style) and that one line cut out
    empty = "robots: []\n"
    around = dump_yaml({k: ([] if k == "robots" else v) for k, v in data.items()})
    at = around.find("\n" + empty) + 1 if not around.startswith(empty) else 0
    if around.count(empty) != 1 or (at == 0 and not around.startswith(empty)):
        return dump_yaml(data)
    writer = _EntryWriter()
    parts = [around[:at], "robots:\n", *(writer.entry(robot) for robot in robots),
             around[at + len(empty) :]]
    return "".join(parts)


_NAME_LIKE = re.compile(r"^[A-Za-z0-9#][A-Za-z0-9_.\-]*$")
"""Strings whose YAML form is either plain or in single quotes, nothing else."""

_SIMPLE = (int, float, str, bool, type(None))

_NUM = r"-?[0-9]+(?:\.[0-9]+)?"
_FLAT = rf"\[(?:{_NUM}(?:, {_NUM})*)?\]"
_PLAIN_NUMBERS = re.compile(rf"\A(?:{_NUM}|{_FLAT}|\[(?:{_FLAT}(?:, {_FLAT})*)?\])\Z")
"""repr() of a decimal number, a list of them or a list of such lists (points): PyYAML
writes these as the same text, on one line."""


class _EntryWriter:
    """One ``robots`` entry (a mapping) as the block-sequence item PyYAML writes."""

    def __init__(self) -> None:
        self.resolver = yaml.resolver.Resolver()
        self.blocks: dict[tuple[str, str], str] = {}
        self.block_ids: dict[tuple[str, int], str] = {}  # the same, by the mapping's id
        self.lines: dict[tuple[str, str], str] = {}

    def entry(self, robot: object) -> str:
        if not isinstance(robot, dict) or not robot:
            return dump_yaml([robot])
        lines: list[str] = []
        for key, value in robot.items():
            if not (isinstance(key, str) and _NAME_LIKE.match(key) and key[0] != "#"):
                return dump_yaml([robot])
            text = self.value_text(key, value)
            if text is None:
                return dump_yaml([robot])
            lines.append(text)
        lines[0] = "- " + lines[0][2:]
        return "".join(lines)

    def value_text(self, key: str, value: object) -> str | None:
        """``  key: value\n`` as PyYAML writes it inside an entry, or None if unsure."""
        if isinstance(value, dict):
            return self.block(key, value)
        shown = repr(value)  # tells -0.0 from 0.0, 1 from 1.0 and True
        is_list = isinstance(value, list)
        if not is_list:
            line = self.lines.get((key, shown))
            if line is not None:
                return line
        if _PLAIN_NUMBERS.match(shown) and not isinstance(value, bool):
            text: str | None = shown  # decimal numbers and lists of them read the same in YAML
        else:
            text = self.flow_list(value) if isinstance(value, list) else self.scalar(value)
        if text is None:
            return None
        line = f"  {key}: {text}\n"
        if len(line) > WIDTH:
            return None  # PyYAML would wrap it
        if not is_list:
            self.lines[(key, shown)] = line
        return line

    def block(self, key: str, value: dict[str, Any]) -> str:
        # nested mappings (control, sensors, params) are few and repeat: PyYAML writes
        # each distinct one once, at the place it has in an entry; entries that share one
        # mapping object (a group's) find it by its id (every entry stays alive meanwhile)
        text = self.block_ids.get((key, id(value)))
        if text is not None:
            return text
        cache_key = (key, repr(value))
        text = self.blocks.get(cache_key)
        if text is None:
            text = "  " + dump_yaml([{key: value}])[2:]
            self.blocks[cache_key] = text
        self.block_ids[(key, id(value))] = text
        return text

    def flow_list(self, value: list[Any]) -> str | None:
        if not value:
            return "[]"
        if all(isinstance(v, _SIMPLE) for v in value):
            items = [self.scalar(v) for v in value]
        elif all(isinstance(v, list) and v and all(isinstance(c, int | float) for c in v)
                 for v in value):
            items = [self.flow_list(v) for v in value]
        else:
            return None
        if any(item is None for item in items):
            return None
        return "[" + ", ".join(item for item in items if item is not None) + "]"

    def scalar(self, value: object) -> str | None:
        """PyYAML's text for a scalar in block context, or None if not simple."""
        if value is None:
            return "null"
        if isinstance(value, bool):
            return "true" if value else "false"
        if type(value) is int:
            return str(value)
        if type(value) is float:
            if value != value or value in (float("inf"), float("-inf")):
                return None
            text = repr(value).lower()
            return text.replace("e", ".0e", 1) if "." not in text and "e" in text else text
        if isinstance(value, str) and _NAME_LIKE.match(value):
            tag = self.resolver.resolve(yaml.ScalarNode, value, (True, False))
            if tag == "tag:yaml.org,2002:str" and value[0] != "#":
                return value
            return f"'{value}'"  # what PyYAML does when plain text would read as another type
        return None

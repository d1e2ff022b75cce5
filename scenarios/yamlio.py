"""Reading scenario YAML: PyYAML's safe loader, stricter about duplicate keys."""

from __future__ import annotations

import re
from typing import Any

import yaml


class ScenarioYamlLoader(yaml.SafeLoader):
    """PyYAML's safe loader with two fixes for hand-written files.

    A key repeated in one mapping is an error (plain safe_load keeps the last silently),
    and ``1e-3`` reads as a float as in YAML 1.2 (YAML 1.1 would make it a string).
    It constructs only plain data, exactly like ``yaml.safe_load``.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, yaml.Node] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    "while constructing a mapping",
                    node.start_mark,
                    f"found duplicate key {key!r}",
                    key_node.start_mark,
                )
            seen[key] = key_node
        return super().construct_mapping(node, deep=deep)


ScenarioYamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def parse_yaml(text: str) -> Any:
    """Parse YAML text with :class:`ScenarioYamlLoader` (safe: plain data only)."""
    return yaml.load(text, Loader=ScenarioYamlLoader)  # noqa: S506 - a SafeLoader subclass

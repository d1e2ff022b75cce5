"""The scenario format's JSON Schema and ``docs/SCENARIOS.md``, both generated from the models.

:func:`scenario_json_schema` is what ``robotarena schema`` prints; :func:`scenarios_markdown`
turns that same schema into the format guide (``robotarena schema --markdown``): a table per
section with every field's type, unit, default, allowed range and meaning (each field's
``described(meaning, unit)``), and the built-in scenarios as linked examples. A test
regenerates the guide and compares it with the committed file, so the two never drift.
"""

from __future__ import annotations

import json
from typing import Any

from robotarena.scenarios.limits import limits_text
from robotarena.scenarios.loader import builtin_names, builtin_path, read_raw
from robotarena.scenarios.schema import Scenario

JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
ROOT = "Scenario"
BUILTIN_LINK = "../scenarios/builtin/{name}.yaml"
"""Where a built-in's YAML is, relative to ``docs/SCENARIOS.md``."""


def scenario_json_schema() -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of the scenario YAML format, for editors."""
    schema = Scenario.model_json_schema()
    return {
        "$schema": JSON_SCHEMA_DIALECT,
        "title": "robotarena scenario",
        "description": "A robotarena scenario file (YAML). Units SI; world origin at the "
        "arena's lower-left corner, x right, y up, theta counter-clockwise from +x. "
        + limits_text(),
        **{k: v for k, v in schema.items() if k not in ("title", "description")},
    }


def _ref_name(node: dict[str, Any]) -> str | None:
    ref = node.get("$ref")
    return ref.rsplit("/", 1)[-1] if isinstance(ref, str) else None


def _anchor(name: str) -> str:
    return name.lower()


def _num(value: Any) -> str:
    return f"{value:,}" if isinstance(value, int) and not isinstance(value, bool) else f"{value:g}"


def type_text(node: dict[str, Any]) -> str:
    """A JSON Schema node as a short type: ``number``, ``[number, number]``, a linked section."""
    name = _ref_name(node)
    if name is not None:
        return f"[{name}](#{_anchor(name)})"
    for key in ("anyOf", "oneOf"):
        if key in node:
            return " or ".join(type_text(option) for option in node[key])
    if "const" in node:
        return f"`{json.dumps(node['const'])}`"
    if "enum" in node:
        return ", ".join(f"`{json.dumps(v)}`" for v in node["enum"])
    kind = node.get("type")
    if kind == "array":
        if "prefixItems" in node:
            return "[" + ", ".join(type_text(item) for item in node["prefixItems"]) + "]"
        return "list of " + type_text(node.get("items", {}))
    if kind == "object":
        return "mapping"
    if kind == "string" and node.get("pattern") == r"^#[0-9a-fA-F]{6}$":
        return "colour"
    return str(kind or "any")


def range_text(node: dict[str, Any]) -> str:
    """The bounds a node states (numbers, lengths, patterns), in words; empty when none."""
    parts: list[str] = []
    for key in ("anyOf", "oneOf"):
        for option in node.get(key, []):
            text = range_text(option)
            if text and text not in parts:
                parts.append(text)
    items = node.get("prefixItems")
    if items:
        inner = {range_text(item) for item in items}
        if len(inner) == 1 and "" not in inner:
            parts.append(f"each {inner.pop()}")
    if "items" in node and _ref_name(node["items"]) is None:
        text = range_text(node["items"])
        if text:
            parts.append(f"each {text}")
    low = ("minimum", ">=") if "minimum" in node else ("exclusiveMinimum", ">")
    high = ("maximum", "<=") if "maximum" in node else ("exclusiveMaximum", "<")
    bounds = [f"{op} {_num(node[key])}" for key, op in (low, high) if key in node]
    parts.extend(bounds[:1] if len(bounds) == 1 else [" and ".join(bounds)] if bounds else [])
    if node.get("type") == "array" and "prefixItems" not in node:
        lo, hi = node.get("minItems"), node.get("maxItems")
        if lo is not None or hi is not None:
            parts.append(f"{_num(lo or 0)} to {_num(hi)} items" if hi is not None
                         else f"at least {_num(lo)} items")
    if node.get("type") == "string":
        if "pattern" in node and type_text(node) != "colour":
            parts.append(f"matches `{node['pattern']}`")
        if "maxLength" in node:
            parts.append(f"at most {_num(node['maxLength'])} characters")
    return "; ".join(parts)


def default_text(node: dict[str, Any], required: bool) -> str:
    """``required``, the default as JSON, or what a default factory gives."""
    if required:
        return "required"
    if "default" in node:
        return f"`{json.dumps(node['default'])}`"
    if _ref_name(node) is not None:
        return "its defaults"
    return "`[]`" if node.get("type") == "array" else "`{}`"


def _meaning(node: dict[str, Any]) -> str:
    text = str(node.get("description", ""))
    unit = node.get("unit")
    if unit and text.endswith(f" [{unit}]"):
        text = text[: -len(unit) - 3]
    return text


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _sections(schema: dict[str, Any]) -> list[tuple[str, dict[str, Any], list[str]]]:
    """(name, model schema, where it is used) for the root and every model, first use first."""
    defs: dict[str, Any] = schema.get("$defs", {})
    order: list[str] = [ROOT]
    used: dict[str, list[str]] = {ROOT: []}
    models = {ROOT: schema, **defs}
    k = 0
    while k < len(order):
        name = order[k]
        k += 1
        for field, node in models[name].get("properties", {}).items():
            for ref in _refs(node):
                where = f"[{name}](#{_anchor(name)}).`{field}`"
                if ref not in used:
                    used[ref] = []
                    order.append(ref)
                used[ref].append(where)
    return [(name, models[name], used[name]) for name in order]


def _refs(node: Any) -> list[str]:
    """Every model a node refers to, in order."""
    if isinstance(node, dict):
        name = _ref_name(node)
        found = [name] if name else []
        for value in node.values():
            found += [r for r in _refs(value) if r not in found]
        return found
    if isinstance(node, list):
        out: list[str] = []
        for value in node:
            out += [r for r in _refs(value) if r not in out]
        return out
    return []


def fields_without_description(schema: dict[str, Any]) -> list[str]:
    """``Model.field`` for every property of the schema that has no description."""
    return [f"{name}.{field}" for name, model, _ in _sections(schema)
            for field, node in model.get("properties", {}).items()
            if not str(node.get("description", "")).strip()]


def _table(model: dict[str, Any]) -> list[str]:
    required = set(model.get("required", []))
    rows = ["| field | type | unit | default | allowed | meaning |", "|---|---|---|---|---|---|"]
    for field, node in model.get("properties", {}).items():
        cells = [f"`{field}`", type_text(node), node.get("unit", "") or "-",
                 default_text(node, field in required), range_text(node) or "-", _meaning(node)]
        rows.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return rows


def builtin_examples() -> list[tuple[str, str]]:
    """(name, one-line description) of every built-in scenario, from its own YAML."""
    out = []
    for name in builtin_names():
        raw, _ = read_raw(builtin_path(name))
        text = " ".join(str(raw.get("description", "")).split())
        first = text.split(". ", 1)[0]
        out.append((name, first if first.endswith(".") or not first else first + "."))
    return out


def scenarios_markdown() -> str:
    """The text of ``docs/SCENARIOS.md``: every section's fields, then the built-ins."""
    schema = scenario_json_schema()
    lines = [
        "# The scenario format",
        "",
        "<!-- Generated by `robotarena schema --markdown --out docs/SCENARIOS.md` from the "
        "pydantic models (robotarena/scenarios/format_doc.py); do not edit by hand. -->",
        "",
        "A scenario is one YAML mapping. Units are SI (m, kg, s, N, N m, rad); the world "
        "frame has its origin at the arena's lower-left corner, x right, y up, angles "
        "counter-clockwise from +x; the robot frame has x along the heading. Unknown keys, "
        "NaN, infinities and numbers written as strings are errors. `robotarena validate "
        "FILE` checks a file (and warns about legal but suspicious setups), `robotarena "
        "schema` prints the same descriptions as a JSON Schema for editors.",
        "",
        limits_text(),
        "",
        "## Examples: the built-in scenarios",
        "",
        "Run one with `robotarena run NAME`; copy its YAML to start your own.",
        "",
    ]
    for name, text in builtin_examples():
        link = BUILTIN_LINK.format(name=name)
        lines.append(f"- [`{name}`]({link}): {text or '(no description)'}")
    for name, model, used in _sections(schema):
        lines += ["", f"## {name}", ""]
        if used:
            lines += [f"Used at {', '.join(used)}.", ""]
        about = " ".join(str(model.get("description", "")).split())
        if about and name != ROOT:
            lines += [about, ""]
        lines += _table(model)
    return "\n".join(lines) + "\n"

"""The format guide: docs/SCENARIOS.md is what the models generate, every field described."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from cli_support import run_cli

from robotarena.scenarios.format_doc import (
    builtin_examples,
    fields_without_description,
    range_text,
    scenario_json_schema,
    scenarios_markdown,
    type_text,
)
from robotarena.scenarios.loader import builtin_names

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_committed_guide_is_what_the_models_generate() -> None:
    committed = (DOCS / "SCENARIOS.md").read_text(encoding="utf-8")
    assert committed == scenarios_markdown(), (
        "docs/SCENARIOS.md is stale: run `robotarena schema --markdown --out docs/SCENARIOS.md`")


def test_every_field_has_a_description() -> None:
    assert fields_without_description(scenario_json_schema()) == []


def test_a_field_without_description_is_found() -> None:
    schema = {"properties": {"a": {"$ref": "#/$defs/M", "description": "an M"}},
              "$defs": {"M": {"properties": {"x": {"type": "number", "description": "x"},
                                             "y": {"type": "number"}}}}}
    assert fields_without_description(schema) == ["M.y"]


def test_rows_carry_type_unit_default_range_and_meaning() -> None:
    text = scenarios_markdown()
    assert "| `dt` | number | s | `0.001` | >= 1e-06 and <= 0.1 | Physics step |" in text
    assert ("| `size` | [integer, integer] | px | `[800, 800]` | each >= 1 and <= 8,192 | "
            "Frame width and height: a bound the frame fits inside (see fit) |") in text
    assert re.search(r"\| `mass` \| number \| kg \| `1.0` \| > 0 \| Robot mass \|", text)
    # every section a field links to exists as a heading
    for anchor in set(re.findall(r"\]\(#([a-z0-9]+)\)", text)):
        assert re.search(rf"^## {anchor}$", text, re.M | re.I), anchor


def test_type_and_range_of_schema_nodes() -> None:
    node = {"anyOf": [{"type": "number", "exclusiveMinimum": 0}, {"type": "null"}]}
    assert (type_text(node), range_text(node)) == ("number or null", "> 0")
    pair = {"type": "array", "prefixItems": [{"type": "number", "minimum": 0}] * 2}
    assert (type_text(pair), range_text(pair)) == ("[number, number]", "each >= 0")
    listed = {"type": "array", "items": {"$ref": "#/$defs/P"}, "minItems": 1, "maxItems": 9}
    assert (type_text(listed), range_text(listed)) == ("list of [P](#p)", "1 to 9 items")


def test_every_builtin_is_a_linked_example() -> None:
    text = scenarios_markdown()
    examples = dict(builtin_examples())
    assert sorted(examples) == builtin_names()
    for name, line in examples.items():
        assert line, f"{name}.yaml has no description"
        link = f"../scenarios/builtin/{name}.yaml"
        assert f"- [`{name}`]({link}): {line}" in text
        assert (DOCS / link).is_file()


def test_schema_markdown_on_the_command_line(monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["schema", "--markdown"], monkeypatch, capsys)
    assert code == 0 and out == scenarios_markdown()

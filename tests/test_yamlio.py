"""The scenario YAML reader: plain data like safe_load, strict keys, merge keys, bounds, and
errors that point at the line and column (with libyaml's parser and the pure-Python one)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
import yaml

from robotarena.scenarios.loader import builtin_names, builtin_path
from robotarena.scenarios.text import reader as yamlio
from robotarena.scenarios.text.reader import YamlError, parse_yaml

PARSERS = ["pure", *(["libyaml"] if yamlio._CParser is not None else [])]


@pytest.fixture(params=PARSERS)
def parser(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    """Run the test with each parser the reader can use."""
    if request.param == "pure":
        monkeypatch.setattr(yamlio, "_LOADER", yamlio._PureLoader)
    yield request.param


def _safe_load_12(text: str) -> Any:
    """What the reader must agree with: safe_load plus YAML 1.2 floats (1e-3)."""
    class Loader(yaml.SafeLoader):
        pass

    Loader.add_implicit_resolver("tag:yaml.org,2002:float", yamlio._FLOAT_12,
                                 list("-+0123456789"))
    return yaml.load(text, Loader=Loader)  # noqa: S506 - a SafeLoader subclass


def _error(text: str) -> YamlError:
    with pytest.raises(YamlError) as info:
        parse_yaml(text)
    return info.value


@pytest.mark.parametrize("name", builtin_names())
def test_builtins_read_as_safe_load_reads_them(name: str, parser: str) -> None:
    text = builtin_path(name).read_text(encoding="utf-8")
    assert parse_yaml(text) == _safe_load_12(text)


SCALARS = (
    "a: 1e-3\nb: 0x10\nc: 1_000\nd: 2024-01-01\ne: !!binary aGVsbG8=\nf: ~\ng: yes\n"
    "h: .inf\ni: '1'\nj: !!str 1\nk: 1:30\nl: -.5e+2\nm: [1, 2.5, x]\nn: {p: null}\n"
    'o: "\\t"\np: |\n  two\n  lines\n'
)


def test_scalars_resolve_as_safe_load_with_yaml12_floats(parser: str) -> None:
    data = parse_yaml(SCALARS)
    assert data == _safe_load_12(SCALARS)
    assert data["a"] == 0.001 and data["k"] == 90 and data["p"] == "two\nlines\n"


def test_aliases_share_and_merge_keys_merge(parser: str) -> None:
    text = (
        "base: &r {mass: 2.0, radius: 0.2}\n"
        "robot:\n  <<: *r\n  radius: 0.3\n"
        "both:\n  <<: [{a: 1}, {a: 2, b: 2}]\n  c: 3\n"
        "copy: *r\n"
        "text: <<\n"
    )
    data = parse_yaml(text)
    assert data["robot"] == {"mass": 2.0, "radius": 0.3}  # the mapping's own key wins
    assert list(data["robot"]) == ["mass", "radius"]
    assert data["both"] == {"a": 1, "b": 2, "c": 3}  # the first listed mapping wins
    assert data["copy"] is data["base"]
    assert data["text"] == "<<"
    assert parse_yaml("'<<': 1\n") == {"<<": 1}  # quoted: an ordinary key


@pytest.mark.parametrize(("text", "line", "column", "words"), [
    ("name: a\nname: b\n", 2, 1, "duplicate key 'name'"),
    ("a: 1\n<<: {b: 1}\n<<: {c: 1}\n", 3, 1, "duplicate key '<<'"),
    ("{[a, b]: 1}\n", 1, 2, "not a list"),
    ("x:\n  {a: 1}: 2\n", 2, 3, "not a mapping"),
    ("a: &x [1, *x]\n", 1, 11, "recursive"),
    ("a: *nope\n", 1, 4, "no anchor"),
    ("a: &x 1\nb: &x 2\n", 2, 4, "defined twice"),
    ("m: {<<: 1}\n", 1, 5, "merge key"),
    ("a: !!python/object:os.system 1\n", 1, 4, "!!python/object:os.system is not allowed"),
    ("a: !!set {x}\n", 1, 4, "!!set is not allowed"),
    ("a: !!int xyz\n", 1, 4, "not a valid int"),
    ("a: 1\n---\nb: 2\n", 2, 1, "single document"),
    ("name: [unclosed\nnext: 1\n", 2, 5, "flow sequence that starts at line 1, column 7"),
    ("a: 'open\n", 2, 1, "quoted scalar that starts at line 1, column 4"),
    ("a: 1\n b: 2\n", 2, 3, "mapping values are not allowed"),
    ("a: x\x01\n", 1, 5, "#x0001 is not allowed"),
])
def test_errors_name_line_and_column(text: str, line: int, column: int, words: str,
                                     parser: str) -> None:
    error = _error(text)
    assert (error.line, error.column) == (line, column), str(error)
    assert words in error.problem
    assert str(error).startswith(f"line {line}, column {column}: ")


def test_snippet_puts_the_caret_under_the_column() -> None:
    text = "name: x\nrobots:\n\t- {name: a, start: [1, 1, 0]]\n"
    error = YamlError("problem", 3, 31)
    assert error.snippet(text) == (
        "    3 | \t- {name: a, start: [1, 1, 0]]\n"
        "      | \t                             ^"
    )
    started = YamlError("problem", 3, 2, start=(2, 4, "a flow sequence"))
    assert started.snippet("a: 1\r\nb: [x\r\nc: 2\r\n").splitlines() == [
        "    2 | b: [x",
        "      |    ^ a flow sequence starts here",
        "    3 | c: 2",
        "      |  ^",
    ]


def test_snippet_of_a_long_line_is_a_window_around_the_column() -> None:
    line = "x" * 5000 + "!" + "y" * 5000
    shown, caret = YamlError("p", 1, 5001).snippet(line).splitlines()
    assert len(shown) < 130 and shown.startswith("    1 | ...") and shown.endswith("...")
    assert shown[caret.index("^")] == "!"


def test_parser_errors_point_where_the_parsers_do(parser: str) -> None:
    error = _error("robots:\n  - name: a\n    start: [1, 1, 0\n  - name: b\n")
    assert error.line == 4 and error.start is not None and error.start[:2] == (3, 12)


@pytest.mark.parametrize("shape", ["[", "{a: ", "- "])
def test_deep_nesting_is_an_error_not_a_crash(shape: str, parser: str) -> None:
    # 20,000 levels was a RecursionError; the pure scanner is quadratic in flow depth,
    # so it gets a shallower (still far too deep) document
    depth = 20_000 if parser == "libyaml" else 1_000
    text = shape * depth + "x"  # "- - - x" nests block sequences on one line
    error = _error(text)
    assert "nested" in error.problem and "at most 100 levels" in error.problem


def test_exactly_the_depth_limit_reads(parser: str) -> None:
    assert parse_yaml("[" * 100 + "]" * 100) is not None
    assert "nested" in _error("[" * 101 + "]" * 101).problem


def test_billion_laughs_stops_at_once(parser: str) -> None:
    lines = ["a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for level in range(1, 10):
        this, prev = chr(ord("a") + level), chr(ord("a") + level - 1)
        lines.append(f"{this}: &{this} [{', '.join([f'*{prev}'] * 10)}]")
    error = _error("\n".join(lines) + "\n")  # 10^9 values: refused, never built
    assert "more than 8,000,000 values" in error.problem and error.line == 7  # 10^7 there


def test_value_limit_counts_aliases_in_full(parser: str) -> None:
    text = "a: &a [1, 2, 3]\nb: [*a, *a, *a]\n"  # 1 + (1 + 4) + (1 + 1 + 3 * 4) = 20 values
    assert parse_yaml(text, max_nodes=20)["b"][2] == [1, 2, 3]
    assert "more than 19 values" in str(_error_with(text, max_nodes=19))


def _error_with(text: str, **limits: int) -> YamlError:
    with pytest.raises(YamlError) as info:
        parse_yaml(text, **limits)
    return info.value


@pytest.mark.skipif(yamlio._CParser is None, reason="the count ahead needs libyaml")
def test_a_long_text_of_tiny_values_is_counted_before_it_is_built(
        monkeypatch: pytest.MonkeyPatch) -> None:
    text = "[" + "0," * 600 + "0]"  # 602 values, 607 events
    assert _error_with(text, max_nodes=200).line == 1  # found while building
    monkeypatch.setattr(yamlio, "_PRECOUNT_CHARS", 100)
    assert len(parse_yaml(text, max_nodes=602)) == 601
    error = _error_with(text, max_nodes=200)
    assert error.line is None and "more than 200 values" in error.problem  # counted ahead

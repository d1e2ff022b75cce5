"""Reading scenario files: one read, bounded size, YAML errors with the offending line."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_support import run_cli

from robotarena.scenarios import loader
from robotarena.scenarios.errors import ScenarioError
from robotarena.scenarios.loader import load_scenario, read_raw


def _message(path: Path) -> str:
    with pytest.raises(ScenarioError) as info:
        read_raw(path)
    return str(info.value)


def test_syntax_error_names_file_line_column_and_shows_the_line(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("name: s\narena:\n  size: [4, 4\nrobots: []\n", encoding="utf-8")
    code, out, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2 and out == ""
    first, *snippet = err.splitlines()
    # the problem's words are the parser's (libyaml's or PyYAML's); the places are ours
    assert first.startswith(f"error: {path}: line 4, column 7: not valid YAML: ")
    assert first.endswith("(while parsing a flow sequence that starts at line 3, column 9)")
    assert snippet == [
        "    3 |   size: [4, 4",
        "      |         ^ a flow sequence starts here",
        "    4 | robots: []",
        "      |       ^",
    ]


def test_duplicate_key_points_at_the_second_one(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("name: a\narena: {size: [2, 2]}\nname: b\n", encoding="utf-8")
    assert _message(path).splitlines() == [
        f"{path}: line 3, column 1: not valid YAML: found duplicate key 'name'; a key may "
        "appear only once in a mapping",
        "    3 | name: b",
        "      | ^",
    ]


def test_merge_keys_load(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(
        "name: merged\narena: {size: [4, 4]}\n"
        "robot_defaults: &r {start: [1, 1, 0], mass: 2.0}\n"
        "robots:\n  - {<<: *r, name: a}\n"
        "  - {<<: *r, name: b, start: [3, 3, 0], path: [[3, 2]]}\n",
        encoding="utf-8")
    raw, _ = read_raw(path)
    del raw["robot_defaults"]  # a place for the anchor; not a scenario key
    scenario = load_scenario(raw)
    assert [(r.name, r.start, r.mass) for r in scenario.robots_resolved()] == [
        ("a", (1.0, 1.0, 0.0), 2.0), ("b", (3.0, 3.0, 0.0), 2.0)]


def test_a_file_over_the_size_limit_is_refused_unread(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("# " + "x" * 200 + "\n", encoding="utf-8")
    monkeypatch.setattr(loader, "MAX_FILE_BYTES", 100)
    message = _message(path)
    assert message == (f"{path}: the file has 203 bytes; allowed: at most 100 bytes (0 MiB)")


def test_not_utf8_names_the_byte_and_line(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_bytes(b"name: a\ndescription: caf\xe9\n")
    assert _message(path) == f"{path}: not a text (UTF-8) file: byte 0xe9 on line 2 is not UTF-8"


@pytest.mark.parametrize(("content", "expected"), [
    ("", "file is empty"),
    ("# only a comment\n", "file is empty"),
    ("- a\n", "top level must be a mapping"),
])
def test_files_that_are_not_scenarios(content: str, expected: str, tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(content, encoding="utf-8")
    assert expected in _message(path)

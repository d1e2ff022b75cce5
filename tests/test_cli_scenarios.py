"""``robotarena validate | schema | list`` from the command line: exit codes and messages."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from cli_support import run_cli

from robotarena.scenarios.loader import builtin_names, load_scenario

Writer = Callable[..., Path]




def good() -> dict[str, Any]:
    return {
        "name": "two",
        "duration": 3.0,
        "arena": {"size": [4.0, 4.0]},
        "robots": [
            {"name": "a", "start": [0.5, 0.5, 0.0], "path": [[3.5, 0.5]]},
            {"name": "b", "start": [0.5, 1.5, 0.0]},
            {"name": "c", "start": [0.5, 2.5, 0.0]},
        ],
    }


def test_validate_prints_a_summary(monkeypatch: pytest.MonkeyPatch,
                                   capsys: pytest.CaptureFixture[str],
                                   write_scenario: Writer) -> None:
    code, out, _ = run_cli(["validate", str(write_scenario(good()))], monkeypatch, capsys)
    assert code == 0
    assert out.strip() == ("ok: two: 3 robots, duration 3 s, dt 0.001 s, arena 4 x 4 m, "
                           "0 obstacles")


def test_validate_builtin_by_name(monkeypatch: pytest.MonkeyPatch,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["validate", "swap_circle"], monkeypatch, capsys)
    assert code == 0 and out.startswith("ok: swap_circle: 8 robots")


def _broken(kind: str) -> dict[str, Any]:
    data = good()
    robots = data["robots"]
    if kind == "unknown_key":
        robots[2]["control"] = {"polar": {"kp_linaer": 1.0}}
    elif kind == "bad_gain":
        robots[2]["control"] = {"polar": {"kp_linear": -0.5}}
    elif kind == "nan":
        data["dt"] = float("nan")
    elif kind == "unstable":
        robots[1]["linear_friction"] = 2000.0
    elif kind == "overlap":
        robots[1]["start"] = [0.6, 0.6, 0.0]
    elif kind == "outside":
        robots[1]["start"] = [4.2, 1.5, 0.0]
    elif kind == "waypoint":
        robots[0]["path"] = [[1.0, 1.0], [1.0, 5.0]]
    return data


CLI_ERRORS = {
    "unknown_key": ["robots[2].control.polar.kp_linaer", "did you mean 'kp_linear'?"],
    "bad_gain": ["robots[2].control.polar.kp_linear: must be >= 0", "got -0.5"],
    "nan": ["dt: must be a finite number", "nan"],
    "unstable": ["robots[1]: robot 'b': b*dt/M = 2000*0.001/1 = 2 >= 1", "unstable"],
    "overlap": ["robots[1].start", "'a' at (0.5, 0.5) and 'b' at (0.6, 0.6) overlap"],
    "outside": ["robots[1].start: robot 'b' at (4.2, 1.5)", "not fully inside"],
    "waypoint": ["robots[0].path[1]: waypoint of robot 'a' (1, 5) is outside"],
}


@pytest.mark.parametrize("kind", sorted(CLI_ERRORS))
def test_validate_errors_exit_2(kind: str, monkeypatch: pytest.MonkeyPatch,
                                capsys: pytest.CaptureFixture[str],
                                write_scenario: Writer) -> None:
    path = write_scenario(_broken(kind))
    code, out, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2 and out == ""
    assert err.startswith(f"error: {path}: ")
    for text in CLI_ERRORS[kind]:
        assert text in err


@pytest.mark.parametrize(("content", "expected"), [
    (None, "no such file"),
    ("", "file is empty"),
    ("name: [unclosed\n", "not valid YAML"),
    ("- just\n- a list\n", "top level must be a mapping"),
    ("name: a\nname: b\n", "duplicate key 'name'"),
])
def test_unreadable_files_exit_2(content: str | None, expected: str, tmp_path: Path,
                                 monkeypatch: pytest.MonkeyPatch,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "scenario.yaml"
    if content is not None:
        path.write_text(content, encoding="utf-8")
    code, _, err = run_cli(["validate", str(path)], monkeypatch, capsys)
    assert code == 2
    assert f"{path}: " in err and expected in err


def test_unknown_builtin_suggests_a_name(monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["validate", "crosing"], monkeypatch, capsys)
    assert code == 2 and "did you mean 'crossing'?" in err and "swarm" in err


def test_validate_with_set(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
                           write_scenario: Writer) -> None:
    path = str(write_scenario(good()))
    code, out, _ = run_cli(["validate", path, "--set", "duration=7"], monkeypatch, capsys)
    assert code == 0 and "duration 7 s" in out
    code, _, err = run_cli(["validate", path, "--set", "defaults.mas=2"], monkeypatch, capsys)
    assert code == 2 and "did you mean 'mass'?" in err
    code, _, err = run_cli(["validate", path, "--set", "defaults.mass"], monkeypatch, capsys)
    assert code == 2 and "expected key=value" in err


def test_usage_errors_exit_2(monkeypatch: pytest.MonkeyPatch,
                             capsys: pytest.CaptureFixture[str]) -> None:
    assert run_cli(["validate"], monkeypatch, capsys)[0] == 2
    assert run_cli(["validate", "crossing", "--bogus"], monkeypatch, capsys)[0] == 2
    assert run_cli(["schema", "extra-arg"], monkeypatch, capsys)[0] == 2


def test_schema_is_json_schema_of_the_format(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["schema"], monkeypatch, capsys)
    assert code == 0
    schema = json.loads(out)
    assert schema["$schema"].startswith("https://json-schema.org/")
    assert {"name", "arena", "robots", "defaults", "dt"} <= set(schema["properties"])
    assert schema["additionalProperties"] is False
    assert set(schema["required"]) == {"name", "arena", "robots"}
    target = tmp_path / "scenario.schema.json"
    code, out, _ = run_cli(["schema", "--out", str(target)], monkeypatch, capsys)
    assert code == 0 and json.loads(target.read_text(encoding="utf-8")) == schema
    code, _, err = run_cli(["schema", "--out", str(tmp_path / "no" / "dir.json")],
                           monkeypatch, capsys)
    assert code == 2 and "cannot write" in err


def test_list_shows_every_builtin_with_its_description(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["list"], monkeypatch, capsys)
    assert code == 0
    starts = [line.split()[0] for line in out.splitlines() if not line.startswith(" ")]
    assert starts == builtin_names()
    assert "1000 robots" in out and "  4 robots" in out
    first_words = " ".join(load_scenario("corridor").description.split()[:4])
    assert first_words in out


def test_console_script_exit_status(write_scenario: Writer) -> None:
    path = write_scenario(_broken("overlap"))
    exe = Path(sys.executable).with_name("robotarena")
    result = subprocess.run([str(exe), "validate", str(path)], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 2 and "overlap at the start" in result.stderr


@pytest.mark.parametrize("markdown", [[], ["--markdown"]])
def test_schema_out_replaces_only_a_schema_or_guide_it_wrote(
        markdown: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    mine = tmp_path / "notes.md"
    for text in ("# my notes\n", '{"title": "not robotarena"}\n'):
        mine.write_text(text)
        code, _, err = run_cli(["schema", *markdown, "--out", str(mine)], monkeypatch, capsys)
        assert code == 2 and f"--out {mine} exists and is not a schema or guide" in err
        assert mine.read_text() == text
    own = tmp_path / "own.txt"
    for kind in ([], ["--markdown"], markdown):  # its own schema or guide is replaced
        assert run_cli(["schema", *kind, "--out", str(own)], monkeypatch, capsys)[0] == 0
    expected, _ = run_cli(["schema", *markdown], monkeypatch, capsys)[1:]
    assert own.read_text() == expected and sorted(tmp_path.iterdir()) == [mine, own]

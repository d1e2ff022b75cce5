"""The README's Python API script runs as printed, and does what its comments say."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def python_block(heading: str) -> str:
    """The first ```python block after the line ``heading`` in the README."""
    text = README.read_text(encoding="utf-8")
    start = text.index(f"\n{heading}\n")
    match = re.search(r"```python\n(.*?)```", text[start:], re.S)
    assert match is not None, f"no python block under {heading!r}"
    return match.group(1)


def test_python_api_script_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    code = python_block("## Python API")
    assert len(code.strip().splitlines()) <= 20
    namespace: dict[str, object] = {}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    out = capsys.readouterr().out
    run_dir = tmp_path / "runs" / "crossing-heavy"
    assert out.startswith("timed_out 3.0 s simulated") or out.startswith("completed")
    assert (run_dir / "animation.gif").is_file() and (run_dir / "report.html").is_file()
    image = namespace["image"]
    assert isinstance(image, np.ndarray) and image.dtype == np.uint8 and image.shape[2] == 3
    pose = namespace["sim"].pose  # type: ignore[attr-defined]
    assert pose.shape == (4, 3) and np.isfinite(pose).all()


def test_the_pure_pursuit_table_is_what_its_script_measures(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """The README's comparison table holds the numbers its script prints, to its digits."""
    monkeypatch.chdir(tmp_path)
    exec(compile(python_block("### Pure pursuit against the slides' follower on `seed_path`"),
                 "README.md", "exec"), {})  # noqa: S102 - our own README
    printed = capsys.readouterr().out.splitlines()
    measured = [re.findall(r"([\d.]+) (?:s|cm)", line) for line in printed]
    text = README.read_text(encoding="utf-8")
    table = text[text.index("| follower | completion (s)"):].split("\n\n")[0].splitlines()[2:]
    shown = [[cell.strip() for cell in row.split("|")[2:5]] for row in table]
    assert len(measured) == len(shown) == 4
    assert measured == shown


def test_the_scenario_paragraph_names_every_built_in() -> None:
    from robotarena.scenarios.loader import builtin_names

    text = README.read_text(encoding="utf-8")
    start = text.index("SCENARIO is a built-in name")
    paragraph = text[start:text.index(") or a YAML file", start)]
    assert [n for n in builtin_names() if f"`{n}`" not in paragraph] == []


def commands_block() -> dict[str, str]:
    """Each command's lines in the README's "## Commands" block (continuations joined)."""
    text = README.read_text(encoding="utf-8")
    start = text.index("\n## Commands\n")
    block = text[start:text.index("\nSCENARIO is a built-in name", start)]
    lines: dict[str, str] = {}
    command = ""
    for line in block.splitlines():
        if line.startswith("    robotarena "):
            command = line.split()[1]
            lines[command] = ""
        if command and line.startswith("    "):
            lines[command] += " " + line.split("#")[0]
    return lines


def test_the_commands_block_shows_every_option_of_every_command() -> None:
    """Each option in a command's --help (either side of a --x/--no-x pair) is in the block."""
    import typer

    from robotarena.scenarios.cli.main import app

    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    shown = commands_block()
    assert sorted(shown) == sorted(group.commands)
    for name, command in group.commands.items():
        options = [p for p in command.params if p.param_type_name == "option"]
        assert options or name == "list", name
        missing = [p.opts[0] for p in options
                   if not any(re.search(rf"(?<![\w-]){re.escape(o)}(?![\w-])", shown[name])
                              for o in p.opts + p.secondary_opts)]
        assert missing == [], name

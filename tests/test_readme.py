"""The README's Python API script runs as printed, and does what its comments say."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
CI = README.parent / ".ci" / "run"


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


def first_screen() -> list[str]:
    """The lines of the README's first ```bash block."""
    match = re.search(r"```bash\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert match is not None, "no bash block in the README"
    return match.group(1).strip().splitlines()


def test_the_first_screen_works_in_a_fresh_shell_as_written() -> None:
    """Nothing relies on an activated environment; a user's line installs no extras; CI
    installs the dev extra and runs the test line, and runs the first line as written."""
    user, developer = first_screen()
    for line in (user, developer):
        for command in re.split(r"\s*&&\s*", line):
            assert command.startswith((".venv/bin/", "python3 -m venv .venv")), command
    assert re.split(r"\s*&&\s*", user) == [
        "python3 -m venv .venv", ".venv/bin/pip install .",
        ".venv/bin/robotarena compare seed_trajectory"]  # fmt: skip
    assert re.split(r"\s*&&\s*", developer) == [
        ".venv/bin/pip install '.[dev]'", ".venv/bin/python -m pytest -q tests"]
    ci = CI.read_text(encoding="utf-8")
    assert "python -m pip install --quiet '.[dev]'" in ci
    assert "python -m pytest -q -p no:cacheprovider tests" in ci
    assert "FIRST_LINE=\"$(sed -n '/^```bash$/{n;p;q}' README.md)\"" in ci
    assert 'bash -c "$FIRST_LINE"' in ci


def test_the_first_screen_says_where_the_cross_check_writes() -> None:
    from robotarena.scenarios.cli.compare import default_compare_dir

    text = README.read_text(encoding="utf-8")
    said = re.search(r"`(runs/compare-seed_trajectory-<YYYYmmdd-HHMMSS>)/`", text)
    assert said is not None
    written = default_compare_dir("seed_trajectory").as_posix()
    assert re.fullmatch(r"runs/compare-seed_trajectory-\d{8}-\d{6}", written)
    assert said.group(1).replace("<YYYYmmdd-HHMMSS>", written[-15:]) == written
    assert "[docs/MODELS.md](docs/MODELS.md)" in text[:text.index("![")]


def test_the_extras_the_first_screen_names_exist_and_dev_is_not_a_users() -> None:
    import tomllib

    first = README.read_text(encoding="utf-8")
    first = first[:first.index("![")]
    extras = tomllib.loads((README.parent / "pyproject.toml").read_text(encoding="utf-8"))[
        "project"]["optional-dependencies"]
    named = re.findall(r"robotarena\[([a-z]+)\]", first)
    assert named and all(n in extras and n != "dev" for n in named)


def test_no_issue_numbers_or_internal_history_in_the_readme_or_docs() -> None:
    pages = [README, *sorted((README.parent / "docs").glob("*.md"))]
    for page in pages:
        text = page.read_text(encoding="utf-8")
        found = re.findall(r"(?i)\b(?:issue|session|round's|this round|each round)\b[^.\n]{0,30}",
                           text)  # fmt: skip
        assert found == [], (page.name, found)

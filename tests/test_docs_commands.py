"""Every ``robotarena COMMAND --option`` the README and docs/ show exists in that command's help.

The docs' Python snippets are run by their own tests; the shell lines are not (they run for
minutes), so a renamed or never-existing option would only be found by a user. This test
reads each command line out of the Markdown and asks the command itself.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from cli_support import run_cli

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
_COMMAND = re.compile(r"robotarena ([a-z]+)((?:[ \t]+(?!\|[ \t])[^\s`#]+)*)")
_OPTION = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*)")
_FENCE = re.compile(r"^```([^\n]*)\n(.*?)^```", re.S | re.M)
_SHELL = ("", "console", "bash", "sh", "shell", "text")
_SPAN = re.compile(r"`([^`\n]+)`")


def code_of(text: str) -> list[str]:
    """The shell code in a Markdown page: fenced shell blocks, indented lines and inline
    spans, with backslash-continued lines joined."""
    text = text.replace("\\\n", " ")
    code = [body for lang, body in _FENCE.findall(text) if lang.strip() in _SHELL]
    prose = _FENCE.sub("", text)
    code += [line for line in prose.splitlines() if line.startswith("    ")]
    code += _SPAN.findall(prose)
    return code


def documented() -> dict[tuple[str, str], str]:
    """(command, option) -> the first page showing it; option "" for the bare command."""
    found: dict[tuple[str, str], str] = {}
    for page in PAGES:
        for match in (m for code in code_of(page.read_text(encoding="utf-8"))
                      for m in _COMMAND.finditer(code)):
            command = match.group(1)
            found.setdefault((command, ""), page.name)
            for option in _OPTION.findall(match.group(2)):
                found.setdefault((command, option), page.name)
    return found


def test_the_docs_show_commands_at_all() -> None:
    shown = documented()
    assert ("run", "--report") in shown and ("sweep", "--grid") in shown
    assert ("bench", "--stages") in shown


@pytest.mark.parametrize(("command", "option"), sorted(documented()))
def test_a_documented_command_line_exists(command: str, option: str,
                                          monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("COLUMNS", "250")
    code, out, err = run_cli([command, "--help"], monkeypatch, capsys)
    assert code == 0, f"robotarena {command} (shown in {documented()[command, option]}): {err}"
    if option:
        assert re.search(rf"(?<![\w-]){re.escape(option)}(?![\w-])", out), (
            f"robotarena {command} {option} is shown in {documented()[command, option]} "
            "but is not an option of the command")

"""docs/CONTROLLERS.md, run as a student would: its files, commands and Python, in order.

Files are the code blocks after ``<!-- file: NAME -->``; commands the ``$ robotarena``
lines of ``console`` blocks; Python the blocks after ``<!-- run -->``. What the text says
they do is checked afterwards, and the PNG committed next to it is the frame they draw.
"""

from __future__ import annotations

import csv
import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from cli_support import run_cli
from PIL import Image

DOC = Path(__file__).resolve().parents[1] / "docs" / "CONTROLLERS.md"
FIGURE = DOC.parent / "controllers_tutorial.png"
BLOCK = re.compile(r"(?:<!-- (file: (?P<name>\S+)|run) -->\n)?```(?P<lang>\w+)\n(?P<body>.*?)```",
                   re.S)


def steps() -> list[tuple[str, str, str]]:
    """``(kind, name, text)`` in document order: kind ``file``, ``command`` or ``python``."""
    out: list[tuple[str, str, str]] = []
    for match in BLOCK.finditer(DOC.read_text(encoding="utf-8")):
        head, body = match.group(0), match.group("body")
        if match.group("name"):
            out.append(("file", match.group("name"), body))
        elif head.startswith("<!-- run -->"):
            out.append(("python", "", body))
        elif match.group("lang") == "console":
            out += [("command", "", line[2:]) for line in body.splitlines()
                    if line.startswith("$ ")]
    return out


def test_the_tutorial_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))  # `from go_to_goal import ...`, as python does
    done = []
    for kind, name, text in steps():
        if kind == "file":
            (tmp_path / name).write_text(text, encoding="utf-8")
        elif kind == "command":
            args = shlex.split(text)
            assert args[0] == "robotarena"
            code, _, err = run_cli(args[1:], monkeypatch, capsys)
            assert code == 0, f"{text}: {err}"
        else:
            exec(compile(text, str(DOC), "exec"), {"__name__": "__tutorial__"})  # noqa: S102
        done.append(kind)
    assert done.count("file") == 2 and done.count("command") == 3 and done.count("python") == 3
    printed = capsys.readouterr().out

    # step 3: every robot completes after about 9 s, without a collision
    robots = json.loads((tmp_path / "runs/tutorial/summary.json").read_text())["robots"]
    assert {r["status"] for r in robots.values()} == {"completed"}
    assert all(r["collisions"] == 0 for r in robots.values())
    assert all(8.0 < r["completion_time"] < 10.0 for r in robots.values())
    assert (tmp_path / "runs/tutorial/report.html").is_file()
    # step 5: without caution they bump into each other, with it they do not
    with open(tmp_path / "sweeps/caution/results.csv", newline="", encoding="utf-8") as fh:
        rows = {float(r["defaults.control.params.caution"]): r for r in csv.DictReader(fh)}
    assert int(rows[0.0]["collisions"]) > 0 and int(rows[0.6]["collisions"]) == 0
    # step 6: the object from Python drives the robots home
    assert "completed ['completed', 'completed', 'completed', 'completed']" in printed
    # ORCA: the head-on pair and the circle swap print what the text says
    text = " ".join(DOC.read_text(encoding="utf-8").split())
    pair = re.search(r"It prints `(\[\[.*?\]\])` and `(completed 16 robots, 0 collisions)`",
                     text)
    assert pair is not None
    assert pair.group(1) in " ".join(printed.split()) and pair.group(2) in printed

    # step 4: the figure in docs/ is that frame (allowing small changes of the drawing)
    drawn = np.asarray(Image.open(tmp_path / "tutorial_frame.png").convert("RGB"))
    shown = np.asarray(Image.open(FIGURE).convert("RGB"))
    assert drawn.shape == shown.shape == (600, 600, 3)
    same = np.all(drawn == shown, axis=2).mean()
    assert same > 0.98, (f"docs/{FIGURE.name} differs from the tutorial's frame in "
                         f"{100 * (1 - same):.1f}% of its pixels; regenerate it with the "
                         "tutorial's step 4 and copy tutorial_frame.png over it")


def test_the_error_the_tutorial_quotes_is_the_one_you_get(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    for kind, name, text in steps():
        if kind == "file":
            (tmp_path / name).write_text(text, encoding="utf-8")
    code, _, err = run_cli(["validate", "tutorial.yaml", "--set",
                            "defaults.control.params.speed=1"], monkeypatch, capsys)
    assert code == 2
    assert "error: tutorial.yaml: defaults.control.params:" in err
    assert "GoToGoal: got an unexpected keyword argument 'speed'; its signature is " \
           "GoToGoal(v_max: float = 0.5," in " ".join(err.split())

"""docs/LEARNING.md's Python, run as written, and the learning example's short version."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

pytest.importorskip("gymnasium")
pytest.importorskip("pettingzoo")

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "LEARNING.md"
RUN = re.compile(r"<!-- run -->\n```python\n(?P<body>.*?)```", re.S)


def test_the_learning_doc_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    blocks = [m.group("body") for m in RUN.finditer(DOC.read_text(encoding="utf-8"))]
    assert len(blocks) == 4
    for body in blocks:
        exec(compile(body, str(DOC), "exec"), {"__name__": "__doc__"})  # noqa: S102
    printed = capsys.readouterr().out.splitlines()
    assert printed[0] == "(4,) [-2. -2.] [2. 2.]"
    assert printed[1].startswith("True True ") and printed[1].endswith(" (400, 400, 3)")
    assert printed[2] == "episodes/episode_000000 True"
    assert printed[3].startswith("['east', 'north', 'south', 'west'] []")
    assert printed[4] == "(8, 4, 19) (8, 4, 2)"
    assert printed[5] == "(8, 4) (8,) (8, 4)"


def test_the_learning_example_beats_the_random_policy(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(ROOT / "examples"))
    sys.modules.pop("train_navigation", None)
    from train_navigation import train

    _, history = train(generations=3, population=8, episodes=2, eval_episodes=8, seed=0,
                       log=None)
    assert history.random_success == 0.0
    assert history.success[-1] >= 0.25  # 3 of 8 held-out episodes reach their goal
    assert history.mean_return[-1] > history.random_return + 1.0

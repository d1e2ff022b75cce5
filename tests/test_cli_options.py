"""Options several commands share, as the user typed them."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_support import run_cli


@pytest.mark.parametrize("args", [["run", "crossing"], ["compare", "crossing"],
                                  ["sweep", "crossing", "--grid", "defaults.mass=1"],
                                  ["schema"], ["render", "RUN"], ["report", "RUN"]])
def test_an_empty_out_is_named_as_written(args: list[str], tmp_path: Path,
                                          monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.chdir(tmp_path)
    args = ["runs/r1" if a == "RUN" else a for a in args]  # refused before it is read
    code, out, err = run_cli([*args, "--out", ""], monkeypatch, capsys)
    assert code == 2 and out == ""
    assert err.startswith("error: --out '' is not allowed") and "'.'" not in err
    assert list(tmp_path.iterdir()) == []

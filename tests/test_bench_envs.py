"""``robotarena bench --envs``: the environments' table and JSON rows."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_support import run_cli

pytest.importorskip("gymnasium")


def test_bench_envs_prints_both_tables_and_writes_json(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "envs.json"
    code, text, _ = run_cli(["bench", "--envs", "--env-pairs", "1x1,2x3", "--seconds", "0.05",
                             "--repeats", "1", "--json", str(out)], monkeypatch, capsys)
    assert code == 0
    assert "env-steps/s" in text and "one space" in text
    rows = json.loads(out.read_text())
    envs = [r for r in rows if r["kind"] == "envs"]
    assert [(r["agents"], r["worlds"], r["dt"]) for r in envs] == [
        (1, 1, 0.01), (2, 3, 0.01), (1, 1, 0.05), (2, 3, 0.05)]
    for r in envs:
        assert r["env_steps_per_s"] > 0 and r["memory_per_world_mb"] > 0
        assert r["agent_steps_per_s"] == pytest.approx(r["env_steps_per_s"] * r["agents"])
    layouts = [r for r in rows if r["kind"] == "envs_layout"]
    assert [r["agents"] for r in layouts] == [1, 2]
    assert all(r["one_space"] > 0 and r["space_each"] > 0 for r in layouts)


@pytest.mark.parametrize("pairs", ["1x0", "ax2", "3", "1x1e308", "-1x2"])
def test_bench_envs_rejects_bad_pairs(pairs: str, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["bench", "--envs", "--env-pairs", pairs], monkeypatch, capsys)
    assert code == 2 and "is not AGENTSxWORLDS" in err


@pytest.mark.parametrize("pairs", ["16x4096", "1x9223372036854775808"])
def test_bench_envs_refuses_more_robots_than_a_process_holds(
        pairs: str, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(["bench", "--envs", "--env-pairs", pairs], monkeypatch, capsys)
    assert code == 2 and "robots; at most 50,000 agents x worlds" in err
    assert "Traceback" not in err

"""The streaming recorders: parts that always read, one file at the end, faults that lose at
most the last few seconds (a failed write, a full disk, SIGKILL)."""

from __future__ import annotations

import errno
import json
import os
import resource
import signal
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
import pytest
from fault_support import ROBOTARENA, forever, start, wait_for

from robotarena.scenarios.loader import load_scenario
from robotarena.scenarios.run.runner import run_scenario
from robotarena.world.record import recorder as recorder_module
from robotarena.world.record.recorder import TRAJECTORY_COLUMNS, EventRecorder, TrajectoryRecorder

NAMES = ["a", "b", "c"]


def _tick(k: int) -> list[np.ndarray]:
    return [np.full(3, k + 0.1 * j) + np.arange(3) for j in range(len(TRAJECTORY_COLUMNS) - 1)]


def _record(rec: TrajectoryRecorder, ticks: range, rate: float = 100.0) -> None:
    for k in ticks:
        rec.record(k / rate, _tick(k))


def _expected_x(ticks: int) -> np.ndarray:
    return np.concatenate([_tick(k)[0] for k in range(ticks)])


def test_parts_always_read_and_close_into_one_file_of_whole_row_groups(tmp_path: Path) -> None:
    path = tmp_path / "trajectory.parquet"
    rec = TrajectoryRecorder(path, NAMES, ticks_per_group=40, flush_seconds=0.5)
    spans = []
    for k in range(230):
        rec.record(k / 100.0, _tick(k))
        on_disk = pq.read_table(path)  # a directory of parts, readable at every tick
        assert on_disk.num_rows == rec.rows_written
        assert rec.rows_written >= 3 * (k + 1) - 3 * 51  # at most 0.5 s + a tick behind
    for part in sorted(path.glob("part-*.parquet")):
        t = pq.read_table(part).column("t").to_numpy()
        spans.append((t.size // 3, t.max() - t.min()))
    assert spans[0] == (1, 0.0)  # the first tick alone, at once
    assert max(span for _, span in spans) <= 0.5
    rec.close()
    rec.close()
    assert path.is_file() and not rec.segmented
    meta = pq.ParquetFile(path).metadata
    assert [meta.row_group(i).num_rows for i in range(meta.num_row_groups)] == [120] * 5 + [90]
    table = pq.read_table(path)
    assert table.column("robot").to_pylist() == NAMES * 230
    assert np.array_equal(table.column("x").to_numpy(), _expected_x(230))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trajectory.parquet"]


def test_parts_are_cut_every_few_mb(tmp_path: Path) -> None:
    rec = TrajectoryRecorder(tmp_path / "t.parquet", NAMES, flush_bytes=3 * 10 * 8 * 7)
    assert rec.ticks_per_part == 7
    _record(rec, range(30))
    assert rec.parts == 1 + 4 and rec.rows_written == 3 * 29


def _disk_full_at_part(number: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """Make the ``number``-th Parquet part written fail half-way, as on a full disk."""
    real = pq.write_table
    calls = []

    def full_disk(table: Any, where: Any, **kwargs: Any) -> None:
        calls.append(where)
        if len(calls) == number:
            Path(where).write_bytes(b"PAR1 half a part")
            raise OSError(errno.ENOSPC, "No space left on device")
        real(table, where, **kwargs)

    monkeypatch.setattr(recorder_module.pq, "write_table", full_disk)


def test_a_failed_part_write_raises_once_and_keeps_the_parts_before(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _disk_full_at_part(3, monkeypatch)
    path = tmp_path / "trajectory.parquet"
    rec = TrajectoryRecorder(path, NAMES, flush_seconds=0.1)
    with pytest.raises(OSError, match="No space"):
        _record(rec, range(40))
    rec.record(1.0, _tick(100))  # a failed recorder records nothing more, quietly
    rec.close()
    assert rec.segmented and rec.parts == 2
    assert sorted(p.name for p in path.iterdir()) == ["part-000000.parquet",
                                                      "part-000001.parquet"]
    assert np.array_equal(pq.read_table(path).column("x").to_numpy(), _expected_x(12))


def test_a_failed_merge_raises_once_and_leaves_the_parts(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "trajectory.parquet"
    rec = TrajectoryRecorder(path, NAMES, flush_seconds=0.1)
    _record(rec, range(40))

    class FullDisk(pq.ParquetWriter):  # the merged file does not fit
        def write_table(self, *_: Any, **__: Any) -> None:
            raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(recorder_module.pq, "ParquetWriter", FullDisk)
    with pytest.raises(OSError, match="No space"):
        rec.close()
    rec.close()
    assert rec.segmented and path.is_dir()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["trajectory.parquet"]
    assert np.array_equal(pq.read_table(path).column("x").to_numpy(), _expected_x(40))


class _FullAfter:
    """A file that takes ``room`` more bytes, writes part of the next chunk, then fails."""

    def __init__(self, inner: Any, room: int) -> None:
        self.inner, self.room = inner, room

    def write(self, data: Any) -> int:
        if len(data) > self.room:
            self.inner.write(bytes(data[:self.room // 2 + 1]))
            raise OSError(errno.ENOSPC, "No space left on device")
        self.room -= len(data)
        return int(self.inner.write(data))

    def fileno(self) -> int:
        return int(self.inner.fileno())

    def close(self) -> None:
        self.inner.close()


def test_a_failed_event_write_is_cut_back_to_whole_lines(tmp_path: Path) -> None:
    path = tmp_path / "events.csv"
    events = EventRecorder(path, dt=0.001)
    events.add(0.5, "completed", "a")
    events.flush()
    events._file = _FullAfter(events._file, room=10)  # type: ignore[assignment]
    events.add(0.6, "completed", "b")
    with pytest.raises(OSError, match="No space"):
        events.flush()
    events.add(0.7, "completed", "c")
    events.close()
    assert path.read_text() == "t,kind,robot,other,impulse\n0.5,completed,a,,0.0\n"


def test_a_failed_write_ends_the_run_failed_with_what_was_recorded(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _disk_full_at_part(3, monkeypatch)
    result = run_scenario(load_scenario(forever(tmp_path)), tmp_path / "run")
    assert result.status == "failed"
    assert result.message.startswith("writing trajectory.parquet failed (No space left on "
                                     "device) at t = 4.100 s, and the run stopped there")
    assert "a directory of 2 Parquet parts" in result.message
    assert [r["status"] for r in result.summary["robots"].values()] == ["failed", "parked"]
    t = pq.read_table(tmp_path / "run" / "trajectory.parquet").column("t").to_numpy()
    assert np.unique(t).max() == pytest.approx(2.05)  # the last 2 s are lost, no more


def test_a_full_disk_ends_the_cli_run_failed_without_a_traceback(tmp_path: Path) -> None:
    # ulimit -f: the parts (about 10 kB) fit, the whole file at the end does not
    def small_files() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (16_000, 16_000))

    out = tmp_path / "run"
    proc = subprocess.run([*ROBOTARENA, "run", str(forever(tmp_path)), "--duration", "16",
                           "--out", str(out), "--no-progress"], preexec_fn=small_files,
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 1, proc.stderr
    assert proc.stdout.startswith("failed: forever on engine, 16.000 s simulated")
    assert "writing trajectory.parquet failed (File too large)" in proc.stderr
    assert "Traceback" not in proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["run"]["status"] == "failed"
    t = np.unique(pq.read_table(out / "trajectory.parquet").column("t").to_numpy())
    assert t[0] == 0.0 and t[-1] == 16.0 and t.size == 321  # every tick is kept, in parts
    assert (out / "events.csv").read_text().endswith("\n")


def test_sigkill_leaves_a_partial_folder_that_reads_to_the_last_part(tmp_path: Path) -> None:
    proc = start("run", str(forever(tmp_path)), "--out", str(tmp_path / "run"),
                 "--no-progress")
    parts = wait_for(str(tmp_path / ".run.partial-*/trajectory.parquet/part-*.parquet"), 3)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=60)
    partial = Path(parts[0]).parents[1]
    assert partial.name == f".run.partial-{proc.pid}"
    assert json.loads((partial / ".robotarena").read_text())["robotarena"] == "run"
    t = np.unique(pq.read_table(partial / "trajectory.parquet").column("t").to_numpy())
    assert t[0] == 0.0 and t[-1] >= 4.0 and np.allclose(np.diff(t), 0.05)
    text = (partial / "events.csv").read_text()
    assert text.startswith("t,kind,robot,other,impulse\n") and text.endswith("\n")


def test_columns_from_buffers_equal_pa_array() -> None:
    import pyarrow as pa

    names = ["a", "bé", "", "robot_0003"]
    column = recorder_module.string_column(names, 3)
    assert column.equals(pa.array(names * 3, type=pa.string()))
    assert recorder_module.string_column([], 5).equals(pa.array([], type=pa.string()))
    values = np.array([[0.5, np.nan, -np.inf], [1e-300, 2.0, 3.0]])
    floats = recorder_module.float_column(values[:, 1])  # a strided view
    expected = pa.array(values[:, 1])
    assert floats.type == expected.type and floats.null_count == expected.null_count == 0
    assert floats.to_numpy().tobytes() == expected.to_numpy().tobytes()  # NaN included


def test_a_run_does_not_import_pandas(tmp_path: Path) -> None:
    # pa.array and pq.read_table import pandas when it is installed: 0.5 s of start-up
    code = ("import sys\n"
            "from robotarena.scenarios.loader import load_scenario\n"
            "from robotarena.scenarios.run.runner import run_scenario\n"
            f"scenario = load_scenario('seed_trajectory', ['duration=0.05'])\n"
            f"run_scenario(scenario, {str(tmp_path / 'r')!r})\n"
            "assert 'pandas' not in sys.modules, 'pandas was imported'\n")
    done = subprocess.run([ROBOTARENA[0], "-c", code], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, done.stderr[-800:]

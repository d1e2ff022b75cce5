"""SHA-256 digests that tie a run directory's files to its ``summary.json``.

A run records, under ``summary.json``'s ``files``, the SHA-256 and size of
``scenario.yaml``, ``trajectory.parquet``, ``events.csv`` (and ``sensors.parquet`` when
recorded) as written. ``render`` and ``report`` check them before reading, so a file
changed afterwards (a flipped bit, an edit) or copied in from another run is refused with
the file named, instead of being drawn as if it were this run's. ``summary.json`` itself
is covered by the SHA-256 of its bytes, ``summary_sha256`` in the directory's
``.robotarena`` marker (written after it). Digests are required: a run directory without
them (written before they existed, or not by robotarena) is refused unless the reader is
told not to verify (``--no-verify``).
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from robotarena.scenarios.errors import UserError

DIGESTED = ("scenario.yaml", "trajectory.parquet", "events.csv", "sensors.parquet")
"""The files of a run directory whose digests ``summary.json`` records."""

CHUNK = 1 << 20


def sha256_file(path: Path) -> str:
    """Hex SHA-256 of the file at ``path``."""
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        while block := handle.read(CHUNK):
            digest.update(block)
    return digest.hexdigest()


def file_digests(run_dir: Path) -> dict[str, dict[str, Any]]:
    """``{name: {"sha256": hex, "bytes": size}}`` for each of :data:`DIGESTED` that is a
    regular file in ``run_dir`` (a trajectory left as a folder of parts is not)."""
    found: dict[str, dict[str, Any]] = {}
    for name in DIGESTED:
        path = run_dir / name
        if path.is_file():
            found[name] = {"sha256": sha256_file(path), "bytes": path.stat().st_size}
    return found


def text_sha256(text: str) -> str:
    """Hex SHA-256 of ``text`` as UTF-8 (how robotarena writes it)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


NO_VERIFY = "--no-verify (verify=False) reads it without these checks"


def verify_summary(run_dir: Path, data: bytes, marker: Mapping[str, Any] | None) -> None:
    """Raise a UserError unless ``data`` (the bytes of ``run_dir``'s ``summary.json``) has
    the SHA-256 that ``marker`` (its ``.robotarena`` marker) records."""
    path = run_dir / "summary.json"
    expected = marker.get("summary_sha256") if marker is not None else None
    if marker is None and (run_dir / ".robotarena").is_file():
        try:  # there but unreadable: say so rather than that it is missing
            (run_dir / ".robotarena").open("rb").close()
        except OSError as exc:
            raise UserError(f"cannot read {run_dir / '.robotarena'}: "
                            f"{exc.strerror or exc}") from None
    if not isinstance(expected, str):
        where = "no .robotarena marker" if marker is None else "its .robotarena marker has none"
        raise UserError(f"{path}: no digest to check it against ({where}): the run was written "
                        f"before robotarena recorded digests, or not by robotarena; {NO_VERIFY}")
    actual = hashlib.sha256(data).hexdigest()
    if actual != expected:
        raise UserError(f"{path}: its SHA-256 ({actual[:12]}...) is not the one the "
                        f".robotarena marker records ({expected[:12]}...): the summary was "
                        f"changed after the run; {NO_VERIFY}")


def verify_digests(run_dir: Path, summary: Mapping[str, Any]) -> None:
    """Raise a UserError naming the first file of ``run_dir`` whose digest differs from the
    one ``summary`` (its ``summary.json``) records, that it does not record, or, if it
    records none, the summary."""
    files = summary.get("files")
    if files is None:
        raise UserError(f"{run_dir / 'summary.json'}: no 'files' digests: the run was written "
                        f"before robotarena recorded them, or not by robotarena; {NO_VERIFY}")
    if not isinstance(files, Mapping):
        raise UserError(f"{run_dir / 'summary.json'}: 'files' is {files!r}, expected a "
                        "mapping of file names to their sha256")
    for name, recorded in files.items():
        expected = recorded.get("sha256") if isinstance(recorded, Mapping) else None
        path = run_dir / str(name)
        if not isinstance(expected, str):
            raise UserError(f"{run_dir / 'summary.json'}: files.{name} has no sha256")
        if not path.is_file():
            raise UserError(f"{path}: missing, but summary.json records it")
        try:
            actual = sha256_file(path)
        except OSError as exc:
            raise UserError(f"cannot read {path}: {exc.strerror or exc}") from None
        if actual != expected:
            raise UserError(f"{path}: its SHA-256 ({actual[:12]}...) is not the one "
                            f"summary.json records ({expected[:12]}...): the file was "
                            "changed after the run, or comes from another run")
    for name in DIGESTED:
        if name not in files and (run_dir / name).is_file():
            raise UserError(f"{run_dir / name}: summary.json records no digest of it: the "
                            "file was added after the run, or comes from another run")

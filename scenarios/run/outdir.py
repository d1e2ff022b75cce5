"""Output directories: what ``--out`` may name, the marker, the temporary name, the final rename.

robotarena writes every output directory (a run's, a comparison's, a sweep's) with a small
marker file, :data:`MARKER`, a JSON object ``{"robotarena": KIND, "version": ..., "pid": ...,
"host": ...}`` with KIND ``run``, ``compare`` or ``sweep``. The marker is how a later command
knows that a directory is one robotarena may replace. The rules for ``--out``:

- a new path, or an empty directory, is written (its parent is created);
- an existing run or compare directory (one with the marker, or a run directory written
  before markers existed) is replaced only with ``--force``, and only if it holds nothing
  but what robotarena writes in one of its kind (:func:`foreign_entries`);
- never replaced, with or without ``--force``: ``.``, ``..`` and ``""``; the current
  directory or one of its parents; a symbolic link; a file, device, FIFO or socket; a
  directory without the marker; a run or compare directory holding anything else (a
  user's notes, a folder of scripts: the refusal names the first few); a sweep directory;
  a directory that holds the scenario file being run.

A run is written under ``.<name>.partial-<pid>`` beside the target (``.partial-<pid>-<hash>``
when that would be longer than a file name may be; the marker goes in first, and at the end
again with ``summary_sha256``, the digest of ``summary.json``) and renamed onto it at the
end. The rename is exclusive: if another process put
something at the target meanwhile, this run's data stays in its ``.partial`` folder and the
command says so (exit status 2) instead of deleting the other result. A ``.partial``
folder whose process is gone is a stale one (a run killed by SIGKILL or a crash): ``run``
reports them, a sweep removes its own.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import socket
import stat
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from robotarena.scenarios.errors import UserError
from robotarena.scenarios.guard.readfile import read_own_json
from robotarena.scenarios.guard.safeio import TEMP_PATTERN, write_file

if TYPE_CHECKING:
    from robotarena.scenarios.schema import Scenario


MARKER = ".robotarena"
"""The marker file robotarena writes in every output directory it creates."""

REPLACEABLE_KINDS = ("run", "compare")
"""Kinds of output directory that ``--force`` may replace (a sweep directory never is)."""

RUN_FILES = frozenset({"scenario.yaml", "summary.json", "events.csv", "animation.mp4",
                       "animation.gif", "report.html", "run.mcap"})
"""Plain files robotarena writes in a run directory (``run``, ``render``, ``report``,
``export``)."""

PARQUET_NAMES = frozenset({"trajectory.parquet", "sensors.parquet"})
"""A run's Parquet outputs: one file, or while (or if) the run is cut short a folder of
``part-NNNNNN.parquet`` files (see :mod:`robotarena.world.record.recorder`)."""

COMPARE_FILES = frozenset({"compare.json", "paths.png", "error_vs_time.png",
                           "convergence.png", "report.html"})
"""Plain files ``compare`` (and ``report`` of a compare directory) write."""

FRAMES_DIR = "frames"
FRAME_RE = re.compile(r"^frame_\d{6,}\.png$")
PART_RE = re.compile(r"^\.?part-\d{6,}\.parquet$")  # hidden while being written
LEFTOVER_RE = re.compile(r"^\.(?:(?:trajectory|sensors)\.parquet\.(?:merged|parts)"
                         r"|(?:report\.html|run\.mcap)\.[^/]*\.tmp)$|^" + TEMP_PATTERN + "$")
"""What a run cut short may leave: a Parquet merge in progress, a report being written."""

def data_names(kind: str) -> frozenset[str]:
    """The names in an output directory of ``kind`` that a report written there must not
    take (all robotarena writes there but ``report.html``)."""
    files = RUN_FILES | PARQUET_NAMES | {FRAMES_DIR} if kind == "run" else COMPARE_FILES
    return (files | {MARKER}) - {"report.html"}


FOREIGN_LISTED = 5
"""Entries robotarena did not write that a refusal names (then how many more)."""
PARTIAL_RE = re.compile(r"^\.(?:(?P<name>.+)\.)?partial-(?P<pid>\d+)(?:-[0-9a-f]{8})?$")
NAME_MAX = 255
"""Bytes a file name may have (Linux, macOS); a longer ``.NAME.partial-PID`` becomes
``.partial-PID-HASH``."""
MARKER_MAX_BYTES = 4096


def write_marker(directory: Path, kind: str, **extra: object) -> None:
    """Write :data:`MARKER` into ``directory`` (``extra`` are further keys: a run's
    ``summary_sha256``, a sweep run's ``depends``); a UserError if that fails."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        release = version("robotarena")
    except PackageNotFoundError:
        release = "unknown"
    data = {"robotarena": kind, "version": release, "pid": os.getpid(),
            "host": socket.gethostname(), **extra}
    write_file(directory / MARKER, json.dumps(data) + "\n", "output marker")


def update_marker(directory: Path, **extra: object) -> None:
    """Add ``extra`` to the marker of ``directory`` (written again, by rename)."""
    marker = read_marker(directory) or {"robotarena": "run"}
    keep = {k: v for k, v in marker.items()
            if k not in ("robotarena", "version", "pid", "host")}
    write_marker(directory, str(marker["robotarena"]), **{**keep, **extra})


def partial_name(out: Path, word: str = "partial") -> str:
    """The temporary name a run or compare writing ``out`` uses beside it:
    ``.NAME.partial-PID``, or ``.partial-PID-HASH`` when that would be too long a name
    (``word`` replaced for the old directory moved aside)."""
    import hashlib

    name = f".{out.name}.{word}-{os.getpid()}"
    if len(os.fsencode(name)) <= NAME_MAX:
        return name
    digest = hashlib.sha256(os.fsencode(out.name)).hexdigest()[:8]
    return f".{word}-{os.getpid()}-{digest}"


def read_marker(directory: Path) -> dict[str, object] | None:
    """The marker of ``directory`` as a mapping, or None if it has none (or a broken one)."""
    data = read_own_json(directory / MARKER, MARKER_MAX_BYTES)
    if not isinstance(data, dict) or not isinstance(data.get("robotarena"), str):
        return None
    return data


def lstat_or_none(path: Path, problem: str) -> os.stat_result | None:
    """``os.lstat(path)``, None if nothing is there; any other failure is a UserError
    ``problem: why``."""
    try:
        return os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise UserError(f"{problem}: {exc.strerror or exc}") from None


def _regular(path: Path) -> bool:
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except OSError:
        return False


def _real_dir(path: Path) -> bool:
    try:
        return stat.S_ISDIR(os.lstat(path).st_mode)
    except OSError:
        return False


def _foreign_in(folder: Path, pattern: re.Pattern[str], prefix: str) -> list[str]:
    """Entries of ``folder`` that are not regular files named like ``pattern``."""
    try:
        entries = sorted(folder.iterdir())
    except OSError:
        return [prefix]
    return [f"{prefix}/{p.name}" for p in entries
            if not (pattern.match(p.name) and _regular(p))]


def foreign_entries(directory: Path, kind: str) -> list[str]:
    """What in ``directory`` robotarena does not write in an output directory of ``kind``
    (``run`` or ``compare``), as paths relative to it, sorted; empty if it wrote it all.

    A run directory may hold :data:`RUN_FILES`, :data:`PARQUET_NAMES` (files or folders of
    parts) and ``frames/`` of ``frame_NNNNNN.png``; a compare directory
    :data:`COMPARE_FILES`; both the marker and what a command cut short leaves
    (:data:`LEFTOVER_RE`). Files must be regular files (a symbolic link is foreign) and
    folders real folders.
    """
    files = RUN_FILES if kind == "run" else COMPARE_FILES
    found: list[str] = []
    for entry in sorted(directory.iterdir()):
        name = entry.name
        if name == MARKER or name in files or LEFTOVER_RE.match(name):
            if _regular(entry) or name.endswith(".parts") and _real_dir(entry):
                continue
        elif kind == "run" and name in PARQUET_NAMES:
            if _regular(entry):
                continue
            if _real_dir(entry):
                found += _foreign_in(entry, PART_RE, name)
                continue
        elif kind == "run" and name == FRAMES_DIR and _real_dir(entry):
            found += _foreign_in(entry, FRAME_RE, name)
            continue
        found.append(name + ("/" if _real_dir(entry) else ""))
    return found


def _is_legacy_run(directory: Path) -> bool:
    """A run directory written before markers: only run files, and robotarena's summary."""
    try:
        summary = json.loads((directory / "summary.json").read_text(encoding="utf-8"))
        versions = summary["run"]["versions"]
        foreign = foreign_entries(directory, "run")
    except (OSError, ValueError, KeyError, TypeError):
        return False
    return not foreign and isinstance(versions, dict) and "robotarena" in versions


def output_kind(directory: Path) -> str | None:
    """``run``, ``compare`` or ``sweep`` if robotarena wrote ``directory``, else None."""
    marker = read_marker(directory)
    if marker is not None:
        return str(marker["robotarena"])
    if (directory / "sweep.json").is_file() and (directory / "runs").is_dir():
        return "sweep"
    return "run" if _is_legacy_run(directory) else None


def _not_a_directory(mode: int) -> str:
    for test, what in ((stat.S_ISREG, "a file"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return what
    return "not a directory"


def source_files(scenario: Scenario) -> list[Path]:
    """The file a loaded scenario came from (none for a mapping): ``--out`` never holds it."""
    source = getattr(scenario, "source", None)
    if source is None:
        return []
    path = Path(source[1])
    return [path] if path.is_file() else []


def _contains(directory: Path, inner: Path) -> bool:
    return inner == directory or directory in inner.parents


def check_target(out: Path, *, force: bool, protect: Sequence[Path] = ()) -> None:
    """Raise a UserError naming ``out`` and why, unless a run or compare may write it.

    See the module docstring for the rules; ``protect`` are files that must survive (the
    scenario file being run).
    """
    text = str(out)
    if out.name in ("", ".", ".."):
        raise UserError(f"--out {text!r} is not allowed: give a directory by name "
                        "(e.g. runs/crossing), not '.', '..' or an empty path")
    info = lstat_or_none(out, f"--out {text}: cannot look at it")
    if info is not None and stat.S_ISLNK(info.st_mode):
        raise UserError(f"--out {text} is a symbolic link; robotarena never replaces a link "
                        "(or what it points to): give the real directory")
    if info is not None and not stat.S_ISDIR(info.st_mode):
        raise UserError(f"--out {text} is {_not_a_directory(info.st_mode)}, not a directory; "
                        "robotarena replaces only empty directories and its own output "
                        "directories: choose another --out")
    resolved = out.resolve()
    if _contains(resolved, Path.cwd().resolve()):
        raise UserError(f"--out {text} is the current directory or one of its parents; "
                        "choose a directory inside it, e.g. runs/NAME")
    for path in protect:
        if _contains(resolved, path.resolve()):
            raise UserError(f"--out {text} holds the scenario file {path}; robotarena never "
                            "replaces it: choose another --out")
    if info is None or not any(out.iterdir()):
        return
    kind = output_kind(out)
    if kind is None:
        raise UserError(f"--out {text} is not empty and robotarena did not write it (no "
                        f"{MARKER} marker); --force replaces only empty directories and "
                        "robotarena output directories: choose another --out")
    if kind not in REPLACEABLE_KINDS:
        raise UserError(f"--out {text} is a robotarena {kind} directory; run and compare "
                        "never replace one: choose another --out")
    foreign = foreign_entries(out, kind)
    if foreign:
        more = len(foreign) - FOREIGN_LISTED
        listed = ", ".join(foreign[:FOREIGN_LISTED]) + (f" and {more} more" if more > 0 else "")
        raise UserError(f"--out {text} is a robotarena {kind} directory but also holds what "
                        f"robotarena did not write there: {listed}; it never replaces such a "
                        "directory, even with --force: move them out or choose another --out")
    if not force:
        raise UserError(f"--out {text} is an existing robotarena {kind} directory; use "
                        "--force to replace it or --out to choose another")


def prepare_out_dir(out: Path, force: bool, kind: str = "run",
                    protect: Sequence[Path] = ()) -> Path:
    """Check ``out`` (:func:`check_target`) and return a fresh temporary directory beside it,
    holding the marker of ``kind``."""
    check_target(out, force=force, protect=protect)
    parent = out.parent
    tmp = parent / partial_name(out)
    if os.path.lexists(tmp):
        raise UserError(f"cannot write --out {out}: {tmp} exists (kept from an earlier run "
                        "with this process id); look at it, then rename or remove it")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp.mkdir()
    except OSError as exc:
        raise UserError(f"cannot write --out {out}: {exc.strerror or exc}") from None
    try:
        write_marker(tmp, kind)
    except UserError:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return tmp


def finish_out_dir(tmp: Path, out: Path, force: bool = False) -> None:
    """Rename the completed ``tmp`` onto ``out``, exclusively.

    ``out`` is checked again (it may have changed while the run went on); an old output
    directory is moved aside and deleted only once the new one is in place. If ``out``
    is taken meanwhile (another run finished first), a UserError says so and ``tmp`` is
    kept. OSError only from the file system itself.
    """
    try:
        check_target(out, force=force)
    except UserError:
        raise UserError(f"--out {out} changed while this run was going (another run "
                        "finished there first?); it was not replaced, and this run's data is "
                        f"kept in {tmp}") from None
    aside: Path | None = None
    if out.is_dir() and any(out.iterdir()):
        aside = out.parent / partial_name(out, "replaced")
        os.rename(out, aside)
    try:
        os.rename(tmp, out)  # onto a missing or empty directory only
    except OSError as exc:
        if aside is not None:
            with contextlib.suppress(OSError):
                os.rename(aside, out)
            shutil.rmtree(aside, ignore_errors=True)  # not restored: --force replaced it
        if out.exists():
            raise UserError(f"--out {out} changed while this run was going (another run "
                            "finished there first?); it was not replaced, and this run's data "
                            f"is kept in {tmp}") from None
        raise exc
    if aside is not None:
        shutil.rmtree(aside, ignore_errors=True)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie, dead but not yet reaped, does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as handle:
            return handle.read().rpartition(")")[2].split()[:1] != ["Z"]
    except OSError:
        return True  # no /proc: assume it runs


def stale_partials(directory: Path) -> list[Path]:
    """``.NAME.partial-PID`` folders in ``directory`` written on this host by a robotarena
    process that is no longer running (sorted)."""
    found: list[Path] = []
    host = socket.gethostname()
    try:
        entries = sorted(directory.iterdir())
    except OSError:
        return found
    for entry in entries:
        match = PARTIAL_RE.match(entry.name)
        if match is None or entry.is_symlink() or not entry.is_dir():
            continue
        marker = read_marker(entry)
        if marker is None or marker.get("host") != host:
            continue
        pid = int(match.group("pid"))
        if pid != os.getpid() and not _alive(pid):
            found.append(entry)
    return found

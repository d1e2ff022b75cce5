"""Writing outputs so that they cannot be redirected: a temporary name, then a rename.

Every file robotarena writes (a run's files, frames, videos, pages, tables, ``bench
--json``, ``schema --out``) goes through this module. A file is written under a short
temporary name in the target's own directory (``.ra-XXXXXXXX.tmp`` plus the target's
suffix, created exclusively, so never through an existing name) and renamed onto the
target when complete: a reader never sees half a file, and the rename replaces the
directory entry itself, never what a symbolic link there points to. Before writing, and
again just before the rename, the target is looked at with ``lstat``: a symbolic link
(or anything but a regular file) where an output goes is a
:class:`~robotarena.scenarios.errors.UserError` naming it (exit status 2), so the link's
target is never touched. Output folders (``frames/``, a sweep's ``runs/``) are checked
the same way: a link there is refused, not followed.

``--out`` and the other output paths expand a leading ``~`` (:func:`output_path`) and are
made absolute when a command starts, so a controller that changes the working directory
does not move them.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
from collections.abc import Iterator
from pathlib import Path
from typing import NoReturn

from robotarena.scenarios.errors import UserError

TEMP_PREFIX = ".ra-"
"""Temporary files are ``.ra-XXXXXXXX.tmp`` (plus the target's suffix): short, so a
target name of up to 255 bytes still has a temporary name the file system allows."""
TEMP_PATTERN = r"\.ra-[A-Za-z0-9_]+\.tmp(?:\.[A-Za-z0-9]+)?"
"""A regular expression for those names (what an interrupted write may leave)."""


def output_path(path: Path | str) -> Path:
    """``path`` with a leading ``~`` expanded and made absolute (not resolved: a link in a
    parent folder stays the user's choice)."""
    return Path(os.path.abspath(os.path.expanduser(str(path))))


def followed(path: Path | str) -> Path:
    """``path``, or where it points when it is itself a symbolic link: a run directory named
    through a link the user made (``latest -> runs/x``) gets its outputs in the real one."""
    return Path(os.path.realpath(path)) if os.path.islink(path) else Path(path)


def _what(mode: int) -> str:
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    if stat.S_ISDIR(mode):
        return "a directory"
    for test, what in ((stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return what
    return "not a regular file"


def lstat_output(path: Path, what: str = "output") -> os.stat_result | None:
    """``os.lstat(path)`` or None when nothing is there; a UserError if it cannot be looked
    at."""
    try:
        return os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise UserError(f"cannot write output to {path} ({what}): "
                        f"{exc.strerror or exc}") from None


def check_file_target(path: Path, what: str = "output") -> bool:
    """Raise a UserError unless ``path`` is free or a regular file (which a write replaces);
    True when it exists. A symbolic link there is refused, whatever it points to."""
    info = lstat_output(path, what)
    if info is None:
        return False
    if stat.S_ISLNK(info.st_mode):
        raise UserError(f"{path} is a symbolic link; robotarena never writes an {what} through "
                        "a link (nor replaces one): remove the link or write elsewhere")
    if not stat.S_ISREG(info.st_mode):
        raise UserError(f"cannot write the {what} {path}: it is {_what(info.st_mode)}, not a "
                        "file robotarena writes")
    return True


def output_dir(path: Path, what: str = "output folder") -> Path:
    """Create the folder ``path`` (and its parents) if missing and return it; a UserError if
    ``path`` itself is a symbolic link or not a directory (links in its parents are the
    user's own choice and followed)."""
    info = lstat_output(path, what)
    if info is not None and stat.S_ISLNK(info.st_mode):
        raise UserError(f"{path} is a symbolic link; robotarena never writes into an {what} "
                        "through a link: remove the link or write elsewhere")
    if info is not None and not stat.S_ISDIR(info.st_mode):
        raise UserError(f"cannot write output to {path}: it is {_what(info.st_mode)}, not a "
                        "directory")
    if info is None:
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"cannot write output to {path}: {exc.strerror or exc}") from None
        if os.path.islink(path):  # put there meanwhile
            raise UserError(f"{path} is a symbolic link; robotarena never writes into an "
                            f"{what} through a link")
    return path


_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_CREATE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | _NOFOLLOW | getattr(os, "O_CLOEXEC", 0)
_TRIES = 100


class AtomicFile:
    """A fresh temporary file (:attr:`path`) beside ``target``, renamed onto it by
    :meth:`commit` or removed by :meth:`discard`.

    The target is checked (:func:`check_file_target`) when this is made and again just
    before the rename. The temporary file is created exclusively (``O_CREAT | O_EXCL |
    O_NOFOLLOW``: never through an existing name or a link) with the permissions a new file
    gets (0666 minus the umask); :attr:`fd` is its open descriptor until :meth:`close_fd`.
    OSError while creating or renaming is a UserError naming ``target``.
    """

    def __init__(self, target: Path, what: str = "output") -> None:
        self.target = Path(target)
        self.what = what
        check_file_target(self.target, what)
        suffix = ".tmp" + self.target.suffix
        for _ in range(_TRIES):
            name = self.target.parent / f"{TEMP_PREFIX}{secrets.token_hex(4)}{suffix}"
            try:
                self.fd: int | None = os.open(name, _CREATE, 0o666)
                break
            except FileExistsError:
                continue
            except OSError as exc:
                raise UserError(f"cannot write the {what} {self.target}: "
                                f"{exc.strerror or exc}") from None
        else:
            raise UserError(f"cannot write the {what} {self.target}: no free temporary name")
        self.path = name
        self.done = False

    def close_fd(self) -> None:
        """Close :attr:`fd` (a library then writes :attr:`path` by name)."""
        if self.fd is not None:
            fd, self.fd = self.fd, None
            os.close(fd)

    def commit(self) -> Path:
        """Rename the written temporary file onto the target (once); returns the target."""
        if self.done:
            return self.target
        try:
            self.close_fd()
            check_file_target(self.target, self.what)
            os.replace(self.path, self.target)
        except BaseException as exc:
            self._fail(exc)
        self.done = True
        return self.target

    @contextlib.contextmanager
    def writing(self) -> Iterator[AtomicFile]:
        """A block that writes the temporary file: renamed onto the target when the block
        ends without an exception, removed otherwise (an OSError raised in the block
        becomes a UserError naming the target)."""
        try:
            yield self
        except BaseException as exc:
            self._fail(exc)
        self.commit()

    def _fail(self, exc: BaseException) -> NoReturn:
        """The temporary file removed, then ``exc`` raised again (an OSError as a
        UserError naming the target)."""
        self.discard()
        if isinstance(exc, OSError):
            raise UserError(f"cannot write the {self.what} {self.target}: "
                            f"{exc.strerror or exc}") from None
        raise exc

    def discard(self) -> None:
        """Remove the temporary file; the target stays as it was."""
        self.done = True
        with contextlib.suppress(OSError):
            self.close_fd()
        with contextlib.suppress(OSError):
            os.unlink(self.path)


@contextlib.contextmanager
def atomic_target(target: Path, what: str = "output") -> Iterator[Path]:
    """An :class:`AtomicFile` as a block: yields the temporary path to write, renamed onto
    ``target`` when the block ends without an exception, removed otherwise (an OSError
    raised in the block becomes a UserError naming ``target``)."""
    file = AtomicFile(target, what)
    file.close_fd()
    with file.writing():
        yield file.path


def write_file(target: Path, data: bytes | str, what: str = "output") -> Path:
    """Write ``data`` (str as UTF-8) to ``target`` through an :class:`AtomicFile`; returns
    it."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    file = AtomicFile(target, what)
    with file.writing():
        view = memoryview(raw)
        while view:
            assert file.fd is not None
            view = view[os.write(file.fd, view):]
    return file.target

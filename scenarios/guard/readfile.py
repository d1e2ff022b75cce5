"""Reading an input file the user named (a scenario, a controller file) without hanging.

Opening a FIFO for reading blocks until a writer appears, and a device can stream forever;
:func:`read_regular` opens without blocking, checks on the open descriptor that the file is
a regular file (no race between a check and the open) and only then reads it.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
         (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
         (stat.S_ISSOCK, "a socket"))


class NotRegularFileError(OSError):
    """The path names something other than a regular file; the message says what."""


class TooLargeError(OSError):
    """The regular file has more than the limit's bytes (``size``), told before reading."""

    def __init__(self, size: int) -> None:
        self.size = size
        super().__init__(f"{size} bytes")


def kind_of(mode: int) -> str:
    """What a file of ``st_mode`` ``mode`` is, in words (``a FIFO (named pipe)``)."""
    return next((name for test, name in KINDS if test(mode)), "not a regular file")


def read_regular(path: str | os.PathLike[str], limit: int) -> bytes:
    """Up to ``limit + 1`` bytes of regular file ``path`` (one more than ``limit`` tells
    the caller it grew past it while read). NotRegularFileError for a directory, FIFO,
    device or socket and TooLargeError for a file over ``limit`` bytes, before anything
    is read; other OSErrors as the system raises them."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except IsADirectoryError:
        raise NotRegularFileError("is a directory, not a file") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise NotRegularFileError(f"is {kind_of(info.st_mode)}, not a regular file")
        if info.st_size > limit:
            raise TooLargeError(info.st_size)
        chunks = []
        left = limit + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


def read_own_json(path: Path, limit: int) -> object | None:
    """The JSON value in ``path`` when it is a regular file (not a link) of at most
    ``limit`` bytes that parses; None otherwise (how robotarena looks at a file it may have
    written before deciding to replace it)."""
    try:
        info = os.lstat(path)
        if not stat.S_ISREG(info.st_mode) or info.st_size > limit:
            return None
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None

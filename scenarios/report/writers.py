"""Frame sinks: numbered PNG files, MP4 (imageio + imageio-ffmpeg, libx264) and GIF (Pillow).

Every writer takes (height, width, 3) uint8 RGB frames through ``write`` and
finishes with ``close``; ``paths`` lists the files it has written. Files are written under
a temporary name and renamed into place (:mod:`robotarena.scenarios.guard.safeio`): a symbolic
link where a frame, a video or the frames folder goes is refused, never followed; a video
cut short (``abort``) leaves no file.
"""

from __future__ import annotations

import contextlib
import struct
import zlib
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from robotarena.scenarios.guard.safeio import (
    AtomicFile,
    check_file_target,
    lstat_output,
    output_dir,
    write_file,
)

RGBFrame = NDArray[np.uint8]

PNG_COMPRESSION = 1  # zlib level for frames: fast; the "up" filter keeps files small anyway
MP4_PARAMS = ("-preset", "superfast", "-crf", "20")  # x264: fast; flat drawings stay sharp


def _png_chunk(tag: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(data, zlib.crc32(tag)) & 0xFFFFFFFF
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", crc)


def encode_png(rgb: RGBFrame, level: int = PNG_COMPRESSION) -> bytes:
    """A PNG file (8-bit RGB) for ``rgb`` of shape (height, width, 3), zlib ``level`` 0-9.

    Rows use PNG's "up" filter computed with numpy; at level 1 this is several
    times faster than Pillow's adaptive filtering and about as small for rendered frames.
    """
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"frame: expected a (height, width, 3) uint8 array, got "
                         f"{rgb.shape} {rgb.dtype}")  # fmt: skip
    h, w, _ = rgb.shape
    flat = rgb.reshape(h, w * 3)
    raw = np.empty((h, w * 3 + 1), dtype=np.uint8)
    raw[:, 0] = 2  # filter type "up": each byte minus the byte above it
    raw[0, 1:] = flat[0]
    np.subtract(flat[1:], flat[:-1], out=raw[1:, 1:])
    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", header)
            + _png_chunk(b"IDAT", zlib.compress(raw.data, level)) + _png_chunk(b"IEND", b""))


class FrameWriter(Protocol):
    """What the render loop writes frames into."""

    paths: list[Path]  # files written so far
    label: str  # "PNG", "MP4", "GIF"
    target: Path  # the frames directory or the video file
    count: int  # frames accepted so far

    def write(self, rgb: RGBFrame) -> None:
        """Add one frame."""

    def close(self) -> None:
        """Finish the output (safe to call twice)."""

    def abort(self) -> None:
        """Stop without finishing: a video leaves no file."""


def check_targets(targets: list[Path]) -> None:
    """Before any writer starts: each video path free or a regular file, each frames folder
    free or a real folder whose ``frame_*.png`` are regular files; else a UserError naming
    the link (or other thing) in the way, so nothing is removed or half-written."""
    for target in targets:
        if target.suffix in (".mp4", ".gif"):
            check_file_target(target, "video")
            continue
        if lstat_output(target, "frames folder") is None:
            continue
        output_dir(target, "frames folder")  # a link or a file there is refused
        for path in sorted(target.glob("frame_*.png")):
            check_file_target(path, "frame")


class PngFrameWriter:
    """Writes ``frame_000000.png``, ``frame_000001.png``, ... into ``directory``.

    Old ``frame_*.png`` files there are removed first, so the directory holds one rendering.
    """

    label = "PNG"

    def __init__(self, directory: Path, level: int = PNG_COMPRESSION) -> None:
        self.target = directory
        self.level = level
        output_dir(directory, "frames folder")
        old = sorted(directory.glob("frame_*.png"))
        for path in old:  # a link among them is refused before any is removed
            check_file_target(path, "frame")
        for path in old:
            path.unlink()
        self.paths: list[Path] = []
        self.count = 0

    def write(self, rgb: RGBFrame) -> None:
        """Write the next numbered frame."""
        path = self.target / f"frame_{self.count:06d}.png"
        write_file(path, encode_png(rgb, self.level), "frame")
        self.paths.append(path)
        self.count += 1

    def close(self) -> None:
        """Nothing is buffered."""

    def abort(self) -> None:
        """The frames written so far stay."""


def _even(rgb: RGBFrame) -> RGBFrame:
    """Pad an odd width or height by one edge pixel: yuv420p needs even sizes."""
    h, w, _ = rgb.shape
    if h % 2 == 0 and w % 2 == 0:
        return rgb
    return np.pad(rgb, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")


class Mp4Writer:
    """H.264 MP4 (libx264, yuv420p) at ``fps``; an odd width or height is padded by one pixel."""

    label = "MP4"

    def __init__(self, path: Path, fps: float) -> None:
        import imageio.v2 as imageio

        self.target = path
        self.paths: list[Path] = []
        self.count = 0
        self._file = AtomicFile(path, "video")
        self._file.close_fd()  # ffmpeg writes it by name
        # Any: imageio's writers are untyped
        self._writer: Any = imageio.get_writer(
            str(self._file.path), format="FFMPEG", mode="I", fps=fps, codec="libx264",
            pixelformat="yuv420p", macro_block_size=1, quality=None,
            ffmpeg_params=list(MP4_PARAMS), ffmpeg_log_level="error",
        )  # fmt: skip

    def write(self, rgb: RGBFrame) -> None:
        """Encode one frame."""
        if not self.paths:
            self.paths.append(self.target)
        self._writer.append_data(_even(rgb))
        self.count += 1

    def close(self) -> None:
        """Flush the encoder and finish the file."""
        if self._writer is not None:
            writer, self._writer = self._writer, None
            try:
                writer.close()
            except BaseException:
                self._file.discard()
                raise
            if self.paths:
                self._file.commit()
        self._file.discard()

    def abort(self) -> None:
        """Stop encoding and leave no file (the target stays as it was)."""
        if self._writer is not None:
            writer, self._writer = self._writer, None
            with contextlib.suppress(Exception):
                writer.close()
        self._file.discard()


class GifWriter:
    """Animated GIF (Pillow) at ``fps``, looping; each frame gets its own 256-colour palette.

    GIF stores delays in 1/100 s, so the played rate is rounded; Pillow keeps
    every frame in memory until ``close`` (about width * height bytes each), and
    merges consecutive identical frames into one longer frame.
    """

    label = "GIF"

    def __init__(self, path: Path, fps: float) -> None:
        self.target = path
        self.paths: list[Path] = []
        self.count = 0
        self.duration_ms = 1000.0 / fps
        self._frames: list[Any] = []
        self._closed = False
        output_dir(path.parent)
        check_file_target(path, "video")

    def write(self, rgb: RGBFrame) -> None:
        """Quantise and keep one frame."""
        from PIL import Image

        image = Image.fromarray(np.ascontiguousarray(rgb), mode="RGB")
        self._frames.append(image.quantize(256, method=Image.Quantize.FASTOCTREE))
        self.count += 1

    def close(self) -> None:
        """Write the file."""
        if self._closed or not self._frames:
            self._closed = True
            return
        self._closed = True
        first, rest = self._frames[0], self._frames[1:]
        self._frames = []
        file = AtomicFile(self.target, "video")
        file.close_fd()  # Pillow writes it by name
        try:
            first.save(file.path, format="GIF", save_all=True, append_images=rest,
                       duration=self.duration_ms, loop=0, optimize=False)  # fmt: skip
        except BaseException:
            file.discard()
            raise
        file.commit()
        self.paths.append(self.target)

    def abort(self) -> None:
        """Drop the frames kept: no file is written."""
        self._closed = True
        self._frames = []

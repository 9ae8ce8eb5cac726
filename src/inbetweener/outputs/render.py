"""Rendering a scene to files: one PNG, a PNG sequence, a GIF, or an H.264 / VP9 video.

Frames are drawn by :mod:`.pool` and written in order by :mod:`.encode`; an interrupted
sequence resumes with ``resume=True``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from ..errors import InputError
from ..fileio import write_atomic
from .encode import _video, gif_bytes, png_bytes
from .pool import _frames, _prefetch


class Progress:
    """A one-line progress bar on stderr: frames done, frames/s and time left."""

    def __init__(self, total: int, stream=None):
        # the stream is looked up when the bar starts, not when this module was imported
        self.total, self.stream, self.start, self.done = total, stream or sys.stderr, time.perf_counter(), 0

    def step(self):
        self.done += 1
        elapsed = time.perf_counter() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else 0.0
        bar = "#" * int(30 * self.done / self.total)
        end = "\n" if self.done == self.total else ""
        if self.stream.isatty() or end:
            self.stream.write(f"\r[{bar:<30s}] {self.done}/{self.total} frames  {rate:.1f} frames/s  {left:.0f} s left{end}")
            self.stream.flush()


def render(scene, output: str, workers: int = 1, frames: tuple[int, int] | None = None,
           frame: int | None = None, scale: float = 1.0, resume: bool = False, progress: bool = True,
           motion_blur: int = 1) -> int:
    """Render a loaded ``scene`` to ``output``; returns the number of frames."""
    times_all = scene.frame_times()
    out = Path(output)
    suffix = out.suffix.lower()
    if frame is not None:
        if suffix != ".png":
            raise InputError("one frame is rendered to a .png file", "frame")
        if not 0 <= frame < len(times_all):
            raise InputError(f"{frame} is outside the scene's {len(times_all)} frames (0..{len(times_all) - 1})", "frame")
        indices = [frame]
    else:
        a, b = frames if frames is not None else (0, len(times_all))
        if not 0 <= a < b <= len(times_all):
            raise InputError(f"{a}:{b} is outside the scene's {len(times_all)} frames", "frames")
        indices = list(range(a, b))
    pattern = None
    if suffix == "" or "%" in out.name:
        pattern = str(out / "frame_%04d.png") if "%" not in out.name else str(out)
        if resume:
            indices = [i for i in indices if not os.path.exists(pattern % i)]
    elif suffix not in (".png", ".gif", ".mp4", ".webm"):
        raise InputError(f"unsupported output {out.suffix!r}: use .png, a folder or name_%04d.png, .gif, .mp4 or .webm")
    bar = Progress(len(indices)) if progress and indices else None
    times = [float(times_all[i]) for i in indices]
    workers = min(workers, max(len(times) // 4, 1))
    yuv = suffix in (".mp4", ".webm") and pattern is None  # the drawing side converts, the encoder only encodes
    from ..render.raster import frame_size

    w, h = (n // 2 * 2 for n in frame_size(scene, scale))  # even, as to_yuv420p crops
    stream = _frames(scene, times, workers, scale, motion_blur, yuv, frame_bytes=w * h * 3 // 2)
    if suffix == ".png" and pattern is None:
        write_atomic(out, png_bytes(next(stream)))
    elif pattern is not None:
        for i, img in zip(indices, stream):
            write_atomic(pattern % i, png_bytes(img))
            if bar:
                bar.step()
    elif suffix == ".gif":
        images = []
        for img in stream:
            images.append(img)
            if bar:
                bar.step()
        write_atomic(out, gif_bytes(images, scene.fps))
    else:
        _video(out, _prefetch(stream), scene.fps, "libx264" if suffix == ".mp4" else "libvpx-vp9", bar)
    return len(indices)

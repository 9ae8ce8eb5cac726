"""Rendering a scene to files: one PNG, a PNG sequence, a GIF, or an H.264 / VP9 video.

Frames are drawn by :mod:`.pool` and written in order by :mod:`.encode`; an interrupted
sequence resumes with ``resume=True``.
"""

from __future__ import annotations

import os
import re
import sys
import time
from pathlib import Path

from ..errors import InputError
from ..fileio import write_atomic
from .encode import CODECS, _video, gif_bytes, png_bytes
from .pool import _prefetch, film_frames, release_shared_memory


class Progress:
    """A one-line progress bar on stderr: frames done, frames/s and time left."""

    def __init__(self, total: int, stream=None, unit: str = "frames"):
        # the stream is looked up when the bar starts, not when this module was imported
        self.total, self.stream, self.start, self.done = total, stream or sys.stderr, time.perf_counter(), 0
        self.unit = unit

    def step(self):
        self.update(self.done + 1)

    def update(self, done: int, note: str = ""):
        """``done`` frames so far; ``note``: what else to show (a cluster's workers and their chunks)."""
        self.done = done
        elapsed = time.perf_counter() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else 0.0
        bar = "#" * int(30 * self.done / self.total)
        end = "\n" if self.done == self.total else ""
        tty = self.stream.isatty()
        if tty or end:
            note = f"  {note}" if note and not end else ""
            clear = "\033[K" if tty else ""  # a shorter line overwrites all of the longer one
            self.stream.write(
                f"\r[{bar:<30s}] {self.done}/{self.total} {self.unit}  {rate:.1f} {self.unit}/s  {left:.0f} s left{note}{clear}{end}"
            )
            self.stream.flush()


def require_drawable(scene, file: str) -> None:
    """Refuse a scene that has nothing to draw (no object with a shape): its film would be blank."""
    if not any(obj.shape for obj in scene.objects):
        raise InputError("the scene has no object with a 'shape' to draw", file=file)


def keeps_alpha(kind: str, scene) -> bool:
    """Whether a ``kind`` output keeps the scene's transparency: VP9 does (yuva420p); H.264 has none."""
    from ..render.raster import transparent

    return kind == "webm" and transparent(scene)


def render(
    scene,
    output: str,
    workers: int = 1,
    frames: tuple[int, int] | None = None,
    frame: int | None = None,
    scale: float = 1.0,
    resume: bool = False,
    progress: bool | Progress = True,
    motion_blur: int = 1,
) -> int:
    """Render a loaded ``scene`` to ``output``; returns the number of frames.  ``workers``: at most
    that many worker processes, started when the drawing is slower than the output (see
    :func:`.pool.film_frames`).  ``progress``: a bar on stderr (True), none, or a :class:`Progress` of
    one's own to watch (the studio's render button)."""
    out = Path(output)
    kind, pattern = output_kind(out)
    indices = frame_indices(scene.frame_count(), frame, frames, single=kind == "png")
    if kind == "sequence":
        indices = _resumable(scene, pattern, indices, scale, motion_blur, resume)
    bar = progress if isinstance(progress, Progress) else Progress(len(indices)) if progress and indices else None
    workers = min(workers, max(len(indices) // 4, 1))
    from ..render.raster import frame_size

    alpha = keeps_alpha(kind, scene)
    yuv = kind in ("mp4", "webm") and not alpha  # the drawing side converts, the encoder only encodes
    frame_size(scene, scale)  # a frame larger than a render may draw is refused before any work
    stream = film_frames(scene, indices, workers, scale, motion_blur, yuv, video=kind in CODECS)
    try:
        if kind == "png" and str(output) == "-":
            sys.stdout.buffer.write(png_bytes(next(stream)))
            sys.stdout.buffer.flush()
        elif kind == "png":
            write_atomic(out, png_bytes(next(stream)))
        elif kind == "sequence":
            _write_sequence(pattern, indices, stream, bar)
        elif kind == "gif":
            images = []
            for img in stream:
                images.append(img)
                if bar:
                    bar.step()
            write_atomic(out, gif_bytes(images, scene.fps))
        else:
            _video(out, _prefetch(stream), scene.fps, CODECS[kind], bar, alpha=alpha)
    finally:
        release_shared_memory()  # however the render ends (a signal, a full disk)
    return len(indices)


def _write_sequence(pattern: str, indices: list[int], frames, bar, threads: int | None = None) -> None:
    """Each frame as its own PNG file (written atomically), compressed by up to ``threads`` threads
    (default: the cores): zlib releases the GIL, and one thread compressing 720p frames (~45 ms
    each) was what a sequence waited for.  An error stops the rest; the files already written stay,
    each whole (``--resume`` keeps them)."""
    from collections import deque
    from concurrent.futures import ThreadPoolExecutor

    threads = threads or min(os.cpu_count() or 1, 8)
    pool = ThreadPoolExecutor(threads, thread_name_prefix="png")
    pending: deque = deque()

    def finish_oldest():  # in order, so that the bar counts whole files and an error surfaces here
        pending.popleft().result()
        if bar:
            bar.step()

    try:
        for i, img in zip(indices, frames):
            pending.append(pool.submit(lambda path, img: write_atomic(path, png_bytes(img)), pattern % i, img))
            while len(pending) > 2 * threads or (pending and pending[0].done()):
                finish_oldest()
        while pending:
            finish_oldest()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _resumable(scene, pattern: str, indices: list[int], scale: float, motion_blur: int, resume: bool) -> list[int]:
    """The frames of a sequence still to draw.  The folder keeps the settings it was rendered with; a
    resume with other settings is refused, and a kept frame that does not decode at the render's size
    is drawn again."""
    import hashlib
    import json

    from ..render.raster import frame_size
    from ..scene.io import dumps

    folder = Path(pattern).parent
    if (folder.exists() or folder.is_symlink()) and not folder.is_dir():
        raise InputError(
            f"the output {str(folder)!r} is there and is not a folder: a name without an extension is a folder "
            "of frames; name a file with its extension (.png, .gif, .mp4, .webm)",
            "output",
        )
    settings = {
        "scale": scale,
        "motion_blur": motion_blur,
        "scene": hashlib.sha256(dumps(scene).encode()).hexdigest() if scene.model is not None else None,
    }
    record = folder / ".inbetweener-render.json"
    if resume and record.exists():
        try:
            before = json.loads(record.read_text())
        except (OSError, ValueError):
            before = {}
        changed = [k for k in settings if before.get(k) != settings[k]]
        if changed:
            what = ", ".join("the scene" if k == "scene" else f"{k.replace('_', '-')} {before.get(k)}" for k in changed)
            raise InputError(
                f"the frames in {str(folder)!r} were rendered with other settings ({what}); resume with "
                "the same ones, or render without --resume",
                "resume",
            )
    write_atomic(record, json.dumps(settings) + "\n")
    if not resume:
        return indices
    size = frame_size(scene, scale)
    return [i for i in indices if not _good_frame(pattern % i, size)]


def _good_frame(path: str, size: tuple[int, int]) -> bool:
    """A kept frame: a PNG that decodes whole, at the render's size."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            im.load()
            return im.size == size
    except (OSError, ValueError):
        return False


_FIELD = re.compile(r"%%|%0?\d*d|%")
VIDEO_SUFFIXES = {".png": "png", ".gif": "gif", ".mp4": "mp4", ".webm": "webm"}


def output_kind(out: Path) -> tuple[str, str | None]:
    """What ``out`` asks for: ``png`` (one frame; ``-``: to standard output), ``sequence`` (a folder, or a name with one ``%d`` /
    ``%04d`` field, ``%%`` for a percent sign), ``gif``, ``mp4`` or ``webm``; and the sequence's pattern."""
    if str(out) == "-":  # standard output: one PNG frame
        return "png", None
    fields = [f for f in _FIELD.findall(out.name) if f != "%%"]
    suffix = out.suffix.lower()
    if fields and fields != ["%"] * len(fields):
        if len(fields) != 1 or "%" in fields:
            raise InputError(
                f"{out.name!r} is not a frame-number pattern: it needs exactly one %d or %04d field "
                "(write %% for a percent sign)",
                "output",
            )
        if suffix != ".png":
            raise InputError(f"unsupported image format {out.suffix or '(none)'!r}: frame sequences are .png", "output")
        return "sequence", str(out)
    if suffix == "":
        return "sequence", str(out / "frame_%04d.png")
    if suffix not in VIDEO_SUFFIXES:
        raise InputError(
            f"unsupported output {out.suffix!r}: use .png, a folder or name_%04d.png, .gif, .mp4 or .webm", "output"
        )
    return VIDEO_SUFFIXES[suffix], None


def frame_indices(count: int, frame: int | None, frames: tuple | None, single: bool) -> list[int]:
    """The frames to draw: ``frame`` K, or ``frames`` (A, B) with B excluded (None: to the end), else all;
    a single-frame output gets frame K, or frame A, or frame 0."""
    if frame is not None:
        if frames is not None:
            raise InputError("give one frame or a range of frames, not both", "frame")
        if not 0 <= frame < count:
            raise InputError(f"{frame} is outside the scene's {count} frames (0..{count - 1})", "frame")
        return [frame]
    a, b = frames if frames is not None else (0, None)
    b = count if b is None else b
    if not 0 <= a < b <= count:
        raise InputError(
            f"{a}:{b} is not a range of the scene's {count} frames (0:{count}; A < B, B excluded)", "frames"
        )
    if single and frames is not None and b - a > 1:
        raise InputError(f"a .png holds one frame, not {b - a}: write to a folder or name_%04d.png", "frames")
    return [a] if single else list(range(a, b))

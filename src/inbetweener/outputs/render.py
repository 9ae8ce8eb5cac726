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
from .encode import png_bytes
from .pool import film_frames, release_shared_memory
from .writers import Writer, writer_for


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
                f"\r[{bar:<30s}] {self.done}/{self.total} {self.unit}  {rate:.1f} {self.unit}/s  {left:.0f} "
                f"s left{note}{clear}{end}"
            )
            self.stream.flush()


def require_drawable(scene, file: str) -> None:
    """Refuse a scene that has nothing to draw (no object with a shape): its film would be blank."""
    if not any(obj.shape for obj in scene.objects):
        raise InputError("the scene has no object with a 'shape' to draw", file=file)


def keeps_alpha(writer: Writer, scene) -> bool:
    """Whether the output keeps the scene's transparency: its writer holds alpha (VP9's yuva420p; H.264
    has none) and the canvas lets something through."""
    from ..render.raster import transparent

    return writer.alpha and transparent(scene)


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
    writer, pattern = writer_for(out)
    indices = frame_indices(scene.frame_count(), frame, frames, single=writer.kind == "png")
    if writer.kind == "sequence":
        indices = _resumable(scene, pattern, indices, scale, motion_blur, resume)
    bar = progress if isinstance(progress, Progress) else Progress(len(indices)) if progress and indices else None
    workers = min(workers, max(len(indices) // 4, 1))
    from ..render.raster import frame_size

    alpha = keeps_alpha(writer, scene)
    yuv = writer.video and not alpha  # the drawing side converts, the encoder only encodes
    frame_size(scene, scale)  # a frame larger than a render may draw is refused before any work
    stream = film_frames(scene, indices, workers, scale, motion_blur, yuv, video=writer.video)
    try:
        if writer.kind == "sequence":
            _write_sequence(pattern, indices, stream, bar)
        else:
            writer.write(output if str(output) == "-" else out, stream, scene.fps, bar, alpha=alpha)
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
    """The frames of a sequence still to draw.  The folder keeps the identity of the render that wrote
    it (:func:`.plan.identity`); a resume with another scene, assets, settings or versions is refused,
    and a kept frame that does not decode at the render's size is drawn again."""
    import json

    from ..render.raster import frame_size
    from .plan import identity

    folder = Path(pattern).parent
    if (folder.exists() or folder.is_symlink()) and not folder.is_dir():
        raise InputError(
            f"the output {str(folder)!r} is there and is not a folder: a name without an extension is a folder "
            "of frames; name a file with its extension (.png, .gif, .mp4, .webm)",
            "output",
        )
    settings = {"scale": scale, "motion_blur": motion_blur}
    record = folder / ".inbetweener-render.json"
    mine = identity(scene, "sequence", **settings)
    if resume and record.exists():
        try:
            before = json.loads(record.read_text())
        except (OSError, ValueError):
            before = {}
        before = before if isinstance(before, dict) else {}
        changed = [k for k in mine if before.get(k) != mine[k]]
        if changed:
            raise InputError(
                f"the frames in {str(folder)!r} were rendered with other settings ({_changes(changed, before, mine)}); "
                "resume with the same ones, or render without --resume",
                "resume",
            )
    write_atomic(record, json.dumps(mine, sort_keys=True) + "\n")
    if not resume:
        return indices
    size = frame_size(scene, scale)
    return [i for i in indices if not _good_frame(pattern % i, size)]


def _changes(changed: list[str], before: dict, now: dict) -> str:
    """What differs between two render identities, as a message names it."""
    out = []
    for k in changed:
        if k == "settings":
            was = before.get(k) if isinstance(before.get(k), dict) else {}
            out += [f"{n.replace('_', '-')} {was.get(n)}" for n, v in now[k].items() if was.get(n) != v]
        elif k == "versions":
            from .plan import version_difference

            was = before.get(k) if isinstance(before.get(k), dict) else {}
            out.append(version_difference(now[k], was, here="now") or "the versions")
        else:
            out.append({"scene": "the scene", "assets": "its assets", "writer": "the writer"}.get(k, k))
    return ", ".join(out)


def _good_frame(path: str, size: tuple[int, int]) -> bool:
    """A kept frame: a PNG that decodes whole, at the render's size."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            im.load()
            return im.size == size
    except (OSError, ValueError):
        return False


def output_kind(out: Path) -> tuple[str, str | None]:
    """The kind of writer ``out`` asks for (see :func:`.writers.writer_for`) and a sequence's pattern."""
    writer, pattern = writer_for(out)
    return writer.kind, pattern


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

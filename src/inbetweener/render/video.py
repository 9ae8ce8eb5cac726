"""Rendering a scene to files: one PNG, a PNG sequence, a GIF, or an H.264 / VP9 video.

Frames render in parallel worker processes, which receive the loaded scene by pickle (the file
is read once, by the caller), and are written in order, so the output is identical whatever the number of workers.  Every file is written
under a temporary name and renamed when complete; an interrupted sequence resumes with
``resume=True``.
"""

from __future__ import annotations

import io
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..fileio import write_atomic

_SCENE = None


def _init(scene, scale, motion_blur=1, yuv=False):
    global _SCENE
    _SCENE = (scene, scale, motion_blur, yuv)


def to_yuv420p(img: np.ndarray) -> np.ndarray:
    """An RGB(A) uint8 frame (cropped to even size) as FFmpeg's yuv420p planes, (3H/2, W) uint8 —
    FFmpeg's own conversion, so the video is the same wherever it runs; done by the render workers."""
    import av

    h, w = img.shape[0] // 2 * 2, img.shape[1] // 2 * 2
    rgb = np.ascontiguousarray(img[:h, :w, :3])
    return av.VideoFrame.from_ndarray(rgb, format="rgb24").reformat(format="yuv420p").to_ndarray()


def yuv_frame(planes: np.ndarray):
    """A PyAV yuv420p frame from (3H/2, W) planes, with the rows' padding zeroed.  PyAV's
    ``from_ndarray`` leaves that padding uninitialised and libx264 reads it, so the same frames gave
    different videos from run to run; with the padding set, they give the same bytes."""
    import av

    h, w = planes.shape[0] * 2 // 3, planes.shape[1]
    frame = av.VideoFrame(w, h, "yuv420p")
    chroma = planes[h:].reshape(-1)
    n = (h // 2) * (w // 2)
    for plane, data in zip(frame.planes, (planes[:h], chroma[:n].reshape(h // 2, w // 2), chroma[n:].reshape(h // 2, w // 2))):
        full = np.zeros((plane.buffer_size // plane.line_size, plane.line_size), np.uint8)
        full[: data.shape[0], : data.shape[1]] = data
        plane.update(full)
    return frame


def _render(times):
    from .raster import draw_frames

    scene, scale, motion_blur, yuv = _SCENE
    frames = draw_frames(scene, times, scale, motion_blur)
    return [to_yuv420p(f) for f in frames] if yuv else frames


_BATCH = 6  # frames per task: the tracks are evaluated once per batch, as arrays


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


def _frames(scene, times, workers: int, scale: float, motion_blur: int = 1, yuv: bool = False,
            frame_bytes: int = 0):
    """Frames in order (RGBA, or yuv420p planes of ``frame_bytes`` each), rendered by ``workers``
    processes (1: in this process); yuv420p frames come back through shared memory."""
    batches = [times[i:i + _BATCH] for i in range(0, len(times), _BATCH)]
    if workers <= 1:
        _init(scene, scale, motion_blur, yuv)
        for batch in batches:
            yield from _render(batch)
        return
    import multiprocessing as mp

    # forkserver, not fork: forking a process that runs threads (BLAS, a browser driver) can deadlock;
    # the server is a fresh single-threaded process that imports the renderer once, then forks workers
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["inbetweener.render.raster", "inbetweener.render.video", "inbetweener.scene", "av"])
    with ctx.Pool(workers, initializer=_init, initargs=(scene, scale, motion_blur, yuv)) as pool:
        if yuv and frame_bytes:
            yield from _through_shared_memory(pool, batches, 2 * workers, frame_bytes)
            return
        for frames in pool.imap(_render, batches):
            yield from frames


_ATTACHED: dict = {}  # a worker's handles on the shared-memory slots, by name


def _render_into(task) -> list:
    """A worker's task: a batch of yuv420p frames written into a shared-memory slot (the frames are
    not pickled); returns their shapes."""
    from multiprocessing import shared_memory

    times, name = task
    frames = _render(times)
    if name not in _ATTACHED:
        _ATTACHED[name] = shared_memory.SharedMemory(name=name)
    buf = _ATTACHED[name].buf
    offset = 0
    for f in frames:
        np.ndarray((f.size,), np.uint8, buffer=buf, offset=offset)[:] = f.ravel()
        offset += f.size
    return [f.shape for f in frames]


def _through_shared_memory(pool, batches, slots: int, frame_bytes: int):
    """The frames of ``batches`` in order, each batch rendered by the pool into one of ``slots``
    shared-memory blocks; a block is handed out again once its frames have been copied out."""
    from collections import deque
    from multiprocessing import shared_memory

    blocks = [shared_memory.SharedMemory(create=True, size=frame_bytes * _BATCH) for _ in range(min(slots, len(batches)))]
    try:
        pending: deque = deque()
        free = deque(range(len(blocks)))
        todo = iter(batches)
        while True:
            while free and (batch := next(todo, None)) is not None:
                k = free.popleft()
                pending.append((k, pool.apply_async(_render_into, ((batch, blocks[k].name),))))
            if not pending:
                return
            k, result = pending.popleft()
            frames, offset = [], 0
            for shape in result.get():
                n = int(np.prod(shape))
                frames.append(np.frombuffer(blocks[k].buf, np.uint8, n, offset).reshape(shape).copy())
                offset += n
            free.append(k)
            yield from frames
    finally:
        for block in blocks:
            block.close()
            block.unlink()


def _prefetch(stream, depth: int = 4):
    """The items of ``stream``, produced by a background thread up to ``depth`` ahead: drawing (skia)
    and encoding (libx264) both release the GIL, so the two overlap even in one process.  If the
    consumer stops early (an error while encoding), the producer stops too and closes ``stream``
    (which shuts its worker pool down)."""
    import queue
    import threading

    q: queue.Queue = queue.Queue(depth)
    done, stop = object(), threading.Event()

    def offer(item) -> bool:
        while not stop.is_set():
            try:
                q.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def produce():
        try:
            for item in stream:
                if not offer(item):
                    break
            else:
                offer(done)
        except BaseException as e:  # handed to the consumer, raised there
            offer(e)
        finally:
            stream.close()

    producer = threading.Thread(target=produce, daemon=True)
    producer.start()
    try:
        while (item := q.get()) is not done:
            if isinstance(item, BaseException):
                raise item
            yield item
    finally:
        stop.set()
        producer.join(timeout=30)


def render(scene, output: str, workers: int = 1, frames: tuple[int, int] | None = None,
           frame: int | None = None, scale: float = 1.0, resume: bool = False, progress: bool = True,
           motion_blur: int = 1) -> int:
    """Render a loaded ``scene`` to ``output``; returns the number of frames."""
    times_all = scene.frame_times()
    out = Path(output)
    suffix = out.suffix.lower()
    if frame is not None:
        if suffix != ".png":
            raise InputError("--frame renders one frame: the output must be a .png")
        if not 0 <= frame < len(times_all):
            raise InputError(f"--frame {frame} is outside the scene's {len(times_all)} frames (0..{len(times_all) - 1})")
        indices = [frame]
    else:
        a, b = frames if frames is not None else (0, len(times_all))
        if not 0 <= a < b <= len(times_all):
            raise InputError(f"--frames {a}:{b} is outside the scene's {len(times_all)} frames")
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
    from .raster import frame_size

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


def png_bytes(img: np.ndarray) -> bytes:
    """One uint8 frame as PNG file bytes."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    return buf.getvalue()


def gif_bytes(frames, fps: float) -> bytes:
    """uint8 frames as an animated, looping GIF's bytes."""
    from PIL import Image

    images = [Image.fromarray(f).convert("RGB") for f in frames]
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return buf.getvalue()


def write_video(out, frames, fps: float, codec: str = "libx264") -> None:
    """Encode a sequence of (H, W, 3 or 4) uint8 frames to ``out`` (atomically)."""
    _video(Path(out), iter(frames), fps, codec, None)


def _video(out: Path, stream, fps: float, codec: str, bar) -> None:
    """Encode frames with PyAV (yuv420p, plays in browsers) into a temp file, then rename."""
    import av
    from fractions import Fraction

    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=out.suffix, dir=out.parent)
    os.close(fd)
    try:
        with av.open(tmp, mode="w") as container:
            vs = None
            for img in stream:
                planes = img if img.ndim == 2 else to_yuv420p(img)  # (3H/2, W) yuv420p
                if vs is None:
                    w, h = planes.shape[1], planes.shape[0] * 2 // 3
                    # x264's macroblock-tree rate control is not reproducible when the picture ends in a
                    # partial 16-px macroblock (seen at 240x134, 480x270, 960x540; 1280x720 is): off there
                    options = {"x264-params": "mbtree=0"} if codec == "libx264" and (w % 16 or h % 16) else {}
                    vs = container.add_stream(codec, rate=Fraction(fps).limit_denominator(1000), options=options)
                    vs.width, vs.height = w, h
                    vs.pix_fmt = "yuv420p"
                frame = yuv_frame(planes)
                for packet in vs.encode(frame):
                    container.mux(packet)
                if bar:
                    bar.step()
            if vs is not None:
                for packet in vs.encode():
                    container.mux(packet)
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise

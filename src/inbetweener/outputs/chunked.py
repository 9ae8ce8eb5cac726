"""Rendering in chunks: a :mod:`.plan` of independent tasks, each drawing a run of frames, and a
client that writes what they return — PNG frames, GIF frames for one palette, or video segments
that it joins by stream copy.  The tasks run here (:func:`run_here`) or on a Dask cluster
(:mod:`inbetweener.outputs.cluster`); either way the output has the same bytes.

A task writes its result into the output's folder itself when it sees that folder (the folder holds
a token file the task can read: a shared disk), else returns it as bytes; the client writes each
result atomically as it arrives.  Video segments wait in a hidden parts folder beside the output
until all are done; ``resume`` keeps the segments and frames a stopped render left.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from ..fileio import write_atomic
from .plan import CHUNK_FRAMES, Plan, assets, make_plan, version_difference, versions
from .writers import WRITERS, segment_suffixes

VIDEO = tuple(s[1:] for s in segment_suffixes())  # the kinds written as segments joined by stream copy
_TOKEN = ".inbetweener-token"


@dataclass(frozen=True)
class Task:
    """One chunk of a plan: the frames to draw (all of the chunk, or those a resumed sequence lacks)
    and where to write them when the task sees that folder."""

    plan: Plan
    start: int
    stop: int
    indices: tuple[int, ...]
    target: str | None = None  # a sequence's pattern or a segment's path (absolute)
    token: str | None = None  # the content of the target folder's token file
    versions: dict | None = None  # the client's, which the worker's must equal

    @property
    def label(self) -> str:
        return f"frames {self.start}:{self.stop}"


def draw(scene, plan: Plan, indices, workers: int = 1, step=None):
    """The frames ``indices`` of ``plan``'s scene, in order (yuv420p planes for an opaque video)."""
    from .pool import film_frames
    from .render import keeps_alpha

    alpha = keeps_alpha(WRITERS[plan.kind], scene)
    stream = film_frames(
        scene,
        list(indices),
        workers,
        plan.settings["scale"],
        plan.settings["motion_blur"],
        yuv=plan.kind in VIDEO and not alpha,
        video=plan.kind in VIDEO,
    )
    for img in stream:
        yield img
        if step:
            step()


def run_task(scene, task: Task, workers: int = 1, step=None):
    """Do ``task``: its frames drawn here; returns ``(task.start, result)``, the result being bytes to
    write (a segment; a list of PNG files), raw frames (a GIF's) or ``None`` when written to the target.
    Deterministic input errors come back as ``InputError`` values, so that Dask does not retry them."""
    try:
        return task.start, _run(scene, task, workers, step)
    except InputError as e:
        return task.start, InputError(f"{task.label}: {e.message}", e.path, e.file)


def _run(scene, task: Task, workers: int, step):
    from .encode import encode_video, png_bytes
    from .pool import prefetch
    from .video_segments import segment_metadata

    differs = (
        version_difference(task.versions, versions(), here="the client has") if task.versions is not None else None
    )
    if differs:
        raise InputError(
            f"the worker on {socket.gethostname()} has {differs}: install the same versions on every worker"
        )
    for path, where in assets(scene):
        if not os.path.exists(path):
            raise InputError(
                f"missing asset {path!r} on {socket.gethostname()} ({where}): put it on a path every worker sees"
            )
    plan = task.plan
    frames = draw(scene, plan, list(task.indices), workers, step)
    if plan.kind == "gif":
        return list(frames)  # one palette for the whole film: the client makes the GIF
    if plan.kind in VIDEO:
        import io

        from .render import keeps_alpha

        writer = WRITERS[plan.kind]

        buf = io.BytesIO()
        encode_video(
            buf,
            prefetch(frames),
            scene.fps,
            writer.codec,
            alpha=keeps_alpha(writer, scene),
            keyint=plan.chunk_frames,
            profile=plan.settings["profile"],
            container_format=plan.kind,
            metadata=segment_metadata(plan, task.start, task.stop, scene.fps),
        )
        data = buf.getvalue()
    else:
        data = [png_bytes(img) for img in frames]
    if task.target is not None and _sees(task.target, task.token):
        _store(task, plan.kind, data)
        return None
    return data


def _store(task: Task, kind: str, data) -> None:
    """A task's result written where it belongs: each PNG at its frame's name, a segment at its path."""
    if kind == "sequence":
        for i, png in zip(task.indices, data):
            write_atomic(task.target % i, png)
    else:
        write_atomic(task.target, data)


@contextmanager
def folder_token(folder: Path | None):
    """A random token written into ``folder`` while results are gathered, so that a task can tell
    it sees the client's folder (:func:`_sees`); None (and nothing written) without a folder."""
    if folder is None:
        yield None
        return
    token = os.urandom(16).hex()
    write_atomic(folder / _TOKEN, token)
    try:
        yield token
    finally:
        (folder / _TOKEN).unlink(missing_ok=True)


def _sees(target: str, token: str | None) -> bool:
    """Whether this process sees the client's output folder: it holds the client's token."""
    try:
        return token is not None and (Path(target).parent / _TOKEN).read_text() == token
    except OSError:
        return False


def run_here(scene, tasks: list[Task], workers: int = 1, bar=None):
    """Run ``tasks`` in this process, one after the other, their frames drawn by ``workers`` processes."""
    for task in tasks:
        yield run_task(scene, task, workers, bar.step if bar else None)


def parts_folder(out: Path) -> Path:
    """Where the segments of a video wait to be joined: a hidden folder beside it."""
    return out.parent / f".{out.name}.parts"


def render_chunked(
    scene,
    output: str,
    chunk_frames: int = CHUNK_FRAMES,
    frames: tuple[int, int] | None = None,
    scale: float = 1.0,
    motion_blur: int = 1,
    resume: bool = False,
    profile: str = "crf",
    workers: int = 1,
    runner=None,
    transfer: str = "auto",
    progress: bool = True,
) -> int:
    """Render ``scene`` to ``output`` in chunks of ``chunk_frames`` (see the module's docstring);
    ``runner(scene, tasks, bar)`` runs the tasks and yields ``(start, result)`` as each ends (default:
    :func:`run_here` with ``workers``); ``transfer``: ``auto`` (write into the output folder when the
    task sees it), or ``bytes`` (always return results to the client).  Returns the frames rendered."""
    from .render import Progress, frame_indices, output_kind

    out = Path(output)
    kind, pattern = output_kind(out)
    if kind == "png":
        raise InputError("a .png holds one frame: render it without chunks", "output")
    if transfer not in ("auto", "bytes"):
        raise InputError(f"unknown transfer {transfer!r}; expected auto or bytes", "transfer")
    count = scene.frame_count()
    indices = frame_indices(count, None, frames, single=False)
    plan = make_plan(
        scene,
        kind,
        indices[0],
        indices[-1] + 1,
        chunk_frames,
        scale=scale,
        motion_blur=motion_blur,
        profile=profile if kind in VIDEO else None,
    )
    from ..render.raster import frame_size

    frame_size(scene, scale)  # a frame larger than a render may draw is refused before any work
    folder = parts_folder(out) if kind in VIDEO else Path(pattern).parent if kind == "sequence" else None
    todo = _todo(scene, plan, kind, pattern, out, folder, resume)
    with folder_token(folder if transfer == "auto" else None) as token:
        tasks = [
            Task(plan, a, b, tuple(ix), target, token, versions() if runner is not None else None)
            for a, b, ix, target in todo
        ]
        drawn = sum(len(t.indices) for t in tasks)
        bar = Progress(drawn) if progress and drawn else None
        run = runner or (lambda scene, tasks, bar: run_here(scene, tasks, workers, bar))
        results, by_start = {}, {t.start: t for t in tasks}
        for start, result in run(scene, tasks, bar):
            if isinstance(result, InputError):
                raise result
            if kind == "gif":
                results[start] = result
            elif result is not None:
                _store(by_start[start], kind, result)
    if kind == "gif":
        from .encode import gif_bytes

        write_atomic(out, gif_bytes([img for a, _ in plan.chunks for img in results[a]], scene.fps))
    elif kind in VIDEO:
        from .video_segments import join_segments, read_segment

        join_segments([read_segment(folder / _segment_name(a, kind)) for a, _ in plan.chunks], out)
        shutil.rmtree(folder, ignore_errors=True)
    return drawn if kind == "sequence" else len(indices)


def render_segment(
    scene,
    output: str,
    frames: tuple[int, int] | None,
    chunk_frames: int = CHUNK_FRAMES,
    scale: float = 1.0,
    motion_blur: int = 1,
    profile: str = "crf",
    workers: int = 1,
) -> int:
    """Frames ``frames`` of ``scene`` as one self-contained segment of the film (for a render farm
    that runs the chunks itself; ``join`` makes the film of them).  Returns the number of frames."""
    from .render import frame_indices, output_kind

    kind, _ = output_kind(Path(output))
    if kind not in VIDEO:
        raise InputError(f"a segment is an .mp4 or a .webm, not {Path(output).suffix or 'a folder'!r}", "segment_out")
    count = scene.frame_count()
    indices = frame_indices(count, None, frames, single=False)
    plan = make_plan(scene, kind, 0, count, chunk_frames, scale=scale, motion_blur=motion_blur, profile=profile)
    _, data = run_task(scene, Task(plan, indices[0], indices[-1] + 1, tuple(indices)), workers)
    if isinstance(data, InputError):
        raise data
    write_atomic(output, data)
    return len(indices)


def _segment_name(start: int, kind: str) -> str:
    return f"chunk_{start:09d}.{kind}"


def _todo(scene, plan: Plan, kind: str, pattern, out: Path, folder, resume: bool) -> list[tuple]:
    """The chunks still to render: (start, stop, indices, target).  A resumed sequence draws the
    frames it lacks; a resumed video keeps the segments of the same plan that read back whole."""
    from .render import _resumable

    chunks = plan.chunks
    if kind == "gif":
        return [(a, b, range(a, b), None) for a, b in chunks]
    if kind == "sequence":
        missing = set(
            _resumable(
                scene,
                pattern,
                list(range(plan.start, plan.stop)),
                plan.settings["scale"],
                plan.settings["motion_blur"],
                resume,
            )
        )
        target = str(Path(pattern).resolve())
        return [
            (a, b, [i for i in range(a, b) if i in missing], target)
            for a, b in chunks
            if any(i in missing for i in range(a, b))
        ]
    record = folder / "plan.json"
    kept = set()
    if resume and record.exists():
        try:
            before = json.loads(record.read_text()).get("plan")
        except (OSError, ValueError, AttributeError):
            before = None
        if before != plan.id:
            raise InputError(
                f"the segments in {str(folder)!r} belong to another render (another scene, settings or "
                "version); resume with the same ones, or render without --resume",
                "resume",
            )
        kept = {a for a, b in chunks if _whole(folder / _segment_name(a, kind), plan, a, b)}
    elif folder.exists():
        shutil.rmtree(folder)
    write_atomic(record, json.dumps({"plan": plan.id, "output": str(out)}) + "\n")
    return [(a, b, range(a, b), str((folder / _segment_name(a, kind)).resolve())) for a, b in chunks if a not in kept]


def _whole(path: Path, plan: Plan, start: int, stop: int) -> bool:
    """A kept segment: it reads back with the plan's id and all its frames."""
    from .video_segments import read_segment

    if not path.exists():
        return False
    try:
        s = read_segment(path)
    except InputError:
        return False
    return s.plan == plan.id and (s.start, s.stop) == (start, stop) and s.complete

"""The plan of a chunked render: which frames each task draws, and the plan's identity.

Chunk boundaries depend only on the frames to render and the chunk size — never on the number of
workers or on timing — so a chunk resubmitted after a fault, or by a resumed render on another
cluster, is the same task with the same key, and its segment has the same bytes.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError

CHUNK_FRAMES = 240  # 8 s at 30 fps: a task of seconds to minutes, a GOP of a usual length


def chunks(start: int, stop: int, chunk_frames: int = CHUNK_FRAMES) -> list[tuple[int, int]]:
    """Frames ``start:stop`` cut into runs of ``chunk_frames`` (the last one shorter), B excluded."""
    if chunk_frames < 1:
        raise InputError(f"a chunk holds at least one frame, not {chunk_frames}", "chunk_frames")
    return [(a, min(a + chunk_frames, stop)) for a in range(start, stop, chunk_frames)]


def versions() -> dict:
    """What decides a frame's pixels and a segment's bytes besides the scene: inbetweener, skia and
    PyAV (whose wheel carries FFmpeg and libx264 / libvpx)."""
    import av
    import skia

    from .. import __version__

    return {
        "inbetweener": __version__,
        "skia": skia.__version__,
        "av": av.__version__,
        "libavcodec": ".".join(map(str, av.library_versions["libavcodec"])),
    }


def version_difference(mine: dict, theirs: dict, here: str = "here") -> str | None:
    """What ``theirs`` (another process's :func:`versions`) has that differs from ``mine`` —
    ``inbetweener 0.0.9 (here 0.1.0)`` —, or None."""
    differs = [f"{k} {theirs.get(k)} ({here} {v})" for k, v in mine.items() if theirs.get(k) != v]
    return ", ".join(differs) or None


def assets(scene) -> list[tuple[str, str]]:
    """The files a scene's frames read while drawing: (path, where) for every sprite and morph image."""
    out = []
    for obj in scene.objects:
        shape = obj.shape
        if shape is not None and shape.kind == "image" and shape.src is not None:
            out.append((shape.src, f"object {obj.id!r}: shape.src"))
        morph = obj.tracks.get("morph")
        images = morph.describe().params.get("images") if morph is not None else None
        for k, path in enumerate(images or []):
            out.append((path, f"object {obj.id!r}: tracks.morph.images[{k}]"))
    return out


@dataclass(frozen=True)
class Plan:
    """A chunked render: its identity (``id``), the output kind, the frames and how they are cut."""

    id: str
    kind: str
    start: int
    stop: int
    total: int  # the scene's frame count
    chunk_frames: int
    settings: dict

    @property
    def chunks(self) -> list[tuple[int, int]]:
        return chunks(self.start, self.stop, self.chunk_frames)

    def key(self, start: int) -> str:
        """The task key of the chunk that starts at frame ``start``."""
        return f"inbetweener-{self.id[:16]}-{start:09d}"


def identity(scene, kind: str, **settings) -> dict:
    """What decides the frames (and a video's bytes) of a render of ``scene`` to a ``kind`` output,
    part by part: the canonical scene, the bytes of its assets, the settings (scale, motion blur,
    encoder profile), the libraries' :func:`versions` and the writer's own (codec settings, colour
    conversion).  A resumed render keeps only what was written under the same identity; a chunked
    render's plan is named by it."""
    from ..scene.io import dumps
    from .writers import WRITERS

    scene_digest = hashlib.sha256()
    try:
        scene_digest.update(dumps(scene).encode())
    except InputError:  # a scene built in code, not from a document: its pickle stands for it
        import pickle

        scene_digest.update(pickle.dumps(scene))
    asset_digest = hashlib.sha256()
    for path, _ in assets(scene):
        try:
            asset_digest.update(Path(path).read_bytes())
        except OSError as e:
            raise InputError(f"cannot read the asset {path!r}: {e.strerror or e}", "scene") from None
    return {
        "scene": scene_digest.hexdigest(),
        "assets": asset_digest.hexdigest(),
        "kind": kind,
        "writer": WRITERS[kind].version,
        "settings": settings,
        "versions": versions(),
    }


def make_plan(scene, kind: str, start: int, stop: int, chunk_frames: int = CHUNK_FRAMES, **settings) -> Plan:
    """The plan of rendering frames ``start:stop`` of ``scene`` to a ``kind`` output with ``settings``
    (scale, motion blur, encoder profile); its id hashes the render's :func:`identity` and the chunk size."""
    chunks(start, stop, chunk_frames)  # a bad chunk size is refused here
    # not the frame range: the segments of one film, rendered by separate commands, share the id
    parts = {**identity(scene, kind, **settings), "chunk_frames": chunk_frames}
    digest = hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()
    return Plan(digest, kind, start, stop, scene.frame_count(), chunk_frames, dict(settings))

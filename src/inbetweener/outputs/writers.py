"""The output writers: one per kind of file a render writes, each saying what it is and writing it.

A :class:`Writer` names its kind and suffixes, whether its frames go to a video encoder (the
render workers then convert them to yuv420p), whether it keeps transparency, whether a chunked
render can write it as segments joined by stream copy, and its ``version`` — what decides its
bytes besides the frames (codec settings, colour conversion), part of a render's identity so that
frames or segments written another way are never kept or joined.  :func:`writer_for` picks the writer
of an output path; adding a format is one class here.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..fileio import write_atomic

_FIELD = re.compile(r"%%|%0?\d*d|%")


@dataclass(frozen=True)
class Writer:
    """One kind of output (see the module's docstring)."""

    kind: str
    suffixes: tuple[str, ...]
    what: str  # as a message names it
    video: bool = False
    codec: str | None = None
    alpha: bool = False
    segments: bool = False
    film: bool = True  # one file holds the film (not one frame, nor a folder of frames)
    version: str = "1"

    def write(self, target, frames, fps: float, bar=None, alpha: bool = False) -> None:
        raise NotImplementedError


class _Png(Writer):
    def write(self, target, frames, fps, bar=None, alpha=False):
        from .encode import png_bytes

        data = png_bytes(next(iter(frames)))
        if str(target) == "-":
            sys.stdout.buffer.write(data)
            sys.stdout.buffer.flush()
        else:
            write_atomic(target, data)


class _Sequence(Writer):
    def write(self, target, frames, fps, bar=None, alpha=False):
        raise NotImplementedError("a sequence is written frame by frame, by its indices (outputs.render)")


class _Gif(Writer):
    def write(self, target, frames, fps, bar=None, alpha=False):
        from .encode import gif_bytes

        images = []
        for img in frames:
            images.append(img)
            if bar:
                bar.step()
        write_atomic(target, gif_bytes(images, fps))


class _Video(Writer):
    def write(self, target, frames, fps, bar=None, alpha=False):
        from .encode import _video
        from .pool import prefetch

        _video(Path(target), prefetch(frames), fps, self.codec, bar, alpha=alpha)


WRITERS: dict[str, Writer] = {
    w.kind: w
    for w in (
        _Png("png", (".png",), "one PNG frame", film=False),
        _Sequence("sequence", (), "a folder of PNG frames", film=False),
        _Gif("gif", (".gif",), "an animated GIF"),
        _Video("mp4", (".mp4",), "an H.264 MP4", video=True, codec="libx264", segments=True, version="x264 bt601"),
        _Video(
            "webm",
            (".webm",),
            "a VP9 WebM",
            video=True,
            codec="libvpx-vp9",
            alpha=True,
            segments=True,
            version="vp9 bt601",
        ),
    )
}
BY_SUFFIX = {s: w for w in WRITERS.values() for s in w.suffixes}


def film_kinds() -> tuple[str, ...]:
    """The kinds that hold a whole film in one file (render-many's formats)."""
    return tuple(k for k, w in WRITERS.items() if w.film)


def segment_suffixes() -> tuple[str, ...]:
    """The suffixes of the outputs a chunked render writes as segments (``join``'s)."""
    return tuple(s for w in WRITERS.values() if w.segments for s in w.suffixes)


def suffix_list() -> str:
    """The outputs a render writes, as its messages list them."""
    films = [s for w in WRITERS.values() if w.film for s in w.suffixes]
    return "a folder or name_%04d.png, " + ", ".join(films[:-1]) + " or " + films[-1]


def writer_for(out: Path) -> tuple[Writer, str | None]:
    """The writer ``out`` asks for — one PNG (``-``: standard output), a sequence (a folder, or a name
    with one ``%d`` / ``%04d`` field, ``%%`` for a percent sign), or a film by its suffix — and the
    sequence's pattern."""
    if str(out) == "-":  # standard output: one PNG frame
        return WRITERS["png"], None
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
        return WRITERS["sequence"], str(out)
    if suffix == "":
        return WRITERS["sequence"], str(out / "frame_%04d.png")
    if suffix not in BY_SUFFIX:
        raise InputError(f"unsupported output {out.suffix!r}: use .png, {suffix_list()}", "output")
    return BY_SUFFIX[suffix], None


def write_frames(out: str | Path, images: list[np.ndarray], fps: float) -> None:
    """uint8 images to ``out`` by its writer: a folder of PNGs (frame_0001.png ...), or a film (.gif,
    .mp4, .webm: what :mod:`.writers` writes)."""
    from .encode import png_bytes, write_video

    out = Path(out)
    writer, _ = writer_for(out)
    if writer.kind == "sequence":
        for k, im in enumerate(images):
            write_atomic(out / f"frame_{k + 1:04d}.png", png_bytes(im))
    elif writer.video:
        rgb = [im[..., :3] if im.ndim == 3 else np.repeat(im[..., None], 3, axis=-1) for im in images]
        write_video(out, rgb, fps=fps, codec=writer.codec)
    else:
        writer.write(out, iter(images), fps)

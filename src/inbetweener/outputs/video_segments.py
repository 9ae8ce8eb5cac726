"""Segments of a chunked video render, and the film joined from them by stream copy.

A segment is a self-contained MP4 / WebM file of one chunk: it starts with a keyframe, its GOPs are
closed, its codec headers do not depend on its content (x264's ``stitchable``), and its metadata say
which frames of which plan it holds.  Joining copies the packets, shifting their timestamps, after
checking that the segments tile the film, hold the frames they claim and share their headers: no
frame is decoded or encoded again.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from ..errors import InputError
from .encode import BITEXACT

_TAG = "inbetweener-segment"


def segment_metadata(plan, start: int, stop: int, fps: float) -> dict:
    """The container metadata that names a segment's plan and frames."""
    info = {"plan": plan.id, "start": start, "stop": stop, "film": [plan.start, plan.stop], "fps": fps}
    return {"comment": json.dumps({_TAG: info}, sort_keys=True)}


@dataclass(frozen=True)
class Segment:
    """What a segment file holds, read back from it."""

    path: str
    plan: str
    start: int
    stop: int
    film: tuple[int, int]  # the frames of the whole film that the segments tile
    fps: float
    frames: int  # the packets it holds: one per frame
    header: tuple  # codec, size, pixel format, extradata: equal for the segments of one film
    starts_with_keyframe: bool

    @property
    def complete(self) -> bool:
        """It holds the frames it claims and starts with a keyframe."""
        return self.frames == self.stop - self.start and self.starts_with_keyframe


def read_segment(path: str | Path) -> Segment:
    """The segment at ``path``; an error names the file when it is not one, or is cut short."""
    import av

    path = str(path)
    try:
        with av.open(path) as c:
            meta = {k.lower(): v for k, v in c.metadata.items()}
            info = json.loads(meta.get("comment", "{}")).get(_TAG)
            if not isinstance(info, dict):
                raise InputError("not a segment of an inbetweener render (no segment metadata)", file=path)
            vs = c.streams.video[0]
            cc = vs.codec_context
            header = (cc.name, cc.width, cc.height, cc.format.name if cc.format else None, bytes(cc.extradata or b""))
            packets = [p for p in c.demux(vs) if p.dts is not None]
    except (av.FFmpegError, IndexError, ValueError, OSError) as e:
        raise InputError(f"cannot read the segment: {e}", file=path) from None
    try:
        return Segment(
            path,
            str(info["plan"]),
            int(info["start"]),
            int(info["stop"]),
            tuple(map(int, info["film"])),
            float(info["fps"]),
            len(packets),
            header,
            bool(packets) and packets[0].is_keyframe,
        )
    except (KeyError, TypeError, ValueError):
        raise InputError("its segment metadata are incomplete", file=path) from None


def check_segments(segments: list[Segment]) -> list[Segment]:
    """The segments in film order, after checking that they tile the frames of one plan's film, each
    holding the frames it claims and starting with a keyframe, with identical codec headers."""
    if not segments:
        raise InputError("no segments to join", "segments")
    segs = sorted(segments, key=lambda s: s.start)
    first = segs[0]
    for s in segs:
        if s.plan != first.plan:
            raise InputError(
                f"belongs to another render than {first.path!r} (another scene, settings or version)", file=s.path
            )
        if s.frames != s.stop - s.start:
            raise InputError(
                f"holds {s.frames} frames, not the {s.stop - s.start} of frames {s.start}:{s.stop} (cut short?)",
                file=s.path,
            )
        if not s.starts_with_keyframe:
            raise InputError("does not start with a keyframe", file=s.path)
        if s.header != first.header:
            raise InputError(f"its codec headers differ from those of {first.path!r}", file=s.path)
    at, end = first.film
    for s in segs:
        if s.start > at:
            raise InputError(f"frames {at}:{s.start} are missing: no segment holds them", "segments")
        if s.start < at:
            raise InputError(f"frames {s.start}:{min(at, s.stop)} are in two segments", file=s.path)
        at = s.stop
    if at != end:
        raise InputError(f"frames {at}:{end} are missing: no segment holds them", "segments")
    return segs


def join_segments(segments: list[Segment], out: str | Path) -> int:
    """Join checked segments into ``out`` (written atomically) by stream copy: packets keep their
    bytes, their timestamps move by the segment's place in the film.  Returns the number of frames."""
    import av

    from ..fileio import atomic_file

    segs = check_segments(segments)
    rate = Fraction(segs[0].fps).limit_denominator(1000)
    frame = Fraction(1) / rate
    with atomic_file(out, Path(out).suffix) as tmp, av.open(tmp, mode="w", container_options=BITEXACT) as dst:
        vout = None
        for s in segs:
            with av.open(s.path) as src:
                vin = src.streams.video[0]
                if vout is None:
                    vout = dst.add_stream_from_template(vin)
                    if vin.metadata.get("alpha_mode") == "1":  # VP9 with alpha: the muxer marks it by pixel format
                        vout.codec_context.pix_fmt = "yuva420p"
                tb = vin.time_base
                for p in src.demux(vin):
                    if p.dts is None:  # the demuxer's end-of-stream marker
                        continue
                    pts, dts = (round(v * tb / frame) + s.start - s.film[0] for v in (p.pts, p.dts))
                    p.stream, p.time_base, p.pts, p.dts, p.duration = vout, frame, pts, dts, 1
                    dst.mux(p)
    return segs[-1].stop - segs[0].start

"""Encoding frames into files: PNG bytes, an animated GIF, H.264 / VP9 video through PyAV.

Every file is written under a temporary name and renamed when complete.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..fileio import png_bytes  # noqa: F401  (the outputs' PNG encoder)


def to_yuv420p(img: np.ndarray) -> np.ndarray:
    """An RGB(A) uint8 frame (cropped to even size) as yuv420p planes, (3H/2, W) uint8, done by the
    render workers: BT.601 at limited range, as FFmpeg converts by default (within 1 of it on flat
    color), each pixel's luma and each 2×2 block's chroma from the block's mean color.  OpenCV's,
    in a third of FFmpeg's time; its own 4:2:0 chroma takes one pixel of the four, which shows as
    colored jaggies along edges."""
    import cv2

    h, w = img.shape[0] // 2 * 2, img.shape[1] // 2 * 2
    img = img[:h, :w]
    code = cv2.COLOR_RGBA2YUV_I420 if img.shape[2] == 4 else cv2.COLOR_RGB2YUV_I420
    planes = cv2.cvtColor(img, code)
    mean = cv2.resize(img, (w // 2, h // 2), interpolation=cv2.INTER_AREA)  # each block's mean color
    planes[h:] = cv2.cvtColor(cv2.resize(mean, (w, h), interpolation=cv2.INTER_NEAREST), code)[h:]
    return planes


def yuv_frame(planes: np.ndarray):
    """A PyAV yuv420p frame from (3H/2, W) planes, with the rows' padding zeroed.  PyAV's
    ``from_ndarray`` leaves that padding uninitialised and libx264 reads it, so the same frames gave
    different videos from run to run; with the padding set, they give the same bytes."""
    import av

    h, w = planes.shape[0] * 2 // 3, planes.shape[1]
    frame = av.VideoFrame(w, h, "yuv420p")
    chroma = planes[h:].reshape(-1)
    n = (h // 2) * (w // 2)
    for plane, data in zip(
        frame.planes, (planes[:h], chroma[:n].reshape(h // 2, w // 2), chroma[n:].reshape(h // 2, w // 2))
    ):
        full = np.zeros((plane.buffer_size // plane.line_size, plane.line_size), np.uint8)
        full[: data.shape[0], : data.shape[1]] = data
        plane.update(full)
    return frame


def gif_delays(n: int, fps: float) -> list[int]:
    """Frame delays in ms for a GIF (which counts in hundredths of a second): whole hundredths that
    alternate so that frame k ends at round(100 (k + 1) / fps) — at 30 fps 30, 40, 30, 30, 40, ... ms,
    so the film lasts n / fps, not 10% less."""
    ends = np.round(np.arange(n + 1) * 100.0 / fps).astype(int)
    return [10 * int(max(d, 1)) for d in np.diff(ends)]


def gif_bytes(frames, fps: float) -> bytes:
    """uint8 frames as an animated, looping GIF's bytes, every frame mapped (Floyd–Steinberg) to one
    palette made from all of them, so that colors do not flicker from frame to frame; frames with
    transparent pixels keep them transparent (GIF's alpha is on or off: alpha 0 is transparent)."""
    from PIL import Image

    frames = [f if f.ndim == 3 else np.repeat(f[..., None], 3, axis=-1) for f in frames]
    alpha = any(f.shape[-1] == 4 and (f[..., 3] == 0).any() for f in frames)
    palette = _palette(frames, 255 if alpha else 256)
    colors = (palette.getpalette() + [0] * 768)[:765] + [0, 0, 0]  # 256 entries; with alpha, the last is transparent
    images = []
    for f in frames:
        im = Image.fromarray(np.ascontiguousarray(f[..., :3])).quantize(palette=palette)
        if alpha and f.shape[-1] == 4:
            index = np.asarray(im).copy()
            index[f[..., 3] == 0] = 255
            im = Image.fromarray(index, "P")
        im.putpalette(colors)
        images.append(im)
    buf = io.BytesIO()
    extra = {"transparency": 255, "disposal": 2} if alpha else {"disposal": 0}
    images[0].save(
        buf,
        format="GIF",
        save_all=True,
        append_images=images[1:],
        duration=gif_delays(len(images), fps),
        loop=0,
        optimize=False,
        palette=bytes(colors),
        **extra,
    )
    return buf.getvalue()


def _palette(frames, colors: int, most: int = 1 << 20):
    """A P-mode image whose palette (median cut) holds the colors of all ``frames`` — of their opaque
    pixels —, from at most ``most`` of their pixels."""
    from PIL import Image

    step = max(1, int(np.sqrt(sum(f.shape[0] * f.shape[1] for f in frames) / most)))
    samples = [f[::step, ::step].reshape(-1, f.shape[-1]) for f in frames]
    pixels = np.concatenate([p[p[:, 3] > 0, :3] if p.shape[-1] == 4 else p for p in samples])
    if len(pixels) == 0:
        pixels = np.zeros((1, 3), np.uint8)
    strip = Image.fromarray(np.ascontiguousarray(pixels[None, :, :3]))
    return strip.quantize(colors=colors, method=Image.Quantize.MEDIANCUT)


def write_video(out, frames, fps: float, codec: str = "libx264") -> None:
    """Encode a sequence of (H, W, 3 or 4) uint8 frames to ``out`` (atomically)."""
    _video(Path(out), iter(frames), fps, codec, None)


LOOKAHEAD = 60  # frames an encoder takes before it works at its pace: x264's rc-lookahead (40) and frame threads
PROFILES = ("crf", "constant-qp")  # the encoder's rate control: x264's default CRF 23, or a constant QP (for tests)


def codec_options(codec: str, width: int, height: int, keyint: int | None = None, profile: str = "crf") -> dict:
    """The encoder's options — one definition for single-pass videos and segments.  ``keyint``: a
    segment of a chunked render, one closed GOP of at most ``keyint`` frames whose headers do not
    depend on its content, so that segments join by stream copy."""
    if codec != "libx264":
        options = {"g": str(keyint)} if keyint else {}
        if profile == "constant-qp":
            # constant quality, no look-ahead across a chunk's end; VP9 carries rate-control state across
            # keyframes all the same, so unlike x264's a joined film differs slightly from a single pass
            options.update({"crf": "20", "b": "0", "lag-in-frames": "0", "auto-alt-ref": "0"})
        return options
    # without cpu-independent, x264 chose code paths by CPU and load: ~8% of encodes of the same
    # frames on a loaded machine differed; with it, 48 of 48 gave one file
    params = ["cpu-independent=1"]
    if width % 16 or height % 16:
        # macroblock-tree rate control is not reproducible when the picture ends in a partial 16-px
        # macroblock (seen at 240x134, 480x270, 960x540; 1280x720 is): off there
        params.append("mbtree=0")
    if profile == "constant-qp":
        params += ["qp=18", "scenecut=0", "b-adapt=0"]
    if keyint:
        params += [f"keyint={keyint}", "open-gop=0", "stitchable=1"]
    return {"x264-params": ":".join(params)}


BITEXACT = {"fflags": "+bitexact"}  # no library version strings, and Matroska's segment UID is not random


def _video(out: Path, stream, fps: float, codec: str, bar, alpha: bool = False) -> None:
    """Encode frames with PyAV into a temp file beside ``out``, then rename."""
    from ..fileio import atomic_file

    with atomic_file(out, out.suffix) as tmp:  # FFmpeg reports a full disk or a size limit as OSError too
        encode_video(tmp, stream, fps, codec, bar, alpha)


def encode_video(
    target,
    stream,
    fps: float,
    codec: str,
    bar=None,
    alpha: bool = False,
    keyint: int | None = None,
    profile: str = "crf",
    metadata: dict | None = None,
    container_format: str | None = None,
) -> int:
    """Encode frames with PyAV into ``target`` (a path or a binary file): yuv420p, which plays in
    browsers (frames as RGB(A), or yuv420p planes from :func:`to_yuv420p`); with ``alpha``, VP9's
    yuva420p from RGBA frames.  ``keyint``: a segment (see :func:`codec_options`), encoded by one
    thread.  Returns the number of frames."""
    from fractions import Fraction

    import av

    rate = Fraction(fps).limit_denominator(1000)
    count = 0
    with av.open(target, mode="w", format=container_format, container_options=BITEXACT) as container:
        container.metadata.update(metadata or {})
        vs = None
        for img in stream:
            planes = img if alpha or img.ndim == 2 else to_yuv420p(img)  # (3H/2, W) yuv420p
            if vs is None:
                w, h = (
                    (img.shape[1] // 2 * 2, img.shape[0] // 2 * 2)
                    if alpha
                    else (planes.shape[1], planes.shape[0] * 2 // 3)
                )
                vs = container.add_stream(codec, rate=rate, options=codec_options(codec, w, h, keyint, profile))
                vs.width, vs.height, vs.pix_fmt = w, h, "yuva420p" if alpha else "yuv420p"
                if keyint:
                    vs.codec_context.thread_count = 1  # the same bytes whatever the machine's cores
            if alpha:
                rgba = np.ascontiguousarray(img[: vs.height, : vs.width])
                frame = av.VideoFrame.from_ndarray(rgba, format="rgba").reformat(format="yuva420p")
            else:
                frame = yuv_frame(planes)
            for packet in vs.encode(frame):
                container.mux(packet)
            count += 1
            if bar:
                bar.step()
        if vs is not None:
            for packet in vs.encode():
                container.mux(packet)
    return count

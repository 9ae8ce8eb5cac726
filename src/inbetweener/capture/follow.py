"""Following one object through a video with OpenCV: a tracker started from a box, or color segmentation.

Both give the object's centre in pixels (x right, y down) at every frame, NaN where it was lost.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError


def read_video(path: str) -> tuple[list[np.ndarray], float]:
    """Every frame of a video file as (H, W, 3) uint8 RGB, and its frame rate."""
    import av

    try:
        with av.open(str(path)) as container:
            if not container.streams.video:
                raise InputError("the file has no video stream", file=str(path))
            stream = container.streams.video[0]
            fps = float(stream.average_rate or stream.guessed_rate or 0)
            frames = [f.to_ndarray(format="rgb24") for f in container.decode(stream)]
    except FileNotFoundError:
        raise InputError("no such video file", file=str(path)) from None
    except av.error.FFmpegError as e:
        raise InputError(
            f"cannot read the video: {e.strerror or e}", file=str(path)
        ) from None  # FFmpeg's words, not its error number
    if not frames:
        raise InputError("the video has no frames", file=str(path))
    if fps <= 0:
        raise InputError("the video does not say its frame rate", file=str(path))
    return frames, fps


def _lab(rgb: np.ndarray) -> np.ndarray:
    """uint8 RGB pixels as CIELAB (L in 0..100, a and b about 0), float32; OpenCV's 8-bit Lab rescaled."""
    import cv2

    lab = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2LAB).astype(np.float32)
    lab[..., 0] *= 100 / 255
    lab[..., 1:] -= 128
    return lab


def follow_color(frames, color, tolerance: float = 40.0, min_area: int = 4) -> np.ndarray:
    """Centres (N, 2) of the largest blob of pixels within ``tolerance`` (CIELAB ΔE) of ``color``."""
    import cv2

    target = _lab(np.uint8([[np.round(np.asarray(color[:3]) * 255)]]))[0, 0]
    centres = np.full((len(frames), 2), np.nan)
    for i, frame in enumerate(frames):
        mask = (np.linalg.norm(_lab(frame) - target, axis=-1) <= tolerance).astype(np.uint8)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        if n <= 1:
            continue
        k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        if stats[k, cv2.CC_STAT_AREA] < min_area:
            continue
        ys, xs = np.nonzero(labels == k)
        centres[i] = xs.mean() + 0.5, ys.mean() + 0.5  # pixel centres, in the renderer's coordinates
    return centres


def follow_roi(frames, roi) -> np.ndarray:
    """Centres (N, 2) of the object in the box ``roi`` = (x, y, w, h) of the first frame, followed by
    OpenCV CamShift on the back-projection of the box's hue–saturation histogram (Bradski 1998);
    the centre is the centroid of the back-projection inside the found window."""
    import cv2

    x, y, w, h = (int(round(v)) for v in roi)
    height, width = frames[0].shape[:2]
    if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > width or y + h > height:
        raise InputError(f"{x},{y},{w},{h} is not a box inside the {width}x{height} video", "roi")
    hsv0 = cv2.cvtColor(frames[0], cv2.COLOR_RGB2HSV)
    # the object's colors, against the whole frame's: what is common everywhere (the background) weighs little
    obj = cv2.calcHist([hsv0[y : y + h, x : x + w]], [0, 1], None, [30, 32], [0, 180, 0, 256])
    everywhere = cv2.calcHist([hsv0], [0, 1], None, [30, 32], [0, 180, 0, 256])
    ratio = obj / np.maximum(everywhere, 1) * (everywhere.sum() / max(obj.sum(), 1))
    hist = np.clip(ratio / max(ratio.max(), 1e-9) * 255, 0, 255).astype(np.float32)
    window = (x, y, w, h)
    criteria = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 20, 0.1)
    centres = np.full((len(frames), 2), np.nan)
    for i, frame in enumerate(frames):
        back = cv2.calcBackProject([cv2.cvtColor(frame, cv2.COLOR_RGB2HSV)], [0, 1], hist, [0, 180, 0, 256], 1)
        _, window = cv2.CamShift(back, window, criteria)
        bx, by, bw, bh = window
        if bw <= 0 or bh <= 0:
            window = (x, y, w, h)
            continue
        patch = back[by : by + bh, bx : bx + bw].astype(float)
        if patch.sum() == 0:
            continue
        yy, xx = np.mgrid[by : by + bh, bx : bx + bw] + 0.5
        centres[i] = (patch * xx).sum() / patch.sum(), (patch * yy).sum() / patch.sum()
    return centres

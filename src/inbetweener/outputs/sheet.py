"""A contact sheet: a few frames of a scene, evenly spaced in time, in a labelled grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..fileio import write_atomic


def contact_sheet(scene, path: str | Path, frames: int = 8, columns: int = 4, width: int = 320) -> None:
    """``frames`` frames from first to last, each ``width`` px wide, with their frame number and time."""
    from ..render.raster import _paint, _skia, draw_frames, typeface
    from .encode import png_bytes

    times = scene.frame_times()
    picks = np.unique(np.round(np.linspace(0, len(times) - 1, frames)).astype(int))
    scale = width / scene.canvas.width
    tiles = draw_frames(scene, times[picks], scale)
    h, w = tiles[0].shape[:2]
    skia = _skia()
    rows, gap, label = -(-len(tiles) // columns), 6, 18
    sheet = skia.Surface(columns * (w + gap) + gap, rows * (h + gap + label) + gap)
    canvas = sheet.getCanvas()
    canvas.clear(skia.ColorWHITE)
    font = skia.Font(typeface(), 12)
    for k, (i, tile) in enumerate(zip(picks, tiles)):
        x, y = gap + (k % columns) * (w + gap), gap + (k // columns) * (h + gap + label)
        image = skia.Image.fromarray(np.ascontiguousarray(tile), colorType=skia.ColorType.kRGBA_8888_ColorType)
        canvas.drawImage(image, x, y + label)
        canvas.drawString(f"frame {i}   t = {times[i]:.2f} s", x, y + 13, font, _paint("#333333", 1.0))
    pixels = sheet.makeImageSnapshot().toarray(colorType=skia.ColorType.kRGBA_8888_ColorType)
    write_atomic(path, png_bytes(pixels[..., :3]))

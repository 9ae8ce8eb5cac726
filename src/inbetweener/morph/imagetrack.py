"""Image morph tracks: a 0 -> 1 (or 0 -> n-1) value track that blends a list of images."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..errors import InputError
from ..fileio import read_image
from . import image as im


@lru_cache(maxsize=32)
def load_image(path: str) -> np.ndarray:
    """An image file as floats (H, W, 4) in [0, 1] (RGBA), cached per process."""
    pixels = read_image(path)
    return pixels if pixels.shape[-1] == 4 else np.concatenate([pixels, np.ones(pixels.shape[:2] + (1,))], axis=-1)


class ImageMorphTrack:
    """``value`` track v(t): image k at v = k, the morph of images k and k+1 between."""

    def __init__(self, value_track, images: list[str], method: str = "dissolve", lines=None, points=None):
        if len(images) < 2:
            raise InputError("an image morph needs at least two images", "images")
        if method not in im.METHODS:
            raise InputError(
                f"unknown image morph method {method!r}; expected one of {', '.join(im.METHODS)}", "method"
            )
        shapes = {load_image(p).shape for p in images}
        if len(shapes) > 1:
            raise InputError(f"the morph's images differ in size: {sorted(shapes)}", "images")
        self.value, self.images, self.method, self.lines, self.points = value_track, list(images), method, lines, points
        self.times = value_track.times
        self.value_shape = ()
        self.discrete = False

    kind = "image"

    def __call__(self, t, order: int = 0):
        """The morph's progress v(t) (image k at v = k); :meth:`frame` gives the pixels."""
        return self.value(t, order)

    def frame(self, t: float) -> np.ndarray:
        """The blended image at time t, (H, W, 4) floats."""
        v = float(np.clip(self.value(np.array([t]))[0], 0, len(self.images) - 1))
        k = min(int(v), len(self.images) - 2)
        frac = v - k
        a, b = load_image(self.images[k]), load_image(self.images[k + 1])
        if frac == 0:
            return a
        return im.morph(a, b, frac, self.method, lines=self.lines, points=self.points)

"""Image channels: a 0 -> n-1 progress (a value channel) that blends a list of images."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..fileio import read_rgba as load_image
from ..morph import image as im
from .protocol import Description


class ImageChannel:
    """``progress`` v(t), a value channel: image k at v = k, the morph of images k and k+1 between."""

    kind = "image"
    value_shape = ()
    discrete = False

    def __init__(self, progress, images: list[str], method: str = "dissolve", lines=None, points=None):
        if len(images) < 2:
            raise InputError("an image morph needs at least two images", "images")
        if method not in im.METHODS:
            raise InputError(
                f"unknown image morph method {method!r}; expected one of {', '.join(im.METHODS)}", "method"
            )
        shapes = {load_image(p).shape for p in images}
        if len(shapes) > 1:
            raise InputError(f"the morph's images differ in size: {sorted(shapes)}", "images")
        self.progress, self.images, self.method, self.lines, self.points = progress, list(images), method, lines, points
        self.times = progress.times
        self.extrapolation = progress.extrapolation

    def __call__(self, t, order: int = 0):
        """The morph's progress v(t) (image k at v = k); :meth:`frame` gives the pixels."""
        return self.progress(t, order)

    def frame(self, t: float) -> np.ndarray:
        """The blended image at time t, (H, W, 4) floats."""
        v = float(np.clip(self.progress(np.array([t]))[0], 0, len(self.images) - 1))
        k = min(int(v), len(self.images) - 2)
        frac = v - k
        a, b = load_image(self.images[k]), load_image(self.images[k + 1])
        if frac == 0:
            return a
        return im.morph(a, b, frac, self.method, lines=self.lines, points=self.points)

    def describe(self) -> Description:
        inner = self.progress.describe()
        return Description(
            kind=self.kind,
            times=self.times,
            values=inner.values,
            value_shape=(),
            modes=inner.modes,
            eases=inner.eases,
            extrapolation=self.extrapolation,
            params={"images": list(self.images), "method": self.method},
            inner=inner,
        )

    def __repr__(self) -> str:
        return f"ImageChannel({len(self.images)} images, method={self.method!r})"

"""The chapter's in-betweens: the n frames between two keys, P(t) = (1 - t) P0 + t P1 by default."""

from __future__ import annotations

import numpy as np

from . import easing as _easing
from .errors import InputError


def inbetweens(
    p0, p1, n: int, interpolation: str = "linear", ease: str | None = None, space: str = "srgb"
) -> np.ndarray:
    """The chapter's n in-betweens of two keys at t = i/(n+1), i = 1..n -> (n, ...).

    With the defaults, P(t) = (1-t) P0 + t P1.  ``ease`` warps t; colors (strings such as
    ``"#ff0000"``) are interpolated in ``space`` and come back as sRGB RGBA.
    """
    if not isinstance(n, (int, np.integer)) or n < 0:
        raise InputError(f"the number of in-betweens must be a whole number >= 0, got {n!r}")
    from .channels.color import ColorChannel
    from .channels.value import ValueChannel
    from .color import is_color

    if ease is not None:
        try:
            _easing.easing(ease)
        except InputError as e:
            raise e.at("ease") from None
    colors = is_color(p0), is_color(p1)
    if colors[0] != colors[1]:
        raise InputError("P0 and P1 must both be colors or both be numbers")
    if not colors[0]:
        a, b = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
        if a.shape != b.shape:
            raise InputError(f"P0 has shape {list(a.shape)} but P1 has shape {list(b.shape)}")
        if interpolation == "linear" and ease is None:
            t = (np.arange(1, n + 1) / (n + 1)).reshape((n,) + (1,) * a.ndim)
            return (1 - t) * a + t * b
        p0, p1 = a, b
    keys = [{"t": 0.0, "v": p0, "ease": ease}, {"t": 1.0, "v": p1}]
    track = (
        ColorChannel(keys, space=space, interpolation=interpolation)
        if colors[0]
        else ValueChannel(keys, interpolation=interpolation)
    )
    return track(np.arange(1, n + 1) / (n + 1))

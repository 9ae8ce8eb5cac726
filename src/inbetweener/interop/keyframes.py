"""A track's segments in the form web players take them: one standard easing per segment, the
progress from one key's value to the next (CSS keyframes, Lottie keyframes)."""

from __future__ import annotations

from ..channels.protocol import Channel, Description
from ..errors import InputError


def number_text(x: float) -> str:
    return f"{float(x):.9g}"


def standard_easing(d: Description, i: int):
    """The CSS easing (``linear``, ``steps(1, end)``, a CSS easing, ``cubic-bezier()``) that makes
    segment ``i`` of a value channel's description ``d`` exactly, or None: curves only for numbers
    (CSS and Lottie ease a vector as a whole)."""
    mode, ease = d.modes[i], d.eases[i]
    if mode == "step":
        return "steps(1, end)" if ease is None else None
    if mode == "linear":
        if ease is None:
            return "linear"
        from ..easing import easing as parse

        try:
            parse(ease)
        except InputError:
            return None
        if ease.startswith(("cubic-bezier", "steps", "ease", "linear")):  # the keywords ease, ease-in ... included
            return ease  # a CSS easing, which CSS applies as we do
        return None
    if ease is not None or d.value_shape != ():
        return None
    v0, v1 = float(d.values[i, 0]), float(d.values[i + 1, 0])
    if v1 == v0:
        return None
    h = d.times[i + 1] - d.times[i]
    if mode == "bezier":
        lx, ly, rx, ry = (a[:, 0] for a in d.handles)
        x1, x2 = (rx[i] - d.times[i]) / h, (lx[i + 1] - d.times[i]) / h
        y1, y2 = (ry[i] - v0) / (v1 - v0), (ly[i + 1] - v0) / (v1 - v0)
        if not (0 <= x1 <= 1 and 0 <= x2 <= 1):
            return None
    else:  # a cubic in time: handles at thirds
        c = d.coeffs[:, i, 0]
        x1, x2 = 1 / 3, 2 / 3
        y1 = (c[1] / 3) / (v1 - v0)
        y2 = 1 - ((c[1] + 2 * c[2] + 3 * c[3]) / 3) / (v1 - v0)
    return f"cubic-bezier({number_text(x1)}, {number_text(y1)}, {number_text(x2)}, {number_text(y2)})"


def keyed(tr: Channel):
    """``(the description whose segments are eased, its keys' values)`` when a web player can take
    ``tr`` key by key — a number or vector channel holding its ends, or a color channel interpolating in
    sRGB (CSS and Lottie interpolate colors there, premultiplied, as it does) —; else None."""
    d = tr.describe()
    if d.kind == "color":
        if d.params.get("space") != "srgb":
            return None
        inner, values = d.inner, d.values
    elif d.kind == "value":
        inner, values = d, d.values
    else:
        return None
    if inner.values is None or inner.discrete or not inner.held_ends:
        return None
    return inner, values


def require_flat(scene, why: str) -> None:
    """Refuse a 3-D scene (a card seen through the camera, or a camera) for a format whose elements
    lie in one plane: ``why`` says so in the format's words."""
    from ..scene.compile import is_card

    cards = [o.id for o in scene.objects if o.shape is not None and is_card(o)]
    if cards or scene.camera is not None:
        what = f"object {cards[0]!r} is a card seen through the camera" if cards else "it has a camera"
        raise InputError(f"the scene is 3-D ({what}); {why}: export it as glTF", "objects")

"""Colors: parsing and color spaces, as CSS Color 4 defines them (color channels: :mod:`inbetweener.channels.color`).

Conventions
-----------
* Input colors: ``#rgb``, ``#rgba``, ``#rrggbb``, ``#rrggbbaa``, CSS ``rgb()``/``rgba()``
  and ``hsl()``/``hsla()`` strings (comma or space syntax, optional ``/ alpha``), or a
  list of 3 or 4 floats in [0, 1] (sRGB, alpha 1 if absent).
* Interpolation spaces: ``srgb`` (the chapter's per-channel formula), ``linear-srgb``,
  ``oklab``, ``oklch`` and ``hsl``; polar spaces take a hue method ``shorter`` (default),
  ``longer``, ``increasing`` or ``decreasing`` (CSS Color 4 §12.4).
* Alpha is premultiplied while interpolating (the hue is not); an achromatic key's hue
  is "powerless" and taken from its neighbour, as CSS does.
* Output: sRGB RGBA floats, clipped to [0, 1].
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from .colornames import NAMED_COLORS
from .errors import InputError

SPACES = ("srgb", "linear-srgb", "oklab", "oklch", "hsl")
HUE_METHODS = ("shorter", "longer", "increasing", "decreasing")
POLAR = {"oklch": 2, "hsl": 0}  # index of the hue channel

_NUM = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"


# --------------------------------------------------------------------------- parsing
def _channel(tok: str, scale: float, text: str) -> float:
    if tok.endswith("%"):
        if not re.fullmatch(_NUM + "%", tok):
            raise InputError(f"malformed color {text!r}: {tok!r} is not a number or percentage")
        return float(tok[:-1]) / 100.0
    if not re.fullmatch(_NUM, tok):
        raise InputError(f"malformed color {text!r}: {tok!r} is not a number or percentage")
    return float(tok) / scale


def _hue(tok: str, text: str) -> float:
    m = re.fullmatch(f"({_NUM})(deg|rad|turn|grad)?", tok)
    if not m:
        raise InputError(f"malformed color {text!r}: {tok!r} is not a hue angle")
    unit = {"deg": 1.0, None: 1.0, "rad": 180 / np.pi, "turn": 360.0, "grad": 0.9}[m.group(2)]
    return float(m.group(1)) * unit


def parse_color(value: Any) -> np.ndarray:
    """One color -> sRGB RGBA floats (4,), not clipped (CSS allows out-of-range rgb())."""
    if isinstance(value, str):
        text = value.strip().lower()
        if text in NAMED_COLORS:
            text = "#" + NAMED_COLORS[text]
        if text.startswith("#"):
            h = text[1:]
            if not re.fullmatch(r"[0-9a-f]+", h) or len(h) not in (3, 4, 6, 8):
                raise InputError(f"malformed color {value!r}: expected #rgb, #rgba, #rrggbb or #rrggbbaa")
            if len(h) in (3, 4):
                h = "".join(c * 2 for c in h)
            rgba = [int(h[i : i + 2], 16) / 255.0 for i in range(0, len(h), 2)]
            return np.array(rgba + [1.0] * (4 - len(rgba)))
        m = re.fullmatch(r"(rgba?|hsla?)\((.*)\)", text)
        if not m:
            raise InputError(
                f"malformed color {value!r}: expected #hex, rgb(), hsl(), a CSS color name or a list of 3 or 4 numbers"
            )
        fn, body = m.group(1), m.group(2).strip()
        if "/" in body:
            main, alpha_tok = (s.strip() for s in body.split("/", 1))
            parts = main.replace(",", " ").split()
            alpha_tok = alpha_tok.strip()
        else:
            parts = body.replace(",", " ").split()
            alpha_tok = parts.pop(3) if len(parts) == 4 else None
        if len(parts) != 3:
            raise InputError(f"malformed color {value!r}: expected 3 channels and an optional alpha")
        alpha = 1.0 if alpha_tok is None else _channel(alpha_tok, 1.0, value)
        if fn.startswith("rgb"):
            rgb = [_channel(p, 255.0, value) for p in parts]
            return np.array(rgb + [alpha])
        hue = _hue(parts[0], value)
        s, lt = (_channel(p if p.endswith("%") else p + "%", 1.0, value) for p in parts[1:])
        return np.concatenate([hsl_to_srgb(np.array([[hue, s, lt]]))[0], [alpha]])
    if isinstance(value, (list, tuple, np.ndarray)) and len(value) in (3, 4):
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.ndim != 1:
            raise InputError(f"malformed color {str(value)[:80]}: expected 3 or 4 numbers") from None
        if not np.all(np.isfinite(arr)):
            raise InputError(f"malformed color {value!r}: channels must be finite")
        return np.concatenate([arr, [1.0] * (4 - len(arr))])
    raise InputError(f"malformed color {value!r}: expected #hex, rgb(), hsl() or a list of 3 or 4 numbers")


def is_color(value: Any) -> bool:
    """True if ``value`` is a color string (list values are treated as plain vectors)."""
    if not isinstance(value, str):
        return False
    try:
        parse_color(value)
    except InputError:
        return False
    return True


def is_gradient(value: Any) -> bool:
    """True if ``value`` is a list of two or more colors (strings or lists), not one color as numbers."""
    return isinstance(value, list) and len(value) >= 2 and all(isinstance(x, (str, list)) for x in value)


def to_hex(rgba: np.ndarray) -> str:
    """sRGB RGBA floats -> ``#rrggbb`` (``#rrggbbaa`` when alpha < 1)."""
    c = np.round(np.clip(rgba, 0, 1) * 255).astype(int)
    s = "#" + "".join(f"{v:02x}" for v in c[:3])
    return s + (f"{c[3]:02x}" if len(c) > 3 and c[3] < 255 else "")


# --------------------------------------------------------------------------- spaces
def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 transfer function, extended oddly for negative values (CSS Color 4)."""
    a = np.abs(c)
    return np.sign(c) * np.where(a <= 0.04045, a / 12.92, ((a + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    a = np.abs(c)
    return np.sign(c) * np.where(a <= 0.0031308, 12.92 * a, 1.055 * a ** (1 / 2.4) - 0.055)


# Björn Ottosson's OKLab (2020), from linear sRGB.
_M1 = np.array(
    [
        [0.4122214708, 0.5363325363, 0.0514459929],
        [0.2119034982, 0.6806995451, 0.1073969566],
        [0.0883024619, 0.2817188376, 0.6299787005],
    ]
)
_M2 = np.array(
    [
        [0.2104542553, 0.7936177850, -0.0040720468],
        [1.9779984951, -2.4285922050, 0.4505937099],
        [0.0259040371, 0.7827717662, -0.8086757660],
    ]
)
_M1_INV = np.linalg.inv(_M1)
_M2_INV = np.linalg.inv(_M2)


def linear_to_oklab(rgb: np.ndarray) -> np.ndarray:
    lms = rgb @ _M1.T
    return np.cbrt(lms) @ _M2.T


def oklab_to_linear(lab: np.ndarray) -> np.ndarray:
    lms = (lab @ _M2_INV.T) ** 3
    return lms @ _M1_INV.T


def srgb_to_hsl(rgb: np.ndarray) -> np.ndarray:
    """sRGB (N, 3) -> (hue degrees, saturation, lightness); hue NaN where achromatic."""
    mx, mn = rgb.max(axis=1), rgb.min(axis=1)
    light = (mx + mn) / 2
    d = mx - mn
    with np.errstate(divide="ignore", invalid="ignore"):
        sat = np.where((light == 0) | (light == 1), 0.0, (mx - light) / np.minimum(light, 1 - light))
        r, g, b = rgb.T
        hue = (
            np.select(
                [mx == r, mx == g],
                [(g - b) / d + np.where(g < b, 6, 0), (b - r) / d + 2],
                (r - g) / d + 4,
            )
            * 60.0
        )
    hue = np.where(d == 0, np.nan, hue)
    return np.stack([hue, sat, light], axis=1)


def hsl_to_srgb(hsl: np.ndarray) -> np.ndarray:
    h = np.mod(np.nan_to_num(hsl[:, 0]), 360.0)
    s, lt = hsl[:, 1], hsl[:, 2]

    def f(n):
        k = np.mod(n + h / 30.0, 12)
        a = s * np.minimum(lt, 1 - lt)
        return lt - a * np.maximum(-1, np.minimum(np.minimum(k - 3, 9 - k), 1))

    return np.stack([f(0), f(8), f(4)], axis=1)


def from_srgb(rgb: np.ndarray, space: str) -> np.ndarray:
    """sRGB (N, 3) -> coordinates in ``space``; polar hues are NaN where powerless."""
    if space == "srgb":
        return rgb.copy()
    if space == "hsl":
        return srgb_to_hsl(rgb)
    lin = srgb_to_linear(rgb)
    if space == "linear-srgb":
        return lin
    lab = linear_to_oklab(lin)
    if space == "oklab":
        return lab
    chroma = np.hypot(lab[:, 1], lab[:, 2])
    hue = np.mod(np.degrees(np.arctan2(lab[:, 2], lab[:, 1])), 360.0)
    return np.stack([lab[:, 0], chroma, np.where(chroma < 1e-7, np.nan, hue)], axis=1)


def to_srgb(c: np.ndarray, space: str) -> np.ndarray:
    if space == "srgb":
        return c
    if space == "hsl":
        return hsl_to_srgb(c)
    if space == "linear-srgb":
        return linear_to_srgb(c)
    if space == "oklch":
        h = np.radians(c[:, 2])
        c = np.stack([c[:, 0], c[:, 1] * np.cos(h), c[:, 1] * np.sin(h)], axis=1)
    return linear_to_srgb(oklab_to_linear(c))


def fix_hues(hue: np.ndarray, method: str) -> np.ndarray:
    """Unwrap a key sequence of hues (degrees) so that each step follows the hue method."""
    h = np.mod(hue, 360.0)
    out = h.copy()
    for i in range(1, len(h)):  # runs over keys, not samples
        d = h[i] - h[i - 1]
        if method == "shorter":
            d = d - 360 if d > 180 else d + 360 if d < -180 else d
        elif method == "longer":
            d = d - 360 if 0 < d < 180 else d + 360 if -180 < d <= 0 else d
        elif method == "increasing":
            d = d + 360 if d < 0 else d
        elif method == "decreasing":
            d = d - 360 if d > 0 else d
        out[i] = out[i - 1] + d
    return out


def fill_powerless(hue: np.ndarray) -> np.ndarray:
    """Missing hues take the next key's hue, else the previous one's (CSS 'missing' components)."""
    hue = hue.copy()
    known = np.flatnonzero(~np.isnan(hue))
    if known.size == 0:
        return np.zeros_like(hue)
    for i in np.flatnonzero(np.isnan(hue)):
        after = known[known > i]
        hue[i] = hue[after[0]] if after.size else hue[known[known < i][-1]]
    return hue

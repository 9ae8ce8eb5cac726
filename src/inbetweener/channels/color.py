"""Color channels: keys of colors, interpolated in a color space as CSS Color 4 interpolates them.

Conventions (:mod:`inbetweener.color` parses colors and converts between spaces)
-----------------------------------------------------------------------------------
* Interpolation spaces: ``srgb`` (the chapter's per-channel formula), ``linear-srgb``, ``oklab``,
  ``oklch`` and ``hsl``; polar spaces take a hue method ``shorter`` (default), ``longer``,
  ``increasing`` or ``decreasing`` (CSS Color 4 §12.4).
* Alpha is premultiplied while interpolating (the hue is not); an achromatic key's hue is
  "powerless" and taken from its neighbour, as CSS does.
* The keys' coordinates are interpolated by a :class:`~.value.ValueChannel` (any value mode);
  output: sRGB RGBA floats, clipped to [0, 1].
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..color import HUE_METHODS, POLAR, SPACES, fill_powerless, fix_hues, from_srgb, parse_color, to_srgb
from ..errors import InputError
from .protocol import Description
from .segments import Keyed
from .value import ValueChannel, as_key, handle, with_value


class ColorChannel(Keyed):
    """A track of colors: ``ColorChannel(keys, space="oklch")(times) -> (..., 4)`` sRGB RGBA; the other
    arguments are the :class:`~.value.ValueChannel`'s (interpolation, extrapolation, ease, params)."""

    kind = "color"
    orders = 0

    def __init__(self, keys: Sequence, space: str = "srgb", hue: str = "shorter", **track_args):
        if space not in SPACES:
            raise InputError(f"unknown color space {space!r}; expected one of {', '.join(SPACES)}", "space")
        if hue not in HUE_METHODS:
            raise InputError(f"unknown hue method {hue!r}; expected one of {', '.join(HUE_METHODS)}", "hue")
        if hue != "shorter" and space not in POLAR:
            raise InputError(f"a hue method only applies to the polar spaces oklch and hsl, not {space!r}", "hue")
        keys = [as_key(k) for k in keys]
        rgba = []
        for i, k in enumerate(keys):
            try:
                rgba.append(parse_color(k.get("v")))
            except InputError as e:
                raise e.at(f"keys[{i}].v") from None
        for i, k in enumerate(keys):
            if any((handle(k, side) or (None, None, None))[2] is not None for side in ("left", "right")):
                raise InputError("free/aligned handles are not supported on color tracks", f"keys[{i}].handles")
        rgba = np.array(rgba)
        coords = from_srgb(rgba[:, :3], space)
        alpha = rgba[:, 3:4]
        pre = np.ones(3, bool)
        if space in POLAR:
            hi = POLAR[space]
            coords[:, hi] = fix_hues(fill_powerless(coords[:, hi]), hue)
            pre[hi] = False
        coords[:, pre] *= alpha  # premultiply all but the hue
        self.space, self.hue, self._pre = space, hue, pre
        self.key_colors = np.clip(rgba, 0.0, 1.0)  # the keys' own colors, returned exactly where the track holds them
        values = np.concatenate([coords, alpha], axis=1)
        self.track = ValueChannel([with_value(k, v) for k, v in zip(keys, values)], **track_args)
        self.keys = self.track.keys
        self.times = self.track.times
        self.extrapolation = self.track.extrapolation
        self.value_shape = (4,)
        self.discrete = False

    def _extrapolated(self, t: np.ndarray, order: int) -> np.ndarray:
        raw = np.asarray(self.track(t), dtype=float).reshape(-1, 4)
        alpha = np.clip(raw[:, 3:4], 0.0, 1.0)
        coords = raw[:, :3].copy()
        safe = np.where(alpha > 0, alpha, 1.0)
        coords[:, self._pre] /= safe
        rgb = to_srgb(coords, self.space)
        out = np.clip(np.concatenate([rgb, alpha], axis=1), 0.0, 1.0)
        if (
            self.space != "srgb"
        ):  # the round trip through another space is inexact: where the track is on a key, the key
            after = np.clip(np.searchsorted(self.track.times, t), 0, len(self.track.times) - 1)
            for k in (after, np.maximum(after - 1, 0)):
                on = (raw == self.track.values[k]).all(axis=1)
                out[on] = self.key_colors[k[on]]
        return out

    def describe(self) -> Description:
        """The keys' colors, with the segments (modes, eases, handles) of the channel that interpolates
        their coordinates (``inner``) and the ``space`` and ``hue`` it interpolates them in."""
        inner = self.track.describe()
        return Description(
            kind=self.kind,
            times=self.times,
            values=self.key_colors,
            value_shape=(4,),
            modes=inner.modes,
            eases=inner.eases,
            ease_params=inner.ease_params,
            easing=inner.easing,
            extrapolation=self.extrapolation,
            smoothing=inner.smoothing,
            params={"space": self.space, "hue": self.hue},
            inner=inner,
        )

    def __repr__(self) -> str:
        return f"ColorChannel({len(self.keys)} keys, space={self.space!r}, hue={self.hue!r})"

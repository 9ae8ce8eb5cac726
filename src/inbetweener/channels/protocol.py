"""The one protocol every channel follows, whatever its values, and the description it gives of itself.

A channel is what a compiled track is: ``times`` (its keys, (n,)), ``value_shape`` (the shape of
one value: ``()``, ``(3,)``, ``(4,)`` for colors and quaternions, ``(N, 2)`` for outlines),
``kind`` (one of :data:`KINDS`) and ``channel(t, order=0)``, which takes any array of times and
returns ``t.shape + value_shape`` values — or with ``order=1`` the first time derivative where the
kind defines one (for orientation: the angular velocity, (..., 3)).

``channel.describe()`` is its public :class:`Description` — times, key values, per-segment modes,
coefficients, eases and handles, extrapolation — which every exporter reads instead of a channel's
own state, as Blender's exporters read the F-curve struct and three.js's read ``times``/``values``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ..errors import InputError

# the kinds of channel: one vocabulary (a file's track ``type`` "image-morph" is an image channel)
KINDS = ("value", "color", "orientation", "shape", "image")


@dataclass(frozen=True, eq=False)
class Description:
    """What a channel is, for the exporters: every field public, none of it a channel's private state.

    * ``times`` (n,), ``values`` (n, ...) — the keys as the channel holds them (value: the numbers,
      (n, D); color: the keys' sRGB RGBA; orientation: unit quaternions (w, x, y, z), each key's sign
      nearest the one before; shape: the matched outlines (n, N, 2)); ``None`` for a channel computed
      from time (along a path).
    * ``modes`` — each segment's interpolation (n - 1 names; a shape channel's blending method).
    * ``eases``, ``ease_params`` — each segment's easing string (or None) and its Penner parameters;
      ``easing`` eases a local parameter u of segments i: ``easing.eased(i, u)``.
    * ``coeffs`` — (4, n - 1, D) power coefficients in u of every segment that is a cubic in u
      (``cubic`` says which), ``handles`` — (left x, left y, right x, right y), each (n, D), every key's
      Bézier handles in time and value, and ``handle_types`` (left, right) per key.
    * ``extrapolation`` — (before, after); ``discrete`` — strings or booleans, held.
    * ``params`` — the track's mode parameters and per-kind facts (a color's ``space`` and ``hue``,
      an orientation's keys ``raw`` as given, keyed ``spins`` and cubic ``tangents``, an image
      morph's ``images``, a path channel's ``curve`` and ``motion``).
    """

    kind: str
    times: np.ndarray
    values: np.ndarray | None
    value_shape: tuple
    modes: tuple = ()
    eases: tuple = ()
    ease_params: tuple = ()
    easing: Any = None
    coeffs: np.ndarray | None = None
    cubic: np.ndarray | None = None
    handles: tuple | None = None
    handle_types: tuple | None = None
    extrapolation: tuple = ("constant", "constant")
    discrete: bool = False
    smoothing: str | None = None
    params: dict = field(default_factory=dict)
    inner: Description | None = None  # a color channel's value channel (its coordinates), an image morph's progress

    @property
    def eased(self) -> bool:
        """Whether any segment is eased."""
        return any(e not in (None, "linear") for e in self.eases)

    @property
    def held_ends(self) -> bool:
        """Whether the channel holds its end values past its keys (no extrapolation to write)."""
        return all(e == "constant" for e in self.extrapolation)


@runtime_checkable
class Channel(Protocol):
    """What every compiled track is (see the module's docstring)."""

    times: np.ndarray
    value_shape: tuple
    kind: str

    def __call__(self, t, order: int = 0) -> np.ndarray: ...

    def describe(self) -> Description: ...


def check_order(channel, order: int, highest: int = 0) -> None:
    """Refuse a derivative order the channel does not define."""
    if order not in range(highest + 1):
        what = "only its values (order 0)" if highest == 0 else f"orders 0 to {highest}"
        raise InputError(f"a {channel.kind} channel gives {what}, not order {order!r}")

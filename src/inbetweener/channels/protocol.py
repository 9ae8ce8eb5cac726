"""The one protocol every channel follows, whatever its values.

A channel is what a compiled track is: ``times`` (its keys, (n,)), ``value_shape`` (the shape of
one value: ``()``, ``(3,)``, ``(4,)`` for colors and quaternions, ``(N, 2)`` for outlines),
``kind`` (``value``, ``color``, ``orientation``, ``shape``, ``image``) and
``channel(t, order=0)``, which takes any array of times and returns ``t.shape + value_shape``
values — or with ``order=1`` the first time derivative where the kind defines one (for
orientation: the angular velocity, (..., 3)).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..errors import InputError

KINDS = ("value", "color", "orientation", "shape", "image")


@runtime_checkable
class Channel(Protocol):
    times: np.ndarray
    value_shape: tuple
    kind: str

    def __call__(self, t, order: int = 0) -> np.ndarray: ...


def check_order(channel, order: int, highest: int = 0) -> None:
    """Refuse a derivative order the channel does not define."""
    if order not in range(highest + 1):
        what = "only its values (order 0)" if highest == 0 else f"orders 0 to {highest}"
        raise InputError(f"a {channel.kind} channel gives {what}, not order {order!r}")

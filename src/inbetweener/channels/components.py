"""A vector channel whose components are channels of their own: separate dimensions.

After Effects' "Separate Dimensions" and Blender's per-component F-curves key ``position.x`` and
``position.y`` on their own, each with its keys, interpolation and easing; the property the renderer
and the exporters read is still the vector.  :class:`ComponentChannel` is that vector: each given
component from its channel, the others from a static value.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..errors import InputError
from .protocol import Channel, Description, check_order


class ComponentChannel:
    """``parts`` (component index -> a scalar channel) over ``base`` (the vector whose other components
    stay as they are): ``channel(t)`` -> (..., len(base)); ``order=1`` the components' derivatives."""

    kind = "value"
    discrete = False

    def __init__(self, parts: Mapping[int, Channel], base):
        self.base = np.asarray(base, dtype=float).reshape(-1)
        for k, part in parts.items():
            if not 0 <= k < self.base.size:
                raise InputError(f"component {k} is not one of the {self.base.size} of the vector", "tracks")
            if tuple(part.value_shape) != () or part.kind != "value":
                raise InputError(f"component {k}'s channel must give numbers, not {part.kind} {list(part.value_shape)}")
        self.parts = dict(sorted(parts.items()))
        self.value_shape = self.base.shape
        self.times = np.unique(np.concatenate([np.asarray(p.times, dtype=float) for p in self.parts.values()]))

    def __call__(self, t, order: int = 0) -> np.ndarray:
        check_order(self, order, 1)
        t = np.asarray(t, dtype=float)
        out = np.broadcast_to(np.zeros_like(self.base) if order else self.base, t.shape + self.base.shape).copy()
        for k, part in self.parts.items():
            out[..., k] = part(t, order)
        return out

    def describe(self) -> Description:
        """Not keyed as a whole: each component's channel in ``params["components"]``, the static vector
        in ``params["base"]``."""
        return Description(
            kind=self.kind,
            times=self.times,
            values=None,
            value_shape=tuple(self.value_shape),
            params={"components": self.parts, "base": self.base},
        )

    def __repr__(self) -> str:
        return f"ComponentChannel(components {list(self.parts)} of {self.base.size})"

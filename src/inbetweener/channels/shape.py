"""Shape channels: keys that are outlines, in-betweened by a registered blending mode.

Outlines with different vertex counts (or ``match="auto"``) are resampled to a common count and
each aligned to the one before it (start vertex and direction); the blending modes themselves are
registered units (:mod:`.modes.shape`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from ..morph import shape as sh
from . import registry
from .protocol import Description
from .segments import Keyed, SegmentEasing, check_key_times, extrapolation_pair, segment_coordinates


class ShapeChannel(Keyed):
    """Keys (time, outline) -> ``channel(t)`` of shape (..., N, 2); ``method`` a registered shape mode
    (``linear``, ``intrinsic``, ``arap``, ...); ``eases`` one easing (or None) per segment."""

    kind = "shape"
    orders = 0
    discrete = False

    def __init__(
        self,
        times: Sequence[float],
        outlines: Sequence,
        method: str = "linear",
        match=None,
        eases=None,
        extrapolation="constant",
    ):
        mode = registry.get(method, "shape", path="method")
        t = check_key_times(times)
        keys = [sh.as_outline(o, f"keys[{i}]") for i, o in enumerate(outlines)]
        if len(keys) != t.size:
            raise InputError(f"expected {t.size} outlines, got {len(keys)}", "keys")
        counts = {len(k) for k in keys}
        if match == "index" and len(counts) > 1:
            raise InputError(
                f"matching by index needs the same vertex count in every key, got {sorted(counts)}; "
                "'auto' resamples and aligns them",
                "match",
            )
        if match == "auto" or len(counts) > 1:
            n = max(counts)
            keys = [sh.resample(keys[0], n)] + [None] * (len(keys) - 1)
            for i in range(1, len(keys)):
                keys[i] = sh.match(keys[i - 1], sh.as_outline(outlines[i]), n)[1]
        self.times, self.keys, self.method, self.match = t, np.array(keys), method, match
        self.extrapolation = extrapolation_pair(extrapolation)
        self.value_shape = self.keys.shape[1:]
        self.eases = list(eases or [None] * (len(t) - 1))
        self._easing = SegmentEasing(self.eases, np.diff(t), paths=[f"keys[{i}].ease" for i in range(len(t) - 1)])
        self._mode = mode
        self._blends: dict = {}
        for k in range(len(t) - 1):  # built now, so that an outline a mode cannot morph is refused at load
            self._blend(k)

    def __getstate__(self):  # factorizations (ARAP's) need not pickle: a worker makes them again when it draws
        return {**self.__dict__, "_blends": {}}

    def _blend(self, k: int):
        if k not in self._blends:
            try:
                self._blends[k] = self._mode.build(self.keys[k], self.keys[k + 1])
            except InputError as e:
                raise e.at(f"keys[{k}]") from None
        return self._blends[k]

    def _inside(self, t: np.ndarray, order: int) -> np.ndarray:
        if len(self.times) == 1:
            return np.broadcast_to(self.keys[0], t.shape + self.value_shape).copy()
        i, u = segment_coordinates(self.times, t)
        u = self._easing.eased(i, u)[0]
        out = np.empty((len(t),) + self.value_shape)
        for k in np.unique(i):  # one blend per segment, vectorized over its samples
            m = i == k
            out[m] = self._blend(int(k))(u[m])
        return out

    def describe(self) -> Description:
        n = len(self.times)
        return Description(
            kind=self.kind,
            times=self.times,
            values=self.keys,
            value_shape=tuple(self.value_shape),
            modes=(self.method,) * (n - 1),
            eases=tuple(self.eases),
            easing=self._easing,
            extrapolation=self.extrapolation,
            params={"method": self.method, "match": self.match},
        )

    def __repr__(self) -> str:
        return f"ShapeChannel({len(self.times)} keys, method={self.method!r})"

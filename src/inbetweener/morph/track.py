"""Shape keyframes: a track whose keys are outlines, in-betweened by a blending method."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..channels.protocol import check_order
from ..channels.segments import SegmentEasing, finite_times, segment_coordinates, with_nan
from ..errors import InputError
from . import shape as sh


class ShapeTrack:
    """Keys (time, outline) -> ``track(t)`` of shape (..., N, 2).

    Outlines with different vertex counts (or ``match="auto"``) are resampled to a common count
    and each aligned to the one before it (start vertex and direction); ``method`` is one of
    ``linear``, ``intrinsic``, ``arap``; ``eases`` one easing (or None) per segment.
    """

    def __init__(self, times: Sequence[float], outlines: Sequence, method: str = "linear", match=None, eases=None):
        if method not in sh.METHODS:
            raise InputError(
                f"unknown shape blending method {method!r}; expected one of {', '.join(sh.METHODS)}", "method"
            )
        t = np.asarray(times, dtype=float)
        if t.ndim != 1 or len(t) == 0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise InputError("shape key times must increase strictly", "keys")
        keys = [sh.as_outline(o, f"keys[{i}]") for i, o in enumerate(outlines)]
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
        self.times, self.keys, self.method = t, np.array(keys), method
        self.value_shape = self.keys.shape[1:]
        self.discrete = False
        self._easing = SegmentEasing(
            list(eases or []), np.diff(t), paths=[f"keys[{i}].ease" for i in range(len(t) - 1)]
        )
        self._arap = {}
        if method == "arap":  # prefactored now, so that an outline it cannot morph is refused at load
            for k in range(len(t) - 1):
                try:
                    self._arap[k] = sh.ARAP(self.keys[k], self.keys[k + 1])
                except InputError as e:
                    raise e.at(f"keys[{k}]") from None

    kind = "shape"

    def __getstate__(self):  # the ARAP factorizations do not pickle: a worker makes them again when it draws
        return {**self.__dict__, "_arap": {}}

    def __call__(self, times, order: int = 0) -> np.ndarray:
        check_order(self, order)
        times, bad = finite_times(times, self.times[0], self.times[-1])
        return with_nan(self._outlines(times), bad)

    def _outlines(self, times) -> np.ndarray:
        t = np.asarray(times, dtype=float)
        shape = t.shape
        t = t.reshape(-1)
        x = self.times
        if len(x) == 1:
            return np.broadcast_to(self.keys[0], shape + self.value_shape).copy()
        i, u = segment_coordinates(x, t)
        u = self._easing.eased(i, u)[0]
        out = np.empty((len(t),) + self.value_shape)
        for k in np.unique(i):  # one blend per segment, vectorized over its samples
            m = i == k
            uk = u[m]
            a, b = self.keys[k], self.keys[k + 1]
            if self.method == "arap":
                if k not in self._arap:
                    self._arap[k] = sh.ARAP(a, b)
                out[m] = self._arap[k](uk)
            else:
                out[m] = sh.blend(a, b, uk, self.method)
        return out.reshape(shape + self.value_shape)

"""What every keyed channel does between two keys: find the segment of each time, and ease its
local parameter u (CSS easing functions or Penner's, as Blender evaluates them)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import easing as _easing
from ..curves.piecewise import segment_coordinates
from ..errors import InputError

__all__ = ["SegmentEasing", "segment_coordinates"]

_STEP = 1e-6  # of u, for the slope of an easing by central differences


def check_leaving(n: int, ease, interpolation) -> None:
    """A key's ease and interpolation shape the segment *leaving* it; the last key has none (in a
    cycle too: it meets the next cycle's first key), so either one there is a mistake (pass None
    for what the caller knows to act otherwise)."""
    for name, value in (("ease", ease), ("interpolation", interpolation)):
        if value is not None:
            where = f"put it on keys[{n - 2}]" if n > 1 else "a track of one key holds its value"
            raise InputError(
                f"keys[{n - 1}] is the last key: a key's {name} shapes the segment leaving it, and no "
                f"segment leaves this one; {where}",
                f"keys[{n - 1}].{name}",
            )


def finite_times(t, t0: float, t1: float, extrapolation=("constant", "constant")):
    """(safe times, which gave no value): a NaN time has no value, nor has ±inf unless that side
    holds its end value (``constant``); the safe times put those at the first key, so that every
    kernel sees finite times, and the caller writes NaN there."""
    t = np.asarray(t, dtype=float)
    bad = np.isnan(t)
    inf = np.isinf(t)
    if inf.any():
        bad |= (t < 0) & inf & (extrapolation[0] != "constant")
        bad |= (t > 0) & inf & (extrapolation[1] != "constant")
        t = np.where(inf, np.where(t < 0, t0, t1), t)
    return (np.where(bad, t0, t) if bad.any() else t), bad


def with_nan(values: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """``values`` with NaN (None for discrete values) where ``bad`` (the time's shape) is set."""
    if bad.any():
        values = np.array(values, dtype=float if values.dtype.kind != "O" else object, copy=True)
        values[bad] = None if values.dtype.kind == "O" else np.nan
    return values


class SegmentEasing:
    """Per-segment easings of the local parameter: ``eased(i, u) -> (u', du'/du)``.

    ``specs[i]`` is segment i's easing string (or None: not eased), ``params[i]`` its Penner
    parameters, ``durations[i]`` its length in time (Penner easings such as ``elastic`` depend on
    it).  Segments with the same easing are eased by one array call.
    """

    def __init__(self, specs: Sequence[str | None], durations, params=None, paths: Sequence[str] | None = None):
        self.durations = np.asarray(durations, dtype=float)
        groups: dict[tuple, list[int]] = {}
        self._css: dict[str, object] = {}
        for i, spec in enumerate(specs):
            if spec is None or spec == "linear":
                continue
            prm = params[i] if params is not None else _easing.PennerParams()
            if not _easing.is_penner(spec) and spec not in self._css:
                try:
                    self._css[spec] = _easing.easing(spec)
                except InputError as e:
                    raise e.at(paths[i] if paths else "") from None
            groups.setdefault((spec, prm), []).append(i)
        self.groups = [(spec, prm, np.array(segs)) for (spec, prm), segs in groups.items()]

    def __bool__(self) -> bool:
        return bool(self.groups)

    def _fn(self, spec: str, prm, u: np.ndarray, h: np.ndarray) -> np.ndarray:
        css = self._css.get(spec)
        return css(u) if css is not None else _easing.penner(spec, u * h, 0.0, 1.0, h, prm)

    def eased(self, i: np.ndarray, u: np.ndarray, slope: bool = False):
        """The eased parameters, and (with ``slope``) d(eased u)/du, else None."""
        if not self.groups:
            return u, (np.ones_like(u) if slope else None)
        u = np.array(u, dtype=float, copy=True)
        du = np.ones_like(u) if slope else None
        for spec, prm, segs in self.groups:
            m = np.isin(i, segs)
            if not m.any():
                continue
            um, hm = u[m], self.durations[i[m]]
            u[m] = self._fn(spec, prm, um, hm)
            if slope:
                lo, hi = np.maximum(um - _STEP, 0), np.minimum(um + _STEP, 1)
                du[m] = (self._fn(spec, prm, hi, hm) - self._fn(spec, prm, lo, hm)) / (hi - lo)
        return u, du

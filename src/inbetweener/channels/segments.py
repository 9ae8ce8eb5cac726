"""What every keyed channel does around its keys, whatever its values: check the key times, find
each time's segment and ease its local parameter u (CSS easing functions or Penner's, as Blender
evaluates them), and carry the channel past its first and last keys (extrapolation: hold, continue
linearly, or repeat — cycle, cycle with offset, ping-pong — as Blender's Cycles modifier does).

:class:`Keyed` is the envelope every keyed channel shares: NaN and infinite times, the cyclic time
map and linear ends; a channel kind supplies only what happens inside its keys and how a lap or a
line continues its own values.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .. import easing as _easing
from ..curves.piecewise import segment_coordinates
from ..errors import InputError

__all__ = [
    "CYCLIC",
    "EXTRAPOLATIONS",
    "Keyed",
    "SegmentEasing",
    "check_key_times",
    "extrapolation_pair",
    "map_cyclic_time",
    "segment_coordinates",
]

EXTRAPOLATIONS = ("constant", "linear", "cycle", "cycle-offset", "ping-pong")
CYCLIC = ("cycle", "cycle-offset", "ping-pong")
MIN_KEY_GAP = 1e-9  # the least time between two keys, relative to their magnitude (at least 1)

_STEP = 1e-6  # of u, for the slope of an easing by central differences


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


def check_key_times(times, where=lambda i: f"keys[{i}].t") -> np.ndarray:
    """The key times as floats (n,), checked once for every kind of channel: at least one, finite,
    strictly increasing, and no two closer than MIN_KEY_GAP (relative to their magnitude), since
    closer keys make segments whose slopes overflow.  ``where(i)``: the path of key i's time."""
    t = np.asarray(times, dtype=float).reshape(-1)
    if t.size == 0:
        raise InputError("a track needs at least one key", "keys")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InputError("must be finite (no NaN or inf)", where(int(bad[0])))
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise InputError(f"key times must increase strictly, but {t[i]:g} follows {t[i - 1]:g}", where(i))
    close = np.flatnonzero(np.diff(t) < MIN_KEY_GAP * np.maximum(1.0, np.abs(t[1:])))
    if close.size:
        i = int(close[0]) + 1
        raise InputError(
            f"keys {t[i - 1]:.17g} and {t[i]:.17g} are closer than {MIN_KEY_GAP:g} (relative to their time)", where(i)
        )
    return t


def extrapolation_pair(extrapolation) -> tuple[str, str]:
    """(before, after) from one name for both sides, a pair, or ``{"before": ..., "after": ...}``."""
    if isinstance(extrapolation, str):
        pair = (extrapolation, extrapolation)
    elif isinstance(extrapolation, tuple) and len(extrapolation) == 2:
        pair = extrapolation
    elif isinstance(extrapolation, Mapping) or hasattr(extrapolation, "before"):
        get = extrapolation.get if isinstance(extrapolation, Mapping) else lambda k, d: getattr(extrapolation, k, d)
        if isinstance(extrapolation, Mapping):
            unknown = set(extrapolation) - {"before", "after"}
            if unknown:
                raise InputError(
                    f"unknown field {sorted(unknown)[0]!r}; expected 'before' and/or 'after'", "extrapolation"
                )
        pair = (get("before", "constant"), get("after", "constant"))
    else:
        raise InputError("expected a string or {'before': ..., 'after': ...}", "extrapolation")
    for mode in pair:
        if mode not in EXTRAPOLATIONS:
            raise InputError(
                f"unknown extrapolation {mode!r}; expected one of {', '.join(EXTRAPOLATIONS)}", "extrapolation"
            )
    return pair


def map_cyclic_time(t: np.ndarray, t0: float, t1: float, extrapolation: tuple[str, str]):
    """Map times outside [t0, t1] into it for cyclic extrapolation (NaN stays NaN).

    Returns the mapped times, the number of whole periods to offset the value by
    (``cycle-offset``; else None) and the derivative sign (-1 on mirrored ping-pong laps).
    """
    period = t1 - t0
    tm = t.copy()
    cycles = None
    sign = np.ones_like(t)
    if period <= 0:
        return np.full_like(t, t0), None, sign
    for side, mask in (("before", t < t0), ("after", t > t1)):
        mode = extrapolation[0 if side == "before" else 1]
        if mode not in CYCLIC or not mask.any():
            continue
        k = np.floor((t[mask] - t0) / period)
        local = t[mask] - k * period
        if side == "after":  # the end of a lap belongs to that lap, as in Blender's Cycles modifier
            # (within rounding: a frame time in seconds, i / fps, lands a few ulps either side of the seam)
            at_end = np.abs(local - t0) <= 8 * np.spacing(np.abs(t[mask]) + abs(period))
            local = np.where(at_end, t1, local)
            k = np.where(at_end, k - 1, k)
        if mode == "ping-pong":
            odd = np.mod(k, 2) == 1
            local = np.where(odd, t0 + t1 - local, local)
            sign[mask] = np.where(odd, -1.0, 1.0)
        if mode == "cycle-offset":
            if cycles is None:
                cycles = np.zeros_like(t)
            cycles[mask] = k
        tm[mask] = local
    return tm, cycles, sign


class Keyed:
    """The envelope of a keyed channel: ``channel(t, order=0)`` for any array of times.

    NaN times give NaN (±inf: the end value where that side holds it); inside the keys the kind's
    :meth:`_inside` answers; past them, ``extrapolation`` (before, after) holds the end value
    (``constant``), continues it along the end's rate of change (``linear``, by :meth:`_linear`), or
    maps the time into the keys (``cycle``, ``ping-pong``; ``cycle-offset`` also shifts each lap by
    :meth:`_lap`).  Subclasses set ``times``, ``extrapolation``, ``value_shape``, ``kind`` and
    ``orders`` (the highest derivative order they give).
    """

    times: np.ndarray
    extrapolation: tuple[str, str] = ("constant", "constant")
    value_shape: tuple = ()
    kind: str = "value"
    orders: int = 0

    def __call__(self, times, order: int = 0) -> np.ndarray:
        from .protocol import check_order

        check_order(self, order, self.orders)
        t, bad = finite_times(times, self.times[0], self.times[-1], self.extrapolation)
        shape = t.shape
        out = self._extrapolated(t.reshape(-1), order)
        return with_nan(out.reshape(shape + out.shape[1:]), bad)

    def _extrapolated(self, t: np.ndarray, order: int) -> np.ndarray:
        x0, x1 = self.times[0], self.times[-1]
        cycles = sign = None
        tm = t
        if any(m in CYCLIC for m in self.extrapolation):
            tm, cycles, sign = map_cyclic_time(t, x0, x1, self.extrapolation)
        out = self._inside(np.clip(tm, x0, x1), order)
        if sign is not None and order and (sign < 0).any():
            out = out * sign.reshape((-1,) + (1,) * (out.ndim - 1))
        if cycles is not None and (cycles != 0).any():
            out = self._lap(out, cycles, order)
        for side, mask in ((0, t < x0), (1, t > x1)):
            mode = self.extrapolation[side]
            if mask.any() and mode not in CYCLIC:
                if mode == "linear":
                    out[mask] = self._linear(side, t[mask] - (x0 if side == 0 else x1), order)
                elif order:
                    out[mask] = 0.0
        return out

    def _inside(self, t: np.ndarray, order: int) -> np.ndarray:
        """Values (or derivatives) at times within the keys, (N, *shape)."""
        raise NotImplementedError

    def _lap(self, values: np.ndarray, cycles: np.ndarray, order: int) -> np.ndarray:
        """``values`` on laps ``cycles`` away from the keys, for ``cycle-offset``: by default each lap
        adds the change from the first key to the last."""
        if order:
            return values
        first, last = self._inside(self.times[:1], 0)[0], self._inside(self.times[-1:], 0)[0]
        return values + cycles.reshape((-1,) + (1,) * (values.ndim - 1)) * (last - first)

    def _linear(self, side: int, dt: np.ndarray, order: int) -> np.ndarray:
        """The end value continued at the end's rate of change, ``dt`` past it (by default: the rate
        from a one-sided difference of the values inside)."""
        x0, x1 = self.times[0], self.times[-1]
        end = x0 if side == 0 else x1
        if len(self.times) == 1:
            v = self._inside(np.array([end]), 0)[0]
            return np.broadcast_to(np.zeros_like(v) if order else v, (len(dt),) + v.shape).copy()
        h = 1e-6 * (x1 - x0)
        a, b = (end, end + h) if side == 0 else (end - h, end)
        va, vb = self._inside(np.array([a, b]), 0)
        rate = (vb - va) / h
        if order:
            return np.broadcast_to(rate, (len(dt),) + rate.shape).copy()
        v = va if side == 0 else vb
        return v + dt.reshape((-1,) + (1,) * v.ndim) * rate

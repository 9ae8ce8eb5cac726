"""Keyframe tracks: keys (time, value) and how to get from each key to the next.

A :class:`Track` is built once (tangents, spline systems and Bézier handles are solved in
the constructor) and then evaluates any array of times in one vectorized pass.

Conventions
-----------
* The interpolation mode of a key governs the segment that *leaves* it; a key without
  one uses the track's mode (default ``linear``).
* ``ease`` warps the local parameter u of the segment leaving the key.  With
  ``interpolation: linear`` a Penner ease reproduces Blender's easing interpolation of
  that name exactly (``elastic`` depends on the change, as in Blender).
* Values are scalars or fixed-shape arrays; strings and booleans are discrete (step only).
* Time units are arbitrary; Blender equivalence takes one unit as one frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import easing as _easing
from .channels import registry
from .channels.protocol import check_order
from .channels.segments import SegmentEasing, finite_times, segment_coordinates, with_nan
from .curves import bezier, piecewise
from .errors import InputError

EXTRAPOLATIONS = ("constant", "linear", "cycle", "cycle-offset", "ping-pong")
CYCLIC = ("cycle", "cycle-offset", "ping-pong")
MIN_KEY_GAP = 1e-9  # the least time between two keys, relative to their magnitude (at least 1)
SMOOTHINGS = ("none", "continuous-acceleration")  # Blender's F-curve auto-handle smoothing


@dataclass(frozen=True)
class Handle:
    """A Bézier handle: its type, and for ``free``/``aligned`` its offset (dt, dv) from the key."""

    type: str = "auto-clamped"
    dt: float | None = None
    dv: Any = None

    def __post_init__(self):
        if self.type not in bezier.HANDLE_TYPES:
            raise InputError(
                f"unknown handle type {self.type!r}; expected one of {', '.join(bezier.HANDLE_TYPES)}", "type"
            )
        given = self.dt is not None or self.dv is not None
        if self.type in ("free", "aligned") and (self.dt is None or self.dv is None):
            raise InputError(f"a {self.type!r} handle needs both dt and dv")
        if self.type not in ("free", "aligned") and given:
            raise InputError(f"a {self.type!r} handle is computed; dt and dv are only for 'free' and 'aligned' handles")


@dataclass(frozen=True)
class Key:
    """One keyframe: time ``t``, value ``v``, and optional per-key overrides."""

    t: float
    v: Any
    interpolation: str | None = None
    ease: str | None = None
    left: Handle | None = None
    right: Handle | None = None
    tangent: Any = None
    in_tangent: Any = None
    out_tangent: Any = None
    tension: float | None = None
    continuity: float | None = None
    bias: float | None = None
    control: Any = None
    back: float | None = None
    amplitude: float | None = None
    period: float | None = None
    params: Mapping[str, Any] = field(default_factory=dict)  # the fields of registered modes not named above

    def get(self, name: str):
        """A per-key field by name (None where the key does not set it)."""
        return getattr(self, name) if name in KEY_ATTRIBUTES else self.params.get(name)


KEY_ATTRIBUTES = frozenset(("tension", "continuity", "bias", "tangent", "in_tangent", "out_tangent", "control"))


def extrapolation_pair(extrapolation) -> tuple[str, str]:
    if isinstance(extrapolation, str):
        pair = (extrapolation, extrapolation)
    elif isinstance(extrapolation, tuple) and len(extrapolation) == 2:
        pair = extrapolation
    elif isinstance(extrapolation, Mapping):
        unknown = set(extrapolation) - {"before", "after"}
        if unknown:
            raise InputError(f"unknown field {sorted(unknown)[0]!r}; expected 'before' and/or 'after'", "extrapolation")
        pair = (extrapolation.get("before", "constant"), extrapolation.get("after", "constant"))
    else:
        raise InputError("expected a string or {'before': ..., 'after': ...}", "extrapolation")
    for side, mode in zip(("before", "after"), pair):
        if mode not in EXTRAPOLATIONS:
            raise InputError(
                f"unknown extrapolation {mode!r}; expected one of {', '.join(EXTRAPOLATIONS)}", "extrapolation"
            )
    return pair


def _discrete_repr(v) -> str:
    return f"the string {v!r}" if isinstance(v, str) else f"the boolean {v!r}"


def _as_value_array(values: Sequence[Any]) -> np.ndarray | None:
    """(n, D) float array of the key values, or None if they are discrete."""
    if any(isinstance(v, (str, bool, np.bool_)) for v in values):
        return None
    arrs = []
    shape = None
    for i, v in enumerate(values):
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"expected a number or a list of numbers, got {v!r}", f"keys[{i}].v") from None
        if shape is None:
            shape = a.shape
        elif a.shape != shape:
            raise InputError(f"value has shape {list(a.shape)} but key 0 has shape {list(shape)}", f"keys[{i}].v")
        if not np.all(np.isfinite(a)):
            raise InputError("value must be finite (no NaN or inf)", f"keys[{i}].v")
        arrs.append(a.reshape(-1))
    return np.stack(arrs)


class Track:
    """An animation curve: keys plus interpolation, easing and extrapolation.

    ``Track(keys, interpolation="natural")(times)`` returns an array of shape
    ``times.shape + value_shape``.  See the module docstring for the conventions.
    """

    def __init__(
        self,
        keys: Sequence[Key],
        interpolation: str = "linear",
        extrapolation: str | Mapping[str, str] = "constant",
        ease: str | None = None,
        *,
        alpha: float = 0.0,
        tension: float = 0.0,
        continuity: float = 0.0,
        bias: float = 0.0,
        slopes: tuple[Any, Any] = (0.0, 0.0),
        bspline_fit: str = "approximating",
        smoothing: str = "continuous-acceleration",
        angle: str | None = None,
        wrap: str = "none",
        back: float = 1.70158,
        amplitude: float = 0.8,
        period: float = 4.1,
        params: Mapping[str, Any] | None = None,
    ):
        keys = [k if isinstance(k, Key) else Key(*k) for k in keys]
        if not keys:
            raise InputError("a track needs at least one key", "keys")
        self.keys = tuple(keys)
        self.interpolation = interpolation
        self.extrapolation = extrapolation_pair(extrapolation)
        self.ease = ease
        self.alpha = alpha
        self.angle = angle
        registry.get(interpolation)
        if smoothing not in SMOOTHINGS:
            raise InputError(
                f"unknown auto smoothing {smoothing!r}; expected one of {', '.join(SMOOTHINGS)}", "smoothing"
            )
        self.smoothing = smoothing
        if bspline_fit not in ("approximating", "interpolating"):
            raise InputError(
                f"unknown bspline fit {bspline_fit!r}; expected 'approximating' or 'interpolating'", "bspline"
            )
        if angle not in (None, "deg", "rad"):
            raise InputError(f"unknown angle unit {angle!r}; expected 'deg' or 'rad'", "angle")
        if wrap not in ("none", "shortest"):
            raise InputError(f"unknown wrap {wrap!r}; expected 'none' or 'shortest'", "wrap")

        t = np.array([self._number(k.t, f"keys[{i}].t") for i, k in enumerate(keys)])
        bad = np.flatnonzero(np.diff(t) <= 0)
        if bad.size:
            i = bad[0] + 1
            raise InputError(f"key times must increase strictly, but {t[i]:g} follows {t[i - 1]:g}", f"keys[{i}].t")
        close = np.flatnonzero(np.diff(t) < MIN_KEY_GAP * np.maximum(1.0, np.abs(t[1:])))
        if close.size:  # closer keys make segments whose slopes overflow
            i = close[0] + 1
            raise InputError(
                f"keys {t[i - 1]:.17g} and {t[i]:.17g} are closer than {MIN_KEY_GAP:g} (relative to their time)",
                f"keys[{i}].t",
            )
        self.times = t
        self.modes = [k.interpolation or interpolation for k in keys]
        for i, m in enumerate(self.modes):
            registry.get(m, path=f"keys[{i}].interpolation")

        values = _as_value_array([k.v for k in keys])
        self.discrete = values is None
        if self.discrete:
            self.discrete_values = np.array([k.v for k in keys], dtype=object)
            for i, m in enumerate(self.modes[:-1]):
                if m != "step":
                    j = next(j for j, k in enumerate(keys) if isinstance(k.v, (str, bool, np.bool_)))
                    raise InputError(
                        f"discrete values (strings, booleans) can only use 'step', not {m!r} "
                        f"(keys[{j}].v is {_discrete_repr(keys[j].v)}, which makes the track discrete)",
                        f"keys[{i}].interpolation",
                    )
            self.value_shape: tuple[int, ...] = ()
            return
        self.value_shape = np.asarray(keys[0].v, dtype=float).shape
        if wrap == "shortest":
            if angle is None:
                raise InputError("'wrap': 'shortest' needs 'angle': 'deg' or 'rad'", "wrap")
            full = 360.0 if angle == "deg" else 2 * math.pi
            step = np.diff(values, axis=0)
            step = full / 2 - np.mod(full / 2 - step, full)  # each turn in (-half, half]
            values = values[:1] + np.concatenate([np.zeros_like(values[:1]), np.cumsum(step, axis=0)])
        self.values = values
        self._params = {
            **(params or {}),
            "alpha": alpha,
            "tension": tension,
            "continuity": continuity,
            "bias": bias,
            "slopes": slopes,
            "bspline": bspline_fit,
        }
        self._penner_defaults = _easing.PennerParams(back, amplitude, period)
        self._build()

    # ------------------------------------------------------------------ construction
    @staticmethod
    def _number(x, path: str) -> float:
        if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
            raise InputError(f"expected a number, got {x!r}", path)
        if not math.isfinite(x):
            raise InputError("must be finite (no NaN or inf)", path)
        return float(x)

    def key_vector(self, i: int | None, name: str, value) -> np.ndarray:
        """``value`` (a key's field ``name``, or a track's where i is None) broadcast to the value shape."""
        where = name if i is None else f"keys[{i}].{name}"
        try:
            a = np.asarray(value, dtype=float)
            a = np.broadcast_to(a, self.value_shape).reshape(-1)
        except (TypeError, ValueError):
            raise InputError(f"expected a value of shape {list(self.value_shape)}, got {value!r}", where) from None
        if not np.all(np.isfinite(a)):
            raise InputError("must be finite (no NaN or inf)", where)
        return a

    def _build(self) -> None:
        t, p = self.times, self.values
        n, dim = p.shape
        self.n_segments = max(n - 1, 0)
        if n == 1:
            return
        seg_modes = np.array(self.modes[:-1])
        coeffs = np.zeros((4, n - 1, dim))
        for mode in set(seg_modes.tolist()):
            if mode == "bezier":
                continue
            sel = seg_modes == mode
            coeffs[:, sel] = registry.get(mode).segments(self)[:, sel]
        self.coeffs = coeffs
        self._all_linear = bool(np.all(seg_modes == "linear"))
        self._bezier_sel = seg_modes == "bezier"
        self._all_bezier = bool(self._bezier_sel.all())
        self._has_bezier_key = "bezier" in self.modes
        self._check_handles()
        if self._has_bezier_key:
            self._build_bezier()
        self._build_easing()
        self._end_slopes = (self._end_slope(0), self._end_slope(1))
        self._cyclic_side = any(m in CYCLIC for m in self.extrapolation)
        plain = not self._bezier_sel.any() and not self._ease_groups
        self._interp_only = plain and self._all_linear and all(m != "linear" for m in self.extrapolation)
        self._ppoly = None
        if plain:
            lines = []
            for side, val in enumerate((p[0], p[-1])):
                slope = self._end_slopes[side] if self.extrapolation[side] == "linear" else np.zeros(dim)
                lines.append((val, slope))
            self._ppoly = piecewise.to_ppoly(t, coeffs, lines[0], lines[1])
            last = coeffs[:, -1]
            self._end_derivative = (last[1] + 2 * last[2] + 3 * last[3]) / (t[-1] - t[-2])
            if dim == 1:
                self._end_derivative = self._end_derivative[0]

    def param(self, name: str):
        """A track-level field of the interpolation modes (``alpha``, ``slopes``, a registered mode's own)."""
        if name in self._params:
            return self._params[name]
        fields = {
            **registry.fields("key"),
            **registry.fields("track"),
        }  # a per-key field's default stands for the track's
        return fields[name][1]

    def per_key(self, name: str) -> np.ndarray:
        """A per-key number (n,): the key's own value, else the track's."""
        default = self.param(name)
        return np.array([default if k.get(name) is None else k.get(name) for k in self.keys], dtype=float)

    def _check_handles(self) -> None:
        for i, k in enumerate(self.keys):
            # Blender stores both handles on every key; they act only on a neighbouring Bézier segment
            if k.left is None and k.right is None:
                continue
            for side, h in (("left", k.left), ("right", k.right)):
                if h is None or h.dt is None:
                    continue
                sign_ok = h.dt <= 0 if side == "left" else h.dt >= 0
                if not sign_ok:
                    raise InputError(
                        f"a {side} handle's dt must be {'<= 0' if side == 'left' else '>= 0'}, got {h.dt:g}",
                        f"keys[{i}].handles.{side}.dt",
                    )
                self.key_vector(i, f"handles.{side}.dv", h.dv)

    def _build_bezier(self) -> None:
        t, p = self.times, self.values
        n, dim = p.shape
        self.handles = self._fcurve_handles()
        lx, ly, rx, ry = self.handles
        tt = np.broadcast_to(t[:, None], (n, dim))
        x = np.stack([tt[:-1], rx[:-1], lx[1:], tt[1:]])  # (4, nseg, dim)
        y = np.stack([p[:-1], ry[:-1], ly[1:], p[1:]])
        # non-bezier segments become straight placeholders; they are never read
        lin_x = np.stack([tt[:-1], tt[:-1] * 2 / 3 + tt[1:] / 3, tt[:-1] / 3 + tt[1:] * 2 / 3, tt[1:]])
        sel = self._bezier_sel[None, :, None]
        x = np.where(sel, x, lin_x)
        y = np.where(sel, y, np.stack([p[:-1]] * 2 + [p[1:]] * 2))
        x, y = bezier.correct_segments(x, y)
        self._bezier = [bezier.BezierSegments(x[:, :, d], y[:, :, d]) for d in range(dim)]
        self._direct_bezier = None  # y(t) tables, built for the first large evaluation (see _bezier_values)

    def _fcurve_handles(self):
        """Every key's Bézier handles, computed as Blender does (they also steer extrapolation)."""
        t, p = self.times, self.values
        n, dim = p.shape
        lt, rt = [], []
        left = np.full((n, 2, dim), np.nan)
        right = np.full((n, 2, dim), np.nan)
        for i, k in enumerate(self.keys):
            for side, h, types, arr in (("left", k.left, lt, left), ("right", k.right, rt, right)):
                h = h or Handle()
                types.append(h.type)
                if h.dt is not None:
                    arr[i, 0] = h.dt
                    arr[i, 1] = self.key_vector(i, f"handles.{side}.dv", h.dv)
        before, after = self.extrapolation
        # Blender treats a curve as cyclic for its handles only when both sides repeat and
        # both end keys have two auto handles
        autos = ("auto", "auto-clamped")
        cyclic = (
            before in ("cycle", "cycle-offset")
            and after in ("cycle", "cycle-offset")
            and all(x in autos for x in (lt[0], rt[0], lt[-1], rt[-1]))
        )
        flat_ends = (before != "linear", after != "linear")
        return bezier.fcurve_handles(
            t, p, lt, rt, left, right, flat_ends=flat_ends, cyclic=cyclic, smoothing=self.smoothing
        )

    def _build_easing(self) -> None:
        """The segments' easings: on a linear segment a Penner ease is Blender's easing formula on the
        values (``_direct``); every other ease warps the local parameter (``_easing``)."""
        specs, params, paths, direct = [], [], [], {}
        for i, k in enumerate(self.keys[:-1]):
            spec = k.ease if k.ease is not None else self.ease
            prm = _easing.PennerParams(
                k.back if k.back is not None else self._penner_defaults.back,
                k.amplitude if k.amplitude is not None else self._penner_defaults.amplitude,
                k.period if k.period is not None else self._penner_defaults.period,
            )
            if spec not in (None, "linear") and self.modes[i] == "linear" and _easing.is_penner(spec):
                direct.setdefault((spec, prm), []).append(i)
                spec = None
            specs.append(spec)
            params.append(prm)
            paths.append(f"keys[{i}].ease" if k.ease is not None else "ease")
        self._easing = SegmentEasing(specs, np.diff(self.times), params, paths)
        self._direct = [(spec, prm, np.array(segs)) for (spec, prm), segs in direct.items()]
        self._ease_groups = bool(self._easing) or bool(self._direct)

    kind = "value"

    def _bezier_values(self, d: int, t: np.ndarray, derivative: bool) -> np.ndarray:
        """Component d of the F-curve at times t inside the keys: solved for x(u) = t, or for a large
        array from y(t) tables within 1e-10 of the track's range (one pass of the common kernel)."""
        seg = self._bezier[d]
        if derivative or t.size < piecewise.COMPILED_FROM:
            i, u = seg.solve(t)
            return seg.slope(i, u) if derivative else seg.value(i, u)
        if self._direct_bezier is None:
            span = np.ptp(self.values, axis=0)
            floor = 1e-12 * np.maximum(1.0, np.abs(self.values).max(axis=0))
            self._direct_bezier = [
                s.direct(max(1e-10 * float(r), float(f))) for s, r, f in zip(self._bezier, span, floor)
            ]
        return self._direct_bezier[d](t)

    # ------------------------------------------------------------------ evaluation
    def __call__(self, times, order: int = 0) -> np.ndarray:
        """Values at ``times`` (any shape) -> ``times.shape + value_shape``; ``order=1``: dv/dt."""
        check_order(self, order, 0 if self.discrete else 1)
        t, bad = finite_times(times, self.times[0], self.times[-1], self.extrapolation)
        return with_nan(self._evaluate(t, derivative=order == 1), bad)

    def derivative(self, times) -> np.ndarray:
        """First derivative dv/dt; step segments have derivative 0."""
        if self.discrete:
            raise TypeError("a discrete track has no derivative")
        return self._evaluate(times, derivative=True)

    def _evaluate(self, times, derivative: bool) -> np.ndarray:
        """Evaluate at any array of times (NaN times give NaN values, as numpy.interp does)."""
        t = np.asarray(times, dtype=float)
        shape = t.shape
        t = t.reshape(-1)
        if self.discrete:
            tm, _, _ = self._map_time(t)
            idx = np.clip(np.searchsorted(self.times, tm, side="right") - 1, 0, len(self.times) - 1)
            return self.discrete_values[idx].reshape(shape)
        if self.n_segments == 0:
            out = (
                np.zeros((t.size,) + self.values.shape[1:])
                if derivative
                else np.broadcast_to(self.values[0], (t.size,) + self.values.shape[1:]).copy()
            )
            return out.reshape(shape + self.value_shape)
        cycles = sign = None
        if self._cyclic_side:
            t, cycles, sign = self._map_time(t)
        if self._interp_only and not derivative:  # linear, held ends: numpy.interp is the kernel
            if self.values.shape[1] == 1:
                v = np.interp(t, self.times, self.values[:, 0])
            else:
                v = np.stack([np.interp(t, self.times, self.values[:, d]) for d in range(self.values.shape[1])], axis=1)
        elif self._ppoly is not None:  # every other piecewise cubic, extrapolation included
            v = self._ppoly(t, 1 if derivative else 0)
            if derivative:  # on the last key: the derivative the motion ends with, from the left
                at_end = t == self.times[-1]
                if at_end.any():
                    v[at_end] = self._end_derivative
        else:  # Bézier or eased segments
            v = self._extend_linear(t, self._inner(t, derivative), derivative)
        if cycles is not None or sign is not None:
            v = v.reshape(t.size, -1)
            if derivative:
                v *= sign[:, None]
            elif cycles is not None:
                v += cycles[:, None] * (self.values[-1] - self.values[0])
        return v.reshape(shape + self.value_shape)

    def _map_time(self, t: np.ndarray):
        return map_cyclic_time(t, self.times[0], self.times[-1], self.extrapolation)

    def _extend_linear(self, t: np.ndarray, v: np.ndarray, derivative: bool) -> np.ndarray:
        for side, mask in ((0, t < self.times[0]), (1, t > self.times[-1])):
            if self.extrapolation[side] != "linear" or not mask.any():
                continue
            slope = self._end_slopes[side]
            if derivative:
                v[mask] = slope
            else:
                end = self.times[0] if side == 0 else self.times[-1]
                val = self.values[0] if side == 0 else self.values[-1]
                v[mask] = val + slope * (t[mask] - end)[:, None]
        return v

    def _end_slope(self, side: int) -> np.ndarray:
        """Slope used by linear extrapolation, as Blender chooses it for the end key's mode."""
        k = 0 if side == 0 else len(self.times) - 1
        mode = self.modes[k]
        t, p = self.times, self.values
        if mode == "step":
            return np.zeros(p.shape[1])
        ease = self.keys[k].ease if self.keys[k].ease is not None else self.ease
        blender_easing = ease is not None and _easing.is_penner(ease)  # an easing "interpolation" in Blender
        if mode == "linear" and not blender_easing:
            a, b = (0, 1) if side == 0 else (-2, -1)
            return (p[b] - p[a]) / (t[b] - t[a])
        if mode == "bezier" or blender_easing:
            lx, ly, rx, ry = self.handles if self._has_bezier_key else self._fcurve_handles()
            hx, hy = (lx[k], ly[k]) if side == 0 else (rx[k], ry[k])
            dx = t[k] - hx
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(dx == 0, 0.0, (p[k] - hy) / np.where(dx == 0, 1, dx))
        return self._inner(np.array([t[k]]), derivative=True)[0]

    def _inner(self, tm: np.ndarray, derivative: bool) -> np.ndarray:
        """Evaluate inside the key range; times outside are clamped to it."""
        x = self.times
        tm = np.clip(tm, x[0], x[-1])
        if self._all_bezier and not self._ease_groups:  # a pure F-curve: each component directly
            v = np.empty((tm.size, len(self._bezier)))
            for d in range(len(self._bezier)):
                v[:, d] = self._bezier_values(d, tm, derivative)
            return v
        i, u = segment_coordinates(x, tm)
        h = np.diff(x)
        u, du = self._easing.eased(i, u, derivative) if self._easing else (u, None)  # du: d(eased u)/du
        direct = [(np.isin(i, segs), spec, prm) for spec, prm, segs in self._direct]
        end = tm >= x[-1]  # exactly on the last key: its value, also after a step or a jump
        if derivative:
            v = piecewise.horner_du(self.coeffs, i, u) / h[i][:, None]
            if du is not None:
                v *= du[:, None]
        else:
            v = piecewise.horner(self.coeffs, i, u)
        if self._bezier_sel.any():
            m = self._bezier_sel[i]
            if m.any():
                tb = x[i[m]] + u[m] * h[i[m]]
                for d in range(len(self._bezier)):
                    v[m, d] = self._bezier_values(d, tb, derivative) * (du[m] if derivative and du is not None else 1.0)
        for m, spec, prm in direct:  # linear + Penner: Blender's easing formula on the values
            if not m.any():
                continue
            seg = i[m]
            t_local = tm[m] - x[seg]
            begin, change = self.values[seg], self.values[seg + 1] - self.values[seg]
            dur = h[seg][:, None]
            f = lambda tl: _easing.penner(spec, tl[:, None], begin, change, dur, prm)  # noqa: E731
            if derivative:
                eps = 1e-6 * dur[:, 0]
                lo, hi = np.maximum(t_local - eps, 0), np.minimum(t_local + eps, h[seg])
                v[m] = (f(hi) - f(lo)) / (hi - lo)[:, None]
            else:
                v[m] = f(t_local)
        if not derivative and end.any():
            v[end] = self.values[-1]
        return v

    def __repr__(self) -> str:
        return (
            f"Track({len(self.keys)} keys, interpolation={self.interpolation!r}, extrapolation={self.extrapolation!r})"
        )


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
        if mode not in ("cycle", "cycle-offset", "ping-pong") or not mask.any():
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


def inbetweens(
    p0, p1, n: int, interpolation: str = "linear", ease: str | None = None, space: str = "srgb"
) -> np.ndarray:
    """The chapter's n in-betweens of two keys at t = i/(n+1), i = 1..n -> (n, ...).

    With the defaults, P(t) = (1-t) P0 + t P1.  ``ease`` warps t; colors (strings such as
    ``"#ff0000"``) are interpolated in ``space`` and come back as sRGB RGBA.
    """
    if not isinstance(n, (int, np.integer)) or n < 0:
        raise InputError(f"the number of in-betweens must be a whole number >= 0, got {n!r}")
    from .color import ColorTrack, is_color

    if ease is not None:
        try:
            _easing.easing(ease)
        except InputError as e:
            raise e.at("ease") from None
    colors = is_color(p0), is_color(p1)
    if colors[0] != colors[1]:
        raise InputError("P0 and P1 must both be colors or both be numbers")
    if not colors[0]:
        a, b = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
        if a.shape != b.shape:
            raise InputError(f"P0 has shape {list(a.shape)} but P1 has shape {list(b.shape)}")
        if interpolation == "linear" and ease is None:
            t = (np.arange(1, n + 1) / (n + 1)).reshape((n,) + (1,) * a.ndim)
            return (1 - t) * a + t * b
        p0, p1 = a, b
    keys = [Key(0.0, p0, ease=ease), Key(1.0, p1)]
    track = (
        ColorTrack(keys, space=space, interpolation=interpolation)
        if colors[0]
        else Track(keys, interpolation=interpolation)
    )
    return track(np.arange(1, n + 1) / (n + 1))

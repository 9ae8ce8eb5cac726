"""Value channels: keys (time, value) of numbers or vectors, and how to get from each key to the next.

A :class:`ValueChannel` is built once (tangents, spline systems and Bézier handles are solved in
the constructor) and then evaluates any array of times in one vectorized pass.

Conventions
-----------
* Keys are key objects of the scene model (:class:`inbetweener.Key`), mappings as a scene file
  writes them (``{"t": 0, "v": 1, "interpolation": "bezier", ...}``) or ``(t, v)`` pairs.
* The interpolation mode of a key governs the segment that *leaves* it; a key without one uses the
  track's mode (default ``linear``).  What Blender stores on every key — its interpolation, ease
  (with ``back``, ``amplitude``, ``period``) and both handles — is kept inert where no segment uses
  it (the last key included); a field of another mode (``tension`` on a catmull-rom key) is an error.
* ``ease`` warps the local parameter u of the segment leaving the key.  With
  ``interpolation: linear`` a Penner ease reproduces Blender's easing interpolation of that name
  exactly (``elastic`` depends on the change, as in Blender).
* Values are scalars or fixed-shape arrays; strings and booleans are discrete (step only).
* Time units are arbitrary; Blender equivalence takes one unit as one frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import easing as _easing
from ..curves import bezier, piecewise
from ..errors import InputError
from . import registry
from .protocol import Description
from .segments import (
    CYCLIC,
    Keyed,
    SegmentEasing,
    check_key_times,
    extrapolation_pair,
    map_cyclic_time,
    segment_coordinates,
)

SMOOTHINGS = ("none", "continuous-acceleration")  # Blender's F-curve auto-handle smoothing
PENNER = {"back": 1.70158, "amplitude": 0.8, "period": 4.1}  # the easing parameters' defaults (Blender's)


def as_key(key) -> Mapping:
    """A key as the channel reads it: a key object or mapping (anything with ``get``), or a (t, v) pair."""
    if hasattr(key, "get"):
        return key
    try:
        t, v = key
    except (TypeError, ValueError):
        raise InputError(f"expected a key (t, v) or a key object, got {key!r}"[:200], "keys") from None
    return {"t": t, "v": v}


class _Revalued:
    """A key whose value is replaced (a color's coordinates in its interpolation space)."""

    __slots__ = ("key", "v")

    def __init__(self, key, v):
        self.key, self.v = key, v

    def get(self, name: str, default=None):
        return self.v if name == "v" else self.key.get(name, default)


def with_value(key, v):
    """``key`` read with the value ``v`` instead of its own."""
    return _Revalued(as_key(key), v)


def handle(key, side: str):
    """(type, dt, dv) of a key's ``left`` or ``right`` handle, or None where the key gives none."""
    handles = key.get("handles")
    h = handles.get(side) if handles is not None else None
    if h is None:
        return None
    return h.get("type") or "auto-clamped", h.get("dt"), h.get("dv")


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


def _time(x, path: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise InputError(f"expected a number, got {x!r}", path)
    return float(x)


class ValueChannel(Keyed):
    """An animation curve of numbers or vectors: keys plus interpolation, easing and extrapolation.

    ``ValueChannel(keys, "natural")(times)`` returns an array of shape ``times.shape + value_shape``
    (``inbetweener.Track`` is this class).  ``params`` are the track's mode fields by name (``alpha``,
    ``tension``, ``slopes``, ``bspline``, ``smoothing``, a registered mode's own) and its easing
    parameters (``back``, ``amplitude``, ``period``); ``angle`` (``deg``/``rad``) with ``wrap:
    shortest`` turns each step of an angle the short way round.  See the module docstring.
    """

    kind = "value"

    def __init__(
        self,
        keys: Sequence,
        interpolation: str = "linear",
        extrapolation: str | Mapping[str, str] = "constant",
        ease: str | None = None,
        *,
        angle: str | None = None,
        wrap: str = "none",
        **params,
    ):
        keys = [as_key(k) for k in keys]
        if not keys:
            raise InputError("a track needs at least one key", "keys")
        self.keys = tuple(keys)
        self.interpolation = interpolation
        self.extrapolation = extrapolation_pair(extrapolation)
        self.ease = ease
        self.angle = angle
        registry.get(interpolation)
        self._params = self._checked_params(params)
        if angle not in (None, "deg", "rad"):
            raise InputError(f"unknown angle unit {angle!r}; expected 'deg' or 'rad'", "angle")
        if wrap not in ("none", "shortest"):
            raise InputError(f"unknown wrap {wrap!r}; expected 'none' or 'shortest'", "wrap")

        self.times = check_key_times([_time(k.get("t"), f"keys[{i}].t") for i, k in enumerate(keys)])
        self.modes = [k.get("interpolation") or interpolation for k in keys]
        for i, m in enumerate(self.modes):
            registry.get(m, path=f"keys[{i}].interpolation")
        self._check_fields()

        values = _as_value_array([k.get("v") for k in keys])
        self.discrete = values is None
        self.orders = 0 if self.discrete else 1
        if self.discrete:
            self.discrete_values = np.array([k.get("v") for k in keys], dtype=object)
            for i, m in enumerate(self.modes[:-1]):
                if m != "step":
                    j = next(j for j, k in enumerate(keys) if isinstance(k.get("v"), (str, bool, np.bool_)))
                    raise InputError(
                        f"discrete values (strings, booleans) can only use 'step', not {m!r} "
                        f"(keys[{j}].v is {_discrete_repr(keys[j].get('v'))}, which makes the track discrete)",
                        f"keys[{i}].interpolation",
                    )
            self.value_shape: tuple[int, ...] = ()
            return
        self.value_shape = np.asarray(keys[0].get("v"), dtype=float).shape
        if wrap == "shortest":
            if angle is None:
                raise InputError("'wrap': 'shortest' needs 'angle': 'deg' or 'rad'", "wrap")
            full = 360.0 if angle == "deg" else 2 * math.pi
            step = np.diff(values, axis=0)
            step = full / 2 - np.mod(full / 2 - step, full)  # each turn in (-half, half]
            values = values[:1] + np.concatenate([np.zeros_like(values[:1]), np.cumsum(step, axis=0)])
        self.values = values
        self._build()

    # ------------------------------------------------------------------ construction
    @staticmethod
    def _checked_params(params: dict) -> dict:
        """The track's parameters, each a field some value mode (or easing) reads."""
        known = {**registry.fields("key"), **registry.fields("track")}
        for name, value in params.items():
            if name not in known and name not in PENNER:
                valid = ", ".join(sorted(set(known) | set(PENNER)))
                raise InputError(f"unknown track field {name!r}; expected one of {valid}", name)
        smoothing = params.get("smoothing", "continuous-acceleration")
        if smoothing not in SMOOTHINGS:
            raise InputError(
                f"unknown auto smoothing {smoothing!r}; expected one of {', '.join(SMOOTHINGS)}", "smoothing"
            )
        fit = params.get("bspline", "approximating")
        if fit not in ("approximating", "interpolating"):
            raise InputError(f"unknown bspline fit {fit!r}; expected 'approximating' or 'interpolating'", "bspline")
        if "slopes" in params:
            params = {**params, "slopes": tuple(params["slopes"])}
        return dict(params)

    def _check_fields(self) -> None:
        """Refuse a mode field where no segment of a mode that reads it is (tension on a catmull-rom
        key or track); fields Blender stores on every key are inert where unused."""
        n = len(self.keys)
        used = set(self.modes[:-1]) or {self.modes[0]}
        for name in self._params:
            why = registry.misplaced(name, "track", "value", used)
            if why:
                raise InputError(why, name)
        key_fields = registry.fields("key")
        for i, k in enumerate(self.keys):
            here = {self.modes[j] for j in (i - 1, i) if 0 <= j < n - 1} or {self.modes[i]}
            for name in key_fields:
                if k.get(name) is not None:
                    why = registry.misplaced(name, "key", "value", here)
                    if why:
                        raise InputError(why, f"keys[{i}].{name}")

    def key_field(self, i: int, name: str):
        """Key i's field ``name`` (a mode's per-key field), or None where the key does not set it."""
        return self.keys[i].get(name)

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

    def param(self, name: str):
        """A track-level field of the interpolation modes (``alpha``, ``slopes``, a registered mode's
        own) or of the easing (``back``, ``amplitude``, ``period``): the track's, else its default."""
        if name in self._params:
            return self._params[name]
        if name in PENNER:
            return PENNER[name]
        fields = {
            **registry.fields("key"),
            **registry.fields("track"),
        }  # a per-key field's default stands for the track's
        return fields[name].default

    def per_key(self, name: str) -> np.ndarray:
        """A per-key number (n,): the key's own value, else the track's."""
        default = self.param(name)
        own = [k.get(name) for k in self.keys]
        return np.array([default if v is None else v for v in own], dtype=float)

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

    def _check_handles(self) -> None:
        for i, k in enumerate(self.keys):
            # Blender stores both handles on every key; they act only on a neighbouring Bézier segment
            for side in ("left", "right"):
                h = handle(k, side)
                if h is None:
                    continue
                kind, dt, dv = h
                if kind not in bezier.HANDLE_TYPES:
                    raise InputError(
                        f"unknown handle type {kind!r}; expected one of {', '.join(bezier.HANDLE_TYPES)}",
                        f"keys[{i}].handles.{side}.type",
                    )
                if dt is None:
                    continue
                sign_ok = dt <= 0 if side == "left" else dt >= 0
                if not sign_ok:
                    raise InputError(
                        f"a {side} handle's dt must be {'<= 0' if side == 'left' else '>= 0'}, got {dt:g}",
                        f"keys[{i}].handles.{side}.dt",
                    )
                self.key_vector(i, f"handles.{side}.dv", dv)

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

    def handle_types(self) -> tuple[list[str], list[str]]:
        """Every key's (left, right) handle types (``auto-clamped`` where a key gives none)."""
        types = [[(handle(k, side) or ("auto-clamped",))[0] for k in self.keys] for side in ("left", "right")]
        return types[0], types[1]

    def _fcurve_handles(self):
        """Every key's Bézier handles, computed as Blender does (they also steer extrapolation)."""
        t, p = self.times, self.values
        n, dim = p.shape
        left = np.full((n, 2, dim), np.nan)
        right = np.full((n, 2, dim), np.nan)
        for i, k in enumerate(self.keys):
            for side, arr in (("left", left), ("right", right)):
                h = handle(k, side)
                if h is not None and h[0] in ("free", "aligned"):  # a computed handle's stored offset is inert
                    arr[i, 0] = h[1]
                    arr[i, 1] = self.key_vector(i, f"handles.{side}.dv", h[2])
        lt, rt = self.handle_types()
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
            t, p, lt, rt, left, right, flat_ends=flat_ends, cyclic=cyclic, smoothing=self.param("smoothing")
        )

    def _segment_eases(self):
        """(easing string or None, its Penner parameters, its path) of every segment."""
        out = []
        for i, k in enumerate(self.keys[:-1]):
            own = k.get("ease")
            prm = _easing.PennerParams(*(k.get(n) if k.get(n) is not None else self.param(n) for n in PENNER))
            out.append((own if own is not None else self.ease, prm, f"keys[{i}].ease" if own is not None else "ease"))
        return out

    def _build_easing(self) -> None:
        """The segments' easings: on a linear segment a Penner ease is Blender's easing formula on the
        values (``_direct``); every other ease warps the local parameter (``_easing``)."""
        specs, params, paths, direct = [], [], [], {}
        for i, (spec, prm, path) in enumerate(self._segment_eases()):
            if spec not in (None, "linear") and self.modes[i] == "linear" and _easing.is_penner(spec):
                direct.setdefault((spec, prm), []).append(i)
                spec = None
            specs.append(spec)
            params.append(prm)
            paths.append(path)
        self._easing = SegmentEasing(specs, np.diff(self.times), params, paths)
        self._direct = [(spec, prm, np.array(segs)) for (spec, prm), segs in direct.items()]
        self._ease_groups = bool(self._easing) or bool(self._direct)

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

    # ------------------------------------------------------------------ what it is, for exporters
    def describe(self) -> Description:
        """The channel's public description (see :class:`~inbetweener.channels.protocol.Description`)."""
        n = len(self.times)
        eases = self._segment_eases()
        cubic = None
        if not self.discrete and n > 1:
            cubic = ~self._bezier_sel
        lt, rt = self.handle_types()
        return Description(
            kind=self.kind,
            times=self.times,
            values=self.discrete_values if self.discrete else self.values,
            value_shape=tuple(self.value_shape),
            modes=tuple(self.modes[:-1]),
            eases=tuple(e for e, _, _ in eases),
            ease_params=tuple(p for _, p, _ in eases),
            easing=getattr(self, "_easing", None),
            coeffs=getattr(self, "coeffs", None),
            cubic=cubic,
            handles=getattr(self, "handles", None),
            handle_types=(tuple(lt), tuple(rt)),
            extrapolation=self.extrapolation,
            discrete=self.discrete,
            smoothing=self.param("smoothing"),
            params={
                "interpolation": self.interpolation,
                "last_mode": self.modes[-1],  # the last key's own mode and ease steer a linear extrapolation
                "last_ease": self.ease_of(n - 1),
                **self._params,
            },
        )

    def ease_of(self, i: int) -> str | None:
        """The easing string of segment i (the key's own, else the track's), or None."""
        own = self.keys[i].get("ease")
        return own if own is not None else self.ease

    # ------------------------------------------------------------------ evaluation
    def derivative(self, times) -> np.ndarray:
        """First derivative dv/dt; step segments have derivative 0."""
        return self(times, 1)

    def _extrapolated(self, t: np.ndarray, order: int) -> np.ndarray:
        """Values at any flat array of times (see :class:`~inbetweener.channels.segments.Keyed`): the
        fast kernels (numpy.interp, the compiled piecewise polynomial) carry the ends themselves."""
        derivative = order == 1
        if self.discrete:
            tm, _, _ = map_cyclic_time(t, self.times[0], self.times[-1], self.extrapolation)
            idx = np.clip(np.searchsorted(self.times, tm, side="right") - 1, 0, len(self.times) - 1)
            return self.discrete_values[idx]
        if self.n_segments == 0:
            if derivative:
                return np.zeros((t.size,) + self.value_shape)
            return np.broadcast_to(self.values[0].reshape(self.value_shape), (t.size,) + self.value_shape).copy()
        cycles = sign = None
        if self._cyclic_side:
            t, cycles, sign = map_cyclic_time(t, self.times[0], self.times[-1], self.extrapolation)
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
        return v.reshape((t.size,) + self.value_shape)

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
        ease = self.ease_of(k) if k < len(self.keys) else None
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

            def f(tl, spec=spec, prm=prm, begin=begin, change=change, dur=dur):
                return _easing.penner(spec, tl[:, None], begin, change, dur, prm)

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
            f"ValueChannel({len(self.keys)} keys, interpolation={self.interpolation!r}, "
            f"extrapolation={self.extrapolation!r})"
        )

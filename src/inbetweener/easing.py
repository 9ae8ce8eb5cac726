"""Easing functions: the Penner family as Blender evaluates it, and CSS easing strings.

An easing maps the local segment parameter u in [0, 1] to an eased parameter.  Every
function here takes and returns numpy arrays.

Conventions
-----------
* ``easing(spec)`` parses a CSS easing string (CSS Easing Functions Level 2:
  ``linear``, ``ease``, ``ease-in``, ``ease-out``, ``ease-in-out``,
  ``cubic-bezier(x1, y1, x2, y2)``, ``steps(n, <jump>)``, ``step-start``, ``step-end``,
  ``linear(<stops>)``) or a Penner name ``<family>-<in|out|in-out>`` and returns a
  vectorized callable ``f(u) -> eased u``.
* Penner easings follow Blender's ``BLI_easing`` formulas (Robert Penner's equations in
  the ``(time, begin, change, duration)`` form).  ``back``, ``elastic`` and ``bounce``
  default to ease-out, the others to ease-in, as Blender's "Automatic" easing does.
  ``elastic`` depends on the change and duration of the segment (its ``amplitude`` is
  in value units and its ``period`` in time units); :func:`penner` takes them.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .errors import InputError

__all__ = [
    "easing",
    "penner",
    "PENNER_FAMILIES",
    "CSSEasing",
    "cubic_bezier",
    "steps",
    "linear_stops",
    "is_penner",
    "PennerParams",
]

PENNER_FAMILIES = ("sine", "quad", "cubic", "quart", "quint", "expo", "circ", "back", "elastic", "bounce")
_DIRECTIONS = ("in", "out", "in-out")
# Blender's "Automatic" easing: the dynamic effects ease out, the others ease in.
_AUTO_DIRECTION = {"back": "out", "elastic": "out", "bounce": "out"}


@dataclass(frozen=True)
class PennerParams:
    """Blender's per-key easing parameters (``BezTriple.back/amplitude/period`` defaults)."""

    back: float = 1.70158
    amplitude: float = 0.8
    period: float = 4.1


# --------------------------------------------------------------------------- Penner (Blender)
_POW_MIN = 2.0**-10
_POW_SCALE = 1.0 / (1.0 - _POW_MIN)


def _bounce_out(t, b, c, d):
    t = t / d
    k = 7.5625
    return np.select(
        [t < 1 / 2.75, t < 2 / 2.75, t < 2.5 / 2.75],
        [
            c * (k * t * t) + b,
            c * (k * (t - 1.5 / 2.75) ** 2 + 0.75) + b,
            c * (k * (t - 2.25 / 2.75) ** 2 + 0.9375) + b,
        ],
        c * (k * (t - 2.625 / 2.75) ** 2 + 0.984375) + b,
    )


def _bounce_in(t, b, c, d):
    return c - _bounce_out(d - t, 0.0, c, d) + b


def _bounce_in_out(t, b, c, d):
    return np.where(
        t < d / 2,
        _bounce_in(t * 2, 0.0, c, d) * 0.5 + b,
        _bounce_out(t * 2 - d, 0.0, c, d) * 0.5 + c * 0.5 + b,
    )


def _elastic_setup(t, c, d, amplitude, period):
    """Shared part of Blender's elastic easings: amplitude, phase shift s and blend factor f.

    Where the amplitude is smaller than the change, Blender uses the change as amplitude
    and blends the curve near the crossing point to avoid a sharp falloff.
    """
    c = np.asarray(c, dtype=float)
    small = (amplitude == 0) | (amplitude < np.abs(c))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s_big = period / (2 * math.pi) * np.arcsin(np.clip(c / amplitude, -1, 1)) if amplitude else 0.0
    s = np.where(small, period / 4, s_big)
    f = np.ones_like(t * c)
    # elastic_blend(): only where the amplitude is too small and the change is non-zero
    with np.errstate(divide="ignore", invalid="ignore"):
        fb = np.where(amplitude != 0, amplitude / np.abs(c), 0.0) * np.ones_like(f)
        s_abs = np.abs(s) * np.ones_like(f)
        near = np.abs(t * d) < s_abs
        lam = np.where(near, np.abs(t * d) / np.where(s_abs == 0, 1, s_abs), 0.0)
        fb = np.where(near, fb * lam + (1.0 - lam), fb)
    f = np.where(small & (c != 0), fb, f)
    amp = np.where(small, c, amplitude)
    return amp, s, f


def _elastic_in(t, b, c, d, amplitude, period):
    u = t / d
    x = u - 1.0
    amp, s, f = _elastic_setup(x, c, d, amplitude, period)
    val = -f * (amp * np.power(2.0, 10 * x) * np.sin((x * d - s) * (2 * math.pi) / period)) + b
    return np.where(t == 0, b, np.where(u == 1, b + c, val))


def _elastic_out(t, b, c, d, amplitude, period):
    u = t / d
    x = -u
    amp, s, f = _elastic_setup(x, c, d, amplitude, period)
    val = f * (amp * np.power(2.0, 10 * x) * np.sin((x * d - s) * (2 * math.pi) / period)) + c + b
    return np.where(t == 0, b, np.where(u == 1, b + c, val))


def _elastic_in_out(t, b, c, d, amplitude, period):
    u = t / (d / 2)
    x = u - 1.0
    amp, s, f = _elastic_setup(x, c, d, amplitude, period)
    w = 2 * math.pi / period
    first = (-0.5 * f) * (amp * np.power(2.0, 10 * x) * np.sin((x * d - s) * w)) + b
    # the second half mirrors the time (Blender negates it before the same formula)
    second = (0.5 * f) * (amp * np.power(2.0, -10 * x) * np.sin((-x * d - s) * w)) + c + b
    val = np.where(x < 0, first, second)
    return np.where(t == 0, b, np.where(u == 2, b + c, val))


def _expo_in(t, b, c, d):
    return np.where(t == 0, b, c * (np.power(2.0, 10 * (t / d - 1)) - _POW_MIN) * _POW_SCALE + b)


def _expo_out(t, b, c, d):
    return np.where(t == 0, b, c * (1 - (np.power(2.0, -10 * t / d) - _POW_MIN) * _POW_SCALE) + b)


def _expo_in_out(t, b, c, d):
    h = d / 2
    return np.where(t < h, _expo_in(t, b, c / 2, h), _expo_out(t - h, b + c / 2, c / 2, h))


def _in_out(ease_in_half, ease_out_half):
    """Penner's in-out from a formula in the half-parameter x = t/(d/2)."""

    def f(t, b, c, d):
        x = t / (d / 2)
        return np.where(x < 1, c / 2 * ease_in_half(x) + b, c / 2 * ease_out_half(x - 2) + b)

    return f


_PENNER_SIMPLE: dict[str, Callable] = {
    "sine-in": lambda t, b, c, d: -c * np.cos(t / d * (math.pi / 2)) + c + b,
    "sine-out": lambda t, b, c, d: c * np.sin(t / d * (math.pi / 2)) + b,
    "sine-in-out": lambda t, b, c, d: -c / 2 * (np.cos(math.pi * t / d) - 1) + b,
    "quad-in": lambda t, b, c, d: c * (t / d) ** 2 + b,
    "quad-out": lambda t, b, c, d: -c * (t / d) * (t / d - 2) + b,
    "quad-in-out": lambda t, b, c, d: np.where(
        t / (d / 2) < 1, c / 2 * (t / (d / 2)) ** 2 + b, -c / 2 * ((t / (d / 2) - 1) * (t / (d / 2) - 3) - 1) + b
    ),
    "cubic-in": lambda t, b, c, d: c * (t / d) ** 3 + b,
    "cubic-out": lambda t, b, c, d: c * ((t / d - 1) ** 3 + 1) + b,
    "cubic-in-out": _in_out(lambda x: x**3, lambda y: y**3 + 2),
    "quart-in": lambda t, b, c, d: c * (t / d) ** 4 + b,
    "quart-out": lambda t, b, c, d: -c * ((t / d - 1) ** 4 - 1) + b,
    "quart-in-out": _in_out(lambda x: x**4, lambda y: -(y**4 - 2)),
    "quint-in": lambda t, b, c, d: c * (t / d) ** 5 + b,
    "quint-out": lambda t, b, c, d: c * ((t / d - 1) ** 5 + 1) + b,
    "quint-in-out": _in_out(lambda x: x**5, lambda y: y**5 + 2),
    "circ-in": lambda t, b, c, d: -c * (np.sqrt(np.maximum(0.0, 1 - (t / d) ** 2)) - 1) + b,
    "circ-out": lambda t, b, c, d: c * np.sqrt(np.maximum(0.0, 1 - (t / d - 1) ** 2)) + b,
    "circ-in-out": _in_out(
        lambda x: -(np.sqrt(np.maximum(0.0, 1 - x * x)) - 1), lambda y: np.sqrt(np.maximum(0.0, 1 - y * y)) + 1
    ),
    "expo-in": _expo_in,
    "expo-out": _expo_out,
    "expo-in-out": _expo_in_out,
    "bounce-in": _bounce_in,
    "bounce-out": _bounce_out,
    "bounce-in-out": _bounce_in_out,
}


def _back(direction: str, t, b, c, d, s):
    if direction == "in":
        x = t / d
        return c * x * x * ((s + 1) * x - s) + b
    if direction == "out":
        x = t / d - 1
        return c * (x * x * ((s + 1) * x + s) + 1) + b
    s = s * 1.525
    x = t / (d / 2)
    y = x - 2
    return np.where(x < 1, c / 2 * (x * x * ((s + 1) * x - s)) + b, c / 2 * (y * y * ((s + 1) * y + s) + 2) + b)


def _split_penner(name: str) -> tuple[str, str] | None:
    for fam in PENNER_FAMILIES:
        if name == fam:
            return fam, _AUTO_DIRECTION.get(fam, "in")
        if name.startswith(fam + "-") and name[len(fam) + 1 :] in _DIRECTIONS:
            return fam, name[len(fam) + 1 :]
    return None


def is_penner(name: str) -> bool:
    """True if ``name`` is a Penner easing name such as ``back-in`` or ``elastic-in-out``."""
    return _split_penner(name.strip().lower()) is not None


def penner(
    name: str,
    time,
    begin=0.0,
    change=1.0,
    duration=1.0,
    params: PennerParams = PennerParams(),
) -> np.ndarray:
    """Blender's ``BLI_easing_<family>_ease_<dir>(time, begin, change, duration, ...)``, vectorized."""
    split = _split_penner(name.strip().lower())
    if split is None:
        raise InputError(
            f"unknown Penner easing {name!r}; expected <family>-in|out|in-out with family in "
            f"{', '.join(PENNER_FAMILIES)}"
        )
    fam, direction = split
    t = np.asarray(time, dtype=float)
    key = f"{fam}-{direction}"
    if fam == "back":
        return _back(direction, t, begin, change, duration, params.back)
    if fam == "elastic":
        fn = {"in": _elastic_in, "out": _elastic_out, "in-out": _elastic_in_out}[direction]
        # Blender treats a zero period as "0.3 of the duration" (0.45 for in-out).
        period = params.period or duration * (0.45 if direction == "in-out" else 0.3)
        return fn(t, begin, change, duration, params.amplitude, period)
    with np.errstate(invalid="ignore"):
        return _PENNER_SIMPLE[key](t, begin, change, duration)


# --------------------------------------------------------------------------- CSS easing
_NUM = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"


class CSSEasing:
    """A parsed CSS easing function: callable on arrays of input progress."""

    def __init__(
        self,
        text: str,
        fn: Callable[[np.ndarray], np.ndarray],
        params: PennerParams | None = None,
        duration: float = 1.0,
    ):
        self.text = text
        self._fn = fn
        self._args = (params, duration)

    def __reduce__(self):  # parsed functions are closures: a pickle carries the text and parses it again
        params, duration = self._args
        return (easing, (self.text, PennerParams() if params is None else params, duration))

    def __call__(self, x) -> np.ndarray:
        return self._fn(np.asarray(x, dtype=float))

    def __repr__(self) -> str:
        return f"CSSEasing({self.text!r})"


def _bezier_poly(p1: float, p2: float):
    """Power-basis coefficients of B(u) = 3(1-u)^2 u p1 + 3(1-u) u^2 p2 + u^3 (P0=0, P3=1)."""
    c = 3.0 * p1
    b = 3.0 * (p2 - p1) - c
    a = 1.0 - c - b
    return a, b, c


def cubic_bezier(x1: float, y1: float, x2: float, y2: float) -> Callable[[np.ndarray], np.ndarray]:
    """CSS ``cubic-bezier(x1, y1, x2, y2)``: solve x(u) = x for u, then return y(u).

    Newton's method from a linear guess, safeguarded by a bisection bracket, iterated to
    machine precision (also where x'(u) vanishes); outside [0, 1] the curve continues along its end tangents
    (CSS Easing 2 §3.1).
    """
    for name, v in (("x1", x1), ("x2", x2)):
        if not (0.0 <= v <= 1.0):
            raise InputError(f"cubic-bezier {name} = {v} is outside [0, 1]")
    ax, bx, cx = _bezier_poly(x1, x2)
    ay, by, cy = _bezier_poly(y1, y2)

    # End tangents for extrapolation, as the spec chooses them.
    if x1 > 0:
        start_slope = y1 / x1
    elif y1 == 0 and x2 > 0:
        start_slope = y2 / x2
    elif x1 == 0 and x2 == 0 and y1 == 0 and y2 == 0:
        start_slope = 1.0
    else:
        start_slope = 0.0
    if x2 < 1:
        end_slope = (y2 - 1) / (x2 - 1)
    elif y2 == 1 and x1 < 1:
        end_slope = (y1 - 1) / (x1 - 1)
    elif x1 == 1 and x2 == 1 and y1 == 1 and y2 == 1:
        end_slope = 1.0
    else:
        end_slope = 0.0

    def solve(x: np.ndarray) -> np.ndarray:
        xc = np.clip(x, 0.0, 1.0)
        lo = np.zeros_like(xc)
        hi = np.ones_like(xc)
        u = xc.copy()
        for _ in range(100):  # Newton kept inside a shrinking bisection bracket
            fx = ((ax * u + bx) * u + cx) * u - xc
            lo = np.where(fx < 0, u, lo)
            hi = np.where(fx > 0, u, hi)
            dx = (3 * ax * u + 2 * bx) * u + cx
            with np.errstate(divide="ignore", invalid="ignore"):
                nu = u - fx / dx
            nu = np.where((nu > lo) & (nu < hi), nu, 0.5 * (lo + hi))
            done = (fx == 0) | (hi - lo <= 1e-15) | (np.abs(nu - u) <= 1e-16)
            u = np.where(fx == 0, u, nu)
            if done.all():
                break
        y = ((ay * u + by) * u + cy) * u
        if np.any(x < 0):
            y = np.where(x < 0, start_slope * np.minimum(x, 0.0), y)
        if np.any(x > 1):
            y = np.where(x > 1, 1.0 + end_slope * (np.maximum(x, 1.0) - 1.0), y)
        return y

    return solve


_JUMPS = {
    "jump-start": "start",
    "start": "start",
    "jump-end": "end",
    "end": "end",
    "jump-none": "none",
    "jump-both": "both",
}


def steps(n: int, position: str = "jump-end") -> Callable[[np.ndarray], np.ndarray]:
    """CSS ``steps(n, position)`` (CSS Easing 2 §4.1), the before flag unset."""
    if position not in _JUMPS:
        raise InputError(f"unknown step position {position!r}; expected one of {', '.join(_JUMPS)}")
    kind = _JUMPS[position]
    if kind == "none" and n < 2:
        raise InputError(f"steps({n}, jump-none) needs at least 2 steps")
    if n < 1:
        raise InputError(f"steps() needs a positive whole number of steps, got {n}")
    jumps = {"both": n + 1, "none": n - 1}.get(kind, n)

    def f(x: np.ndarray) -> np.ndarray:
        step = np.floor(x * n)
        if kind in ("start", "both"):
            step = step + 1
        step = np.where((x >= 0) & (step < 0), 0, step)
        step = np.where((x <= 1) & (step > jumps), jumps, step)
        return step / jumps

    return f


def linear_stops(points: list[tuple[float, float | None]]) -> Callable[[np.ndarray], np.ndarray]:
    """CSS ``linear()`` from (output, input-or-None) points, canonicalized as CSS Easing 2 §2.1."""
    if len(points) < 2:
        raise InputError("linear() needs at least two stops")
    outs = np.array([p[0] for p in points], dtype=float)
    ins: list[float | None] = [p[1] for p in points]
    if ins[0] is None:
        ins[0] = 0.0
    if ins[-1] is None:
        ins[-1] = max([1.0] + [v for v in ins[:-1] if v is not None])
    largest = -math.inf
    for i, v in enumerate(ins):  # an input below a preceding one is raised to it
        if v is not None:
            largest = max(largest, v)
            ins[i] = largest
    i = 0
    while i < len(ins):  # runs of missing inputs are spaced evenly between their neighbours
        if ins[i] is None:
            j = i
            while ins[j] is None:
                j += 1
            a, b = ins[i - 1], ins[j]
            for k in range(i, j):
                ins[k] = a + (b - a) * (k - i + 1) / (j - i + 1)
            i = j
        i += 1
    xin = np.array(ins, dtype=float)

    def f(x: np.ndarray) -> np.ndarray:
        # index of the last point with input <= x (0 if none), never the very last point
        a = np.searchsorted(xin, x, side="right") - 1
        a = np.clip(a, 0, len(xin) - 2)
        xa, xb, ya, yb = xin[a], xin[a + 1], outs[a], outs[a + 1]
        same = xb == xa
        with np.errstate(divide="ignore", invalid="ignore"):
            y = ya + (x - xa) / np.where(same, 1.0, xb - xa) * (yb - ya)
        return np.where(same, yb, y)

    return f


CSS_KEYWORDS = {  # the CSS easing keywords' cubic-bezier() control points
    "ease": (0.25, 0.1, 0.25, 1.0),
    "ease-in": (0.42, 0.0, 1.0, 1.0),
    "ease-out": (0.0, 0.0, 0.58, 1.0),
    "ease-in-out": (0.42, 0.0, 0.58, 1.0),
}


PRESETS = (
    "linear",
    *CSS_KEYWORDS,
    "step-start",
    "step-end",
    *(f"{family}-{direction}" for family in PENNER_FAMILIES for direction in _DIRECTIONS),
)
"""The easings a menu offers: the CSS keywords and the Penner families in each direction."""


def _numbers(args: str, count: int, what: str) -> list[float]:
    parts = [p.strip() for p in args.split(",")]
    if len(parts) != count or not all(re.fullmatch(_NUM, p) for p in parts):
        raise InputError(f"malformed {what}: expected {count} comma-separated numbers, got {args!r}")
    return [float(p) for p in parts]


def _parse_css(text: str) -> Callable[[np.ndarray], np.ndarray]:
    s = text.strip().lower()
    if s == "linear":
        return lambda x: np.array(x, dtype=float, copy=True)
    if s in CSS_KEYWORDS:
        return cubic_bezier(*CSS_KEYWORDS[s])
    if s == "step-start":
        return steps(1, "jump-start")
    if s == "step-end":
        return steps(1, "jump-end")
    m = re.fullmatch(r"([a-z-]+)\s*\((.*)\)", s, flags=re.S)
    if not m:
        raise InputError(f"unknown easing {text!r}; expected a CSS easing function or a Penner name like 'back-in'")
    name, args = m.group(1), m.group(2)
    if name == "cubic-bezier":
        return cubic_bezier(*_numbers(args, 4, "cubic-bezier()"))
    if name == "steps":
        parts = [p.strip() for p in args.split(",")]
        if not (1 <= len(parts) <= 2) or not re.fullmatch(r"[+-]?\d+", parts[0]):
            raise InputError(f"malformed steps(): expected steps(<integer>[, <position>]), got {text!r}")
        return steps(int(parts[0]), parts[1] if len(parts) == 2 else "jump-end")
    if name == "linear":
        pts: list[tuple[float, float | None]] = []
        for stop in args.split(","):
            toks = stop.split()
            if not toks or not re.fullmatch(_NUM, toks[0]) or len(toks) > 3:
                raise InputError(
                    f"malformed linear() stop {stop.strip()!r}: expected <number> [<percentage> [<percentage>]]"
                )
            pcts = []
            for tok in toks[1:]:
                if not re.fullmatch(_NUM + "%", tok):
                    raise InputError(f"malformed linear() stop {stop.strip()!r}: {tok!r} is not a percentage")
                pcts.append(float(tok[:-1]) / 100.0)
            out = float(toks[0])
            if not pcts:
                pts.append((out, None))
            for p in pcts:
                pts.append((out, p))
        return linear_stops(pts)
    raise InputError(f"unknown easing function {name}(); expected cubic-bezier(), steps() or linear()")


def easing(spec: str, params: PennerParams = PennerParams(), duration: float = 1.0) -> CSSEasing:
    """Parse an easing string into a vectorized ``f(u)``.

    A Penner name is evaluated with change 1 over ``duration`` time units (what matters for
    ``elastic``, whose period is in time units).
    """
    if not isinstance(spec, str):
        raise InputError(f"an easing must be a string, got {type(spec).__name__}")
    if is_penner(spec):
        name = spec.strip().lower()
        return CSSEasing(
            spec, lambda u: penner(name, np.asarray(u, float) * duration, 0.0, 1.0, duration, params), params, duration
        )
    return CSSEasing(spec, _parse_css(spec))

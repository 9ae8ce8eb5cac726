"""The built-in value interpolation modes, each registered once with its fields and its segments.

Value modes reduce every segment to a cubic in the local parameter u (see
:mod:`inbetweener.curves.piecewise`); ``bezier`` is Blender's F-curve, solved for x(u) = t by
the track itself, so it registers its fields only.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import BeforeValidator

from ...errors import InputError
from ...values import Number, NumberArray, UnitNumber, Value
from ..registry import Field, Interpolator, register

Fit = Literal["approximating", "interpolating"]
Smoothing = Literal["none", "continuous-acceleration"]


def _step(tr):
    from ...curves import tangents

    return tangents.step(tr.times, tr.values)


def _linear(tr):
    from ...curves import tangents

    return tangents.linear(tr.times, tr.values)


def _catmull_rom(tr):
    from ...curves import tangents

    return tangents.catmull_rom(tr.times, tr.values, tr.param("alpha"))


def _cardinal(tr):
    from ...curves import tangents

    return tangents.cardinal(tr.times, tr.values, tr.per_key("tension"))


def _kochanek_bartels(tr):
    from ...curves import tangents

    return tangents.kochanek_bartels(tr.times, tr.values, *(tr.per_key(n) for n in ("tension", "continuity", "bias")))


def _natural(tr):
    from ...curves import spline

    return spline.natural(tr.times, tr.values)


def _clamped(tr):
    from ...curves import spline

    s0, s1 = tr.param("slopes")
    return spline.clamped(
        tr.times, tr.values, tr.key_vector(None, "slopes[0]", s0), tr.key_vector(None, "slopes[1]", s1)
    )


def _bspline(tr):
    from ...curves import bspline

    return (bspline.interpolating if tr.param("bspline") == "interpolating" else bspline.approximating)(
        tr.times, tr.values
    )


def _monotone(tr):
    from ...curves import tangents

    return tangents.monotone(tr.times, tr.values)


def _hermite(tr):
    from ...curves import tangents

    p, n = tr.values, len(tr.times)
    out_t, in_t = np.zeros_like(p), np.zeros_like(p)
    for i in range(n):
        leaving = i < n - 1 and tr.modes[i] == "hermite"
        arriving = i > 0 and tr.modes[i - 1] == "hermite"
        tangent, o, a = (tr.key_field(i, name) for name in ("tangent", "out_tangent", "in_tangent"))
        o = tangent if o is None else o
        a = tangent if a is None else a
        if leaving:
            if o is None:
                raise InputError("a hermite key needs 'tangent' or 'out_tangent' (dv/dt leaving the key)", f"keys[{i}]")
            out_t[i] = tr.key_vector(i, "out_tangent", o)
        if arriving:
            if a is None:
                raise InputError(
                    "the key ending a hermite segment needs 'tangent' or 'in_tangent' (dv/dt)", f"keys[{i}]"
                )
            in_t[i] = tr.key_vector(i, "in_tangent", a)
    return tangents.hermite(tr.times, p, out_t, in_t)


def _quadratic_bezier(tr):
    from ...curves import tangents

    ctrl = np.zeros_like(tr.values)
    for i in range(len(tr.times) - 1):
        if tr.modes[i] == "quadratic-bezier":
            control = tr.key_field(i, "control")
            if control is None:
                raise InputError("a quadratic-bezier key needs 'control', the middle control point", f"keys[{i}]")
            ctrl[i] = tr.key_vector(i, "control", control)
    return tangents.quadratic_bezier(tr.times, tr.values, ctrl)


def _pair(x):  # [start, end] end slopes (numbers or vectors); a tuple given in code counts as a list
    return list(x) if isinstance(x, tuple) else x


Slopes = Annotated[tuple[Value, Value], BeforeValidator(_pair)]
_TENSION = {"tension": (Number, 0.0)}
_TCB = {"tension": (Number, 0.0), "continuity": (Number, 0.0), "bias": (Number, 0.0)}
_TANGENTS = {"tangent": (Value, None), "in_tangent": (Value, None), "out_tangent": (Value, None)}

for _mode in (
    Interpolator("step", _step, doc="hold the key's value until the next key"),
    Interpolator("linear", _linear, doc="the chapter's linear in-between"),
    Interpolator(
        "bezier",
        None,
        track_fields={
            "smoothing": Field(
                Smoothing,
                "continuous-acceleration",
                stored=True,
                doc="Blender's auto-handle smoothing, which it stores on every F-curve",
            )
        },
        doc="Blender's F-curve Bézier: handles per key, solved for x(u) = t",
    ),
    Interpolator("hermite", _hermite, key_fields=_TANGENTS, doc="cubic Hermite with the keys' tangents dv/dt"),
    Interpolator(
        "catmull-rom",
        _catmull_rom,
        track_fields={"alpha": (UnitNumber, 0.0)},
        doc="Catmull-Rom: uniform (alpha 0), centripetal (0.5) or chordal (1)",
    ),
    Interpolator("cardinal", _cardinal, key_fields=_TENSION, track_fields=_TENSION, doc="cardinal spline with tension"),
    Interpolator(
        "kochanek-bartels",
        _kochanek_bartels,
        key_fields=_TCB,
        track_fields=_TCB,
        doc="Kochanek–Bartels: tension, continuity, bias per key",
    ),
    Interpolator("natural", _natural, doc="natural cubic spline (C2, zero curvature at the ends)"),
    Interpolator(
        "clamped", _clamped, track_fields={"slopes": (Slopes, (0.0, 0.0))}, doc="cubic spline with given end slopes"
    ),
    Interpolator(
        "bspline",
        _bspline,
        track_fields={"bspline": (Fit, "approximating")},
        doc="uniform cubic B-spline, approximating or interpolating",
    ),
    Interpolator("monotone", _monotone, doc="monotone cubic (PCHIP): no overshoot"),
    Interpolator(
        "quadratic-bezier",
        _quadratic_bezier,
        key_fields={"control": (NumberArray | Number, None)},
        doc="the chapter's quadratic Bézier through a middle control point",
    ),
):
    register(_mode)

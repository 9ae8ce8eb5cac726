"""Easing: CSS easing against exact parametric curves and the spec's definitions, Penner's closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener.curves.bezier import de_casteljau
from inbetweener.easing import PENNER_FAMILIES, PennerParams, easing, penner
from inbetweener.errors import InputError

unit = st.floats(0.0, 1.0, allow_nan=False)
overshoot = st.floats(-2.0, 3.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(unit, overshoot, unit, overshoot)
def test_cubic_bezier_is_exact_on_its_own_parametric_curve(x1, y1, x2, y2):
    # the curve's own points (x(u), y(u)), from de Casteljau: easing(x(u)) must be y(u)
    ctrl = np.array([[0, 0], [x1, y1], [x2, y2], [1, 1]], dtype=float)
    u = np.linspace(0, 1, 101)
    pts = de_casteljau(ctrl, u)
    got = easing(f"cubic-bezier({x1!r}, {y1!r}, {x2!r}, {y2!r})")(pts[:, 0])
    # where x'(u) vanishes, one x has a range of u; any of them is exact up to the flat spot
    dx = np.gradient(pts[:, 0], u)
    dy = np.gradient(pts[:, 1], u)
    steep = np.abs(dy) > 1e3 * np.maximum(np.abs(dx), 1e-12)
    assert np.all(np.abs(got - pts[:, 1])[~steep] < 1e-7)


@pytest.mark.parametrize(
    "name, coords",
    [
        ("ease", (0.25, 0.1, 0.25, 1)),
        ("ease-in", (0.42, 0, 1, 1)),
        ("ease-out", (0, 0, 0.58, 1)),
        ("ease-in-out", (0.42, 0, 0.58, 1)),
    ],
)
def test_keywords_are_the_spec_curves(name, coords):
    x = np.linspace(0, 1, 57)
    np.testing.assert_allclose(easing(name)(x), easing("cubic-bezier({}, {}, {}, {})".format(*coords))(x), atol=0)


def test_cubic_bezier_extrapolates_along_the_end_tangents():
    f = easing("cubic-bezier(0.25, 0.5, 0.75, 0.5)")
    assert f(np.array([-1.0]))[0] == pytest.approx(-2.0)  # slope y1/x1 = 2 through the origin
    assert f(np.array([2.0]))[0] == pytest.approx(3.0)  # slope (1-y2)/(1-x2) = 2 through (1, 1)


@pytest.mark.parametrize(
    "spec, x, expected",
    [
        ("steps(4)", [0, 0.24, 0.25, 0.5, 0.99, 1], [0, 0, 0.25, 0.5, 0.75, 1]),
        ("steps(4, jump-start)", [0, 0.24, 0.25, 0.99, 1], [0.25, 0.25, 0.5, 1, 1]),
        ("steps(5, jump-none)", [0, 0.19, 0.2, 0.5, 0.99, 1], [0, 0, 0.25, 0.5, 1, 1]),
        ("steps(3, jump-both)", [0, 0.33, 0.34, 0.99, 1], [0.25, 0.25, 0.5, 0.75, 1]),
        ("step-start", [0, 0.5, 1], [1, 1, 1]),
        ("step-end", [0, 0.5, 0.999, 1], [0, 0, 0, 1]),
        ("linear(0, 0.25 75%, 1)", [0, 0.375, 0.75, 0.875, 1], [0, 0.125, 0.25, 0.625, 1]),
        ("linear(0, 0.5 25% 75%, 1)", [0.1, 0.25, 0.5, 0.75, 0.875], [0.2, 0.5, 0.5, 0.5, 0.75]),
        ("linear(0, 0.3 60%, 0.2 40%, 1)", [0.6, 0.8], [0.2, 0.6]),  # 40% raised to 60%
        ("linear(0, 1)", [-0.5, 1.5], [-0.5, 1.5]),  # extrapolates from the end segments
    ],
)
def test_steps_and_linear_follow_the_spec(spec, x, expected):
    np.testing.assert_allclose(easing(spec)(np.array(x, dtype=float)), expected, atol=1e-12)


@pytest.mark.parametrize(
    "bad",
    [
        "cubic-bezier(1.1, 0, 0.5, 1)",
        "cubic-bezier(0.5, 0, -0.1, 1)",
        "cubic-bezier(0.5, 0, 1)",
        "cubic-bezier(a, 0, 1, 1)",
        "steps(0)",
        "steps(1, jump-none)",
        "steps(2, middle)",
        "steps(1.5)",
        "linear(0)",
        "linear(0, 0.5 50px, 1)",
        "bouncy",
        "back-sideways",
        "spring(1)",
    ],
)
def test_malformed_easing_is_an_input_error(bad):
    with pytest.raises(InputError):
        easing(bad)


def test_penner_closed_forms():
    u = np.linspace(0, 1, 41)
    s = 1.70158
    closed = {
        "quad-in": u**2,
        "quad-out": 1 - (1 - u) ** 2,
        "cubic-in": u**3,
        "cubic-out": 1 - (1 - u) ** 3,
        "quart-in": u**4,
        "quint-out": 1 - (1 - u) ** 5,
        "sine-in": 1 - np.cos(u * np.pi / 2),
        "sine-in-out": (1 - np.cos(np.pi * u)) / 2,
        "circ-in": 1 - np.sqrt(1 - u**2),
        "back-in": u**2 * ((s + 1) * u - s),
        "cubic-in-out": np.where(u < 0.5, 4 * u**3, 1 - (-2 * u + 2) ** 3 / 2),
    }
    for name, expected in closed.items():
        np.testing.assert_allclose(easing(name)(u), expected, atol=1e-12, err_msg=name)
    # bounce-out touches 1 at 1/2.75, 2/2.75 ... (Penner's quarter arcs)
    np.testing.assert_allclose(easing("bounce-out")(np.array([1 / 2.75])), [1.0])


def test_auto_direction_is_blenders():
    u = np.linspace(0, 1, 11)
    for fam in PENNER_FAMILIES:
        direction = "out" if fam in ("back", "elastic", "bounce") else "in"
        np.testing.assert_array_equal(easing(fam)(u), easing(f"{fam}-{direction}")(u))


@settings(max_examples=100, deadline=None)
@given(
    st.sampled_from([f"{f}-{d}" for f in PENNER_FAMILIES for d in ("in", "out", "in-out")]),
    st.floats(0.1, 50),
    st.floats(0.3, 3),
    st.floats(0.0, 2.0),
    st.floats(0.1, 8),
)
def test_every_easing_maps_0_to_0_and_1_to_1(name, duration, back, amplitude, period):
    prm = PennerParams(back, amplitude, period)
    ends = penner(name, np.array([0.0, duration]), 0.0, 1.0, duration, prm)
    np.testing.assert_allclose(ends, [0.0, 1.0], atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(unit, overshoot, unit, overshoot)
def test_css_cubic_bezier_maps_0_to_0_and_1_to_1(x1, y1, x2, y2):
    f = easing(f"cubic-bezier({x1!r}, {y1!r}, {x2!r}, {y2!r})")
    np.testing.assert_allclose(f(np.array([0.0, 1.0])), [0.0, 1.0], atol=1e-12)


def test_elastic_period_is_in_time_units():
    # amplitude below the change: s = period/4, so the curve crosses its end value every
    # half period of *time*, whatever the segment's duration
    for duration in (20.0, 50.0):
        t = np.array([1.0, 3.0, 5.0])  # period 4: t = P/4, 3P/4, 5P/4
        got = penner("elastic-out", t, 0.0, 1.0, duration, PennerParams(period=4.0))
        np.testing.assert_allclose(got, 1.0, atol=1e-12)

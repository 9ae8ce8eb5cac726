"""Tracks against independent oracles: scipy, the chapter's matrices, Barry–Goldman, closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline, CubicSpline, PchipInterpolator, make_interp_spline

from inbetweener import Handle, InputError, Key, Track, inbetweens

RNG = np.random.default_rng(11)


def _keys(t, v, **kw):
    return [Key(float(a), b, **kw) for a, b in zip(t, v)]


def _random_keys(n=12, dim=None, even=False):
    t = np.arange(n, dtype=float) * 0.7 if even else np.cumsum(RNG.uniform(0.2, 2.0, n))
    v = RNG.normal(size=(n,) if dim is None else (n, dim))
    return t, v


# ------------------------------------------------------------------ scipy
@pytest.mark.parametrize("dim", [None, 3])
def test_natural_and_clamped_match_scipy_cubic_spline(dim):
    t, v = _random_keys(15, dim)
    ts = np.linspace(t[0], t[-1], 2001)
    np.testing.assert_allclose(Track(_keys(t, v), "natural")(ts), CubicSpline(t, v, bc_type="natural")(ts), atol=1e-12)
    s0, s1 = (1.5, -0.5) if dim is None else ([1.0, 2.0, 3.0], [0.0, -1.0, 0.5])
    ours = Track(_keys(t, v), "clamped", slopes=(s0, s1))
    ref = CubicSpline(t, v, bc_type=((1, np.array(s0)), (1, np.array(s1))))
    np.testing.assert_allclose(ours(ts), ref(ts), atol=1e-12)
    np.testing.assert_allclose(ours.derivative(ts), ref(ts, 1), atol=1e-10)


def test_monotone_matches_scipy_pchip():
    t, v = _random_keys(30)
    ts = np.linspace(t[0], t[-1], 3001)
    tr = Track(_keys(t, v), "monotone")
    np.testing.assert_allclose(tr(ts), PchipInterpolator(t, v)(ts), atol=1e-12)
    np.testing.assert_allclose(tr.derivative(ts), PchipInterpolator(t, v)(ts, 1), atol=1e-10)


def test_interpolating_bspline_matches_scipy_with_natural_ends():
    t, v = _random_keys(14, even=True)
    ts = np.linspace(t[0], t[-1], 1001)
    ref = make_interp_spline(t, v, k=3, bc_type="natural")
    np.testing.assert_allclose(Track(_keys(t, v), "bspline", bspline="interpolating")(ts), ref(ts), atol=1e-12)


def test_approximating_bspline_matches_scipy_bspline_with_uniform_knots():
    v = RNG.normal(size=9)
    t = np.arange(9, dtype=float)
    ctrl = np.concatenate([[2 * v[0] - v[1]], v, [2 * v[-1] - v[-2]]])  # reflected ends
    ref = BSpline(np.arange(len(ctrl) + 4) - 3.0, ctrl, 3)
    ts = np.linspace(0, 8, 801)
    np.testing.assert_allclose(Track(_keys(t, v), "bspline")(ts), ref(ts), atol=1e-12)
    # approximating: misses interior keys, meets the ends
    tr = Track(_keys(t, v), "bspline")
    assert abs(tr(t[4]) - v[4]) > 1e-6
    np.testing.assert_allclose(tr(t[[0, -1]]), v[[0, -1]], atol=1e-12)


# ------------------------------------------------------------------ the chapter's matrices
CATMULL_ROM = 0.5 * np.array([[0, 2, 0, 0], [-1, 0, 1, 0], [2, -5, 4, -1], [-1, 3, -3, 1]])
HERMITE = np.array([[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]])


def test_uniform_catmull_rom_is_the_chapters_matrix():
    t, p = np.arange(8.0), RNG.normal(size=(8, 2))
    tr = Track(_keys(t, p), "catmull-rom", alpha=0.0)
    for i in range(1, 6):  # interior segments i..i+1, neighbours i-1..i+2
        u = np.linspace(0, 1, 21)
        basis = np.stack([np.ones_like(u), u, u**2, u**3], axis=1)
        expected = basis @ CATMULL_ROM @ p[i - 1 : i + 3]
        np.testing.assert_allclose(tr(i + u), expected, atol=1e-12)


def test_hermite_is_the_chapters_matrix_form():
    p0, p1, v0, v1 = np.array([0.0, 1.0]), np.array([3.0, 2.0]), np.array([1.0, 4.0]), np.array([-2.0, 0.5])
    tr = Track([Key(0.0, p0, interpolation="hermite", tangent=v0), Key(1.0, p1, tangent=v1)])
    u = np.linspace(0, 1, 33)
    expected = np.stack([u**3, u**2, u, np.ones_like(u)], axis=1) @ HERMITE @ np.stack([p0, p1, v0, v1])
    np.testing.assert_allclose(tr(u), expected, atol=1e-12)
    np.testing.assert_allclose(tr.derivative([0.0, 1.0]), [v0, v1], atol=1e-12)


def _barry_goldman(p, tau, s):
    """Catmull-Rom point by Barry and Goldman's pyramid of linear interpolations (1988)."""

    def lerp(a, b, ta, tb):
        return ((tb - s)[:, None] * a + (s - ta)[:, None] * b) / (tb - ta)

    a1, a2, a3 = (lerp(p[k], p[k + 1], tau[k], tau[k + 1]) for k in range(3))
    b1, b2 = lerp(a1, a2, tau[0], tau[2]), lerp(a2, a3, tau[1], tau[3])
    return lerp(b1, b2, tau[1], tau[2])


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_catmull_rom_alpha_matches_the_barry_goldman_pyramid(alpha):
    t = np.cumsum(RNG.uniform(0.5, 2, 7))
    p = RNG.normal(size=(7, 2)) * [3, 1]
    tr = Track(_keys(t, p), "catmull-rom", alpha=alpha)
    for i in range(1, 5):
        q = p[i - 1 : i + 3]
        tau = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1) ** alpha)])
        u = np.linspace(0, 1, 17)
        s = tau[1] + u * (tau[2] - tau[1])
        np.testing.assert_allclose(tr(t[i] + u * (t[i + 1] - t[i])), _barry_goldman(q, tau, s), atol=1e-10)


def test_cardinal_and_kochanek_bartels_reduce_to_catmull_rom():
    t, p = np.arange(9.0), RNG.normal(size=9)
    ts = np.linspace(0, 8, 401)
    cr = Track(_keys(t, p), "catmull-rom")(ts)
    np.testing.assert_allclose(Track(_keys(t, p), "cardinal", tension=0.0)(ts), cr, atol=1e-12)
    np.testing.assert_allclose(Track(_keys(t, p), "kochanek-bartels")(ts), cr, atol=1e-12)
    # tension 1: zero tangents, the Hermite segment of flat tangents
    flat = Track([Key(float(a), b, tangent=0.0) for a, b in zip(t, p)], "hermite")(ts)
    np.testing.assert_allclose(Track(_keys(t, p), "cardinal", tension=1.0)(ts), flat, atol=1e-12)
    np.testing.assert_allclose(Track(_keys(t, p), "kochanek-bartels", tension=1.0)(ts), flat, atol=1e-12)


def test_kochanek_bartels_bias_and_continuity_per_key():
    t, p = np.arange(5.0), np.array([0.0, 1.0, 0.0, 1.0, 0.0])
    keys = [Key(a, b, bias=1.0 if i == 2 else None) for i, (a, b) in enumerate(zip(t, p))]
    tr = Track(keys, "kochanek-bartels")
    # full bias: the tangent at key 2 is the incoming chord P2 - P1 = -1 (per unit time)
    assert tr.derivative([2.0])[0] == pytest.approx(-1.0)
    # continuity -1: a corner whose incoming tangent is the incoming chord, outgoing the outgoing one
    sharp = Track(
        [Key(a, b, continuity=-1.0 if i == 2 else None) for i, (a, b) in enumerate(zip(t, p))], "kochanek-bartels"
    )
    assert sharp.derivative([1.999999, 2.000001]) == pytest.approx([-1.0, 1.0], abs=1e-4)


# ------------------------------------------------------------------ the chapter's worked examples
P = np.array([[2.5, 8], [3.5, 6], [3.5, 3.5], [2, 1]])
Q = np.array([[8.8, 8], [8.5, 6], [8.8, 3.5], [10, 1]])


def test_chapter_control_point_inbetweens():
    r = inbetweens(P, Q, 3)  # t = 0.25, 0.5, 0.75
    expected_r1 = np.array([[4.075, 8.0], [4.75, 6.0], [4.825, 3.5], [4.0, 1.0]])  # 3/4 P + 1/4 Q by hand
    expected_r2 = np.array([[5.65, 8.0], [6.0, 6.0], [6.15, 3.5], [6.0, 1.0]])
    expected_r3 = np.array([[7.225, 8.0], [7.25, 6.0], [7.475, 3.5], [8.0, 1.0]])
    np.testing.assert_allclose(r, [expected_r1, expected_r2, expected_r3], atol=1e-12)
    # the same through a vertex-array track with keys at 0 and 1
    tr = Track([Key(0.0, P), Key(1.0, Q)])
    np.testing.assert_allclose(tr([0.25, 0.5, 0.75]), r, atol=1e-12)


def _star(n_points=8, r_out=2.0, r_in=0.8):
    a = np.arange(2 * n_points) * np.pi / n_points
    r = np.where(np.arange(2 * n_points) % 2 == 0, r_out, r_in)
    return np.c_[r * np.cos(a), r * np.sin(a)]


def test_star_to_sword_vertex_blend():
    star = _star()  # 16 vertices A_0..A_15
    sword = np.array(
        [
            [0, 5],
            [0.3, 4.5],
            [0.3, 1],
            [1.2, 1],
            [1.2, 0.7],
            [0.3, 0.7],
            [0.3, -0.5],
            [0.15, -0.5],
            [0, -1.5],
            [-0.15, -0.5],
            [-0.3, -0.5],
            [-0.3, 0.7],
            [-1.2, 0.7],
            [-1.2, 1],
            [-0.3, 1],
            [-0.3, 4.5],
        ]
    )
    assert star.shape == sword.shape == (16, 2)
    tr = Track([Key(0.0, star), Key(1.0, sword)])
    for t in (0.25, 0.5, 0.75):
        np.testing.assert_allclose(tr(t), (1 - t) * star + t * sword, atol=1e-12)  # B_i = (1-t) A_i + t E_i
    np.testing.assert_allclose(tr([0.0, 1.0]), [star, sword], atol=1e-12)


def test_rotation_angle_0_to_315_turns_the_long_way_unless_shortest():
    n = 6
    t = np.arange(1, n + 1) / (n + 1)
    plain = Track([Key(0.0, 0.0), Key(1.0, 315.0)], angle="deg")
    np.testing.assert_allclose(plain(t), 315 * t, atol=1e-12)  # θ(t) = (1-t)·0 + t·315, as the chapter
    short = Track([Key(0.0, 0.0), Key(1.0, 315.0)], angle="deg", wrap="shortest")
    np.testing.assert_allclose(short(t), -45 * t, atol=1e-12)
    rad = Track([Key(0.0, 0.1), Key(1.0, 2 * np.pi - 0.1)], angle="rad", wrap="shortest")
    np.testing.assert_allclose(rad(0.5), 0.0, atol=1e-12)


def test_quadratic_bezier_peach():
    p0, p1, p2 = np.array([0.0, 0.0]), np.array([4.0, 6.0]), np.array([8.0, 0.0])
    tr = Track([Key(0.0, p0, interpolation="quadratic-bezier", control=p1), Key(1.0, p2)])
    for t in (0, 0.25, 0.5, 0.75, 1):
        np.testing.assert_allclose(tr(t), (1 - t) ** 2 * p0 + 2 * t * (1 - t) * p1 + t**2 * p2, atol=1e-12)
        np.testing.assert_allclose(tr.derivative(t), (2 * t - 2) * p0 + (2 - 4 * t) * p1 + 2 * t * p2, atol=1e-12)


def test_inbetweens_is_the_chapters_formula():
    got = inbetweens(2.0, 10.0, 3)
    np.testing.assert_allclose(got, [4.0, 6.0, 8.0])
    assert inbetweens(0.0, 1.0, 0).shape == (0,)
    with pytest.raises(InputError):
        inbetweens([0, 1], [0, 1, 2], 2)


# ------------------------------------------------------------------ properties
INTERPOLATING = [
    "step",
    "linear",
    "natural",
    "clamped",
    "catmull-rom",
    "cardinal",
    "kochanek-bartels",
    "monotone",
    "bezier",
    "hermite",
    "quadratic-bezier",
]


@st.composite
def key_sets(draw, min_size=2, max_size=12):
    n = draw(st.integers(min_size, max_size))
    gaps = draw(st.lists(st.floats(0.05, 5.0), min_size=n - 1, max_size=n - 1))
    t = np.concatenate([[draw(st.floats(-10, 10))], np.zeros(n - 1)])
    t[1:] = t[0] + np.cumsum(gaps)
    v = np.array(draw(st.lists(st.floats(-100, 100), min_size=n, max_size=n)))
    return t, v


def _track(mode, t, v, **kw):
    extra = {}
    if mode == "hermite":
        extra["tangent"] = 0.5
    if mode == "quadratic-bezier":
        extra["control"] = 1.0
    return Track([Key(float(a), float(b), **extra) for a, b in zip(t, v)], mode, **kw)


@settings(max_examples=60, deadline=None)
@given(key_sets(), st.sampled_from(INTERPOLATING + ["bspline"]), st.sampled_from([0.0, 0.5, 1.0]))
def test_interpolating_modes_pass_through_every_key(keys, mode, alpha):
    t, v = keys
    kw = {"alpha": alpha} if mode == "catmull-rom" else {"bspline": "interpolating"} if mode == "bspline" else {}
    tr = _track(mode, t, v, **kw)
    np.testing.assert_allclose(tr(t), v, atol=1e-9 * (1 + np.abs(v).max()))


@settings(max_examples=80, deadline=None)
@given(key_sets(min_size=3))
def test_monotone_never_overshoots_monotone_data(keys):
    t, v = keys
    v = np.sort(v)
    assume(np.all(np.diff(v) > 0))
    ts = np.linspace(t[0], t[-1], 2000)
    y = _track("monotone", t, v)(ts)
    assert y.min() >= v[0] - 1e-9 and y.max() <= v[-1] + 1e-9
    assert np.all(np.diff(y) >= -1e-9)


def _jumps(tr, at, order):
    """|left - right| of the order-th derivative at the interior keys (by one-sided differences)."""
    h = 1e-5
    if order == 1:
        left = (tr(at) - tr(at - h)) / h
        right = (tr(at + h) - tr(at)) / h
    else:
        left = (tr(at) - 2 * tr(at - h) + tr(at - 2 * h)) / h**2
        right = (tr(at + 2 * h) - 2 * tr(at + h) + tr(at)) / h**2
    return np.abs(left - right)


@settings(max_examples=40, deadline=None)
@given(key_sets(min_size=4))
def test_continuity_c1_and_c2(keys):
    t, v = keys
    scale = 1 + np.abs(v).max()
    # C1 in time: hermite (given tangents), monotone, Kochanek–Bartels (continuity 0), natural
    for mode in ("hermite", "monotone", "kochanek-bartels", "natural"):
        tr = _track(mode, t, v)
        assert _jumps(tr, t[1:-1], 1).max() < 1e-2 * scale / min(1, np.diff(t).min()), mode
    # C2 in time: natural; C2 (and C1) in u on evenly spaced keys: uniform B-splines, Catmull-Rom is C1
    tr = _track("natural", t, v)
    assert _jumps(tr, t[1:-1], 2).max() < 2e-1 * scale / min(1, np.diff(t).min()) ** 2
    even = np.arange(len(t), dtype=float)
    for mode, kw in (("bspline", {}), ("bspline", {"bspline": "interpolating"})):
        tr = _track(mode, even, v, **kw)
        assert _jumps(tr, even[1:-1], 2).max() < 2e-1 * scale, mode
    assert _jumps(_track("catmull-rom", even, v), even[1:-1], 1).max() < 1e-2 * scale


@pytest.mark.parametrize(
    "mode", ["linear", "natural", "catmull-rom", "monotone", "bspline", "bezier", "kochanek-bartels"]
)
def test_derivative_matches_finite_differences(mode):
    t, v = _random_keys(10)
    tr = Track(_keys(t, v), mode, ease=None)
    ts = np.linspace(t[0] + 1e-3, t[-1] - 1e-3, 777)
    ts = ts[np.min(np.abs(ts[:, None] - t[None, :]), axis=1) > 1e-4]
    h = 1e-6
    np.testing.assert_allclose(tr.derivative(ts), (tr(ts + h) - tr(ts - h)) / (2 * h), atol=1e-4, rtol=1e-5)


def test_eased_segment_derivative_follows_the_chain_rule():
    tr = Track([Key(0.0, 0.0, ease="ease-in-out"), Key(2.0, 4.0, interpolation="natural"), Key(3.0, 1.0)], "linear")
    ts = np.linspace(0.01, 2.99, 301)
    h = 1e-6
    np.testing.assert_allclose(tr.derivative(ts), (tr(ts + h) - tr(ts - h)) / (2 * h), atol=1e-4)


# ------------------------------------------------------------------ extrapolation
def test_cyclic_extrapolations():
    t, v = np.array([1.0, 2.0, 4.0]), np.array([0.0, 3.0, 1.0])
    base = Track(_keys(t, v), "natural")
    ts = np.linspace(1, 4, 61)
    cyc = Track(_keys(t, v), "natural", "cycle")
    off = Track(_keys(t, v), "natural", "cycle-offset")
    pp = Track(_keys(t, v), "natural", "ping-pong")
    inner = ts[1:-1]  # the keys' own ends belong to the key range
    for k in (-3, -1, 1, 2):
        np.testing.assert_allclose(cyc(inner + 3 * k), base(inner), atol=1e-12)
        np.testing.assert_allclose(off(inner + 3 * k), base(inner) + k * (v[-1] - v[0]), atol=1e-12)
    np.testing.assert_allclose(pp(4 + (ts - 1)), base(4 - (ts - 1)), atol=1e-12)  # mirrored lap
    np.testing.assert_allclose(pp(ts + 6), base(ts), atol=1e-12)  # two laps on: as the first
    mixed = Track(_keys(t, v), "linear", {"before": "constant", "after": "linear"})
    assert mixed(-5.0) == pytest.approx(0.0) and mixed(6.0) == pytest.approx(1.0 - 1.0 * (6.0 - 4.0))  # slope -1


def test_linear_extrapolation_uses_the_end_tangent_of_smooth_modes():
    t, v = _random_keys(6)
    tr = Track(_keys(t, v), "natural", "linear")
    d0, d1 = CubicSpline(t, v, bc_type="natural")([t[0], t[-1]], 1)
    np.testing.assert_allclose(tr([t[0] - 2, t[-1] + 3]), [v[0] - 2 * d0, v[-1] + 3 * d1], atol=1e-10)
    np.testing.assert_allclose(tr.derivative([t[0] - 2, t[-1] + 3]), [d0, d1], atol=1e-10)


def test_step_holds_and_lands_on_keys():
    tr = Track(_keys([0, 1, 2], [5.0, 7.0, 9.0]), "step")
    np.testing.assert_array_equal(tr([-1, 0, 0.5, 1, 1.999, 2, 3]), [5, 5, 5, 7, 7, 9, 9])


def test_discrete_values_step():
    tr = Track(_keys([0, 1, 2], ["a", "b", "c"]), "step")
    assert list(tr([0.5, 1.0, 5.0])) == ["a", "b", "c"]
    with pytest.raises(InputError, match="only use 'step'"):
        Track(_keys([0, 1], ["a", "b"]), "linear")


def test_per_key_modes_and_vector_shapes():
    keys = [
        Key(0.0, [0.0, 0.0], interpolation="step"),
        Key(1.0, [1.0, 2.0], interpolation="linear"),
        Key(2.0, [3.0, 2.0], interpolation="bezier"),
        Key(3.0, [0.0, 0.0]),
    ]
    tr = Track(keys, "natural")
    out = tr(np.array([[0.5, 1.5], [2.0, 2.5]]))
    assert out.shape == (2, 2, 2)
    np.testing.assert_allclose(out[0, 0], [0, 0])
    np.testing.assert_allclose(out[0, 1], [2.0, 2.0])
    np.testing.assert_allclose(out[1, 0], [3.0, 2.0])


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Track(_keys([0, 1, 1], [0, 1, 2])), r"keys\[2\].t: key times must increase"),
        (lambda: Track(_keys([0, 2, 1], [0, 1, 2])), r"keys\[2\].t"),
        (lambda: Track(_keys([0, 1], [0, float("nan")])), r"^v: expected a finite number"),
        (lambda: Track(_keys([0, float("inf")], [0, 1])), r"^t: expected a finite number"),
        (lambda: Track([(0, 0), (1, float("nan"))]), r"keys\[1\].v: value must be finite"),
        (lambda: Track([(0, 0), (float("inf"), 1)]), r"keys\[1\].t: must be finite"),
        (lambda: Track(_keys([0, 1], [[0, 1], [0, 1, 2]])), r"keys\[1\].v: value has shape \[3\]"),
        (lambda: Track(_keys([0, 1], [0, 1]), "cubic"), r"interpolation: unknown interpolation 'cubic'"),
        (lambda: Track([Key(0, 0, ease="ease-inn"), Key(1, 1)]), r"^ease: unknown easing"),
        (lambda: Track([Key(0, 0, ease="cubic-bezier(2,0,1,1)"), Key(1, 1)]), r"^ease: cubic-bezier x1 = 2"),
        (lambda: Track([{"t": 0, "v": 0, "ease": "ease-inn"}, {"t": 1, "v": 1}]), r"keys\[0\].ease: unknown easing"),
        (
            lambda: Track([Key(0, 0, left=Handle("free", 0.5, 1)), Key(1, 1)], "bezier"),
            r"handles.left.dt: a left handle's dt must be <= 0",
        ),
        (lambda: Handle("free", 0.5), r"needs both dt and dv"),
        (
            lambda: Track([Key(0, 0, interpolation="bezier", tension=0.5), Key(1, 1)]),
            r"keys\[0\].tension: tension applies",
        ),
        (lambda: Track([Key(0, 0), Key(1, 1)], "hermite"), r"keys\[0\]: a hermite key needs"),
        (lambda: Track([]), r"at least one key"),
    ],
)
def test_bad_input_names_the_path(make, match):
    with pytest.raises(InputError, match=match):
        make()


def test_a_computed_handle_keeps_the_offset_blender_stores_inert():
    """Blender stores both handles' positions on every key, the computed (auto, vector) ones too: they
    load, and the curve is the one of the handle type alone."""
    plain = Track([Key(0, 0, right=Handle("auto")), Key(1, 1, left=Handle("vector")), Key(2, 0)], "bezier")
    stored = Track(
        [Key(0, 0, right=Handle("auto", 0.5, 1.0)), Key(1, 1, left=Handle("vector", -0.2, 3.0)), Key(2, 0)], "bezier"
    )
    ts = np.linspace(0, 2, 41)
    np.testing.assert_array_equal(stored(ts), plain(ts))


def test_a_discrete_value_among_numbers_is_named():
    with pytest.raises(InputError, match=r"keys\[0\].interpolation: .*keys\[1\].v is the string 'x'"):
        Track([Key(0, [0.0, 0.0]), Key(1, "x")], interpolation="linear")


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 600), st.integers(0, 2**32 - 1))
def test_the_tridiagonal_solver_agrees_with_lapack(n, seed):
    """Small diagonally dominant systems are solved in numpy (no scipy at start-up): same answers."""
    from scipy.linalg import solve_banded as lapack

    from inbetweener.curves.banded import solve_banded

    rng = np.random.default_rng(seed)
    ab = rng.normal(size=(3, n))
    ab[1] = np.sign(ab[1]) * (np.abs(ab[0]) + np.abs(ab[2]) + 0.1 + np.abs(ab[1]))
    rhs = rng.normal(size=(n, 2))
    np.testing.assert_allclose(solve_banded((1, 1), ab, rhs), lapack((1, 1), ab, rhs), rtol=1e-10, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 40), st.integers(0, 2**32 - 1))
def test_small_and_large_evaluations_use_kernels_that_agree(n, seed):
    """Below COMPILED_FROM samples numpy evaluates the piecewise polynomial, above it scipy's PPoly."""
    from inbetweener.curves import piecewise

    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.1, 1, n))
    tr = Track([Key(float(a), float(b)) for a, b in zip(t, rng.normal(size=n))], "natural", "linear")
    x = np.linspace(t[0] - 1, t[-1] + 1, piecewise.COMPILED_FROM + 1)
    big = tr(x)
    small = np.concatenate([tr(chunk) for chunk in np.array_split(x, 8)])
    np.testing.assert_allclose(small, big, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(
        np.concatenate([tr(c, 1) for c in np.array_split(x, 8)]), tr(x, 1), rtol=1e-11, atol=1e-11
    )


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 30), st.integers(0, 2**32 - 1), st.booleans())
@example(2, 20747, True)  # a zero-length handle: one Newton step left 5e-10 of the range in the solve itself
def test_large_bezier_evaluations_match_the_exact_solve(n, seed, zero_handles):
    """A large array is evaluated from y(t) tables (quintic pieces); they stay within 1e-9 of the range of
    the exact solve of x(u) = t, also where a zero-length handle makes y ~ sqrt near a key."""
    from inbetweener.curves import piecewise

    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.2, 2.0, n))
    v = rng.normal(size=n) * 10
    dt = 0.0 if zero_handles else 0.3
    keys = [
        Key(
            float(a),
            float(b),
            left=Handle("free", -dt, float(b + rng.normal())),
            right=Handle("free", dt, float(b + rng.normal())),
        )
        for a, b in zip(t, v)
    ]
    tr = Track(keys, "bezier")
    x = np.linspace(t[0], t[-1], piecewise.COMPILED_FROM + 7)[:-1]  # on the last key the track gives the key itself
    seg = tr._bezier[0]
    exact = seg.value(*seg.solve(x))
    span = max(np.ptp(tr.values), 1e-12)
    assert np.abs(tr(x) - exact).max() <= 1e-9 * span


def test_a_vector_of_separate_dimensions_is_each_components_own_channel():
    """position.x linear, position.y eased: the vector channel gives each component from its own keys,
    the static rest (z) unchanged, and the derivatives per component."""
    from inbetweener.channels import ComponentChannel

    x = Track([Key(0, 0.0), Key(1, 100.0)])
    y = Track([Key(0, 0.0, ease="ease-in-out"), Key(2, 50.0)])
    v = ComponentChannel({0: x, 1: y}, [0, 0, 7])
    ts = np.array([0.0, 0.5, 1.0, 1.5])
    out = v(ts)
    np.testing.assert_allclose(out[:, 0], x(ts))
    np.testing.assert_allclose(out[:, 1], y(ts))
    assert (out[:, 2] == 7).all() and out.shape == (4, 3) and v.value_shape == (3,)
    np.testing.assert_allclose(v(ts, 1)[:, 0], x(ts, 1))
    np.testing.assert_array_equal(v.times, [0, 1, 2])
    with pytest.raises(InputError, match="component 3 is not one of the 3"):
        ComponentChannel({3: x}, [0, 0, 0])

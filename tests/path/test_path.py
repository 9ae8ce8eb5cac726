"""Paths: closed-form lengths, the chapter's peach, SVG against svgpathtools, frames on a helix."""

from __future__ import annotations

import numpy as np
import pytest
import svgpathtools
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetweener import InputError, Key, Track, load_scene
from inbetweener import rotation as rot
from inbetweener.path import ArcLengthTable, Curve
from inbetweener.path.frames import frenet, heading, rmf
from inbetweener.path.speed import PathMotion, integrate_velocity, preset

SVG_SAMPLES = [
    "M 0 0 C 10 0 10 10 20 10",
    "M10 80 Q 95 10 180 80 T 300 80",
    "M10,10 h50 v30 h-50 z m 100 0 l 20 20 20 -20",
    "M 80 80 A 45 45, 0, 0, 0, 125 125 L 125 80 Z",
    "M10 315 L 110 215 A 30 50 0 0 1 162.55 162.45 L 172.55 152.45 A 30 50 -45 0 1 215.1 109.9 L 315 10",
    "M20,20a25,25 -30 0,1 50,-25",
    "m 10 10 s 20 20 40 0 s 10 -30 50 0 t 10 10",
    "M100,200 C100,100 250,100 250,200 S400,300 400,200",
    "M 300 300 a 50 80 30 1 0 100 -40 a 50 50 0 1 1 -60 60",
    "M0,0L10,0L10,0L20,5",  # a zero-length segment in the middle
]


def helix(n=400, r=2.0, c=0.5, turns=2):
    th = np.linspace(0, 2 * np.pi * turns, n)
    pts = np.c_[r * np.cos(th), r * np.sin(th), c * th]
    dth = th[1] - th[0]
    tan = np.c_[-r * np.sin(th), r * np.cos(th), np.full_like(th, c)] * dth  # dp/du with u = point index
    return Curve.hermite(pts, tan), th, r, c


def test_closed_form_lengths():
    assert Curve.polyline([[0, 0], [3, 4], [3, 4], [6, 8]]).length == pytest.approx(10, abs=1e-12)
    assert Curve.arc([1, 2], 2.0, 10, 280).length == pytest.approx(2.0 * np.radians(270), rel=1e-13)
    circle = Curve.from_svg("M 0 0 A 3 3 0 0 1 6 0 A 3 3 0 0 1 0 0")
    assert circle.length == pytest.approx(6 * np.pi, rel=1e-13)
    f = lambda x: 0.5 * x * np.sqrt(1 + x * x) + 0.5 * np.arcsinh(x)  # noqa: E731  ∫ sqrt(1 + x²)
    parabola = Curve.from_svg("M 0 0 Q 1 2 2 0")  # y = x(2 - x): length = ½ ∫_{-2}^{2} sqrt(1 + w²) dw
    assert parabola.length == pytest.approx((f(2) - f(-2)) / 2, rel=1e-13)
    h, th, r, c = helix()
    assert h.length == pytest.approx(np.hypot(r, c) * th[-1], rel=1e-8)


def test_the_thrown_peach():
    p0, p1, p2 = np.array([100.0, 600]), np.array([400.0, 100]), np.array([700.0, 600])
    path = Curve.from_svg("M 100 600 Q 400 100 700 600")
    t = np.array([0, 0.25, 0.5, 0.75, 1])
    expected = (1 - t)[:, None] ** 2 * p0 + 2 * (t * (1 - t))[:, None] * p1 + (t**2)[:, None] * p2
    np.testing.assert_allclose(path.point(t), expected, atol=1e-12)
    d = (2 * t - 2)[:, None] * p0 + (2 - 4 * t)[:, None] * p1 + (2 * t)[:, None] * p2  # P'(t), the chapter's formula
    np.testing.assert_allclose(heading(path, t), np.degrees(np.arctan2(d[:, 1], d[:, 0])), atol=1e-12)
    scene = load_scene(__import__("pathlib").Path(__file__).parents[2] / "examples" / "peach.json")
    peach = scene.objects[0].tracks
    np.testing.assert_allclose(peach["position"](t), expected, atol=1e-9)
    np.testing.assert_allclose(peach["rotation"](t), np.degrees(np.arctan2(d[:, 1], d[:, 0])), atol=1e-9)


@pytest.mark.parametrize("d", SVG_SAMPLES)
def test_svg_matches_svgpathtools(d):
    ours = Curve.from_svg(d)
    ref = svgpathtools.parse_path(d)
    ref_segments = [s for s in ref if abs(s.end - s.start) > 0 or not isinstance(s, svgpathtools.Line)]
    ref_segments = [s for s in ref_segments if s.length() > 0]
    assert ours.n_segments == len(ref_segments)
    v = np.linspace(0, 1, 11)
    for i, seg in enumerate(ref_segments):
        pts = np.array([seg.point(x) for x in v])
        np.testing.assert_allclose(ours.point(i + v * (1 - 1e-15)), np.c_[pts.real, pts.imag], atol=1e-9)
    # lengths: svgpathtools' own geometry, integrated independently by scipy's adaptive quad
    from scipy.integrate import quad

    exact = sum(
        quad(lambda x, g=seg: abs(g.derivative(x)), 0, 1, epsabs=1e-13, epsrel=1e-13, limit=200)[0]
        for seg in ref_segments
    )
    assert ours.length == pytest.approx(exact, rel=1e-11)


@pytest.mark.parametrize(
    "d, where",
    [
        ("M 0 0 L 10 x", 11),
        ("L 10 10", 0),
        ("M 0 0 C 1 2 3", 13),
        ("M 0 0 Z 5", 8),
        ("M 0 0 A 5 5 0 0", 15),
        ("M 0 0 L 1 2 ; 3", 12),
    ],
)
def test_malformed_svg_names_the_offset(d, where):
    with pytest.raises(InputError, match=f"character {where}"):
        Curve.from_svg(d)


def test_bad_paths():
    with pytest.raises(InputError, match="at least 2 points"):
        Curve.polyline([[0, 0]])
    with pytest.raises(InputError, match="point 1 is not finite"):
        Curve.catmull_rom([[0, 0], [np.nan, 1], [2, 2]])
    with pytest.raises(InputError, match="empty SVG"):
        Curve.from_svg("   ")
    with pytest.raises(InputError, match="no segment of positive length"):
        Curve.from_svg("M 1 1 L 1 1")
    with pytest.raises(InputError, match="zero length"):
        Curve.polyline([[1, 1], [1, 1]]).length


rng_points = st.integers(3, 12).flatmap(
    lambda n: st.lists(st.tuples(st.floats(-50, 50), st.floats(-50, 50), st.floats(-50, 50)), min_size=n, max_size=n)
)


@settings(max_examples=30, deadline=5000)
@given(rng_points, st.sampled_from([0.0, 0.5, 1.0]))
def test_arc_length_properties(points, alpha):
    p = np.array(points)
    if np.min(np.linalg.norm(np.diff(p, axis=0), axis=1)) < 1e-3:
        return
    path = Curve.catmull_rom(p, alpha)
    u = np.linspace(*path.domain, 500)
    s = path.arc_length(u)
    assert np.all(np.diff(s) >= -1e-12)  # A(u) monotone
    back = path.parameter_at(s, exact=True)
    moving = path.speed(u) > 1e-6
    np.testing.assert_allclose(back[moving], u[moving], atol=1e-9)
    # equal distances really are equal: the arc between consecutive unit-speed samples
    s_eq = np.linspace(0, path.length, 200)
    gaps = np.diff(path.arc_length(path.parameter_at(s_eq)))
    np.testing.assert_allclose(gaps, path.length / 199, atol=1e-8 * path.length)


@settings(max_examples=40, deadline=None)
@given(rng_points, st.sampled_from([0.0, 0.5]), st.sampled_from([1e-7, 1e-9, 1e-11]))
def test_the_inverse_table_keeps_its_tolerance(points, alpha, tol):
    """u(s) from the table lands where the exact arc length is s, to the table's tolerance of the
    length, however the pieces were split (uniform Catmull-Rom makes cusps and loops)."""
    p = np.array(points)
    if np.min(np.linalg.norm(np.diff(p, axis=0), axis=1)) < 1e-3:
        return
    path = Curve.catmull_rom(p, alpha).with_tolerance(tol)
    s = np.linspace(0, path.length, 4001)
    err = np.abs(path.arc_length(path.parameter_at(s)) - s).max()
    assert err <= tol * path.length


def test_tables_built_together_are_the_tables_built_alone():
    """prepare_all joins the paths' segments into one quadrature: each path gets the table it builds
    alone (the same nodes), to its own tolerance, 2-D and 3-D, arcs and lines, zero-length pieces."""
    from inbetweener.path.arclength import prepare_all

    tols = [1e-9, 1e-11, 1e-7]
    walks = [np.cumsum(np.random.default_rng(n).normal(size=(n, 3)) * 50, axis=0) for n in (2, 5, 30)]

    def fresh():
        svg = [Curve.from_svg(d).with_tolerance(tols[i % 3]) for i, d in enumerate(SVG_SAMPLES)]
        return svg + [Curve.catmull_rom(w, 0.5).with_tolerance(tols[len(w) % 3]) for w in walks]

    alone, together = fresh(), fresh()
    together[1].arclength  # one already has its quadrature: its table is built from it
    prepare_all(together)
    for a, b in zip(alone, together):
        assert b._arclength._table is not None
        a.arclength.prepare()
        assert b.length == pytest.approx(a.length, rel=1e-13)
        np.testing.assert_array_equal(b.arclength.s0.shape, a.arclength.s0.shape)
        s = np.linspace(0, a.length, 2001)
        np.testing.assert_allclose(b.parameter_at(s), a.parameter_at(s), rtol=0, atol=1e-12 * a.n_segments)
        np.testing.assert_allclose(b.arc_length(b.parameter_at(s)), s, rtol=0, atol=b.arclength_tol * b.length)
    with pytest.raises(InputError, match=r"^objects\[1\]\.path: the path has zero length"):
        prepare_all(
            [Curve.polyline([[0, 0], [1, 1]]), Curve.polyline([[1, 1], [1, 1]])], ["objects[0].path", "objects[1].path"]
        )


def test_forward_difference_table_is_close_but_not_exact():
    path = Curve.from_svg("M 0 0 Q 1 2 2 0")
    table = ArcLengthTable(path, samples_per_segment=200)
    assert table.length == pytest.approx(path.length, rel=1e-5)
    assert table.length < path.length  # chords are shorter than the arc
    s = np.linspace(0, path.length, 50)
    assert np.abs(table.u_of_s(s) - path.parameter_at(s)).max() < 1e-3


def test_frames_on_a_helix():
    h, th, r, c = helix()
    u = np.linspace(0, h.n_segments, 3000)
    t, n, b = frenet(h, u)
    theta = np.interp(u, np.arange(len(th)), th)
    # the principal normal of a helix points at its axis
    np.testing.assert_allclose(n, np.c_[-np.cos(theta), -np.sin(theta), 0 * theta], atol=1e-5)
    q = rmf(h, u, up=[0, 0, 1])
    m = rot.to_matrix(q)
    np.testing.assert_allclose(np.einsum("nji,njk->nik", m, m), np.broadcast_to(np.eye(3), m.shape), atol=1e-12)
    np.testing.assert_allclose(m[:, :, 0], t, atol=1e-12)
    # closed form: the RMF turns against the Frenet frame at the torsion τ = c / (r² + c²) per unit length
    normal = m[:, :, 1]
    phi = np.unwrap(np.arctan2(np.einsum("ij,ij->i", normal, b), np.einsum("ij,ij->i", normal, n)))
    s = h.arc_length(u)
    slope = np.polyfit(s, phi, 1)[0]
    assert abs(abs(slope) - c / (r * r + c * c)) < 1e-4
    assert np.abs(phi - np.polyval(np.polyfit(s, phi, 1), s)).max() < 1e-4


def test_speed_control():
    path = Curve.polyline([[0, 0], [10, 0]])
    for name, expected_mid in (
        ("ease-in", 1 - np.cos(np.pi / 4)),
        ("ease-out", np.sin(np.pi / 4)),
        ("ease-in-out", 0.5),
    ):
        prog = preset(name, 2.0)
        assert prog(np.array([0.0, 1.0, 2.0])) == pytest.approx([0, expected_mid, 1])
    para = preset("ease-in-out", 1.0, "parabolic", accel=0.25)
    x = np.linspace(0, 1, 1001)
    p = para(x)
    assert p[0] == 0 and p[-1] == pytest.approx(1)
    v = np.gradient(p, x)
    assert np.ptp(v[(x > 0.3) & (x < 0.7)]) < 1e-9  # cruising at constant speed
    assert v[100] == pytest.approx(v[200] / 2, rel=1e-2)  # constant acceleration: speed ∝ t
    # a velocity curve integrates to the distance; backwards motion is allowed
    vel = Track([Key(0.0, 4.0), Key(1.0, 4.0), Key(2.0, -4.0)], "linear")
    s = integrate_velocity(vel, 0.0)
    assert s(np.array([1.0, 2.0])) == pytest.approx([4.0, 4.0])
    motion = PathMotion(path, s, "distance")
    np.testing.assert_allclose(
        motion.position([0.5, 1.0, 1.5]), [[2.0, 0], [4.0, 0], [5.0, 0]], atol=1e-12
    )  # 4 + ∫ (4 - 8τ)
    with pytest.raises(InputError, match="leaves the path"):
        PathMotion(path, lambda t: 20 * t, "distance", outside="error").position([1.0])
    np.testing.assert_allclose(PathMotion(path, lambda t: 20 * t, "distance").position([1.0]), [[10.0, 0]])


def test_objects_on_paths_in_scenes():
    doc = {
        "inbetweener": 1,
        "duration": 2.0,
        "objects": [
            {
                "id": "leaf",
                "path": {
                    "points": [[0, 0, 0], [1, 1, 0], [2, 0, 1], [3, 1, 1]],
                    "curve": "catmull-rom",
                    "orient": "rmf",
                    "progress": "normalized",
                    "speed": {"preset": "ease-in-out", "duration": 2.0},
                },
            }
        ],
    }
    scene = load_scene(doc)
    ch = scene.objects[0].tracks
    assert set(ch) == {"position", "orientation"}
    t = np.linspace(0, 2, 9)
    pos = ch["position"](t)
    np.testing.assert_allclose(pos[[0, -1]], [[0, 0, 0], [3, 1, 1]], atol=1e-9)
    q = ch["orientation"](t)
    assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-12
    with pytest.raises(InputError, match=r"objects\[0\].path.points\[1\]\[0\]: expected a finite number"):
        load_scene({"inbetweener": 1, "objects": [{"id": "a", "path": {"points": [[0, 0], [float("nan"), 0]]}}]})
    with pytest.raises(InputError, match=r"objects\[0\].path.svg: malformed SVG path data at character 7"):
        load_scene({"inbetweener": 1, "objects": [{"id": "a", "path": {"svg": "M 0 0 Q"}}]})


def test_arc_length_methods_and_the_tangent_frame():
    path = Curve.catmull_rom([[0, 0, 0], [1, 2, 0], [3, 1, 1], [4, 3, 2]])
    s = np.linspace(0, path.length, 40)
    fd = path.parameter_at(s, method="table")
    assert np.abs(fd - path.parameter_at(s)).max() < 1e-4
    with pytest.raises(InputError, match="unknown arc-length method"):
        path.parameter_at(s, method="simpson")
    from inbetweener.path.frames import along_tangent

    u = np.linspace(*path.domain, 50)
    m = rot.to_matrix(along_tangent(path, u, up=[0, 0, 1]))
    np.testing.assert_allclose(m[:, :, 0], path.tangent(u) / path.speed(u)[:, None], atol=1e-12)
    assert np.all(m[:, 2, 1] > 0)  # body y leans towards +z
    np.testing.assert_allclose(np.einsum("nij,nik->njk", m, m), np.broadcast_to(np.eye(3), m.shape), atol=1e-12)


def test_unit_speed_deviation_is_reported_and_small():
    path = Curve.catmull_rom(np.cumsum(np.random.default_rng(4).normal(size=(30, 3)), axis=0), alpha=0.5)
    dev = path.speed_deviation(5000)
    assert 0 < dev < 1e-3  # the tabulated inverse is not exactly unit speed between its nodes, but close
    pts = path.unit_speed(400)
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert chords.max() <= path.length / 399 * (1 + 1e-9)  # no chord longer than its arc


def test_a_path_without_speed_spans_the_scene():
    doc = {
        "inbetweener": 1,
        "duration": 4.0,
        "objects": [{"id": "a", "path": {"points": [[0, 0], [10, 0]], "curve": "polyline"}}],
    }
    pos = load_scene(doc).objects[0].tracks["position"]
    np.testing.assert_allclose(pos(np.array([0.0, 2.0, 4.0])), [[0, 0], [5, 0], [10, 0]], atol=1e-12)

"""Quaternion interpolation: scipy's Slerp as the oracle, closed forms, properties."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation as R
from scipy.spatial.transform import Slerp

from inbetweener import InputError
from inbetweener import rotation as rot
from inbetweener.channels import registry
from inbetweener.channels.orientation import OrientationChannel

MODES = registry.names("orientation")

RNG = np.random.default_rng(17)
T = np.cumsum(RNG.uniform(0.5, 2.0, 12))
# a smooth random walk of orientations (neighbours < 60° apart), as animation keys are
KEYS = rot.from_rotvec(np.cumsum(RNG.normal(0, 0.5, (12, 3)), axis=0))


def angle(a, b):
    return rot.angle_between(a, b)


def test_slerp_matches_scipy():
    Q = R.random(40, random_state=3)
    t = np.cumsum(RNG.uniform(0.3, 2, 40))
    ts = np.linspace(t[0], t[-1], 5001)
    ours = OrientationChannel(t, rot.from_xyzw(Q.as_quat()), "slerp")(ts)
    assert angle(ours, rot.from_xyzw(Slerp(t, Q)(ts).as_quat())).max() < 1e-12


def test_slerp_takes_the_shorter_arc_at_constant_speed_and_is_exact_at_the_ends():
    q0 = rot.from_axis_angle([0, 0, 1], 10, degrees=True)
    q1 = -rot.from_axis_angle([0, 0, 1], 100, degrees=True)  # the same rotation, far hemisphere
    u = np.linspace(0, 1, 11)
    out = rot.slerp(q0, q1, u)
    np.testing.assert_allclose(np.degrees(angle(out, q0)), 90 * u, atol=1e-10)  # 90°, not 270°
    np.testing.assert_array_equal(rot.slerp(q0, q1, 0.0), q0)
    np.testing.assert_array_equal(rot.slerp(q0, q1, 1.0), -q1)  # exact, in the chosen hemisphere
    # nearly equal keys: no division by ~0, still unit and between them
    q2 = rot.normalize(q0 + [0, 1e-12, 0, 0])
    mid = rot.slerp(q0, q2, 0.5)
    assert abs(rot.norm(mid) - 1) < 1e-15 and angle(mid, q0) < 1e-11
    # 180° apart: two equally short arcs, q1 kept as given (documented), still a rotation path
    q3 = rot.from_axis_angle([1, 0, 0], np.pi)
    half = rot.slerp(rot.IDENTITY, q3, 0.5)
    assert np.degrees(angle(half, rot.IDENTITY)) == pytest.approx(90)
    np.testing.assert_allclose(rot.to_axis_angle(half)[0], [1, 0, 0], atol=1e-15)


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.floats(-1, 1), min_size=8, max_size=8).filter(
        lambda v: min(np.linalg.norm(v[:4]), np.linalg.norm(v[4:])) > 0.1
    )
)
def test_slerp_properties(v):
    q0, q1 = rot.normalize(v[:4]), rot.normalize(v[4:])
    u = np.linspace(0, 1, 21)
    out = rot.slerp(q0, q1, u)
    assert np.abs(rot.norm(out) - 1).max() < 1e-14
    total = angle(q0, q1)
    assert total <= np.pi + 1e-12  # the shorter way
    np.testing.assert_allclose(angle(out, q0), u * total, atol=1e-9)  # constant angular speed


@pytest.mark.parametrize("mode", ["slerp", "nlerp", "squad", "catmull-rom", "expmap", "euler", "matrix"])
def test_interpolating_modes_pass_through_the_keys(mode):
    tr = OrientationChannel(T, KEYS, mode)
    assert angle(tr(T), KEYS).max() < 1e-9


def test_bsplines_approximate_or_interpolate():
    approx = OrientationChannel(T, KEYS, "bspline")
    assert angle(approx(T[[0, -1]]), KEYS[[0, -1]]).max() < 1e-12  # ends are met
    assert angle(approx(T[1:-1]), KEYS[1:-1]).max() > 1e-3  # the inside is approximated
    interp = OrientationChannel(T, KEYS, "bspline", bspline="interpolating")
    assert angle(interp(T), KEYS).max() < 1e-9
    far = rot.from_xyzw(R.random(6, random_state=0).as_quat())
    with pytest.raises(InputError, match="did not converge"):
        OrientationChannel(np.arange(6.0), far, "bspline", bspline="interpolating")


def _jump(track, at, order):
    """Jump of the order-th derivative of the body-axis path at the keys (one-sided differences)."""
    h = 1e-4
    f = lambda t: rot.rotate(track(t), [0.3, 0.5, 0.8])  # noqa: E731
    if order == 1:
        return np.abs((f(at + h) - f(at)) / h - (f(at) - f(at - h)) / h).max()
    return np.abs((f(at + 2 * h) - 2 * f(at + h) + f(at)) / h**2 - (f(at) - 2 * f(at - h) + f(at - 2 * h)) / h**2).max()


def test_continuity_c1_and_c2_numerically():
    even = np.arange(12.0)
    for mode, fit, order, tol in [
        ("squad", "approximating", 1, 1e-2),
        ("bspline", "approximating", 2, 5e-2),
        ("bspline", "interpolating", 2, 5e-2),
        ("catmull-rom", "approximating", 1, 1e-2),
    ]:
        tr = OrientationChannel(even, KEYS, mode, **({"bspline": fit} if mode == "bspline" else {}))
        assert _jump(tr, even[1:-1], order) < tol, (mode, fit)
    # slerp is only C0: its velocity jumps at the keys
    assert _jump(OrientationChannel(even, KEYS, "slerp"), even[1:-1], 1) > 0.1


@pytest.mark.parametrize("mode", MODES)
def test_angular_velocity_matches_the_rotation_rate(mode):
    tr = OrientationChannel(T, KEYS, mode)
    ts = np.linspace(T[0] + 0.01, T[-1] - 0.01, 301)
    ts = ts[np.min(np.abs(ts[:, None] - T[None, :]), axis=1) > 1e-2]
    w = tr.angular_velocity(ts)
    h = 1e-6  # independent check: the world-frame rotation from t-h to t+h is exp(ω·2h)
    rel = rot.mul(tr(ts + h), rot.conjugate(tr(ts - h)))
    rel = np.where(rel[:, :1] < 0, -rel, rel)
    np.testing.assert_allclose(w, rot.to_rotvec(rel) / (2 * h), atol=1e-6, rtol=1e-6)


def test_slerp_angular_velocity_is_constant_per_segment():
    tr = OrientationChannel(T[:2], KEYS[:2], "slerp")
    w = tr.angular_velocity(np.linspace(T[0], T[1], 7))
    np.testing.assert_allclose(
        w, np.tile(rot.to_rotvec(rot.mul(KEYS[1], rot.conjugate(KEYS[0]))) / (T[1] - T[0]), (7, 1)), atol=1e-12
    )


def test_euler_interpolation_has_uneven_angular_speed():
    # the chapter's warning, measured: per-angle Euler interpolation speeds up and slows down
    keys = rot.from_euler([[0, 0, 0], [170, 85, 120]], "YXZ", degrees=True)  # passing near gimbal lock
    ts = np.linspace(0.01, 0.99, 99)
    speed = {
        m: np.linalg.norm(OrientationChannel([0.0, 1.0], keys, m).angular_velocity(ts), axis=-1)
        for m in ("euler", "slerp")
    }
    assert speed["euler"].max() / speed["euler"].min() > 2.0  # measured: 2.24
    assert speed["slerp"].max() / speed["slerp"].min() < 1 + 1e-9


def test_expmap_with_given_rotation_vectors_spins_twice():
    rv = np.array([[0, 0, 0], [0, 0, 4 * np.pi]])  # 0° -> 720° about z, as keyed
    tr = OrientationChannel([0.0, 1.0], rot.from_rotvec(rv), "expmap", rotvecs=rv)
    w = tr.angular_velocity(np.linspace(0.1, 0.9, 9))
    np.testing.assert_allclose(w[:, 2], 4 * np.pi, rtol=1e-6)


def test_naive_matrix_lerp_is_not_a_rotation_until_orthonormalized():
    m0, m1 = rot.to_matrix(rot.IDENTITY), rot.to_matrix(rot.from_axis_angle([0, 0, 1], np.radians(170)))
    raw = rot.matrix_lerp(m0, m1, 0.5)
    assert abs(np.linalg.det(raw) - 1) > 0.5  # shrinks
    fixed = rot.matrix_lerp(m0, m1, 0.5, orthonormalize=True)
    np.testing.assert_allclose(fixed @ fixed.T, np.eye(3), atol=1e-12)


def test_squad_and_bezier_helpers():
    c = rot.squad_controls(KEYS)
    u = np.linspace(0, 1, 9)
    np.testing.assert_allclose(rot.squad_segment(KEYS[3], KEYS[4], c[3], c[4], u)[[0, -1]], KEYS[[3, 4]], atol=1e-12)
    b = rot.bezier(KEYS[:4], u)
    assert angle(b[[0, -1]], KEYS[[0, 3]]).max() < 1e-12
    track = OrientationChannel(T, KEYS, "squad")
    assert angle(track(T), KEYS).max() < 1e-9


def test_bad_orientation_input():
    with pytest.raises(InputError, match="increase strictly"):
        OrientationChannel([0, 0], KEYS[:2])
    with pytest.raises(InputError, match="zero"):
        OrientationChannel([0, 1], [[1, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(InputError, match="unknown orientation interpolation 'quartic'"):
        OrientationChannel([0, 1], KEYS[:2], "quartic")


def test_results_are_continuous_in_sign():
    for mode in set(MODES) - {"step", "cubic"}:  # a hold jumps; glTF's cubic follows the keys' signs as given
        out = OrientationChannel(T, KEYS, mode)(np.linspace(T[0], T[-1], 2000))
        assert rot.dot(out[1:], out[:-1]).min() > 0.9, mode


@pytest.mark.parametrize("ext", ["cycle", "cycle-offset", "ping-pong", "linear"])
def test_orientation_extrapolation(ext):
    tr = OrientationChannel(T[:4], KEYS[:4], "slerp", extrapolation=ext)
    period = T[3] - T[0]
    inner = np.linspace(T[0] + 0.01, T[3] - 0.01, 50)
    if ext == "cycle":
        assert angle(tr(inner + period), tr(inner)).max() < 1e-12
    elif ext == "cycle-offset":
        lap = rot.mul(KEYS[3], rot.conjugate(KEYS[0]))
        assert angle(tr(inner + period), rot.mul(lap, tr(inner))).max() < 1e-12
    elif ext == "ping-pong":
        assert angle(tr(T[3] + (inner - T[0])), tr(T[3] - (inner - T[0]))).max() < 1e-12
    else:
        w = tr.angular_velocity([T[3]])[0]
        after = tr(T[3] + 0.7)
        assert angle(after, rot.mul(rot.from_rotvec(0.7 * w), KEYS[3])).max() < 1e-12
        np.testing.assert_allclose(tr.angular_velocity([T[3] + 5.0])[0], w)


def test_kochanek_bartels_on_quaternions():
    even = np.arange(12.0)
    kb = OrientationChannel(even, KEYS, "kochanek-bartels")
    assert angle(kb(even), KEYS).max() < 1e-12
    assert _jump(kb, even[1:-1], 1) < 2e-2  # C1 with continuity 0
    tight = OrientationChannel(even, KEYS, "kochanek-bartels", tension=1.0)
    # tension 1: zero tangents, the motion stops at every key
    assert np.linalg.norm(tight.angular_velocity(even[1:-1] + 1e-3), axis=-1).max() < 0.05
    corner = OrientationChannel(even, KEYS, "kochanek-bartels", continuity=-1.0)
    assert _jump(corner, even[1:-1], 1) > 0.05


@pytest.mark.parametrize("mode", ["slerp", "bspline", "squad", "euler"])
def test_angular_velocity_of_eased_segments(mode):
    eases = ["ease-in-out", None, "back-out"] + [None] * 8
    tr = OrientationChannel(T, KEYS, mode, eases=eases)
    ts = np.linspace(T[0] + 0.02, T[3] - 0.02, 97)
    ts = ts[np.min(np.abs(ts[:, None] - T[None, :]), axis=1) > 2e-2]
    h = 1e-6
    rel = rot.mul(tr(ts + h), rot.conjugate(tr(ts - h)))
    rel = np.where(rel[:, :1] < 0, -rel, rel)
    np.testing.assert_allclose(tr.angular_velocity(ts), rot.to_rotvec(rel) / (2 * h), atol=1e-5, rtol=1e-5)


def test_step_holds_each_key_and_cubic_is_gltfs_hermite_on_the_components():
    rng = np.random.default_rng(3)
    q = rng.normal(size=(4, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[2] *= -1  # a sign as a file may give it: the cubic must not flip it
    t = np.array([0.0, 0.5, 1.25, 2.0])
    step = OrientationChannel(t, q, "step")
    tt = np.array([0.0, 0.3, 0.5, 1.0, 1.9, 2.0])
    expected = [q[0], q[0], q[1], q[1], q[2], q[3]]
    for got, want in zip(step(tt), expected):
        assert abs(abs(np.dot(got, want)) - 1) < 1e-12
    a, b = rng.normal(size=(2, 4, 4))  # in and out tangents, dq/dt
    cubic = OrientationChannel(t, q, "cubic", key_fields={"in_tangent": a, "out_tangent": b})
    u = np.linspace(0, 1, 7)
    for k in range(3):
        d = t[k + 1] - t[k]
        p = (
            (2 * u**3 - 3 * u**2 + 1)[:, None] * q[k]
            + (d * (u**3 - 2 * u**2 + u))[:, None] * b[k]
            + (-2 * u**3 + 3 * u**2)[:, None] * q[k + 1]
            + (d * (u**3 - u**2))[:, None] * a[k + 1]
        )
        np.testing.assert_allclose(cubic(t[k] + u * d), p / np.linalg.norm(p, axis=1, keepdims=True), atol=1e-12)
    # its angular velocity is the derivative of the curve: against a central difference
    s = np.array([0.2, 0.9, 1.6])
    h = 1e-6
    dq = (cubic(s + h) - cubic(s - h)) / (2 * h)
    w = 2 * np.array([rot.mul(x, rot.conjugate(y))[1:] for x, y in zip(dq, cubic(s))])
    np.testing.assert_allclose(cubic(s, order=1), w, atol=1e-6)
    assert np.all(step(s, order=1) == 0)
    with pytest.raises(InputError, match="in_tangent applies to 'cubic'; this key's segments are 'slerp'"):
        OrientationChannel(t, q, "slerp", key_fields={"in_tangent": a, "out_tangent": b})

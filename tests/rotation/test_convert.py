"""Rotation conversions against scipy.spatial.transform and the chapter's formulas."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation as R

from inbetweener import InputError
from inbetweener import rotation as rot

SEQUENCES = ["".join(p) for p in itertools.product("xyz", repeat=3) if p[0] != p[1] and p[1] != p[2]]
ALL = SEQUENCES + [s.upper() for s in SEQUENCES]  # 24 variants
Q = R.random(3000, random_state=7)
q = rot.from_xyzw(Q.as_quat())


def same_rotation(a, b, tol=1e-12):
    assert np.abs(np.abs(rot.dot(a, b)) - 1).max() < tol


def test_xyzw_round_trip():
    np.testing.assert_array_equal(rot.to_xyzw(rot.from_xyzw(Q.as_quat())), Q.as_quat())
    np.testing.assert_array_equal(rot.from_xyzw([0, 0, 0, 1]), [1, 0, 0, 0])


@pytest.mark.parametrize("seq", ALL)
def test_euler_matches_scipy_in_every_order(seq):
    rng = np.random.default_rng(abs(hash(seq)) % 2**32)
    angles = rng.uniform(-np.pi, np.pi, (2000, 3))
    same_rotation(rot.from_euler(angles, seq), rot.from_xyzw(R.from_euler(seq, angles).as_quat()))
    np.testing.assert_allclose(rot.to_euler(q, seq), Q.as_euler(seq), atol=1e-12)
    # near and at gimbal lock (middle angle at ±90° or 0°/180°): the same canonical set as scipy
    proper = seq[0].lower() == seq[2].lower()
    locks = np.array([0.0, np.pi]) if proper else np.array([-np.pi / 2, np.pi / 2])
    g = angles[:400].copy()
    g[:, 1] = rng.choice(locks, 400) + rng.choice([0.0, 1e-9, -1e-9, 1e-5], 400) * (1 if not proper else 1)
    if proper:
        g[:, 1] = np.abs(g[:, 1])
    qg = rot.from_euler(g, seq)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ours, locked = rot.to_euler(qg, seq, return_lock=True)
        ref = R.from_quat(rot.to_xyzw(qg)).as_euler(seq)
    assert locked.any()
    same_rotation(rot.from_euler(ours, seq), qg, tol=1e-12)  # whatever the split, it is the rotation
    np.testing.assert_allclose(ours[locked], ref[locked], atol=1e-6)


def test_fixed_angles_are_the_chapters_rx_then_ry_then_rz():
    a, b, c = np.radians([10, 45, 90])
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    rz = np.array([[np.cos(c), -np.sin(c), 0], [np.sin(c), np.cos(c), 0], [0, 0, 1]])
    m = rot.to_matrix(rot.from_euler([10, 45, 90], "xyz", degrees=True))
    np.testing.assert_allclose(m, rz @ ry @ rx, atol=1e-15)  # fixed (extrinsic) angles
    # intrinsic x-y-z equals extrinsic z-y-x
    same_rotation(rot.from_euler([10, 45, 90], "XYZ", degrees=True), rot.from_euler([90, 45, 10], "zyx", degrees=True))


def test_matrix_round_trips_and_both_shepperd_branches():
    np.testing.assert_allclose(rot.to_matrix(q), Q.as_matrix(), atol=1e-15)
    same_rotation(rot.from_matrix(Q.as_matrix()), q, tol=1e-15)
    # near 180° the trace is -1: the diagonal branches carry the precision
    half_turns = rot.from_axis_angle(np.random.default_rng(1).normal(size=(500, 3)), np.pi - 1e-9)
    same_rotation(rot.from_matrix(rot.to_matrix(half_turns)), half_turns, tol=1e-15)
    assert np.all(rot.from_matrix(Q.as_matrix())[:, 0] >= 0)
    np.testing.assert_allclose(rot.to_matrix4(q)[:, :3, :3], Q.as_matrix(), atol=1e-15)
    same_rotation(rot.from_matrix(rot.to_matrix4(q)), q)


def test_matrix_columns_are_the_rotated_axes():
    # the chapter's matrix, checked against q v q⁻¹ on the basis vectors
    m = rot.to_matrix(q[:50])
    for k, e in enumerate(np.eye(3)):
        np.testing.assert_allclose(m[:, :, k], rot.rotate(q[:50], e), atol=1e-15)


def test_slightly_off_matrices_are_repaired_and_bad_ones_refused():
    m = Q.as_matrix()[:20] + 1e-6 * np.random.default_rng(2).normal(size=(20, 3, 3))
    same_rotation(rot.from_matrix(m), q[:20], tol=1e-10)
    with pytest.raises(InputError, match="determinant"):
        rot.from_matrix(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(InputError, match="exceeds"):
        rot.from_matrix(np.diag([1.0, 2.0, 0.5]))
    with pytest.raises(InputError, match="3x3 or 4x4"):
        rot.from_matrix(np.eye(2))


def test_rotvec_matches_scipy_near_zero_and_pi():
    rng = np.random.default_rng(3)
    axes = rng.normal(size=(300, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    for angle in (0.0, 1e-12, 1e-7, 1e-3, 1.0, np.pi - 1e-7, np.pi):
        v = axes * angle
        ref = R.from_rotvec(v)
        same_rotation(rot.from_rotvec(v), rot.from_xyzw(ref.as_quat()), tol=1e-15)
        np.testing.assert_allclose(
            rot.to_rotvec(rot.from_xyzw(ref.as_quat())), ref.as_rotvec(), atol=1e-12 if angle < 3 else 2e-7
        )
    np.testing.assert_allclose(rot.to_rotvec(q), Q.as_rotvec(), atol=1e-12)
    v = np.array([[0.0, 0.0, 1.5 * np.pi]])
    np.testing.assert_allclose(rot.reparameterize(v), [[0, 0, -0.5 * np.pi]])
    same_rotation(rot.from_rotvec(rot.reparameterize(v)), rot.from_rotvec(v))


def test_axis_angle_and_degrees():
    axis, angle = rot.to_axis_angle(rot.from_axis_angle([0, 0, 2], 90, degrees=True), degrees=True)
    np.testing.assert_allclose(axis, [0, 0, 1])
    assert angle == pytest.approx(90)


def test_heading_pitch_bank_ranges_and_gimbal_lock():
    hpb = rot.to_heading_pitch_bank(rot.from_heading_pitch_bank([[170, 30, -100], [-120, 89.9, 10]]))
    np.testing.assert_allclose(hpb, [[170, 30, -100], [-120, 89.9, 10]], atol=1e-9)
    with pytest.warns(rot.GimbalLockWarning):
        out, locked = rot.to_heading_pitch_bank(
            rot.from_heading_pitch_bank([[30, 90, 20], [10, 20, 30]]), return_lock=True
        )
    assert locked.tolist() == [True, False]
    assert out[0, 2] == 0.0 and out[0, 1] == pytest.approx(90)  # bank = 0 at ±90° pitch
    same_rotation(rot.from_heading_pitch_bank(out[:1]), rot.from_heading_pitch_bank([[30, 90, 20]]))
    e = rot.to_euler(q, "YXZ", degrees=True)
    assert e[:, 0].min() > -180 and e[:, 0].max() <= 180 and np.abs(e[:, 1]).max() <= 90


@pytest.mark.parametrize("bad", ["XXZ", "xyx ", "xYz", "abc", "xy", "XYY"])
def test_unknown_euler_orders_are_errors(bad):
    with pytest.raises(InputError, match="Euler order"):
        rot.from_euler([0, 0, 0], bad)


def test_quaternion_multiplication_table():
    e, i, j, k = np.eye(4)
    table = {
        ("i", "i"): -e,
        ("j", "j"): -e,
        ("k", "k"): -e,
        ("i", "j"): k,
        ("j", "k"): i,
        ("k", "i"): j,
        ("j", "i"): -k,
        ("k", "j"): -i,
        ("i", "k"): -j,
    }
    units = {"i": i, "j": j, "k": k}
    for (a, b), expected in table.items():
        np.testing.assert_array_equal(rot.mul(units[a], units[b]), expected)
    np.testing.assert_array_equal(rot.mul(rot.mul(i, j), k), -e)  # ijk = -1


def test_composition_order_first_q1_then_q2_is_q2_q1():
    q1, q2 = q[:100], q[100:200]
    v = np.random.default_rng(4).normal(size=(100, 3))
    np.testing.assert_allclose(rot.rotate(rot.mul(q2, q1), v), rot.rotate(q2, rot.rotate(q1, v)), atol=1e-13)
    np.testing.assert_allclose(rot.rotate(q1, v), (Q[:100]).apply(v), atol=1e-13)


def test_exp_log_power():
    same_rotation(rot.exp(rot.log(q)), q)
    np.testing.assert_allclose(np.linalg.norm(rot.log(rot.from_axis_angle([1, 0, 0], 1.2)), axis=-1), 0.6)
    half = rot.power(rot.canonicalize(q[:100]), 0.5)
    same_rotation(rot.mul(half, half), q[:100])
    np.testing.assert_allclose(rot.mul(q, rot.inverse(q)), np.tile([1.0, 0, 0, 0], (len(q), 1)), atol=1e-15)


def test_bad_quaternions():
    for bad in ([0, 0, 0, 0], [1, np.nan, 0, 0], [1, 0, 0]):
        with pytest.raises(InputError):
            rot.normalize(bad)


def test_helpers():
    a, b = np.array([1.0, 0, 0]), np.array([0, 1.0, 1.0])
    np.testing.assert_allclose(rot.rotate(rot.from_two_vectors(a, b), a), b / np.linalg.norm(b), atol=1e-15)
    opposite = rot.from_two_vectors(a, -a)
    np.testing.assert_allclose(rot.rotate(opposite, a), -a, atol=1e-15)
    look = rot.look_at([1.0, 0, 0], up=[0, 1.0, 0])
    np.testing.assert_allclose(rot.rotate(look, [0, 0, -1.0]), [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rot.rotate(look, [0, 1.0, 0]), [0, 1, 0], atol=1e-15)
    assert rot.angle_between(q[:10], q[:10]).max() < 1e-15
    np.testing.assert_allclose(
        rot.angle_between(q[:200], q[200:400]), (Q[:200].inv() * Q[200:400]).magnitude(), atol=1e-12
    )
    m = rot.mean(q[:50])
    same_rotation(m, rot.from_xyzw(Q[:50].mean().as_quat()), tol=1e-12)
    seq = rot.canonicalize(np.array([[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [0.9, 0.1, 0, 0]]))
    assert np.all(rot.dot(seq[1:], seq[:-1]) > 0)


unit_quat = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3)


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(unit_quat, st.sampled_from(ALL))
def test_round_trips_through_every_representation(v, seq):
    p = rot.normalize(v)
    same_rotation(rot.from_matrix(rot.to_matrix(p)), p, tol=1e-13)
    np.testing.assert_allclose(rot.to_matrix(p), rot.to_matrix(-p), atol=1e-15)  # q and -q: one rotation
    same_rotation(rot.from_rotvec(rot.to_rotvec(p)), p, tol=1e-13)
    same_rotation(rot.from_axis_angle(*rot.to_axis_angle(p)), p, tol=1e-13)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        same_rotation(rot.from_euler(rot.to_euler(p, seq), seq), p, tol=1e-12)
    assert abs(rot.norm(rot.mul(p, rot.normalize(v[::-1]))) - 1) < 1e-14

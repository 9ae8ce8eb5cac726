"""Conversions between quaternions, rotation matrices, axis–angle, rotation vectors and Euler angles.

Conventions
-----------
* Quaternions are (w, x, y, z), unit, returned with w >= 0 (canonical).
* Matrices rotate column vectors: v' = R v.  ``to_matrix`` is the chapter's form
  [[1-2y²-2z², 2xy-2zw, 2xz+2yw], [2xy+2zw, 1-2x²-2z², 2yz-2xw], [2xz-2yw, 2yz+2xw, 1-2x²-2y²]].
* Euler sequences as scipy writes them: three axis letters, upper case intrinsic (rotating
  axes), lower case extrinsic (fixed axes — the chapter's fixed angles).  Intrinsic "XYZ"
  equals extrinsic "zyx" with the angles reversed.  Tait–Bryan (three different axes) and
  proper (first = last) orders are all allowed; a repeated neighbour ("XXZ") is an error.
* Euler ranges: first and third angle in (-180°, 180°], middle in [-90°, 90°] (Tait–Bryan)
  or [0°, 180°] (proper).  At gimbal lock the third angle is set to 0 (for heading–pitch–bank,
  bank = 0 at ±90° pitch) and the lock is reported.
* Rotation vectors (exponential map, Grassia 1998): angle · axis, |v| <= π on output.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import InputError
from . import quaternion as qt

_AXES = {"x": 0, "y": 1, "z": 2}
GIMBAL_TOLERANCE = 1e-7  # radians from the singular middle angle


class GimbalLockWarning(UserWarning):
    """Euler angles were extracted at (or within 1e-7 rad of) gimbal lock."""


def _canonical(q: np.ndarray) -> np.ndarray:
    return np.where(q[..., :1] < 0, -q, q)


# --------------------------------------------------------------------------- matrices
def to_matrix(q) -> np.ndarray:
    """Quaternions (..., 4) -> rotation matrices (..., 3, 3); non-unit input is scaled by 2/|q|²."""
    q = qt.as_quat(q)
    w, x, y, z = (q[..., k] for k in range(4))
    s = 2.0 / (w * w + x * x + y * y + z * z)
    out = np.empty(q.shape[:-1] + (3, 3))
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    out[..., 0, 0] = 1 - (yy + zz)
    out[..., 0, 1] = xy - wz
    out[..., 0, 2] = xz + wy
    out[..., 1, 0] = xy + wz
    out[..., 1, 1] = 1 - (xx + zz)
    out[..., 1, 2] = yz - wx
    out[..., 2, 0] = xz - wy
    out[..., 2, 1] = yz + wx
    out[..., 2, 2] = 1 - (xx + yy)
    return out


def to_matrix4(q) -> np.ndarray:
    """Unit quaternions -> homogeneous 4x4 matrices with no translation."""
    r = to_matrix(q)
    out = np.zeros(r.shape[:-2] + (4, 4))
    out[..., :3, :3] = r
    out[..., 3, 3] = 1.0
    return out


def from_matrix(m, orthogonality_tolerance: float = 1e-3) -> np.ndarray:
    """Rotation matrices (..., 3, 3) or (..., 4, 4) -> canonical unit quaternions (Shepperd 1978).

    The branch is chosen on the largest of the trace and the diagonal elements, so no
    division is by a small number.  A slightly non-orthogonal matrix is first replaced by
    its nearest rotation (polar decomposition); one with determinant <= 0 or further than
    ``orthogonality_tolerance`` from orthogonal is an error.
    """
    m = np.asarray(m, dtype=float)
    if m.shape[-2:] == (4, 4):
        m = m[..., :3, :3]
    if m.shape[-2:] != (3, 3):
        raise InputError(f"a rotation matrix must be 3x3 or 4x4, got shape {list(m.shape)}")
    if not np.all(np.isfinite(m)):
        raise InputError("a rotation matrix must be finite")
    det = np.linalg.det(m)
    if np.any(det <= 0):
        raise InputError(f"not a rotation matrix: determinant {det.min():.3g} <= 0 (a reflection or singular)")
    err = np.abs(np.einsum("...ki,...kj->...ij", m, m) - np.eye(3)).max(axis=(-2, -1))
    if np.any(err > orthogonality_tolerance):
        raise InputError(f"not a rotation matrix: |RᵀR - I| = {err.max():.3g} exceeds {orthogonality_tolerance:g}")
    off = err > 1e-12
    if np.any(off):  # nearest rotation, R = U Vᵀ of the SVD
        u, _, vt = np.linalg.svd(m[off])
        m = m.copy()
        m[off] = u @ vt
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    trace = m00 + m11 + m22
    choice = np.argmax(np.stack([trace, m00, m11, m22], axis=-1), axis=-1)
    q = np.empty(m.shape[:-2] + (4,))
    w_b = np.stack(
        [1 + trace, m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1
    )
    x_b = np.stack(
        [m[..., 2, 1] - m[..., 1, 2], 1 + m00 - m11 - m22, m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0]], -1
    )
    y_b = np.stack(
        [m[..., 0, 2] - m[..., 2, 0], m[..., 0, 1] + m[..., 1, 0], 1 - m00 + m11 - m22, m[..., 1, 2] + m[..., 2, 1]], -1
    )
    z_b = np.stack(
        [m[..., 1, 0] - m[..., 0, 1], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1], 1 - m00 - m11 + m22], -1
    )
    q = np.select([choice[..., None] == k for k in range(4)], [w_b, x_b, y_b, z_b])
    return _canonical(q / np.linalg.norm(q, axis=-1, keepdims=True))


# --------------------------------------------------------------------------- axis–angle, rotation vectors
def from_axis_angle(axis, angle, degrees: bool = False) -> np.ndarray:
    axis = np.asarray(axis, dtype=float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    if np.any(n == 0) or not np.all(np.isfinite(axis)):
        raise InputError("a rotation axis must be a finite non-zero vector")
    angle = np.asarray(angle, dtype=float)
    if degrees:
        angle = np.radians(angle)
    shape = np.broadcast_shapes(axis.shape[:-1], angle.shape)
    half = np.broadcast_to(angle, shape)[..., None] / 2
    unit = np.broadcast_to(axis / n, shape + (3,))
    return np.concatenate([np.cos(half), np.sin(half) * unit], axis=-1)


def to_axis_angle(q, degrees: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis (..., 3) and angle in [0, π] (identity: axis x)."""
    q = _canonical(qt.normalize(q))
    s = np.linalg.norm(q[..., 1:], axis=-1)
    angle = 2 * np.arctan2(s, q[..., 0])
    axis = np.where((s > 0)[..., None], q[..., 1:] / np.where(s > 0, s, 1)[..., None], np.array([1.0, 0.0, 0.0]))
    return axis, np.degrees(angle) if degrees else angle


def from_rotvec(v, degrees: bool = False) -> np.ndarray:
    """Rotation vectors θ·axis -> unit quaternions (not canonicalized: |v| > π stays as keyed)."""
    v = np.asarray(v, dtype=float)
    if not np.all(np.isfinite(v)):
        raise InputError("a rotation vector must be finite")
    if degrees:
        v = np.radians(v)
    return qt.exp(v / 2)


def to_rotvec(q, degrees: bool = False) -> np.ndarray:
    """Unit quaternions -> rotation vectors with |v| <= π, stable near 0 (Grassia 1998)."""
    v = 2 * qt.log(_canonical(qt.normalize(q)))
    return np.degrees(v) if degrees else v


def reparameterize(v) -> np.ndarray:
    """Grassia's re-parameterization: replace v (|v| > π) by the equivalent (1 - 2π/|v|) v."""
    v = np.asarray(v, dtype=float)
    a = np.linalg.norm(v, axis=-1, keepdims=True)
    k = np.where(a > np.pi, 1 - 2 * np.pi / np.where(a > 0, a, 1), 1.0)
    return v * k


# --------------------------------------------------------------------------- Euler angles
def parse_sequence(seq: str) -> tuple[list[int], bool]:
    """Axis indices and whether the sequence is intrinsic; errors on anything else."""
    if not isinstance(seq, str) or len(seq) != 3 or not (seq.isupper() or seq.islower()):
        raise InputError(
            f"unknown Euler order {seq!r}: expected 3 axis letters, all upper case (intrinsic) or all lower "
            "case (extrinsic)"
        )
    axes = [_AXES.get(c.lower()) for c in seq]
    if None in axes:
        raise InputError(f"unknown Euler order {seq!r}: axes are x, y and z")
    if axes[0] == axes[1] or axes[1] == axes[2]:
        raise InputError(
            f"meaningless Euler order {seq!r}: two successive rotations about the same axis are one rotation"
        )
    return axes, seq.isupper()


def elementary(axis: int, angle) -> np.ndarray:
    """The rotation by ``angle`` (radians) about coordinate axis 0, 1 or 2, as quaternions."""
    angle = np.asarray(angle, dtype=float)
    q = np.zeros(angle.shape + (4,))
    q[..., 0] = np.cos(angle / 2)
    q[..., 1 + axis] = np.sin(angle / 2)
    return q


def from_euler(angles, seq: str, degrees: bool = False) -> np.ndarray:
    """Euler angles (..., 3) in sequence ``seq`` -> quaternions.

    Extrinsic "xyz" (about fixed x, then y, then z): q = q_z(γ) q_y(β) q_x(α), the chapter's
    q = q_θ3 q_θ2 q_θ1.  Intrinsic "XYZ": q = q_x(α) q_y(β) q_z(γ).
    """
    axes, intrinsic = parse_sequence(seq)
    a = np.asarray(angles, dtype=float)
    if a.shape[-1:] != (3,):
        raise InputError(f"Euler angles need 3 values, got shape {list(a.shape)}")
    if not np.all(np.isfinite(a)):
        raise InputError("Euler angles must be finite")
    if degrees:
        a = np.radians(a)
    # the product of three elementary rotations, on component arrays (no stacking in between)
    half = a / 2
    c, s_ = np.cos(half), np.sin(half)
    elem = []
    for k, ax in enumerate(axes):
        comp = [c[..., k], 0.0, 0.0, 0.0]
        comp[1 + ax] = s_[..., k]
        elem.append(comp)
    first, second, third = elem if intrinsic else elem[::-1]
    w, x, y, z = qt.mul_components(qt.mul_components(first, second), third)
    out = np.empty(a.shape[:-1] + (4,))
    out[..., 0], out[..., 1], out[..., 2], out[..., 3] = w, x, y, z
    return out


def to_euler(q, seq: str, degrees: bool = False, return_lock: bool = False):
    """Quaternions -> Euler angles (..., 3) in ``seq``; see the module docstring for ranges.

    The direct method of Bernardes and Viollet (2022) on the quaternion, exact for all 12
    axis orders.  With ``return_lock`` also returns the gimbal-lock flags.
    """
    axes, intrinsic = parse_sequence(seq)
    q = qt.normalize(q)
    if intrinsic:  # intrinsic ijk = extrinsic kji, angles reversed
        axes = axes[::-1]
    i, j, k = axes
    proper = i == k
    if proper:
        k = 3 - i - j
    eps = (i - j) * (j - k) * (k - i) / 2  # +1 for an even permutation, -1 for odd
    w, v = q[..., 0], q[..., 1:]
    qi, qj, qk = v[..., i], v[..., j], v[..., k]
    if proper:
        a, b, c, d = w, qi, qj, qk * eps
    else:
        a, b, c, d = w - qj, qi + qk * eps, qj + w, qk * eps - qi
    middle = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    lock_zero = np.abs(middle) <= GIMBAL_TOLERANCE
    lock_pi = np.abs(middle - np.pi) <= GIMBAL_TOLERANCE
    locked = lock_zero | lock_pi
    first = half_sum - half_diff
    third = half_sum + half_diff
    # at a lock only the sum (middle 0) or difference (middle π) of the outer angles is
    # defined; the angle applied last in the *given* order is set to 0
    if intrinsic:  # that is the extrinsic first angle
        first = np.where(locked, 0.0, first)
        third = np.where(lock_zero, 2 * half_sum, np.where(lock_pi, 2 * half_diff, third))
    else:
        first = np.where(lock_zero, 2 * half_sum, np.where(lock_pi, -2 * half_diff, first))
        third = np.where(locked, 0.0, third)
    if not proper:
        third = eps * third
        middle = middle - np.pi / 2
    angles = np.stack([first, middle, third], axis=-1)
    if intrinsic:
        angles = angles[..., ::-1]
    angles = wrap_angle(angles)
    if np.any(locked):
        warnings.warn(
            f"gimbal lock in {np.count_nonzero(locked)} rotation(s) for order {seq!r}: the third angle is set to 0",
            GimbalLockWarning,
            stacklevel=2,
        )
    if degrees:
        angles = np.degrees(angles)
    return (angles, locked) if return_lock else angles


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Angles into (-π, π]."""
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def from_heading_pitch_bank(hpb, degrees: bool = True) -> np.ndarray:
    """Heading (about y), pitch (about x), bank (about z), intrinsic: the order "YXZ"."""
    return from_euler(hpb, "YXZ", degrees=degrees)


def to_heading_pitch_bank(q, degrees: bool = True, return_lock: bool = False):
    """Heading and bank in (-180°, 180°], pitch in [-90°, 90°]; bank = 0 at ±90° pitch."""
    return to_euler(q, "YXZ", degrees=degrees, return_lock=return_lock)


# --------------------------------------------------------------------------- helpers
def from_two_vectors(a, b) -> np.ndarray:
    """The shortest rotation taking direction a to direction b (half-angle construction)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    w = 1 + np.einsum("...i,...i->...", a, b)
    v = np.cross(a, b)
    # opposite vectors: any perpendicular axis; pick one deterministically
    opposite = w < 1e-12
    if np.any(opposite):
        helper = np.where(np.abs(a[..., :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
        perp = np.cross(a, helper)
        v = np.where(opposite[..., None], perp / np.linalg.norm(perp, axis=-1, keepdims=True), v)
        w = np.where(opposite, 0.0, w)
    q = np.concatenate([w[..., None], v], axis=-1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def look_at(forward, up=(0.0, 1.0, 0.0), forward_axis=(0.0, 0.0, -1.0), up_axis=(0.0, 1.0, 0.0)) -> np.ndarray:
    """The rotation that points ``forward_axis`` along ``forward`` with ``up_axis`` towards ``up``.

    Defaults follow the camera convention of glTF and three.js (look down -z, y up).
    """
    f = np.asarray(forward, dtype=float)
    f = f / np.linalg.norm(f, axis=-1, keepdims=True)
    u = np.broadcast_to(np.asarray(up, dtype=float), f.shape)
    r = np.cross(f, u)
    rn = np.linalg.norm(r, axis=-1, keepdims=True)
    if np.any(rn < 1e-12):
        raise InputError("look_at: the up vector is parallel to the direction to look at")
    r = r / rn
    u2 = np.cross(r, f)
    world = np.stack([r, u2, -f], axis=-1)  # columns: where x, y, -z of the body go... in world
    fa = np.asarray(forward_axis, dtype=float)
    ua = np.asarray(up_axis, dtype=float)
    ra = np.cross(fa, ua)
    body = np.stack([ra, np.cross(ra, fa), -fa], axis=-1)
    return from_matrix(world @ np.swapaxes(body, -1, -2))

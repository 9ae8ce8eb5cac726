"""Unit-quaternion algebra, array-first.

Conventions
-----------
* A quaternion is stored as ``(w, x, y, z)`` in the last axis (scalar first, as the chapter
  writes q = [w, v]); :func:`to_xyzw` / :func:`from_xyzw` convert for scipy and glTF.
* ``mul(a, b)`` is the Hamilton product ab.  Rotations compose right to left: rotating by
  q1 first, then by q2, is ``mul(q2, q1)`` (the chapter's order).
* A unit quaternion rotates a vector by q v q⁻¹; q and -q are the same rotation.
* ``log`` returns the vector part θ/2 · axis (the half-angle convention of exp/log on S³),
  ``exp`` its inverse; ``power(q, u) = exp(u log q)``.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def as_quat(q, name: str = "quaternion") -> np.ndarray:
    """Validate an array of quaternions (..., 4): finite and non-zero."""
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (4,):
        raise InputError(f"a {name} needs 4 components (w, x, y, z), got shape {list(q.shape)}")
    if not np.all(np.isfinite(q)):
        raise InputError(f"a {name} must be finite (no NaN or inf)")
    if np.any(np.einsum("...i,...i->...", q, q) == 0):
        raise InputError(f"a zero {name} is not a rotation")
    return q


def to_xyzw(q) -> np.ndarray:
    """(w, x, y, z) -> (x, y, z, w), the order of scipy and glTF."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def from_xyzw(q) -> np.ndarray:
    """(x, y, z, w) -> (w, x, y, z)."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[..., 3:], q[..., :3]], axis=-1)


def mul_components(a, b) -> tuple:
    """Hamilton product on (w, x, y, z) tuples of arrays or numbers: the kernels' form."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def mul(a, b) -> np.ndarray:
    """Hamilton product ab (i² = j² = k² = ijk = -1), broadcasting."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.stack(mul_components(np.moveaxis(a, -1, 0), np.moveaxis(b, -1, 0)), axis=-1)


def conjugate(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def dot(a, b) -> np.ndarray:
    return np.einsum("...i,...i->...", np.asarray(a, float), np.asarray(b, float))


def norm(q) -> np.ndarray:
    return np.sqrt(dot(q, q))


def normalize(q) -> np.ndarray:
    q = as_quat(q)
    return q / norm(q)[..., None]


def inverse(q) -> np.ndarray:
    """q⁻¹ = q* / |q|²."""
    q = as_quat(q)
    return conjugate(q) / dot(q, q)[..., None]


def add(a, b) -> np.ndarray:
    return np.asarray(a, float) + np.asarray(b, float)


def scale(q, s) -> np.ndarray:
    return np.asarray(q, float) * np.asarray(s, float)[..., None]


def exp(v) -> np.ndarray:
    """exp of a pure quaternion (0, v): (cos|v|, sin|v| v/|v|), stable near 0."""
    v = np.asarray(v, dtype=float)
    a = np.linalg.norm(v, axis=-1)
    small = a < 1e-4
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(small, 1 - a * a / 6 + a**4 / 120, np.sin(a) / np.where(small, 1, a))
    return np.concatenate([np.cos(a)[..., None], k[..., None] * v], axis=-1)


def log(q) -> np.ndarray:
    """Vector part of log q for a unit quaternion: θ/2 · axis, |result| in [0, π]."""
    q = np.asarray(q, dtype=float)
    w = q[..., 0]
    s = np.linalg.norm(q[..., 1:], axis=-1)
    a = np.arctan2(s, w)
    near_one = (s < 1e-8) & (w > 0)  # a/s -> 1/w: the Taylor limit, no 0/0
    v = q[..., 1:]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):  # unselected branches
        unit = v / np.where(s > 0, s, 1)[..., None]  # a ratio of small numbers: never overflows
        out = np.where(near_one[..., None], v / np.where(w > 0, w, 1)[..., None], a[..., None] * unit)
    # q = -1 exactly: a half-turn of the 4-sphere with no axis; take x deterministically
    minus_one = (s == 0) & (w < 0)
    if np.any(minus_one):
        out = np.where(minus_one[..., None], np.array([np.pi, 0.0, 0.0]), out)
    return out


def power(q, u) -> np.ndarray:
    """q^u = exp(u log q) for unit q."""
    return exp(np.asarray(u, float)[..., None] * log(q))


def rotate(q, v) -> np.ndarray:
    """Rotate vectors v (..., 3) by unit quaternions q: the vector part of q v q⁻¹."""
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    w, u = q[..., :1], q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def canonicalize(q) -> np.ndarray:
    """Flip each quaternion of a sequence (axis 0) into the hemisphere of its predecessor."""
    q = np.array(q, dtype=float)
    if q.shape[0] < 2:
        return q
    d = dot(q[1:], q[:-1])
    # a flip propagates: the sign of key i is the product of all sign changes up to i
    signs = np.concatenate([np.ones((1,) + d.shape[1:]), np.cumprod(np.where(d < 0, -1.0, 1.0), axis=0)])
    return q * signs[..., None]


def angle_between(a, b) -> np.ndarray:
    """The rotation angle (radians, in [0, π]) taking a to b."""
    a, b = normalize(a), normalize(b)
    b = np.where((dot(a, b) < 0)[..., None], -b, b)
    # 2·atan2(|a-b|, |a+b|) stays accurate where arccos(a·b) loses half the digits
    return 4 * np.arctan2(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


def mean(q, weights=None) -> np.ndarray:
    """Weighted average rotation (Markley et al. 2007): the top eigenvector of Σ w q qᵀ."""
    q = normalize(q)
    w = np.ones(q.shape[0]) if weights is None else np.asarray(weights, dtype=float)
    m = np.einsum("n,ni,nj->ij", w, q, q)
    vals, vecs = np.linalg.eigh(m)
    out = vecs[:, -1]
    return out if out[0] >= 0 else -out

"""Orientation along a path: 2-D heading, Frenet frames, and rotation-minimizing frames.

Body axes: x along the tangent, y along the frame's normal/up vector, z = x × y.  Frames are
returned as quaternions (w, x, y, z) that feed the orientation tracks; 2-D headings in degrees.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..rotation import convert
from ..rotation import quaternion as qt


def heading(path, u, offset_angle: float = 0.0) -> np.ndarray:
    """2-D heading atan2(dy, dx) of the tangent, in degrees, plus ``offset_angle`` (the chapter's peach)."""
    d = path.tangent(u)
    return np.degrees(np.arctan2(d[..., 1], d[..., 0])) + offset_angle


def signed_curvature(path, u, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """κ = (p' × p'')·up / |p'|³ in 3-D; (x'y'' - y'x'')/|p'|³ in 2-D."""
    d1, d2 = path.tangent(u), path.second(u)
    sp = np.linalg.norm(d1, axis=-1)
    if path.dim == 2:
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
    else:
        cross = np.cross(d1, d2) @ np.asarray(up, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sp > 0, cross / np.where(sp > 0, sp, 1) ** 3, 0.0)


def _unit(v):
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 0, n, 1)


def frame_quaternion(t, r):
    """Quaternion of the frame with columns (t, r, t × r)."""
    return convert.from_matrix(np.stack([t, r, np.cross(t, r)], axis=-1))


def frenet(path, u) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit tangent, principal normal and binormal (3-D).  Where the curvature vanishes the
    normal is undefined; there the frame of the nearest defined sample is used."""
    if path.dim != 3:
        raise InputError("Frenet frames need a 3-D path")
    d1, d2 = path.tangent(u), path.second(u)
    t = _unit(d1)
    b = np.cross(d1, d2)
    bn = np.linalg.norm(b, axis=-1)
    ok = bn > 1e-12 * np.maximum(1, np.linalg.norm(d1, axis=-1) ** 2)
    if not ok.any():
        raise InputError("the path is straight: its Frenet frame is undefined (use 'rmf' with an up vector)")
    idx = np.arange(len(ok))
    good = np.flatnonzero(ok)
    nearest = good[np.clip(np.searchsorted(good, idx), 0, len(good) - 1)]
    b = _unit(np.where(ok[:, None], b, b[nearest]))
    n = np.cross(b, t)
    return t, _unit(n), b


def rmf(path, u, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Rotation-minimizing frames by double reflection (Wang, Jüttler, Zheng and Liu 2008).

    ``u`` must be sorted along the path (samples of one pass); the first frame's normal is
    ``up`` made perpendicular to the first tangent.  Each step's two reflections make one
    rotation (the quaternion n2 n1); the frames are the running product of those rotations,
    formed by a parallel prefix scan (no loop over samples).  Returns quaternions (N, 4).
    """
    u = np.asarray(u, dtype=float)
    if path.dim != 3:
        raise InputError("rotation-minimizing frames need a 3-D path")
    x = path.point(u)
    t = _unit(path.tangent(u))
    up = np.asarray(up, dtype=float)
    r0 = up - (up @ t[0]) * t[0]
    if np.linalg.norm(r0) < 1e-9:
        raise InputError("the up vector is parallel to the path's first tangent")
    r0 = r0 / np.linalg.norm(r0)
    v1 = x[1:] - x[:-1]
    c1 = np.einsum("ij,ij->i", v1, v1)
    n1 = _unit(v1)
    t_l = t[:-1] - 2 * np.einsum("ij,ij->i", n1, t[:-1])[:, None] * n1
    v2 = t[1:] - t_l
    n2 = _unit(v2)
    pure = lambda v: np.concatenate([np.zeros((len(v), 1)), v], axis=1)  # noqa: E731
    step = qt.mul(pure(n2), pure(n1))  # reflection in n1, then in n2: the rotation n2 n1
    # a repeated point (v1 = 0) or no turn left after the first reflection (v2 = 0): carry the frame
    degenerate = (c1 == 0) | (np.einsum("ij,ij->i", v2, v2) == 0)
    step = np.where(degenerate[:, None], qt.IDENTITY, step)
    prefix = _prefix_product(step)
    r = np.concatenate([r0[None], qt.rotate(prefix, np.broadcast_to(r0, (len(prefix), 3)))])
    r = _unit(r - np.einsum("ij,ij->i", r, t)[:, None] * t)
    return qt.canonicalize(frame_quaternion(t, r))


def along_tangent(path, u, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Body x along the tangent, body y as near ``up`` as it can be (a camera's look-along frame).

    Unlike the RMF this keeps the world's up, so it turns (and may flip) where the path runs
    along ``up``; there the frame of the nearest sample that defines it is used.
    """
    if path.dim != 3:
        raise InputError("a 3-D frame needs a 3-D path")
    t = _unit(path.tangent(u))
    up = np.asarray(up, dtype=float)
    r = up - (t @ up)[:, None] * t
    size = np.linalg.norm(r, axis=1)
    ok = size > 1e-9
    if not ok.any():
        raise InputError("the path runs along the up vector everywhere: choose another 'up'")
    good = np.flatnonzero(ok)
    nearest = good[np.clip(np.searchsorted(good, np.arange(len(ok))), 0, len(good) - 1)]
    r = np.where(ok[:, None], r, r[nearest])
    r = _unit(r - np.einsum("ij,ij->i", r, t)[:, None] * t)
    return qt.canonicalize(frame_quaternion(t, r))


def _prefix_product(q: np.ndarray) -> np.ndarray:
    """Running products P_k = q_k q_{k-1} ... q_0 by Hillis–Steele doubling."""
    p = q.copy()
    step = 1
    while step < len(p):
        p[step:] = qt.mul(p[step:], p[:-step])
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        step *= 2
    return p


def bank(quats: np.ndarray, curvature: np.ndarray, gain: float, max_degrees: float = 45.0) -> np.ndarray:
    """Roll each frame about its tangent (body x) by gain · curvature radians, limited to ±max."""
    angle = np.clip(gain * curvature, -np.radians(max_degrees), np.radians(max_degrees))
    roll = convert.from_axis_angle(np.array([1.0, 0.0, 0.0]), angle)
    return qt.mul(quats, roll)

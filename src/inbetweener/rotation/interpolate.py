"""Quaternion interpolation: slerp, nlerp, squad, Bézier and Catmull-Rom by de Casteljau,
the cumulative cubic B-spline, the exponential map, and — for teaching — naive Euler and
matrix interpolation.  All take arrays and broadcast.
"""

from __future__ import annotations

import numpy as np

from ..curves.banded import solve_banded
from ..errors import InputError
from . import quaternion as qt

_NLERP_BELOW = 1e-6  # half-angle (rad) under which slerp falls back to normalized lerp


def _shorter(q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """q1 or -q1, whichever is nearer q0 (the chapter's test); a tie (dot = 0) keeps q1."""
    return np.where((np.einsum("...i,...i->...", q0, q1).real < 0)[..., None], -q1, q1)


def _norm(x):
    """|x| as sqrt(x·x): the same for real input, and analytic, so complex-step derivatives work."""
    return np.sqrt(np.einsum("...i,...i->...", x, x))


def _arc(q0, q1):
    """The angle θ between unit quaternions, 2·atan2(|q0 - q1|, |q0 + q1|)."""
    if np.iscomplexobj(q0) or np.iscomplexobj(q1):
        return 2 * np.arctan(_norm(q0 - q1) / _norm(q0 + q1))
    return 2 * np.arctan2(np.linalg.norm(q0 - q1, axis=-1), np.linalg.norm(q0 + q1, axis=-1))


def slerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Spherical linear interpolation sin((1-t)θ)/sin θ · q0 + sin(tθ)/sin θ · q1.

    θ is computed as 2·atan2(|q0 - q1|, |q0 + q1|), accurate for all angles; below 1e-6 rad
    the normalized lerp is used, and t = 0 and t = 1 return q0 and q1 exactly.  Rotations
    exactly 180° apart (q0·q1 = 0) have two equally short arcs: q1 is kept as given.
    Complex input (a complex-step derivative) is carried through analytically.
    """
    complex_step = any(np.iscomplexobj(a) for a in (q0, q1, t))
    if complex_step:
        q0, q1, t = (np.asarray(a, dtype=complex) for a in (q0, q1, t))
    else:
        q0, q1, t = qt.normalize(q0), qt.normalize(q1), np.asarray(t, dtype=float)
    if shortest:
        q1 = _shorter(q0, q1)
    t = t[..., None]
    theta = _arc(q0, q1)[..., None]
    small = theta.real < _NLERP_BELOW
    s = np.sin(theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.where(small, 1 - t, np.sin((1 - t) * theta) / np.where(small, 1, s))
        b = np.where(small, t, np.sin(t * theta) / np.where(small, 1, s))
    out = a * q0 + b * q1
    out = out / _norm(out)[..., None]
    out = np.where(t == 0, q0, out)
    return np.where(t == 1, q1, out)


def nlerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Normalized linear interpolation: cheap, right path, uneven angular speed."""
    q0 = qt.normalize(q0)
    q1 = qt.normalize(q1)
    if shortest:
        q1 = _shorter(q0, q1)
    t = np.asarray(t, dtype=float)[..., None]
    out = (1 - t) * q0 + t * q1
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def squad_controls(q: np.ndarray) -> np.ndarray:
    """Shoemake's inner quadrangle points s_i = q_i exp(-(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i-1}))/4).

    The ends use themselves as neighbours (s_0 = q_0, s_{n-1} = q_{n-1}).
    """
    q = qt.canonicalize(qt.normalize(q))
    prev = np.concatenate([q[:1], q[:-1]])
    nxt = np.concatenate([q[1:], q[-1:]])
    inv = qt.conjugate(q)
    return qt.mul(q, qt.exp(-(qt.log(qt.mul(inv, nxt)) + qt.log(qt.mul(inv, prev))) / 4))


def squad(q0, q1, s0, s1, u) -> np.ndarray:
    """squad = slerp(slerp(q0, q1, u), slerp(s0, s1, u), 2u(1-u)), without hemisphere flips."""
    u = np.asarray(u)
    return slerp(slerp(q0, q1, u, shortest=False), slerp(s0, s1, u, shortest=False), 2 * u * (1 - u), shortest=False)


def bezier(ctrl, u) -> np.ndarray:
    """Quaternion Bézier curve by de Casteljau on slerps; ctrl (k+1, ..., 4), u broadcast."""
    ctrl = np.asarray(ctrl)
    pts = list(ctrl) if np.iscomplexobj(ctrl) else [qt.normalize(c) for c in np.asarray(ctrl, dtype=float)]
    u = np.asarray(u)
    while len(pts) > 1:
        pts = [slerp(a, b, u, shortest=False) for a, b in zip(pts[:-1], pts[1:])]
    return pts[0]


def catmull_rom(q_prev, q0, q1, q_next, u) -> np.ndarray:
    """Uniform Catmull-Rom on the sphere: Barry and Goldman's pyramid, every lerp a slerp."""
    u = np.asarray(u)
    a1 = slerp(q_prev, q0, u + 1, shortest=False)
    a2 = slerp(q0, q1, u, shortest=False)
    a3 = slerp(q1, q_next, u - 1, shortest=False)
    b1 = slerp(a1, a2, (u + 1) / 2, shortest=False)
    b2 = slerp(a2, a3, u / 2, shortest=False)
    return slerp(b1, b2, u, shortest=False)


def kochanek_bartels_controls(q: np.ndarray, tension, continuity, bias) -> tuple[np.ndarray, np.ndarray]:
    """Inner Bézier control points of Kochanek–Bartels segments on S³ (per-key T, C, B).

    The TCB tangents are formed in the tangent space of each key from g0 = log(q_{i-1}⁻¹ q_i)
    and g1 = log(q_i⁻¹ q_{i+1}); segment i is the quaternion Bézier q_i, q_i exp(TS_i/3),
    q_{i+1} exp(-TD_{i+1}/3), q_{i+1}.  With T = C = B = 0 the tangent is (g0 + g1)/2.
    """
    ext = reflect_ends(q)
    n = len(q)
    T, C, B = (np.broadcast_to(np.asarray(a, float), (n,))[:, None] for a in (tension, continuity, bias))
    g0 = log_between(ext[:-2], ext[1:-1])
    g1 = log_between(ext[1:-1], ext[2:])
    outgoing = (1 - T) * (1 + C) * (1 + B) / 2 * g0 + (1 - T) * (1 - C) * (1 - B) / 2 * g1
    incoming = (1 - T) * (1 - C) * (1 + B) / 2 * g0 + (1 - T) * (1 + C) * (1 - B) / 2 * g1
    after = qt.mul(q, qt.exp(outgoing / 3))  # leaving key i
    before = qt.mul(q, qt.exp(-incoming / 3))  # arriving at key i
    return after, before


def log_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """log(a⁻¹ b): the half-angle rotation vector from a to b, in a's frame."""
    return qt.log(qt.mul(qt.conjugate(a), b))


def reflect_ends(q: np.ndarray) -> np.ndarray:
    """Phantom keys q_{-1} = q_0 (q_1⁻¹ q_0) and q_n = q_{n-1} (q_{n-2}⁻¹ q_{n-1})."""
    first = qt.mul(q[0], qt.mul(qt.conjugate(q[1]), q[0]))
    last = qt.mul(q[-1], qt.mul(qt.conjugate(q[-2]), q[-1]))
    return np.concatenate([first[None], q, last[None]])


# --------------------------------------------------------------------------- cumulative B-spline
def _cumulative_basis(u: np.ndarray):
    """Cumulative uniform cubic B-spline basis B̃1, B̃2, B̃3 (Kim, Kim and Shin 1995)."""
    u2, u3 = u * u, u * u * u
    return (5 + 3 * u - 3 * u2 + u3) / 6, (1 + 3 * u + 3 * u2 - 2 * u3) / 6, u3 / 6


def bspline_segment(c0, c1, c2, c3, u) -> np.ndarray:
    """q(u) = c0 · exp(B̃1 ω1) · exp(B̃2 ω2) · exp(B̃3 ω3), ω_j = log(c_{j-1}⁻¹ c_j): C2 on S³."""
    b1, b2, b3 = _cumulative_basis(np.asarray(u, dtype=float))
    w1 = qt.log(qt.mul(qt.conjugate(c0), c1))
    w2 = qt.log(qt.mul(qt.conjugate(c1), c2))
    w3 = qt.log(qt.mul(qt.conjugate(c2), c3))
    out = qt.mul(c0, qt.exp(b1[..., None] * w1))
    out = qt.mul(out, qt.exp(b2[..., None] * w2))
    return qt.mul(out, qt.exp(b3[..., None] * w3))


def bspline_control_points(keys: np.ndarray, iterations: int = 50, tol: float = 1e-14) -> np.ndarray:
    """Control quaternions whose cumulative B-spline passes through the keys.

    Newton's method on the residuals r_i = log(q(t_i)⁻¹ key_i): control point j moves by
    exp(δ_j) on the right, and since key i depends only on control points i-1, i, i+1 the
    Jacobian is block-tridiagonal; it is measured by finite differences (every third control
    point at once) and solved as a banded system.  Steps are halved while the residual grows.
    """
    keys = qt.canonicalize(qt.normalize(keys))
    n = len(keys)

    def residual(ctrl):
        return qt.log(qt.mul(qt.conjugate(evaluate_bspline_at_keys(ctrl)), keys)).ravel()

    c = keys.copy()
    r = residual(c)
    eps = 1e-7
    for _ in range(iterations):
        size = np.abs(r).max()
        if size < tol:
            break
        ab = np.zeros((11, 3 * n))  # the Jacobian in band storage: 5 diagonals each side
        for phase in range(3):
            for d in range(3):
                delta = np.zeros((n, 3))
                delta[phase::3, d] = eps
                dr = (residual(qt.mul(c, qt.exp(delta))) - r) / eps
                for j in range(phase, n, 3):  # the key rows control point j touches
                    rows = np.arange(3 * max(j - 1, 0), 3 * min(j + 2, n))
                    col = 3 * j + d
                    ab[5 + rows - col, col] = dr[rows]
        step = -solve_banded((5, 5), ab, r).reshape(n, 3)
        for _ in range(30):  # backtrack while the residual would grow
            trial = qt.canonicalize(qt.mul(c, qt.exp(step)))
            trial_r = residual(trial)
            if np.abs(trial_r).max() < size:
                break
            step = step / 2
        else:
            break
        c, r = trial, trial_r
    if np.abs(r).max() > 1e-9:
        raise InputError(
            f"the interpolating quaternion B-spline did not converge "
            f"(keys {np.degrees(4 * np.abs(r).max()):.3g}° off): "
            "neighbouring keys are too far apart; add keys or use 'squad'"
        )
    return c


def evaluate_bspline_at_keys(c: np.ndarray) -> np.ndarray:
    """The cumulative B-spline of control points c (reflected ends) at each key time."""
    q = reflect_ends(c)
    n = len(c)
    # key i is the start (u = 0) of segment i, which uses q[i], q[i+1], q[i+2], q[i+3]
    idx = np.arange(n)
    last = idx == n - 1
    i = np.where(last, n - 2, idx)
    u = np.where(last, 1.0, 0.0)
    return bspline_segment(q[i], q[i + 1], q[i + 2], q[i + 3], u)


# --------------------------------------------------------------------------- naive, for teaching
def euler_lerp(e0, e1, t) -> np.ndarray:
    """Per-angle linear interpolation of Euler angles (what the chapter warns about)."""
    t = np.asarray(t, dtype=float)[..., None]
    return (1 - t) * np.asarray(e0, float) + t * np.asarray(e1, float)


def matrix_lerp(m0, m1, t, orthonormalize: bool = False) -> np.ndarray:
    """Per-element matrix interpolation; optionally projected back onto rotations (polar/SVD)."""
    t = np.asarray(t, dtype=float)[..., None, None]
    m = (1 - t) * np.asarray(m0, float) + t * np.asarray(m1, float)
    if orthonormalize:
        u, _, vt = np.linalg.svd(m)
        d = np.sign(np.linalg.det(u @ vt))
        u[..., :, -1] *= d[..., None]
        m = u @ vt
    return m

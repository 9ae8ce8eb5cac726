"""Local cubic interpolants defined by their tangents at the keys.

Each function takes key times ``t`` (n,) and values ``p`` (n, D) and returns power
coefficients (4, n-1, D) for the segments (see :mod:`.piecewise`).  The end keys get a
phantom neighbour by reflection, P[-1] = 2 P[0] - P[1], so the end tangent is the chord.
"""

from __future__ import annotations

import numpy as np

from .piecewise import hermite_coeffs


def linear(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """P(u) = (1-u) P0 + u P1 (the chapter's linear in-between formula)."""
    c = np.zeros((4, len(t) - 1, p.shape[1]))
    c[0] = p[:-1]
    c[1] = p[1:] - p[:-1]
    return c


def step(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Hold the key value until the next key."""
    c = np.zeros((4, len(t) - 1, p.shape[1]))
    c[0] = p[:-1]
    return c


def reflect_ends(p: np.ndarray) -> np.ndarray:
    """Keys with a phantom neighbour reflected at each end: P[-1] = 2 P[0] - P[1]."""
    return np.concatenate([2 * p[:1] - p[1:2], p, 2 * p[-1:] - p[-2:-1]])


def catmull_rom(t: np.ndarray, p: np.ndarray, alpha: float = 0.0) -> np.ndarray:
    """Catmull-Rom through the keys; knot spacing |P[i+1] - P[i]|^alpha (Barry–Goldman tangents).

    alpha = 0 is uniform (the chapter's matrix 0.5·[[0,2,0,0],[-1,0,1,0],[2,-5,4,-1],[-1,3,-3,1]]),
    0.5 centripetal, 1 chordal.  Each segment's knot interval maps linearly onto its time
    interval, so the curve is C1 in the knot parameter.
    """
    q = reflect_ends(p)
    chord = np.linalg.norm(np.diff(q, axis=0), axis=1)
    d = chord**alpha if alpha else np.ones_like(chord)
    # a zero-length chord (repeated key) would give a zero knot interval; give it unit length
    d = np.where(d > 0, d, 1.0)
    d0, d1 = d[:-1, None], d[1:, None]
    # dP/dtau at each key (Barry & Goldman 1988, derivative of the pyramidal form)
    m = (q[1:-1] - q[:-2]) / d0 - (q[2:] - q[:-2]) / (d0 + d1) + (q[2:] - q[1:-1]) / d1
    seg = d[1:-1, None]  # knot interval of segment i
    return hermite_coeffs(p[:-1], p[1:], m[:-1] * seg, m[1:] * seg)


def cardinal(t: np.ndarray, p: np.ndarray, tension=0.0) -> np.ndarray:
    """Cardinal spline: tangents (1 - tension) (P[i+1] - P[i-1]) / 2 in the uniform parameter.

    ``tension`` is one number or one per key.
    """
    q = reflect_ends(p)
    c = np.broadcast_to(np.asarray(tension, dtype=float), (len(t),))[:, None]
    m = (1.0 - c) * (q[2:] - q[:-2]) / 2.0
    return hermite_coeffs(p[:-1], p[1:], m[:-1], m[1:])


def kochanek_bartels(
    t: np.ndarray, p: np.ndarray, tension: np.ndarray, continuity: np.ndarray, bias: np.ndarray
) -> np.ndarray:
    """Kochanek–Bartels (TCB) spline, per-key tension, continuity and bias (Kochanek & Bartels 1984).

    Tangents are adjusted for uneven key spacing as in the paper, so with continuity 0 the
    curve is C1 in time.
    """
    q = reflect_ends(p)
    T, C, B = (np.broadcast_to(np.asarray(a, float), (len(t),))[:, None] for a in (tension, continuity, bias))
    before = q[1:-1] - q[:-2]  # P[i] - P[i-1]
    after = q[2:] - q[1:-1]  # P[i+1] - P[i]
    outgoing = (1 - T) * (1 + C) * (1 + B) / 2 * before + (1 - T) * (1 - C) * (1 - B) / 2 * after
    incoming = (1 - T) * (1 - C) * (1 + B) / 2 * before + (1 - T) * (1 + C) * (1 - B) / 2 * after
    h = np.diff(t)
    h_prev = np.concatenate([h[:1], h])  # spacing before key i (phantom: same as the first)
    h_next = np.concatenate([h, h[-1:]])
    out_scale = (2 * h_next / (h_prev + h_next))[:, None]
    in_scale = (2 * h_prev / (h_prev + h_next))[:, None]
    return hermite_coeffs(p[:-1], p[1:], (outgoing * out_scale)[:-1], (incoming * in_scale)[1:])


def hermite(t: np.ndarray, p: np.ndarray, out_tangent: np.ndarray, in_tangent: np.ndarray) -> np.ndarray:
    """Hermite segments from per-key time derivatives dv/dt (out of key i, into key i+1)."""
    h = np.diff(t)[:, None]
    return hermite_coeffs(p[:-1], p[1:], out_tangent[:-1] * h, in_tangent[1:] * h)


def monotone_slopes(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Shape-preserving slopes dv/dt (Fritsch–Carlson with Fritsch–Butland weights, as PCHIP)."""
    h = np.diff(t)[:, None]
    delta = np.diff(p, axis=0) / h
    n = len(t)
    m = np.zeros_like(p)
    if n == 2:
        m[:] = delta[0]
        return m
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    d0, d1 = delta[:-1], delta[1:]
    same = (np.sign(d0) * np.sign(d1)) > 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        harmonic = (w1 + w2) / (w1 / d0 + w2 / d1)
    m[1:-1] = np.where(same, harmonic, 0.0)
    m[0] = _pchip_end(h[0], h[1], delta[0], delta[1])
    m[-1] = _pchip_end(h[-1], h[-2], delta[-1], delta[-2])
    return m


def _pchip_end(h0, h1, d0, d1):
    """One-sided three-point end slope, limited to keep the end monotone."""
    d = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    d = np.where(np.sign(d) != np.sign(d0), 0.0, d)
    return np.where((np.sign(d0) != np.sign(d1)) & (np.abs(d) > np.abs(3 * d0)), 3 * d0, d)


def monotone(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Monotone cubic Hermite interpolation: never overshoots the keys."""
    m = monotone_slopes(t, p)
    return hermite(t, p, m, m)


def quadratic_bezier(t: np.ndarray, p: np.ndarray, control: np.ndarray) -> np.ndarray:
    """B(u) = (1-u)² P0 + 2u(1-u) P1 + u² P2 per segment, P1 = control of the starting key."""
    c = np.zeros((4, len(t) - 1, p.shape[1]))
    p0, p2, p1 = p[:-1], p[1:], control[:-1]
    c[0] = p0
    c[1] = 2 * (p1 - p0)
    c[2] = p0 - 2 * p1 + p2
    return c

"""One evaluation kernel for every piecewise-cubic interpolant.

Segment i spans key times ``[x[i], x[i+1]]`` and is a cubic in the local parameter
``u = (t - x[i]) / (x[i+1] - x[i])``:

    v(u) = c[0, i] + c[1, i] u + c[2, i] u² + c[3, i] u³

Step, linear, Hermite, Catmull-Rom, cardinal, Kochanek-Bartels, natural, clamped,
monotone, B-spline and quadratic Bézier segments all reduce to this form, so a track
built from them evaluates in one pass of one kernel: scipy's compiled ``PPoly``, with
two extra segments outside the keys that carry the constant or linear extrapolation.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PPoly

# Hermite basis in the power basis, rows u^0..u^3, columns (p0, p1, m0, m1):
# the transpose-reversed form of the chapter's matrix [[2,-2,1,1],[-3,3,-2,-1],[0,0,1,0],[1,0,0,0]].
HERMITE_POWER = np.array(
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [-3.0, 3.0, -2.0, -1.0],
        [2.0, -2.0, 1.0, 1.0],
    ]
)

# Uniform cubic B-spline basis in the power basis, rows u^0..u^3, columns (C[i-1], C[i], C[i+1], C[i+2]).
BSPLINE_POWER = np.array(
    [
        [1.0, 4.0, 1.0, 0.0],
        [-3.0, 0.0, 3.0, 0.0],
        [3.0, -6.0, 3.0, 0.0],
        [-1.0, 3.0, -3.0, 1.0],
    ]
) / 6.0


def hermite_coeffs(p0: np.ndarray, p1: np.ndarray, m0: np.ndarray, m1: np.ndarray) -> np.ndarray:
    """Power coefficients (4, n, D) of Hermite segments with end tangents m in local-u units."""
    basis = np.stack([p0, p1, m0, m1])  # (4, n, D)
    return np.einsum("kj,jnd->knd", HERMITE_POWER, basis)


def segment_coordinates(x: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segment index i and local parameter u in [0, 1] for times t, clamped to the key range.

    ``numpy.interp`` against the key indices returns ``i + u`` in one fast pass.
    """
    n = len(x) - 1
    s = np.interp(t, x, np.arange(n + 1, dtype=float))
    i = np.minimum(s.astype(np.intp), n - 1)
    return i, s - i


def horner(c: np.ndarray, i: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Evaluate power coefficients c (4, n, D) of segments i at local parameters u -> (N, D)."""
    uu = u[:, None]
    v = c[3].take(i, axis=0)
    v *= uu
    v += c[2].take(i, axis=0)
    v *= uu
    v += c[1].take(i, axis=0)
    v *= uu
    v += c[0].take(i, axis=0)
    return v


def horner_du(c: np.ndarray, i: np.ndarray, u: np.ndarray) -> np.ndarray:
    """dv/du of segments i at u -> (N, D)."""
    uu = u[:, None]
    v = 3.0 * c[3].take(i, axis=0)
    v *= uu
    v += 2.0 * c[2].take(i, axis=0)
    v *= uu
    v += c[1].take(i, axis=0)
    return v


def to_ppoly(x: np.ndarray, c: np.ndarray, before: tuple, after: tuple) -> PPoly:
    """A ``PPoly`` in time from u-coefficients c (4, n, D), with extrapolation segments.

    ``before``/``after`` are (value, slope) lines continued beyond the first/last key;
    a segment of unit length on each side holds them, and PPoly's own extrapolation
    extends those lines (exactly: they are polynomials of degree <= 1).
    """
    h = np.diff(x)
    scale = h[None, :, None] ** np.arange(4)[:, None, None]  # u = (t - x_i) / h_i
    ct = c / scale
    dim = c.shape[2]
    out = np.zeros((4, len(h) + 2, dim))
    out[:, 1:-1] = ct[::-1]  # PPoly wants the highest power first
    (v0, s0), (v1, s1) = before, after
    out[3, 0], out[2, 0] = v0 - s0, s0  # line through (x0, v0) with slope s0, from x0 - 1
    out[3, -1], out[2, -1] = v1, s1
    breaks = np.concatenate([[x[0] - 1.0], x, [x[-1] + 1.0]])
    nonzero = np.flatnonzero(np.any(out.reshape(4, -1) != 0, axis=1))
    out = out[nonzero[0] :] if nonzero.size else out[3:]  # step -> degree 0, linear -> 1: less work per sample
    if dim == 1:
        out = out[..., 0]
    return PPoly(np.ascontiguousarray(out), breaks, extrapolate=True)

"""One evaluation kernel for every piecewise-cubic interpolant.

Segment i spans key times ``[x[i], x[i+1]]`` and is a cubic in the local parameter
``u = (t - x[i]) / (x[i+1] - x[i])``:

    v(u) = c[0, i] + c[1, i] u + c[2, i] u² + c[3, i] u³

Step, linear, Hermite, Catmull-Rom, cardinal, Kochanek-Bartels, natural, clamped,
monotone, B-spline and quadratic Bézier segments all reduce to this form, so a track
built from them evaluates in one vectorized pass.
"""

from __future__ import annotations

import numpy as np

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

"""Banded linear systems (the global splines, Blender's auto-handle smoothing, interpolating
B-splines).

Small diagonally dominant tridiagonal systems — a spline through a few hundred keys — are solved
here by the Thomas algorithm (stable without pivoting for such matrices), so that loading a small
scene does not import scipy.linalg (~0.1 s); anything else goes to LAPACK through scipy.
"""

from __future__ import annotations

import numpy as np

THOMAS_UP_TO = 512  # unknowns


def solve_banded(bands: tuple[int, int], ab, rhs):
    """``scipy.linalg.solve_banded``: solve A x = rhs for A in diagonal-ordered form ``ab``."""
    ab = np.asarray(ab, dtype=float)
    rhs = np.asarray(rhs, dtype=float)
    if tuple(bands) == (1, 1) and ab.shape[1] <= THOMAS_UP_TO and _dominant(ab):
        return _thomas(ab, rhs)
    from scipy.linalg import solve_banded as solve

    return solve(bands, ab, rhs)


def _dominant(ab: np.ndarray) -> bool:
    left = np.concatenate([[0.0], np.abs(ab[2, :-1])])
    right = np.concatenate([np.abs(ab[0, 1:]), [0.0]])
    return bool(np.all(np.abs(ab[1]) > left + right))


def _thomas(ab: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Forward elimination and back substitution on the three diagonals (every column of rhs at once)."""
    sup, diag, sub = ab[0, 1:], ab[1].copy(), ab[2, :-1]
    d = rhs.astype(float, copy=True)
    n = len(diag)
    for i in range(1, n):
        w = sub[i - 1] / diag[i - 1]
        diag[i] -= w * sup[i - 1]
        d[i] -= w * d[i - 1]
    x = np.empty_like(d)
    x[-1] = d[-1] / diag[-1]
    for i in range(n - 2, -1, -1):
        x[i] = (d[i] - sup[i] * x[i + 1]) / diag[i]
    return x

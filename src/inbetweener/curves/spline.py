"""Global cubic splines: natural and clamped, C2 in time.

A change to one key moves the whole curve (global control), unlike the local schemes in
:mod:`.tangents`.  Construction solves one tridiagonal system with LAPACK's banded
solver; evaluation is the shared piecewise-cubic kernel.
"""

from __future__ import annotations

import numpy as np

from .banded import solve_banded
from .tangents import hermite


def cubic_slopes(t: np.ndarray, p: np.ndarray, end_slopes: tuple | None = None) -> np.ndarray:
    """Key slopes dv/dt of the C2 cubic spline through the keys.

    ``end_slopes=None`` gives the natural spline (zero second derivative at both ends);
    ``(s0, s1)`` the clamped spline with those first derivatives at the ends.

    Interior rows:  h[i] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i-1] m[i+1] = 3 (h[i] δ[i-1] + h[i-1] δ[i]).
    """
    n = len(t)
    h = np.diff(t)
    delta = np.diff(p, axis=0) / h[:, None]
    ab = np.zeros((3, n))  # banded storage: super, main, sub diagonals
    rhs = np.zeros_like(p)
    ab[1, 1:-1] = 2 * (h[:-1] + h[1:])
    ab[0, 2:] = h[:-1]  # coefficient of m[i+1] in row i
    ab[2, :-2] = h[1:]  # coefficient of m[i-1] in row i
    rhs[1:-1] = 3 * (h[1:, None] * delta[:-1] + h[:-1, None] * delta[1:])
    if end_slopes is None:
        ab[1, 0], ab[0, 1], rhs[0] = 2.0, 1.0, 3 * delta[0]
        ab[1, -1], ab[2, -2], rhs[-1] = 2.0, 1.0, 3 * delta[-1]
    else:
        s0, s1 = (np.broadcast_to(np.asarray(s, float), p.shape[1:]) for s in end_slopes)
        ab[1, 0], ab[0, 1], rhs[0] = 1.0, 0.0, s0
        ab[1, -1], ab[2, -2], rhs[-1] = 1.0, 0.0, s1
    return solve_banded((1, 1), ab, rhs)


def natural(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Natural cubic spline segments (power coefficients, see :mod:`.piecewise`)."""
    m = cubic_slopes(t, p)
    return hermite(t, p, m, m)


def clamped(t: np.ndarray, p: np.ndarray, start_slope, end_slope) -> np.ndarray:
    """Clamped cubic spline segments with the given end slopes dv/dt."""
    m = cubic_slopes(t, p, (start_slope, end_slope))
    return hermite(t, p, m, m)

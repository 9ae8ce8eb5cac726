"""Gauss–Legendre quadrature over many intervals at once (arc lengths, integrated velocities)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

ORDER = 10  # exact for polynomials of degree 19
_X, _W = np.polynomial.legendre.leggauss(ORDER)


def gauss_legendre(f: Callable[[np.ndarray], np.ndarray], a, b) -> np.ndarray:
    """∫_a^b f for arrays of intervals: ``f`` takes the nodes, shape ``a.shape + (ORDER,)``, and
    returns the integrand there (same shape); Σ_j w_j f(x_j) (b - a)/2."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    half = (b - a) / 2
    x = ((a + b) / 2)[..., None] + half[..., None] * _X
    return (np.asarray(f(x), dtype=float) @ _W) * half

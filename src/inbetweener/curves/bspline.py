"""Uniform cubic B-splines over the keys, approximating or interpolating.

Segment i (key i to key i+1) is the uniform cubic B-spline segment of control points
C[i-1], C[i], C[i+1], C[i+2] in the local parameter u.  Phantom control points are
reflected at the ends, C[-1] = 2 C[0] - C[1], which makes the curve start and end at the
first and last control point with zero second derivative.
"""

from __future__ import annotations

import numpy as np

from .banded import solve_banded
from .piecewise import BSPLINE_POWER
from .tangents import reflect_ends


def _segments(ctrl: np.ndarray) -> np.ndarray:
    q = reflect_ends(ctrl)
    window = np.stack([q[:-3], q[1:-2], q[2:-1], q[3:]])  # (4, n-1, D)
    return np.einsum("kj,jnd->knd", BSPLINE_POWER, window)


def approximating(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The keys are the control points: the curve passes near them (through the end keys)."""
    return _segments(p)


def control_points(p: np.ndarray) -> np.ndarray:
    """Control points C with (C[i-1] + 4 C[i] + C[i+1]) / 6 = P[i], reflected phantoms.

    With reflection the end rows reduce to C[0] = P[0] and C[n-1] = P[n-1]; on evenly
    spaced keys the result equals the natural cubic spline.
    """
    n = len(p)
    ab = np.zeros((3, n))
    ab[1] = 4.0
    ab[0, 1:] = 1.0
    ab[2, :-1] = 1.0
    ab[1, 0] = ab[1, -1] = 6.0
    ab[0, 1] = 0.0
    ab[2, -2] = 0.0
    return solve_banded((1, 1), ab, 6.0 * p)


def interpolating(t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Control points solved so the curve passes through every key."""
    return _segments(control_points(p))

"""One evaluation kernel for every piecewise-cubic interpolant.

Segment i spans key times ``[x[i], x[i+1]]`` and is a cubic in the local parameter
``u = (t - x[i]) / (x[i+1] - x[i])``:

    v(u) = c[0, i] + c[1, i] u + c[2, i] u² + c[3, i] u³

Step, linear, Hermite, Catmull-Rom, cardinal, Kochanek-Bartels, natural, clamped,
monotone, B-spline and quadratic Bézier segments all reduce to this form, so a track
built from them evaluates in one pass of one kernel, :class:`Piecewise` (scipy's compiled
``PPoly`` layout), with two extra segments outside the keys that carry the constant or linear
extrapolation.
"""

from __future__ import annotations

import numpy as np

# from this many samples on, scipy's compiled PPoly kernel evaluates (importing scipy.interpolate
# costs ~0.3 s once; below it, numpy's searchsorted + Horner is as fast and a small bake starts at once)
COMPILED_FROM = 20_000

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
BSPLINE_POWER = (
    np.array(
        [
            [1.0, 4.0, 1.0, 0.0],
            [-3.0, 0.0, 3.0, 0.0],
            [3.0, -6.0, 3.0, 0.0],
            [-1.0, 3.0, -3.0, 1.0],
        ]
    )
    / 6.0
)


def bernstein_to_power(ctrl: np.ndarray) -> np.ndarray:
    """Bézier control points (k+1, ...), degree k <= 3 -> cubic power coefficients (4, ...) in u."""
    ctrl = np.asarray(ctrl, dtype=float)
    k, zero = len(ctrl) - 1, np.zeros_like(ctrl[0])
    if k == 1:
        p0, p1 = ctrl
        return np.stack([p0, p1 - p0, zero, zero])
    if k == 2:
        p0, p1, p2 = ctrl
        return np.stack([p0, 2 * (p1 - p0), p0 - 2 * p1 + p2, zero])
    p0, p1, p2, p3 = ctrl
    return np.stack([p0, 3 * (p1 - p0), 3 * (p0 - 2 * p1 + p2), p3 - p0 + 3 * (p1 - p2)])


def power_to_bernstein(c: np.ndarray) -> np.ndarray:
    """Cubic power coefficients (4, ...) -> the four Bézier control points (4, ...)."""
    c0, c1, c2, c3 = np.asarray(c, dtype=float)
    return np.stack([c0, c0 + c1 / 3, c0 + 2 * c1 / 3 + c2 / 3, c0 + c1 + c2 + c3])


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


class Piecewise:
    """A piecewise polynomial in scipy's ``PPoly`` layout: ``c`` (k, m, ...) highest power first,
    ``x`` (m + 1,) breakpoints; piece i holds sum_j c[j, i] (t - x[i])^(k-1-j), and the end pieces
    continue beyond the breakpoints (``PPoly(..., extrapolate=True)``).

    ``p(t, nu=0)``: values (``t.shape + c.shape[2:]``) or the nu-th derivative.  Large arrays are
    evaluated by scipy's compiled kernel, small ones by numpy (the same numbers to rounding).
    """

    def __init__(self, c: np.ndarray, x: np.ndarray):
        self.c = np.ascontiguousarray(c, dtype=float)
        self.x = np.ascontiguousarray(x, dtype=float)
        self._compiled = None
        self._derivatives: dict[int, np.ndarray] = {0: self.c}

    def __getstate__(self):
        return {"c": self.c, "x": self.x}

    def __setstate__(self, state):
        self.__init__(state["c"], state["x"])

    def _coefficients(self, nu: int) -> np.ndarray:
        if nu not in self._derivatives:
            c = self.c
            k = c.shape[0]
            powers = np.arange(k - 1, -1, -1, dtype=float)  # the power of each row
            for _ in range(nu):
                c = (c * powers[: len(c), None].reshape((-1,) + (1,) * (c.ndim - 1)))[:-1] if len(c) > 1 else c * 0
                powers = powers[1:] if len(powers) > 1 else powers
            self._derivatives[nu] = c if len(c) else np.zeros((1,) + self.c.shape[1:])
        return self._derivatives[nu]

    def __call__(self, t, nu: int = 0) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        if t.size >= COMPILED_FROM:
            if self._compiled is None:
                from scipy.interpolate import PPoly

                self._compiled = PPoly(self.c, self.x, extrapolate=True)
            return self._compiled(t, nu)
        shape = t.shape
        t = t.reshape(-1)
        c = self._coefficients(nu)
        i = np.clip(np.searchsorted(self.x, t, side="right") - 1, 0, len(self.x) - 2)
        dt = (t - self.x[i]).reshape((-1,) + (1,) * (c.ndim - 2))
        v = c[0].take(i, axis=0)
        for row in c[1:]:
            v = v * dt + row.take(i, axis=0)
        return v.reshape(shape + c.shape[2:])


def to_ppoly(x: np.ndarray, c: np.ndarray, before: tuple, after: tuple) -> Piecewise:
    """A piecewise polynomial in time from u-coefficients c (4, n, D), with extrapolation segments.

    ``before``/``after`` are (value, slope) lines continued beyond the first/last key;
    a segment of unit length on each side holds them, and the end pieces' own continuation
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
    return Piecewise(out, breaks)

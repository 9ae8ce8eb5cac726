"""Arc length s = A(u) and its inverse u = A⁻¹(s).

* ``ArcLength`` (the default): adaptive Gauss–Legendre quadrature of the speed |p'(u)| per
  segment (Guenter and Parent 1990) to a relative tolerance, then a table of (s, u) nodes
  whose inverse is a monotone cubic Hermite spline with the exact slopes du/ds = 1/|p'(u)|;
  intervals are split until the inverse is within ``tol`` of the length everywhere checked.
  ``u_of_s(s, exact=True)`` refines it by Newton steps on A(u) - s, kept inside the table
  interval (a bisection bracket), so u never leaves its segment.
* ``ArcLengthTable``: the chapter's forward-difference table (Watt and Watt) — chord lengths
  at equal parameter steps, inverted by linear interpolation; cheap and approximate.
"""

from __future__ import annotations

import numpy as np

from ..curves.piecewise import Piecewise
from ..curves.quadrature import ORDER, gauss_legendre
from ..errors import InputError



class ArcLength:
    """Exact arc-length parameterization of a :class:`~inbetweener.path.Path`."""

    def __init__(self, path, tol: float = 1e-11, max_rounds: int = 40):
        self.path = path
        n = path.n_segments
        # intervals as (segment, v0, v1)
        seg = np.arange(n)
        v0 = np.zeros(n)
        v1 = np.ones(n)
        done_seg, done_v0, done_v1, done_len = [], [], [], []
        scale = None
        for rnd in range(max_rounds):
            whole = self._gl(seg, v0, v1)
            mid = (v0 + v1) / 2
            halves = self._gl(seg, v0, mid) + self._gl(seg, mid, v1)
            if scale is None:  # the whole path's length sets the tolerance, once
                scale = max(float(np.sum(halves)), 1e-300)
            # the error budget is shared by parameter width; rounding (~1e-15 of a piece) always passes
            ok = np.abs(whole - halves) <= np.maximum(1e-3 * tol * scale * (v1 - v0), 1e-14 * np.abs(halves))
            if rnd == max_rounds - 1:
                ok[:] = True
            for lst, val in ((done_seg, seg[ok]), (done_v0, v0[ok]), (done_v1, v1[ok]), (done_len, halves[ok])):
                lst.append(val)
            if ok.all():
                break
            seg, v0, v1 = (np.concatenate([a[~ok], a[~ok]]) for a in (seg, v0, v1))
            m = len(seg) // 2
            mids = (v0 + v1) / 2
            v1[:m] = mids[:m]
            v0[m:] = mids[m:]
        seg, v0, v1, lengths = (np.concatenate(x) for x in (done_seg, done_v0, done_v1, done_len))
        order = np.lexsort((v0, seg))
        seg, v0, v1, lengths = seg[order], v0[order], v1[order], lengths[order]
        self.length = float(lengths.sum())
        if self.length <= 0:
            raise InputError("the path has zero length")
        # distances along the quadrature intervals answer s(u) now; the inverse table u(s), which
        # costs most, is built when a distance is first turned into a parameter
        self._set_intervals(seg, v0, v1, lengths)
        self._pending = (tol,)
        self._table = None

    def _set_intervals(self, seg, v0, v1, lengths) -> None:
        self.seg, self.v0, self.v1, self.lengths = seg, v0, v1, lengths
        self.s0 = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
        self.u0 = seg + v0

    def prepare(self) -> "ArcLength":
        """Build the inverse table now (before the path is handed to render workers by pickle)."""
        _ = self._inverse
        return self

    @property
    def _inverse(self):
        if self._table is None:
            self._refine_inverse(self.seg, self.v0, self.v1, self.lengths, *self._pending)
        return self._table

    # ------------------------------------------------------------------ quadrature
    def _gl(self, seg, a, b) -> np.ndarray:
        """Σ_j w_j |p'(v_j)| (b - a)/2 over 10 Gauss–Legendre nodes, for many intervals at once."""
        if len(seg) == 0:
            return np.zeros(0)
        nodes = np.repeat(seg, ORDER)
        return gauss_legendre(lambda v: self._speed(nodes, v.ravel()).reshape(v.shape), a, b)

    def _speed(self, seg, v) -> np.ndarray:
        return np.linalg.norm(self.path.evaluate_segment(seg, v, 1), axis=-1)

    # ------------------------------------------------------------------ the inverse table
    def _refine_inverse(self, seg, v0, v1, lengths, tol):
        length = self.length
        for rnd in range(60):
            keep = lengths > 0  # zero-length pieces carry no distance: skipped, never divided by
            seg, v0, v1, lengths = seg[keep], v0[keep], v1[keep], lengths[keep]
            s0 = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
            sp0, sp1 = self._speed(seg, v0), self._speed(seg, v1)
            du = v1 - v0
            secant = du / lengths
            with np.errstate(divide="ignore"):
                m0 = np.minimum(np.where(sp0 > 0, 1 / sp0, np.inf), 3 * secant)
                m1 = np.minimum(np.where(sp1 > 0, 1 / sp1, np.inf), 3 * secant)
            h = lengths
            c = np.stack([(m0 + m1 - 2 * secant) / h**2, (3 * secant - 2 * m0 - m1) / h, m0, v0])
            # check each piece at a quarter, half and three quarters of its s-range (near a
            # point of zero speed the inverse is sqrt-like, and the middle alone can pass)
            bad = np.zeros(len(h), bool)
            for frac in (0.25, 0.5, 0.75):
                sm = frac * h
                v_at = ((c[0] * sm + c[1]) * sm + c[2]) * sm + c[3]
                exact = self._gl(seg, v0, np.clip(v_at, v0, v1))
                bad |= np.abs(exact - sm) > np.maximum(tol * length, 1e-14 * h)
            if not bad.any() or rnd == 59:
                break
            # split the bad pieces at their parameter midpoint, with exact lengths for both halves
            mid = (v0[bad] + v1[bad]) / 2
            left = self._gl(seg[bad], v0[bad], mid)
            right = self._gl(seg[bad], mid, v1[bad])
            seg = np.concatenate([seg[~bad], seg[bad], seg[bad]])
            nv0 = np.concatenate([v0[~bad], v0[bad], mid])
            nv1 = np.concatenate([v1[~bad], mid, v1[bad]])
            lengths = np.concatenate([lengths[~bad], left, right])
            order = np.lexsort((nv0, seg))
            seg, v0, v1, lengths = seg[order], nv0[order], nv1[order], lengths[order]
        self._set_intervals(seg, v0, v1, lengths)
        breaks = np.concatenate([s0, [length]])
        coeffs = c.copy()
        coeffs[3] = seg + v0  # the global parameter u = segment + v
        self._table = Piecewise(coeffs, breaks)

    # ------------------------------------------------------------------ queries
    def u_of_s(self, s, exact: bool = False) -> np.ndarray:
        """Curve parameter at distance s (clamped to [0, length])."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        u = self._inverse(s)
        if not exact:
            return u
        shape = u.shape
        s, u = s.reshape(-1), u.reshape(-1)
        k = np.clip(np.searchsorted(self.s0, s, side="right") - 1, 0, len(self.s0) - 1)
        seg, lo, hi = self.seg[k], self.v0[k], self.v1[k]
        v = np.clip(u - seg, lo, hi)
        for _ in range(50):  # Newton on A(v) - s, bracketed by [lo, hi]
            f = self.s0[k] + self._gl(seg, self.v0[k], v) - s
            lo = np.where(f < 0, v, lo)
            hi = np.where(f > 0, v, hi)
            sp = self._speed(seg, v)
            with np.errstate(divide="ignore", invalid="ignore"):
                nv = v - f / sp
            nv = np.where((nv > lo) & (nv < hi), nv, (lo + hi) / 2)
            if np.all(np.abs(nv - v) < 1e-15):
                v = nv
                break
            v = nv
        return (seg + v).reshape(shape)

    def s_of_u(self, u) -> np.ndarray:
        """Distance from the start to parameter u (exact quadrature from the nearest node)."""
        u = np.asarray(u, dtype=float)
        shape = u.shape
        u = np.clip(u.reshape(-1), 0.0, float(self.path.n_segments))
        k = np.clip(np.searchsorted(self.u0, u, side="right") - 1, 0, len(self.u0) - 1)
        seg = self.seg[k]
        v = np.clip(u - seg, self.v0[k], self.v1[k])
        return (self.s0[k] + self._gl(seg, self.v0[k], v)).reshape(shape)

    def du_ds(self, s) -> np.ndarray:
        """du/ds of the tabulated inverse (what ``u_of_s`` follows); exactly 1/|p'(u)| at the nodes."""
        return self._inverse(np.clip(np.asarray(s, dtype=float), 0.0, self.length), 1)


class ArcLengthTable:
    """The chapter's forward-difference table: chord lengths at n equal parameter steps per segment."""

    def __init__(self, path, samples_per_segment: int = 1000):
        self.path = path
        u = np.linspace(0.0, path.n_segments, path.n_segments * samples_per_segment + 1)
        i = np.minimum(np.floor(u).astype(np.intp), path.n_segments - 1)
        p = path.evaluate_segment(i, u - i, 0)
        chords = np.linalg.norm(np.diff(p, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(chords)])
        keep = np.concatenate([[True], np.diff(s) > 0])
        self.u, self.s = u[keep], s[keep]
        self.length = float(s[-1])

    def u_of_s(self, s, exact: bool = False) -> np.ndarray:
        return np.interp(np.clip(np.asarray(s, float), 0, self.length), self.s, self.u)

    def s_of_u(self, u) -> np.ndarray:
        return np.interp(np.asarray(u, float), self.u, self.s)

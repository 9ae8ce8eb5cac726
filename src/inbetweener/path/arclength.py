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
    """Exact arc-length parameterization of a :class:`~inbetweener.path.Curve`."""

    def __init__(self, path, tol: float = 1e-11, max_rounds: int = 40):
        self._measured(path, tol, *_quadrature(path, np.zeros(path.n_segments, np.intp), np.array([tol]), max_rounds))

    def _measured(self, path, tol: float, seg, v0, v1, lengths) -> None:
        """The path measured to ``tol``: its quadrature intervals and their lengths (alone, or by
        :func:`measure_all`)."""
        self.path, self._tol = path, tol
        self.length = float(lengths.sum())
        if self.length <= 0:
            raise InputError("the path has zero length")
        # distances along the quadrature intervals answer s(u) now; the inverse table u(s), which
        # costs most, is built when a distance is first turned into a parameter
        self._set_intervals(seg, v0, v1, lengths)
        self._table = None

    def _set_intervals(self, seg, v0, v1, lengths) -> None:
        self.seg, self.v0, self.v1, self.lengths = seg, v0, v1, lengths
        self.s0 = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
        self.u0 = seg + v0

    def _set_table(self, seg, v0, v1, lengths, c) -> None:
        self._set_intervals(seg, v0, v1, lengths)
        c[-1] = seg + v0  # the global parameter u = segment + v
        self._table = Piecewise(c, np.concatenate([self.s0, [self.length]]))

    def prepare(self) -> ArcLength:
        """Build the inverse table now (before the path is handed to render workers by pickle)."""
        _ = self._inverse
        return self

    @property
    def _inverse(self):
        if self._table is None:
            _tabulate([self])
        return self._table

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
            f = self.s0[k] + _gl(self.path, seg, self.v0[k], v) - s
            lo = np.where(f < 0, v, lo)
            hi = np.where(f > 0, v, hi)
            sp = _speed(self.path, seg, v)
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
        return (self.s0[k] + _gl(self.path, seg, self.v0[k], v)).reshape(shape)

    def du_ds(self, s) -> np.ndarray:
        """du/ds of the tabulated inverse (what ``u_of_s`` follows); exactly 1/|p'(u)| at the nodes."""
        return self._inverse(np.clip(np.asarray(s, dtype=float), 0.0, self.length), 1)


def measure_all(paths, where: list[str] | None = None) -> None:
    """Measure many paths (the quadrature of their arc length, not yet the inverse table) in one pass
    over all their segments, each to its own tolerance: what each would measure alone, without
    numpy's per-call cost once per path.  ``where``: each path's place, for errors."""
    todo = [p for p in paths if p._arclength is None]
    for group, joined, owner, first in _joined(todo):
        seg, v0, v1, lengths = _quadrature(joined, owner, np.array([p.arclength_tol for p in group]))
        cuts = np.searchsorted(seg, first)
        for k, path in enumerate(group):
            a, b = cuts[k], cuts[k + 1]
            measured = ArcLength.__new__(ArcLength)
            try:
                measured._measured(path, path.arclength_tol, seg[a:b] - first[k], v0[a:b], v1[a:b], lengths[a:b])
            except InputError as e:
                raise e if where is None else e.at(where[next(i for i, p in enumerate(paths) if p is path)]) from None
            path._arclength = measured


def prepare_all(paths, where: list[str] | None = None) -> None:
    """Build the arc-length tables of many paths, measured and tabulated in one pass over all their
    segments (see :func:`measure_all`): the falling leaves' 60 paths in ~55 ms instead of ~90 one by one."""
    measure_all(paths, where)
    _tabulate([p._arclength for p in paths if p._arclength._table is None])


def _tabulate(tables: list[ArcLength]) -> None:
    """Build the inverse tables of measured paths in one pass over all their segments, each to its own
    tolerance (one path alone: over its own segments)."""
    of = {id(t.path): t for t in tables}
    for group, joined, owner, first in _joined([t.path for t in tables]):
        mine = [of[id(p)] for p in group]
        seg = np.concatenate([t.seg + first[k] for k, t in enumerate(mine)])  # numbered in the joined path
        v0, v1, lengths = (np.concatenate([getattr(t, name) for t in mine]) for name in ("v0", "v1", "lengths"))
        budget = np.array([t._tol * t.length for t in mine])[owner]
        pieces = _inverse_pieces(joined, seg, v0, v1, lengths, budget)
        cuts = np.searchsorted(pieces[0], first)
        for k, table in enumerate(mine):
            a, b = cuts[k], cuts[k + 1]
            table._set_table(pieces[0][a:b] - first[k], *(x[..., a:b] for x in pieces[1:]))


def _joined(paths):
    """Per dimension: the paths, one path of all their segments, each segment's path (its index in
    the group) and where each path's segments start."""
    from .chain import SegmentChain

    for dim in sorted({p.dim for p in paths}):
        group = [p for p in paths if p.dim == dim]
        counts = [p.n_segments for p in group]
        joined = group[0] if len(group) == 1 else SegmentChain.joined(group)
        yield group, joined, np.repeat(np.arange(len(group)), counts), np.concatenate([[0], np.cumsum(counts)])


# ---------------------------------------------------------------------- kernels over many intervals
# ``owner[i]`` is the path that segment i belongs to: the same kernels build one path's table, or the
# tables of many paths joined into one (see :func:`prepare_all`), each to its own tolerance.


def _gl(path, seg, a, b) -> np.ndarray:
    """Σ_j w_j |p'(v_j)| (b - a)/2 over 10 Gauss–Legendre nodes, for many intervals at once."""
    if len(seg) == 0:
        return np.zeros(0)
    nodes = np.repeat(seg, ORDER)
    return gauss_legendre(lambda v: _speed(path, nodes, v.ravel()).reshape(v.shape), a, b)


def _speed(path, seg, v) -> np.ndarray:
    return np.linalg.norm(path.evaluate_segment(seg, v, 1), axis=-1)


def _by_segment(arrays):
    """The intervals (seg, v0, v1, ...) ordered along the path."""
    order = np.lexsort((arrays[1], arrays[0]))
    return [a[..., order] for a in arrays]


def _quadrature(path, owner, tol, max_rounds: int = 40):
    """Adaptive Gauss–Legendre quadrature of the speed: intervals halved until the whole and its
    halves agree to ``tol[owner]`` of their path's length (shared by parameter width); returns
    (seg, v0, v1, lengths)."""
    seg = np.arange(path.n_segments)
    v0, v1 = np.zeros(len(seg)), np.ones(len(seg))
    done = []
    budget = None
    for rnd in range(max_rounds):
        whole = _gl(path, seg, v0, v1)
        mid = (v0 + v1) / 2
        halves = _gl(path, seg, v0, mid) + _gl(path, seg, mid, v1)
        if budget is None:  # each path's whole length sets its tolerance, once
            budget = (tol * np.maximum(np.bincount(owner, halves), 1e-300))[owner]
        # rounding (~1e-15 of a piece) always passes
        ok = np.abs(whole - halves) <= np.maximum(1e-3 * budget[seg] * (v1 - v0), 1e-14 * np.abs(halves))
        if rnd == max_rounds - 1:
            ok[:] = True
        done.append((seg[ok], v0[ok], v1[ok], halves[ok]))
        if ok.all():
            break
        seg, v0, v1 = (np.concatenate([a[~ok], a[~ok]]) for a in (seg, v0, v1))
        m = len(seg) // 2
        mids = (v0 + v1) / 2
        v1[:m] = mids[:m]
        v0[m:] = mids[m:]
    return _by_segment([np.concatenate([d[j] for d in done]) for j in range(4)])


def _inverse_pieces(path, seg, v0, v1, lengths, tol_of_segment):
    """The inverse table's pieces (seg, v0, v1, lengths, coefficients), ordered along the path: each
    piece checked where it is new only, the bad ones split into equal parameter parts with exact
    lengths for each, until v(s) is within ``tol_of_segment`` (a distance) everywhere checked.  A
    quintic's error shrinks as h⁶, so a piece off by e splits at once into about (e / tol)^(1/6)
    parts rather than being halved again and again."""
    done = []
    for rnd in range(60):
        keep = lengths > 0  # zero-length pieces carry no distance: skipped, never divided by
        seg, v0, v1, lengths = seg[keep], v0[keep], v1[keep], lengths[keep]
        c = _pieces(path, seg, v0, v1, lengths)
        # check each piece at a quarter, half and three quarters of its s-range (near a point of
        # zero speed the inverse is sqrt-like, and the middle alone can pass), the three at once
        sm = np.array([[0.25], [0.5], [0.75]]) * lengths
        v_at = c[0]
        for row in c[1:]:  # Horner, highest power first
            v_at = v_at * sm + row
        exact = _gl(path, np.tile(seg, 3), np.tile(v0, 3), np.clip(v_at, v0, v1).ravel()).reshape(3, -1)
        # checked to 0.7 of the tolerance: between the checked points the error may be a little larger
        allowed = np.maximum(0.7 * tol_of_segment[seg], 1e-14 * lengths)
        error = np.abs(exact - sm).max(axis=0)
        bad = error > allowed
        if rnd == 59:
            bad[:] = False
        done.append((seg[~bad], v0[~bad], v1[~bad], lengths[~bad], c[:, ~bad]))
        if not bad.any():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            parts = np.clip(np.ceil(1.25 * (error[bad] / allowed[bad]) ** (1 / 6)), 2, 16).astype(np.intp)
        parts[~np.isfinite(error[bad])] = 2
        whose = np.repeat(np.flatnonzero(bad), parts)
        j = np.arange(len(whose)) - np.repeat(np.cumsum(parts) - parts, parts)  # 0 .. parts-1 within each piece
        m = np.repeat(parts, parts)
        a, w = v0[whose], v1[whose] - v0[whose]
        seg, v0, v1 = seg[whose], a + w * j / m, np.where(j + 1 == m, v1[whose], a + w * (j + 1) / m)
        lengths = _gl(path, seg, v0, v1)
    return _by_segment([np.concatenate([d[j] for d in done], axis=-1) for j in range(5)])


def _pieces(path, seg, v0, v1, h) -> np.ndarray:
    """Power coefficients (6, n), highest first, of v(s) on each piece, s from the piece's start:
    quintic Hermite with v, dv/ds = 1/|p'| and d²v/ds² = -(p'·p'')/|p'|⁴ at both ends (Hermite
    interpolation of the inverse function, exact to fifth order); where the speed vanishes at an
    end, a cubic with slopes limited to three secants, as Fritsch and Carlson keep it monotone."""
    d1a, d1b = path.evaluate_segment(seg, v0, 1), path.evaluate_segment(seg, v1, 1)
    d2a, d2b = path.evaluate_segment(seg, v0, 2), path.evaluate_segment(seg, v1, 2)
    sp0, sp1 = np.linalg.norm(d1a, axis=-1), np.linalg.norm(d1b, axis=-1)
    du = v1 - v0
    secant = du / h
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        m0, m1 = 1 / sp0, 1 / sp1
        a0 = -np.einsum("ij,ij->i", d1a, d2a) / sp0**4
        a1 = -np.einsum("ij,ij->i", d1b, d2b) / sp1**4
        d0 = du - m0 * h - a0 * h * h / 2
        dd1 = m1 - m0 - a0 * h
        dd2 = a1 - a0
        quintic = np.stack(
            [
                (12 * d0 - 6 * dd1 * h + dd2 * h * h) / (2 * h**5),
                (-30 * d0 + 14 * dd1 * h - 2 * dd2 * h * h) / (2 * h**4),
                (20 * d0 - 8 * dd1 * h + dd2 * h * h) / (2 * h**3),
                a0 / 2,
                m0,
                v0,
            ]
        )
        lm0 = np.minimum(np.where(sp0 > 0, m0, np.inf), 3 * secant)
        lm1 = np.minimum(np.where(sp1 > 0, m1, np.inf), 3 * secant)
        cubic = np.stack(
            [
                np.zeros_like(h),
                np.zeros_like(h),
                (lm0 + lm1 - 2 * secant) / h**2,
                (3 * secant - 2 * lm0 - lm1) / h,
                lm0,
                v0,
            ]
        )
    smooth = np.isfinite(quintic).all(axis=0) & (sp0 * secant > 1e-9) & (sp1 * secant > 1e-9)
    return np.where(smooth[None], quintic, cubic)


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

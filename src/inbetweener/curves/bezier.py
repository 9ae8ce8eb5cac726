"""Bézier curves: de Casteljau, the chapter's quadratic construction, and Blender F-curve segments.

Blender F-curve semantics (``BKE_nurb_handle_calc`` with auto-smoothing "None",
``BKE_fcurve_correct_bezpart`` and the cubic solve of ``fcurve_eval_keyframes``):

* every key has a left and a right handle, points in (time, value) space;
* ``auto`` handles lie on the line through the key parallel to
  (P[i+1]-P[i])/Δt[i] + (P[i]-P[i-1])/Δt[i-1], with time lengths Δt/2.5614 (neighbour
  spacing ratio limited to 5); ``auto-clamped`` handles are additionally kept flat at
  extrema and never pass the neighbours' values; the end keys of a curve with constant
  extrapolation get flat auto handles;
* ``vector`` handles point a third of the way to the neighbouring key;
* ``aligned`` handles keep their length and point opposite the other handle (if both are
  aligned the left one leads); ``free`` handles are used as given;
* a handle that reaches past the other key of its segment in time is shortened along its
  own direction to the segment's span, so x(u) is monotone and the curve a function of time.
"""

from __future__ import annotations

import numpy as np

from .piecewise import Piecewise, bernstein_to_power
from .smoothing import smooth_auto_handles

HANDLE_TYPES = ("free", "aligned", "vector", "auto", "auto-clamped")
AUTO_HANDLE_LENGTH = 2.5614  # Blender's auto-handle length divisor (arc of a circle by 4 Béziers)


def de_casteljau(ctrl: np.ndarray, u) -> np.ndarray:
    """Point of the Bézier curve with control points ``ctrl`` (k+1, D) at parameters u (N,) -> (N, D)."""
    ctrl = np.asarray(ctrl, dtype=float)
    u = np.asarray(u, dtype=float)[:, None, None]
    pts = np.broadcast_to(ctrl, (u.shape[0],) + ctrl.shape).copy()
    for _ in range(ctrl.shape[0] - 1):  # k rounds of repeated linear interpolation
        pts = (1 - u) * pts[:, :-1] + u * pts[:, 1:]
    return pts[:, 0]


def quadratic_control(p0, d0, p2, d2) -> np.ndarray:
    """The chapter's p1: the intersection of the line through p0 along d0 and through p2 along d2."""
    p0, d0, p2, d2 = (np.asarray(a, dtype=float) for a in (p0, d0, p2, d2))
    a = np.array([[d0[0], -d2[0]], [d0[1], -d2[1]]])
    if abs(np.linalg.det(a)) < 1e-12:
        raise ValueError("the end tangents are parallel: they have no intersection")
    s, _ = np.linalg.solve(a, p2 - p0)
    return p0 + s * d0


# --------------------------------------------------------------------------- Blender handles
def fcurve_handles(
    t: np.ndarray,
    p: np.ndarray,
    left_type: list[str],
    right_type: list[str],
    left: np.ndarray,
    right: np.ndarray,
    flat_ends: tuple[bool, bool],
    cyclic: bool = False,
    smoothing: str = "none",
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Absolute handle positions (left_x, left_y, right_x, right_y), each (n, D).

    ``left``/``right`` are (n, 2, D) offsets (dt, dv) of user-given handles (``free`` and
    ``aligned``; NaN elsewhere).  ``flat_ends`` (first, last): give an end key with two auto
    handles flat handles (Blender does this under constant extrapolation).  Each value
    component is its own F-curve, as in Blender.  ``smoothing`` is Blender's F-curve auto
    smoothing: ``none`` or ``continuous-acceleration`` (see :func:`smooth_auto_handles`).
    """
    n, dim = p.shape
    tt = np.broadcast_to(t[:, None], (n, dim)).astype(float)
    lx = tt + np.nan_to_num(left[:, 0])
    ly = p + np.nan_to_num(left[:, 1])
    rx = tt + np.nan_to_num(right[:, 0])
    ry = p + np.nan_to_num(right[:, 1])
    if n < 2:
        return lx, ly, rx, ry
    lt = np.array(left_type)[:, None]
    rt = np.array(right_type)[:, None]
    # neighbours; the ends are mirrored (or wrapped around with an offset for cyclic curves)
    prev_x = np.concatenate([[2 * t[0] - t[1]], t[:-1]])[:, None] * np.ones(dim)
    prev_y = np.concatenate([2 * p[:1] - p[1:2], p[:-1]])
    next_x = np.concatenate([t[1:], [2 * t[-1] - t[-2]]])[:, None] * np.ones(dim)
    next_y = np.concatenate([p[1:], 2 * p[-1:] - p[-2:-1]])
    has_both = np.ones((n, 1), bool)
    if cyclic and n > 2:
        period, offset = t[-1] - t[0], p[-1] - p[0]
        prev_x[0], prev_y[0] = t[-2] - period, p[-2] - offset
        next_x[-1], next_y[-1] = t[1] + period, p[1] + offset
    else:
        has_both[0] = has_both[-1] = False

    ax, ay = tt - prev_x, p - prev_y  # dvec_a
    bx, by = next_x - tt, next_y - p  # dvec_b
    len_a = np.where(ax == 0, 1.0, ax)
    len_b = np.where(bx == 0, 1.0, bx)
    tvx = bx / len_b + ax / len_a
    tvy = by / len_b + ay / len_a
    if smoothing == "none":
        length = tvx * AUTO_HANDLE_LENGTH
        la = np.minimum(len_a, 5 * len_b)
        lb = np.minimum(len_b, 5 * la)
    else:  # time lengths of a third of each interval: x(u) is then linear in time
        length = np.full_like(tvx, 6.0)
        la, lb = len_a, len_b
    ok = length != 0
    safe = np.where(ok, length, 1.0)

    l_auto = np.isin(lt, ("auto", "auto-clamped")) & ok
    r_auto = np.isin(rt, ("auto", "auto-clamped")) & ok
    lx = np.where(l_auto, tt - tvx * la / safe, lx)
    ly = np.where(l_auto, p - tvy * la / safe, ly)
    rx = np.where(r_auto, tt + tvx * lb / safe, rx)
    ry = np.where(r_auto, p + tvy * lb / safe, ry)

    # auto-clamped: flat at extrema, never beyond the neighbouring values
    d1, d2 = prev_y - p, next_y - p
    extremum = ((d1 <= 0) & (d2 <= 0)) | ((d1 >= 0) & (d2 >= 0))
    rising = d1 <= 0
    l_clamp = (lt == "auto-clamped") & l_auto & has_both
    r_clamp = (rt == "auto-clamped") & r_auto & has_both
    l_over = np.where(rising, prev_y > ly, prev_y < ly)
    r_over = np.where(rising, next_y < ry, next_y > ry)
    l_violate = l_clamp & ~extremum & l_over
    r_violate = r_clamp & ~extremum & r_over
    ly = np.where(l_clamp & extremum, p, np.where(l_violate, prev_y, ly))
    ry = np.where(r_clamp & extremum, p, np.where(r_violate, next_y, ry))
    # a handle clamped to a neighbour's value re-aligns the other one (the left one wins)
    h1x, h2x = lx - tt, tt - rx
    with np.errstate(divide="ignore", invalid="ignore"):
        new_ry = p + (p - ly) / h1x * h2x
        new_ly = p + (p - ry) / h2x * h1x
    ry = np.where(l_violate, new_ry, ry)
    ly = np.where(~l_violate & r_violate, new_ly, ly)

    l_vec, r_vec = lt == "vector", rt == "vector"
    lx, ly = np.where(l_vec, tt - ax / 3, lx), np.where(l_vec, p - ay / 3, ly)
    rx, ry = np.where(r_vec, tt + bx / 3, rx), np.where(r_vec, p + by / 3, ry)

    both_auto = np.isin(lt, ("auto", "auto-clamped")) & np.isin(rt, ("auto", "auto-clamped"))
    locked = both_auto & ((lt == "auto-clamped") | (rt == "auto-clamped")) & has_both & extremum
    if cyclic and n > 2:
        # where auto-clamping acted on an end key of a cycle, both ends go flat (symmetric)
        acted = (l_clamp | r_clamp) & extremum
        ends = acted[0] | acted[-1]
        for k in (0, n - 1):
            ly[k] = np.where(ends, p[k], ly[k])
            ry[k] = np.where(ends, p[k], ry[k])
            locked[k] |= ends
    if not cyclic:
        for k, flat in zip((0, n - 1), flat_ends):
            if flat and both_auto[k, 0]:
                ly[k] = ry[k] = p[k]
                locked[k] = True

    # aligned handles: keep their own length, point away from the other handle
    both_set = ~(np.isin(lt, ("free",)) | np.isin(rt, ("free",)))
    l_len = np.hypot(lx - tt, ly - p)
    r_len = np.hypot(rx - tt, ry - p)
    la_, lb_ = np.where(l_len == 0, 1.0, l_len), np.where(r_len == 0, 1.0, r_len)
    r_align = both_set & (rt == "aligned") & (la_ > 1e-6)
    rx = np.where(r_align, tt + lb_ / la_ * (tt - lx), rx)
    ry = np.where(r_align, p + lb_ / la_ * (p - ly), ry)
    l_align = both_set & (lt == "aligned") & (lb_ > 1e-6)
    lx = np.where(l_align, tt + la_ / lb_ * (tt - rx), lx)
    ly = np.where(l_align, p + la_ / lb_ * (p - ry), ly)
    lx, rx = np.minimum(lx, tt), np.maximum(rx, tt)  # a handle may not cross its key in time
    if smoothing != "none":  # a second pass, over whole runs of auto keys
        clamped = np.broadcast_to((lt == "auto-clamped") | (rt == "auto-clamped"), (n, dim))
        free = np.broadcast_to(both_auto & ~locked, (n, dim))
        if cyclic and n > 2 and free[0].all() and free[-1].all():
            return _smooth_cyclic(t, p, lx, ly, rx, ry, free, locked, clamped, lt, rt)
        lx, ly, rx, ry = smooth_auto_handles(t, p, lx, ly, rx, ry, free, locked, clamped, lt, rt)
    return lx, ly, rx, ry


def _smooth_cyclic(t, p, lx, ly, rx, ry, free, locked, clamped, lt, rt, reach: int = 40):
    """Smoothing of a cyclic curve: unroll the cycle far enough each way, solve, keep the middle.

    The spline's response to a distant key decays by 2 - sqrt(3) ~ 0.27 per key, so with
    ``reach`` keys on each side the middle copy is the periodic solution to rounding.
    """
    n = len(t)
    period, offset = t[-1] - t[0], p[-1] - p[0]
    laps = -(-reach // (n - 1))
    idx = np.concatenate([np.arange(n - 1)] * (2 * laps + 1) + [[0]])
    lap = np.concatenate([np.full(n - 1, k) for k in range(-laps, laps + 1)] + [[laps + 1]])
    shift_t, shift_v = lap * period, lap[:, None] * offset
    out = smooth_auto_handles(
        t[idx] + shift_t, p[idx] + shift_v,
        lx[idx] + shift_t[:, None], ly[idx] + shift_v, rx[idx] + shift_t[:, None], ry[idx] + shift_v,
        free[idx], locked[idx], clamped[idx], lt[idx], rt[idx],
    )  # fmt: skip
    mid = slice(laps * (n - 1), laps * (n - 1) + n)  # lap 0: its last key is key n-1 itself
    return tuple(a[mid] for a in out)


def correct_segments(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scale back, along its own direction, any handle reaching past the other key in time.

    With both handles within the segment's time span, x(u) is monotone (its Bernstein
    derivative stays non-negative), so the segment is a function of time.  x, y: (4, n, D).
    """
    x, y = x.copy(), y.copy()
    span = x[3] - x[0]
    for end, handle in ((0, 1), (3, 2)):
        dx, dy = x[end] - x[handle], y[end] - y[handle]
        over = np.abs(dx) > span
        fac = np.where(over, span / np.where(over, np.abs(dx), 1.0), 1.0)
        x[handle] = np.where(over, x[end] - fac * dx, x[handle])
        y[handle] = np.where(over, y[end] - fac * dy, y[handle])
    return x, y


class BezierSegments:
    """Cubic Bézier segments y(x) of one value component, evaluated by solving x(u) = t.

    The inverse u(x) is tabulated at 32 sub-steps per segment as a monotone cubic Hermite
    spline (slopes 1/x'(u), limited as Fritsch and Carlson do), which gives a first guess
    good to ~1e-9; one Newton step on the true cubic then solves to machine precision.
    Where the guess is poor (x'(u) near 0, at a zero-length handle) a bracketed
    Newton–bisection finishes, on those samples only.
    """

    SUBSTEPS = 32

    def __init__(self, x: np.ndarray, y: np.ndarray):
        """x, y: (4, nseg) Bernstein control coordinates, x monotone per segment."""
        self.px = bernstein_to_power(x)
        self.py = bernstein_to_power(y)
        nseg = x.shape[1]
        k = self.SUBSTEPS
        u = np.arange(k + 1) / k
        a3, a2, a1, a0 = (self.px[j][:, None] for j in (3, 2, 1, 0))
        xs = ((a3 * u + a2) * u + a1) * u + a0  # (nseg, k+1): both ends of every segment
        dxs = (3 * a3 * u + 2 * a2) * u + a1
        ss = np.arange(nseg)[:, None] + u
        # one cubic Hermite piece per sub-interval, slopes taken inside the segment (x'(u)
        # jumps at the keys), limited to 3 secants so each piece stays monotone
        h = np.diff(xs, axis=1)
        secant = (1.0 / k) / np.where(h > 0, h, np.inf)
        with np.errstate(divide="ignore"):
            inv = np.where(dxs > 0, 1.0 / dxs, np.inf)
        m0 = np.minimum(inv[:, :-1], 3 * secant)
        m1 = np.minimum(inv[:, 1:], 3 * secant)
        hh = np.where(h > 0, h, 1.0)
        c = np.stack([(m0 + m1 - 2 * secant) / hh**2, (3 * secant - 2 * m0 - m1) / hh, m0, ss[:, :-1]])
        breaks = np.concatenate([xs[:, :-1].ravel(), xs[-1, -1:]])
        c = c.reshape(4, -1)
        keep = np.concatenate([np.diff(breaks) > 0, [True]])[:-1]  # drop empty sub-intervals
        bk = np.concatenate([breaks[:-1][keep], breaks[-1:]])
        self._guess = Piecewise(c[:, keep], bk)
        self.table_x = bk
        self.table_s = np.concatenate([ss[:, :-1].ravel()[keep], [float(nseg)]])
        self.nseg = nseg

    def direct(self, tol: float, rounds: int = 14) -> DirectBezier:
        """y as a piecewise polynomial in x itself, within ``tol`` of the curve: quintic Hermite pieces
        between points of the curve (y, dy/dx and d²y/dx² there, from the cubics x(u) and y(u)), each
        checked at a quarter, the middle and three quarters of its parameter range against the curve's
        own points and split in u until it passes.  Pieces that never pass (x'(u) -> 0 at a zero-length
        handle, where y ~ sqrt) keep the exact solve."""
        k = 4
        seg = np.repeat(np.arange(self.nseg), k)
        u0 = np.tile(np.arange(k) / k, self.nseg)
        u1 = u0 + 1.0 / k
        done: list[tuple] = []
        for rnd in range(rounds + 1):
            (x0, y0, m0, a0), (x1, y1, m1, a1) = self._jet(seg, u0), self._jet(seg, u1)
            h = x1 - x0
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                d0 = y1 - y0 - m0 * h - a0 * h * h / 2  # what the quadratic from the left end misses at the right
                d1 = m1 - m0 - a0 * h
                d2 = a1 - a0
                c3 = (20 * d0 - 8 * d1 * h + d2 * h * h) / (2 * h**3)
                c4 = (-30 * d0 + 14 * d1 * h - 2 * d2 * h * h) / (2 * h**4)
                c5 = (12 * d0 - 6 * d1 * h + d2 * h * h) / (2 * h**5)
                coeffs = np.stack([c5, c4, c3, a0 / 2, m0, y0])
            err = np.zeros_like(h)
            for f in (0.25, 0.5, 0.75):
                uc = u0 + f * (u1 - u0)
                tau = self._x(seg, uc)[0] - x0
                with np.errstate(invalid="ignore", over="ignore"):
                    approx = ((((c5 * tau + c4) * tau + c3) * tau + a0 / 2) * tau + m0) * tau + y0
                    err = np.maximum(err, np.abs(approx - self.value(seg, uc)))
            good = np.isfinite(err) & (err <= tol) & (h > 0)
            empty = ~(h > 0)  # a piece of no width in x holds no time
            take = good | empty | (rnd == rounds)
            done.append((seg[take], u0[take], x0[take], coeffs[:, take], (~good & ~empty)[take], empty[take]))
            if take.all():
                break
            seg, a, b = seg[~take], u0[~take], u1[~take]
            mid = (a + b) / 2
            seg, u0, u1 = np.concatenate([seg, seg]), np.concatenate([a, mid]), np.concatenate([mid, b])
        seg, u0, x0, c, exact, empty = (np.concatenate([d[j] for d in done], axis=-1) for j in range(6))
        keep = ~empty
        seg, u0, x0, c, exact = seg[keep], u0[keep], x0[keep], c[:, keep], exact[keep]
        order = np.lexsort((u0, seg))
        x0, c, exact = x0[order], c[:, order], exact[order]
        end, _ = self._x(np.array([self.nseg - 1]), np.array([1.0]))
        return DirectBezier(self, Piecewise(np.nan_to_num(c, posinf=0.0, neginf=0.0), np.concatenate([x0, end])), exact)

    def _jet(self, i, u):
        """x, y, dy/dx and d²y/dx² at parameters u of segments i."""
        a3, a2, a1, a0 = (self.px[j].take(i) for j in (3, 2, 1, 0))
        b3, b2, b1, b0 = (self.py[j].take(i) for j in (3, 2, 1, 0))
        x = ((a3 * u + a2) * u + a1) * u + a0
        y = ((b3 * u + b2) * u + b1) * u + b0
        dx, dy = (3 * a3 * u + 2 * a2) * u + a1, (3 * b3 * u + 2 * b2) * u + b1
        ddx, ddy = 6 * a3 * u + 2 * a2, 6 * b3 * u + 2 * b2
        with np.errstate(divide="ignore", invalid="ignore"):
            return x, y, dy / dx, (ddy * dx - dy * ddx) / dx**3

    def _dy(self, i, u):
        b3, b2, b1 = (self.py[j].take(i) for j in (3, 2, 1))
        return (3 * b3 * u + 2 * b2) * u + b1

    def _x(self, i, u):
        a3, a2, a1, a0 = (self.px[j].take(i) for j in (3, 2, 1, 0))
        return ((a3 * u + a2) * u + a1) * u + a0, (3 * a3 * u + 2 * a2) * u + a1

    def solve(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and Bézier parameter u with x_i(u) = t (t inside the key range)."""
        s = self._guess(t)
        np.clip(s, 0.0, self.nseg, out=s)
        i = np.minimum(s.astype(np.intp), self.nseg - 1)
        u = s - i
        f, df = self._x(i, u)
        f -= t
        with np.errstate(divide="ignore", invalid="ignore"):
            step = f / df
        u -= step
        np.clip(u, 0.0, 1.0, out=u)
        # what this step leaves is ~ step² · x''/2x' in u: small but for a vanishing x' (a zero-length
        # handle), where it reached 5e-10 of the range; those, and NaN (df = 0), go to the bracketed solve
        a3, a2 = self.px[3].take(i), self.px[2].take(i)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            left = step * step * np.abs(3 * a3 * u + a2) / np.abs(df)
        bad = ~((np.abs(step) <= 1e-6) & (left <= 1e-15))
        if bad.any():
            idx = np.flatnonzero(bad)
            u[idx] = self._bracketed(t[idx], i[idx])
        return i, u

    def _bracketed(self, t: np.ndarray, i: np.ndarray) -> np.ndarray:
        """Newton kept inside a bisection bracket (the segment), run to convergence."""
        lo, hi = np.zeros_like(t), np.ones_like(t)
        k = np.searchsorted(self.table_x, t, side="right") - 1  # the table interval is a tighter bracket
        k = np.clip(k, 0, len(self.table_x) - 2)
        same = np.floor(self.table_s[k]).astype(np.intp) == i
        lo = np.where(same, self.table_s[k] - i, lo)
        nxt = self.table_s[k + 1] - i
        hi = np.where(same & (nxt <= 1), nxt, hi)
        u = 0.5 * (lo + hi)
        for _ in range(100):
            f, df = self._x(i, u)
            f -= t
            lo = np.where(f < 0, u, lo)
            hi = np.where(f > 0, u, hi)
            with np.errstate(divide="ignore", invalid="ignore"):
                nu = u - f / df
            nu = np.where((nu > lo) & (nu < hi), nu, 0.5 * (lo + hi))
            if np.all((f == 0) | (np.abs(nu - u) <= 1e-15) | (hi - lo <= 1e-15)):
                return np.where(f == 0, u, nu)
            u = np.where(f == 0, u, nu)
        return u

    def value(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        b3, b2, b1, b0 = (self.py[j].take(i) for j in (3, 2, 1, 0))
        return ((b3 * u + b2) * u + b1) * u + b0

    def slope(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        """dy/dx at the solved parameters."""
        a3, a2, a1 = (self.px[j].take(i) for j in (3, 2, 1))
        b3, b2, b1 = (self.py[j].take(i) for j in (3, 2, 1))
        with np.errstate(divide="ignore", invalid="ignore"):
            return ((3 * b3 * u + 2 * b2) * u + b1) / ((3 * a3 * u + 2 * a2) * u + a1)


class DirectBezier:
    """y(t) of F-curve segments as one piecewise cubic in t (see :meth:`BezierSegments.direct`): one
    evaluation by the common kernel, the exact solve only on the few pieces that need it."""

    def __init__(self, segments: BezierSegments, table: Piecewise, exact: np.ndarray):
        self.segments, self.table, self.exact = segments, table, exact
        self._any_exact = bool(exact.any())

    def __call__(self, t: np.ndarray) -> np.ndarray:
        v = self.table(t)
        if self._any_exact:
            piece = np.clip(np.searchsorted(self.table.x, t, side="right") - 1, 0, len(self.exact) - 1)
            m = self.exact[piece]
            if m.any():
                i, u = self.segments.solve(t[m])
                v[m] = self.segments.value(i, u)
        return v

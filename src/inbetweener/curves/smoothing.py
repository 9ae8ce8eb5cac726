"""Blender's "continuous acceleration" auto smoothing of F-curve handles.

With auto handles a third of each interval long, x(u) is linear in time and every segment
between such keys is a cubic in time; the key slopes m that make the curve C2 solve the
cubic-spline system

    h[i] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i-1] m[i+1] = 3 (h[i] δ[i-1] + h[i-1] δ[i]).

The curve splits into runs of free auto keys between fixed keys (other handle types,
locked flat ends and auto-clamped extrema).  A run's end is held at the fixed key's facing
handle slope, or — for a curve end or a vector handle — has zero acceleration:
2 m[0] + m[1] = 3 δ[0].  Auto-clamped keys keep their slope between 0 and 3δ on both sides
(their handles never pass a neighbour's value); violators are locked at the bound and the
run solved again, and a locked slope whose own equation pulls it back inside is released.
"""

from __future__ import annotations

import numpy as np

from .banded import solve_banded


def smooth_auto_handles(t, p, lx, ly, rx, ry, free, locked, clamped, left_type, right_type):
    """New handle positions (lx, ly, rx, ry) after smoothing; inputs are (n, D) arrays.

    ``free`` marks keys whose two auto handles are solved for; ``locked`` keys whose auto
    handles were fixed (flat ends, auto-clamped extrema); ``clamped`` keys with an
    auto-clamped handle; ``left_type``/``right_type`` (n, 1) the handle type names.
    A run's end key is solved too where its facing handle is a vector, or an unlocked auto
    handle at an end of the curve.
    """
    n, dim = p.shape
    h = np.diff(t)
    lx, ly, rx, ry = lx.copy(), ly.copy(), rx.copy(), ry.copy()
    for d in range(dim):
        y = p[:, d]
        delta = np.diff(y) / h
        for s, e in _runs(free[:, d]):
            solve_first = _solvable_end(right_type[s, 0], s == 0, locked[s, 0]) or bool(free[s, d])
            solve_last = _solvable_end(left_type[e, 0], e == n - 1, locked[e, 0]) or bool(free[e, d])
            if e - s == 1 and solve_first == solve_last:
                continue  # two keys and nothing to solve between them
            first = None if solve_first else _fixed_handle(rx[s, d] - t[s], ry[s, d] - y[s], h[s])
            last = None if solve_last else _fixed_handle(t[e] - lx[e, d], y[e] - ly[e, d], h[e - 1])
            lo, hi = _clamp_bounds(delta[s:e], clamped[s : e + 1, d])
            m = _solve_run(h[s:e], delta[s:e], first, last, lo, hi)
            for k, mk in zip(range(s, e + 1), m):
                if free[k, d] or (k == s and solve_first):
                    _output(k, d, "right", mk, t, y, lx, ly, rx, ry, left_type, right_type, n)
                if free[k, d] or (k == e and solve_last):
                    _output(k, d, "left", mk, t, y, lx, ly, rx, ry, left_type, right_type, n)
    return lx, ly, rx, ry


def _solvable_end(handle_type: str, curve_end: bool, locked: bool) -> bool:
    return handle_type == "vector" or (curve_end and handle_type in ("auto", "auto-clamped") and not locked)


def _fixed_handle(hx: float, hy: float, span: float) -> tuple[float, float]:
    """A fixed handle facing a run, as (equivalent slope 3·height/span, length correction).

    A handle that would overlap the neighbour's third-long auto handle is first scaled to
    fit.  Its time length hx enters the neighbour's C2 equation through adj = 1 - 3 hx/span:
    the end acceleration of the segment is 6 (hy - δ·span + g (2 + adj)) / span², g the
    neighbour's handle height.
    """
    fac = span / (hx + span / 3.0)
    if fac < 1.0:
        hx, hy = hx * fac, hy * fac
    return 3.0 * hy / span, 1.0 - 3.0 * hx / span


def _output(k, d, side, m, t, y, lx, ly, rx, ry, left_type, right_type, n):
    """Write a solved slope into an auto or vector handle; fix up its partner handle."""
    this, other = (right_type, left_type) if side == "right" else (left_type, right_type)
    if this[k, 0] not in ("auto", "auto-clamped", "vector"):
        return
    if side == "right":
        ry[k, d] = y[k] + m * (rx[k, d] - t[k])
        hx, hy = rx[k, d] - t[k], ry[k, d] - y[k]
    else:
        ly[k, d] = y[k] - m * (t[k] - lx[k, d])
        hx, hy = lx[k, d] - t[k], ly[k, d] - y[k]
    ox, oy = (lx, ly) if side == "right" else (rx, ry)
    if other[k, 0] == "aligned":  # keeps its length, turns to stay opposite
        length = np.hypot(ox[k, d] - t[k], oy[k, d] - y[k])
        scale = length / np.hypot(hx, hy)
        ox[k, d], oy[k, d] = t[k] - hx * scale, y[k] - hy * scale
    elif k in (0, n - 1) and other[k, 0] in ("auto", "auto-clamped", "vector"):
        ox[k, d], oy[k, d] = t[k] - hx, y[k] - hy  # curve ends mirror the solved handle


def _runs(free: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) key ranges, inclusive: fixed key (or curve end) .. fixed key (or curve end)."""
    n = len(free)
    bounds = [0] + [k for k in range(1, n - 1) if not free[k]] + [n - 1]
    return [(a, b) for a, b in zip(bounds[:-1], bounds[1:]) if any(free[a : b + 1]) or b - a == 1]


def _clamp_bounds(delta: np.ndarray, clamped: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Slope bounds of auto-clamped keys of a run: between 0 and 3δ on each interval of it."""
    k = len(delta) + 1
    lo, hi = np.full(k, -np.inf), np.full(k, np.inf)
    for i in np.flatnonzero(clamped):
        for j in (i - 1, i):
            if 0 <= j < k - 1:
                a, b = sorted((0.0, 3 * delta[j]))
                lo[i], hi[i] = max(lo[i], a), min(hi[i], b)
    return lo, hi


def _solve_run(h, delta, first, last, lo, hi):
    """Slopes of one run; ``first``/``last`` are fixed ends (slope, adj) or None (zero acceleration).

    Bounded slopes are locked and released as Blender's solver does: violators are fixed at
    their bound (those pushed to a non-zero bound first) and the run solved again; a locked
    slope whose own equation would pull it back inside is released, at most twice.
    """
    k = len(h) + 1
    a, b, c, r = np.zeros(k), np.zeros(k), np.zeros(k), np.zeros(k)  # lower, diagonal, upper, rhs
    for i in range(1, k - 1):
        a[i], b[i], c[i] = h[i], 2 * (h[i - 1] + h[i]), h[i - 1]
        r[i] = 3 * (h[i] * delta[i - 1] + h[i - 1] * delta[i])
    if first is None:
        b[0], c[0], r[0] = 2.0, 1.0, 3 * delta[0]
    else:
        b[0], r[0] = 1.0, first[0]
    if last is None:
        a[-1], b[-1], r[-1] = 1.0, 2.0, 3 * delta[-1]
    else:
        b[-1], r[-1] = 1.0, last[0]
    # a fixed end handle of non-standard length changes its neighbour's own coefficient
    if first is not None and (k > 2 or last is None):
        b[1] += first[1] * (h[1] if k > 2 else 1.0)
    if last is not None and (k > 2 or first is None):
        b[k - 2] += last[1] * (h[k - 3] if k > 2 else 1.0)
    equations = (a.copy(), b.copy(), c.copy(), r.copy())
    bounded = np.isfinite(lo) | np.isfinite(hi)
    locked = np.zeros(k, bool)
    releases = np.zeros(k, int)
    m = np.zeros(k)
    for _ in range(4 * k + 4):
        m = _tridiagonal(a, b, c, r)
        over = bounded & ~locked & ((m < lo - 1e-12) | (m > hi + 1e-12))
        if over.any():
            goal = np.where(m > hi, hi, lo)
            pick = over & (goal != 0)  # lock those pushed to a non-zero bound first
            if not pick.any():
                pick = over
            for i in np.flatnonzero(pick):
                locked[i] = True
                a[i], b[i], c[i], r[i] = 0.0, 1.0, 0.0, goal[i]
            continue
        released = False
        a0, b0, c0, r0 = equations
        for i in np.flatnonzero(locked & (releases < 2)):
            state = b0[i] * m[i] + (a0[i] * m[i - 1] if i > 0 else 0.0) + (c0[i] * m[i + 1] if i < k - 1 else 0.0)
            want = np.sign(r0[i] - state)
            if (want > 0 and m[i] < hi[i]) or (want < 0 and m[i] > lo[i]):
                locked[i] = False
                releases[i] += 1
                a[i], b[i], c[i], r[i] = a0[i], b0[i], c0[i], r0[i]
                released = True
        if not released:
            break
    return m


def _tridiagonal(a, b, c, r):
    """Solve the system with sub-diagonal a, diagonal b, super-diagonal c."""
    k = len(b)
    if k == 1:
        return r / b
    ab = np.zeros((3, k))
    ab[0, 1:] = c[:-1]
    ab[1] = b
    ab[2, :-1] = a[1:]
    return solve_banded((1, 1), ab, r)

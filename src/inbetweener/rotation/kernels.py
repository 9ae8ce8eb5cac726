"""Evaluation kernels of the orientation track: per-segment constants precomputed, then
per-sample work on the four quaternion components as separate arrays (no stacking)."""

from __future__ import annotations

import numpy as np

from . import quaternion as qt

_SMALL = 1e-6


class SlerpSegments:
    """slerp between consecutive quaternions q[i], q[i+1] (already in one hemisphere)."""

    def __init__(self, q0: np.ndarray, q1: np.ndarray):
        self.q0 = [np.ascontiguousarray(q0[:, k]) for k in range(4)]
        self.q1 = [np.ascontiguousarray(q1[:, k]) for k in range(4)]
        theta = 2 * np.arctan2(np.linalg.norm(q0 - q1, axis=-1), np.linalg.norm(q0 + q1, axis=-1))
        self.small = theta < _SMALL
        self.theta = theta
        self.inv_sin = np.where(self.small, 1.0, 1.0 / np.where(self.small, 1.0, np.sin(theta)))

    def __call__(self, i: np.ndarray, u: np.ndarray):
        th = self.theta.take(i)
        k = self.inv_sin.take(i)
        a = np.sin((1 - u) * th) * k
        b = np.sin(u * th) * k
        if self.small.any():
            sm = self.small.take(i)
            a = np.where(sm, 1 - u, a)
            b = np.where(sm, u, b)
        out = [a * c0.take(i) + b * c1.take(i) for c0, c1 in zip(self.q0, self.q1)]
        if self.small.any():
            n = np.sqrt(sum(c * c for c in out))
            out = [c / n for c in out]
        return out


def slerp4(a, b, t):
    """slerp of component tuples with per-sample angle (for the outer slerp of squad)."""
    d = sum(x * y for x, y in zip(a, b))
    d = np.clip(d, -1.0, 1.0)
    th = np.arccos(d)
    s = np.sin(th)
    small = th < _SMALL
    with np.errstate(invalid="ignore", divide="ignore"):
        ka = np.where(small, 1 - t, np.sin((1 - t) * th) / np.where(small, 1, s))
        kb = np.where(small, t, np.sin(t * th) / np.where(small, 1, s))
    out = [ka * x + kb * y for x, y in zip(a, b)]
    n = np.sqrt(sum(c * c for c in out))
    return [c / n for c in out]


class BsplineSegments:
    """Cumulative cubic B-spline segments: c0 · exp(B̃1 ω1) · exp(B̃2 ω2) · exp(B̃3 ω3)."""

    def __init__(self, ext: np.ndarray):
        c0 = ext[:-3]
        self.c0 = [np.ascontiguousarray(c0[:, k]) for k in range(4)]
        self.axes, self.angles = [], []
        for j in range(3):  # ω_j = log(c_{j-1}⁻¹ c_j): a half-angle and a unit axis per segment
            w = qt.log(qt.mul(qt.conjugate(ext[j : len(ext) - 3 + j]), ext[j + 1 : len(ext) - 2 + j]))
            a = np.linalg.norm(w, axis=-1)
            axis = np.where((a > 0)[:, None], w / np.where(a > 0, a, 1)[:, None], 0.0)
            self.angles.append(a)
            self.axes.append([np.ascontiguousarray(axis[:, k]) for k in range(3)])

    def _factors(self, i, u):
        u2 = u * u
        u3 = u2 * u
        basis = ((5 + 3 * u - 3 * u2 + u3) / 6, (1 + 3 * u + 3 * u2 - 2 * u3) / 6, u3 / 6)
        factors = []
        for j in range(3):
            ang = basis[j] * self.angles[j].take(i)
            s = np.sin(ang)
            factors.append(
                (np.cos(ang), s * self.axes[j][0].take(i), s * self.axes[j][1].take(i), s * self.axes[j][2].take(i))
            )
        return factors

    def __call__(self, i: np.ndarray, u: np.ndarray):
        q = [c.take(i) for c in self.c0]
        for e in self._factors(i, u):
            q = qt.mul_components(q, e)
        return list(q)

    def omega(self, i: np.ndarray, u: np.ndarray) -> np.ndarray:
        """World angular velocity per unit u, differentiated exactly: each factor exp(B̃_j ω_j)
        turns at B̃_j' · 2ω_j about its own axis, seen through the factors after it."""
        e1, e2, e3 = (np.stack(f, axis=-1) for f in self._factors(i, u))
        d = ((3 - 6 * u + 3 * u * u) / 6, (3 + 6 * u - 6 * u * u) / 6, 3 * u * u / 6)
        w = [
            2 * d[j][:, None] * self.angles[j].take(i)[:, None] * np.stack([a.take(i) for a in self.axes[j]], -1)
            for j in range(3)
        ]
        body = w[2] + qt.rotate(qt.conjugate(e3), w[1]) + qt.rotate(qt.conjugate(qt.mul(e2, e3)), w[0])
        q = np.stack(self(i, u), axis=-1)
        return qt.rotate(q, body)

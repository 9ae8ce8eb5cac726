"""The segments of a path curve: cubic polynomials in the power basis, and elliptical arcs.

Segment i covers the curve parameter u in [i, i+1], with the local parameter v = u - i.  A cubic
is stored as power coefficients (4, dim); an :class:`Arc` as c + a cos θ + b sin θ, θ = θ0 + v Δθ,
so circles and ellipses are exact.  :class:`SegmentChain` evaluates any of them (and their first and
second derivatives) on arrays; :class:`~inbetweener.path.curve.Curve` adds arc length on top.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class Arc:
    """An elliptical arc segment: c + a cos θ + b sin θ for θ from theta0 to theta0 + sweep."""

    center: np.ndarray
    a: np.ndarray
    b: np.ndarray
    theta0: float
    sweep: float


class SegmentChain:
    """A 2-D or 3-D chain of segments: ``point(u)``, ``tangent(u)`` (dp/du), ``second(u)`` on arrays of u."""

    def __init__(self, segments: list, dim: int, breaks: list[int] | None = None):
        if not segments:
            raise InputError("a path needs at least one segment (two points)")
        self.dim = dim
        self.n_segments = len(segments)
        self.domain = (0.0, float(self.n_segments))
        self._poly = np.zeros((4, self.n_segments, dim))
        self._is_arc = np.zeros(self.n_segments, bool)
        self._arcs: dict[int, Arc] = {}
        for i, seg in enumerate(segments):
            if isinstance(seg, Arc):
                self._is_arc[i] = True
                self._arcs[i] = seg
            else:
                c = np.asarray(seg, dtype=float)
                if not np.all(np.isfinite(c)):
                    raise InputError(f"segment {i} has a NaN or infinite point")
                self._poly[:, i] = c
        self.subpath_starts = sorted(set(breaks or [0]))
        if self._is_arc.any():
            idx = np.flatnonzero(self._is_arc)
            self._arc_idx = idx
            self._arc_c = np.stack([self._arcs[i].center for i in idx])
            self._arc_a = np.stack([self._arcs[i].a for i in idx])
            self._arc_b = np.stack([self._arcs[i].b for i in idx])
            self._arc_t0 = np.array([self._arcs[i].theta0 for i in idx])
            self._arc_sw = np.array([self._arcs[i].sweep for i in idx])
            self._arc_slot = np.full(self.n_segments, -1)
            self._arc_slot[idx] = np.arange(len(idx))

    # ---------------------------------------------------------------- evaluation
    def _split(self, u) -> tuple[np.ndarray, np.ndarray, tuple]:
        u = np.asarray(u, dtype=float)
        shape = u.shape
        u = u.reshape(-1)
        i = np.clip(np.floor(u).astype(np.intp), 0, self.n_segments - 1)
        v = np.clip(u - i, 0.0, 1.0)
        return i, v, shape

    def _eval(self, u, nu: int) -> np.ndarray:
        i, v, shape = self._split(u)
        return self.evaluate_segment(i, v, nu).reshape(shape + (self.dim,))

    def evaluate_segment(self, i: np.ndarray, v: np.ndarray, nu: int = 0) -> np.ndarray:
        """Derivative ``nu`` (0, 1, 2) of segments i at local parameters v in [0, 1], (N, dim).

        Unlike ``point(u)`` this reaches the end (v = 1) of a segment, for one-sided values at joints.
        """
        c = self._poly
        vv = v[:, None]
        if nu == 0:
            out = ((c[3].take(i, 0) * vv + c[2].take(i, 0)) * vv + c[1].take(i, 0)) * vv + c[0].take(i, 0)
        elif nu == 1:
            out = (3 * c[3].take(i, 0) * vv + 2 * c[2].take(i, 0)) * vv + c[1].take(i, 0)
        else:
            out = 6 * c[3].take(i, 0) * vv + 2 * c[2].take(i, 0)
        if self._is_arc.any():
            m = self._is_arc[i]
            if m.any():
                k = self._arc_slot[i[m]]
                sw = self._arc_sw[k]
                th = self._arc_t0[k] + v[m] * sw
                cos, sin = np.cos(th)[:, None], np.sin(th)[:, None]
                a, b = self._arc_a[k], self._arc_b[k]
                if nu == 0:
                    out[m] = self._arc_c[k] + a * cos + b * sin
                elif nu == 1:
                    out[m] = sw[:, None] * (-a * sin + b * cos)
                else:
                    out[m] = -(sw**2)[:, None] * (a * cos + b * sin)
        return out

    def point(self, u) -> np.ndarray:
        """Positions p(u), (..., dim)."""
        return self._eval(u, 0)

    def tangent(self, u) -> np.ndarray:
        """First derivatives dp/du, (..., dim) (not normalized)."""
        return self._eval(u, 1)

    def second(self, u) -> np.ndarray:
        """Second derivatives d²p/du², (..., dim)."""
        return self._eval(u, 2)

    def speed(self, u) -> np.ndarray:
        """|dp/du|."""
        return np.linalg.norm(self.tangent(u), axis=-1)

    # ---------------------------------------------------------------- what the segments are
    @property
    def poly(self) -> np.ndarray:
        """The power coefficients (4, n_segments, dim) of every segment (zeros where it is an arc)."""
        return self._poly

    @property
    def is_arc(self) -> np.ndarray:
        """Which segments are arcs, (n_segments,) booleans."""
        return self._is_arc

    def segment(self, i: int):
        """Segment i as it was given: an :class:`Arc`, or its power coefficients (4, dim)."""
        return self._arcs[i] if self._is_arc[i] else self._poly[:, i]

    @classmethod
    def joined(cls, chains: list[SegmentChain]) -> SegmentChain:
        """One chain of the segments of ``chains`` (of one dimension) in turn, each a subpath."""
        segments, breaks = [], []
        for p in chains:
            breaks.append(len(segments))
            segments += [p.segment(i) for i in range(p.n_segments)]
        return SegmentChain(segments, chains[0].dim, breaks)

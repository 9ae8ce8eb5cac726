"""Path curves in 2-D and 3-D: a sequence of segments, each a cubic polynomial or an elliptical arc.

Conventions
-----------
* The curve parameter u runs over ``domain = (0, n_segments)``; segment i covers [i, i+1]
  with the local parameter v = u - i.
* Lines, quadratic and cubic Béziers, Catmull-Rom, Hermite and B-spline pieces are stored
  exactly as cubics in the power basis; arcs as c + A cos θ + B sin θ, θ = θ0 + v Δθ (A, B
  the scaled axes), so circles and ellipses are exact.
* A path may have several subpaths (SVG ``M`` inside a path): the segments follow one
  another and the position jumps between subpaths; the jump has no length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..curves import bspline as _bspline
from ..curves import tangents as _tangents
from ..curves.piecewise import bernstein_to_power, hermite_coeffs
from ..errors import InputError


@dataclass(frozen=True)
class Arc:
    """An elliptical arc segment: c + a cos θ + b sin θ for θ from theta0 to theta0 + sweep."""

    center: np.ndarray
    a: np.ndarray
    b: np.ndarray
    theta0: float
    sweep: float


class Path:
    """A 2-D or 3-D path: ``point(u)``, ``tangent(u)`` (dp/du), ``second(u)`` on arrays of u."""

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
        self._arclength = None
        self.arclength_tol = 1e-11  # relative to the length; see with_tolerance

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

    # ---------------------------------------------------------------- arc length
    @property
    def arclength(self):
        from .arclength import ArcLength

        if self._arclength is None:
            self._arclength = ArcLength(self, self.arclength_tol)
        return self._arclength

    def with_tolerance(self, tol: float) -> Path:
        """A copy of this path whose arc-length table is built to ``tol`` of the length (default 1e-11);
        scenes use 1e-9, a millionth of a pixel on a 1000-px path, which builds about 3x faster."""
        import copy

        out = copy.copy(self)
        out.arclength_tol, out._arclength = float(tol), None
        return out

    @property
    def length(self) -> float:
        return self.arclength.length

    def arclength_table(self, samples_per_segment: int = 1000):
        """The chapter's forward-difference table (chords at equal parameter steps), cached."""
        from .arclength import ArcLengthTable

        key = ("table", samples_per_segment)
        if getattr(self, "_table_key", None) != key:
            self._table, self._table_key = ArcLengthTable(self, samples_per_segment), key
        return self._table

    def _method(self, method: str):
        if method == "quadrature":
            return self.arclength
        if method == "table":
            return self.arclength_table()
        raise InputError(f"unknown arc-length method {method!r}; expected 'quadrature' or 'table'")

    def arc_length(self, u, method: str = "quadrature") -> np.ndarray:
        """s = A(u), the distance along the path from its start."""
        return self._method(method).s_of_u(u)

    def parameter_at(self, s, exact: bool = False, method: str = "quadrature") -> np.ndarray:
        """u = A⁻¹(s); ``exact`` refines the table lookup by bracketed Newton steps."""
        return self._method(method).u_of_s(s, exact=exact)

    def unit_speed(self, n: int) -> np.ndarray:
        """n points at equal distances along the whole path, (n, dim)."""
        if n < 2:
            raise InputError(f"unit_speed needs at least 2 samples, got {n}")
        return self.point(self.parameter_at(np.linspace(0.0, self.length, n)))

    def outline(self, n: int) -> np.ndarray:
        """n points at equal distances around a closed path (its end, the start again, left out), (n, dim)."""
        return self.unit_speed(n + 1)[:-1]

    def speed_deviation(self, n: int = 10_000) -> float:
        """The largest | |dp/ds| - 1 | of the arc-length parameterization at n samples."""
        s = np.linspace(0.0, self.length, n)
        u = self.parameter_at(s)
        sp = self.speed(u) * self.arclength.du_ds(s)
        moving = self.speed(u) > 1e-12
        return float(np.abs(sp[moving] - 1).max()) if moving.any() else 0.0

    # ---------------------------------------------------------------- constructors
    @staticmethod
    def _points(points, minimum: int = 2) -> np.ndarray:
        p = np.asarray(points, dtype=float)
        if p.ndim != 2 or p.shape[1] not in (2, 3):
            raise InputError(f"expected a list of 2-D or 3-D points, got shape {list(p.shape)}")
        if len(p) < minimum:
            raise InputError(f"a path needs at least {minimum} points, got {len(p)}")
        if not np.all(np.isfinite(p)):
            bad = int(np.flatnonzero(~np.all(np.isfinite(p), axis=1))[0])
            raise InputError(f"point {bad} is not finite (NaN or inf)")
        return p

    @classmethod
    def joined(cls, paths: list[Path]) -> Path:
        """One path of the segments of ``paths`` (of one dimension) in turn, each a subpath."""
        segments, breaks = [], []
        for p in paths:
            breaks.append(len(segments))
            segments += [p._arcs[i] if p._is_arc[i] else p._poly[:, i] for i in range(p.n_segments)]
        return cls(segments, paths[0].dim, breaks)

    @classmethod
    def polyline(cls, points) -> Path:
        p = cls._points(points)
        return cls([bernstein_to_power(p[i : i + 2]) for i in range(len(p) - 1)], p.shape[1])

    @classmethod
    def bezier(cls, ctrl, degree: int = 3) -> Path:
        """A chain of Bézier segments sharing end points: 3k+1 points (cubic) or 2k+1 (quadratic)."""
        p = cls._points(ctrl, degree + 1)
        if (len(p) - 1) % degree:
            raise InputError(f"a degree-{degree} Bézier chain needs {degree}k+1 control points, got {len(p)}")
        return cls([bernstein_to_power(p[i : i + degree + 1]) for i in range(0, len(p) - 1, degree)], p.shape[1])

    @classmethod
    def catmull_rom(cls, points, alpha: float = 0.5) -> Path:
        """Through the points; knots spaced |ΔP|^alpha (0 uniform, 0.5 centripetal, 1 chordal)."""
        p = cls._points(points)
        c = _tangents.catmull_rom(np.arange(len(p), dtype=float), p, alpha)
        return cls([c[:, i] for i in range(c.shape[1])], p.shape[1])

    @classmethod
    def bspline(cls, points) -> Path:
        """Uniform cubic B-spline with the points as control points (ends met)."""
        p = cls._points(points)
        c = _bspline.approximating(np.arange(len(p), dtype=float), p)
        return cls([c[:, i] for i in range(c.shape[1])], p.shape[1])

    @classmethod
    def hermite(cls, points, tangents) -> Path:
        """Hermite chain: positions and tangents dp/du at the points."""
        p = cls._points(points)
        m = np.asarray(tangents, dtype=float)
        if m.shape != p.shape:
            raise InputError(f"expected one tangent per point, shape {list(p.shape)}, got {list(m.shape)}")
        c = hermite_coeffs(p[:-1], p[1:], m[:-1], m[1:])
        return cls([c[:, i] for i in range(c.shape[1])], p.shape[1])

    @classmethod
    def arc(cls, center, radius: float, start: float, end: float, degrees: bool = True) -> Path:
        """A circular arc in the plane from angle ``start`` to ``end`` (counter-clockwise if end > start)."""
        c = np.asarray(center, dtype=float)
        if radius <= 0 or not np.isfinite(radius):
            raise InputError(f"an arc needs a positive radius, got {radius}")
        a0, a1 = np.radians([start, end]) if degrees else (start, end)
        return cls([Arc(c, np.array([radius, 0.0]), np.array([0.0, radius]), float(a0), float(a1 - a0))], 2)

    @classmethod
    def from_svg(cls, d: str) -> Path:
        """SVG path data (M, L, H, V, C, S, Q, T, A, Z, absolute and relative, several subpaths)."""
        from .svg import parse_svg

        segments, breaks = parse_svg(d)
        return cls(segments, 2, breaks)

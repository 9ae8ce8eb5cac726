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

import numpy as np

from ..curves import bspline as _bspline
from ..curves import tangents as _tangents
from ..curves.piecewise import bernstein_to_power, hermite_coeffs
from ..errors import InputError
from .chain import Arc, SegmentChain


class Curve(SegmentChain):
    """A 2-D or 3-D path curve: its segments (:class:`~.chain.SegmentChain`), its exact arc length and the
    chapter's constructors (polyline, Bézier chains, Catmull-Rom, B-spline, Hermite, arcs, SVG data)."""

    def __init__(self, segments: list, dim: int, breaks: list[int] | None = None):
        super().__init__(segments, dim, breaks)
        self._arclength = None
        self.arclength_tol = 1e-11  # relative to the length; see with_tolerance

    # ---------------------------------------------------------------- arc length
    @property
    def arclength(self):
        from .arclength import ArcLength

        if self._arclength is None:
            self._arclength = ArcLength(self, self.arclength_tol)
        return self._arclength

    def with_tolerance(self, tol: float) -> Curve:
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
    def joined(cls, chains: list[SegmentChain]) -> Curve:
        """One curve of the segments of ``chains`` (of one dimension) in turn, each a subpath."""
        chain = SegmentChain.joined(chains)
        return cls([chain.segment(i) for i in range(chain.n_segments)], chain.dim, chain.subpath_starts)

    @classmethod
    def polyline(cls, points) -> Curve:
        p = cls._points(points)
        return cls([bernstein_to_power(p[i : i + 2]) for i in range(len(p) - 1)], p.shape[1])

    @classmethod
    def bezier(cls, ctrl, degree: int = 3) -> Curve:
        """A chain of Bézier segments sharing end points: 3k+1 points (cubic) or 2k+1 (quadratic)."""
        p = cls._points(ctrl, degree + 1)
        if (len(p) - 1) % degree:
            raise InputError(f"a degree-{degree} Bézier chain needs {degree}k+1 control points, got {len(p)}")
        return cls([bernstein_to_power(p[i : i + degree + 1]) for i in range(0, len(p) - 1, degree)], p.shape[1])

    @classmethod
    def catmull_rom(cls, points, alpha: float = 0.5) -> Curve:
        """Through the points; knots spaced |ΔP|^alpha (0 uniform, 0.5 centripetal, 1 chordal)."""
        p = cls._points(points)
        c = _tangents.catmull_rom(np.arange(len(p), dtype=float), p, alpha)
        return cls([c[:, i] for i in range(c.shape[1])], p.shape[1])

    @classmethod
    def bspline(cls, points) -> Curve:
        """Uniform cubic B-spline with the points as control points (ends met)."""
        p = cls._points(points)
        c = _bspline.approximating(np.arange(len(p), dtype=float), p)
        return cls([c[:, i] for i in range(c.shape[1])], p.shape[1])

    @classmethod
    def hermite(cls, points, tangents) -> Curve:
        """Hermite chain: positions and tangents dp/du at the points."""
        p = cls._points(points)
        m = np.asarray(tangents, dtype=float)
        if m.shape != p.shape:
            raise InputError(f"expected one tangent per point, shape {list(p.shape)}, got {list(m.shape)}")
        c = hermite_coeffs(p[:-1], p[1:], m[:-1], m[1:])
        return cls([c[:, i] for i in range(c.shape[1])], p.shape[1])

    @classmethod
    def arc(cls, center, radius: float, start: float, end: float, degrees: bool = True) -> Curve:
        """A circular arc in the plane from angle ``start`` to ``end`` (counter-clockwise if end > start)."""
        c = np.asarray(center, dtype=float)
        if radius <= 0 or not np.isfinite(radius):
            raise InputError(f"an arc needs a positive radius, got {radius}")
        a0, a1 = np.radians([start, end]) if degrees else (start, end)
        return cls([Arc(c, np.array([radius, 0.0]), np.array([0.0, radius]), float(a0), float(a1 - a0))], 2)

    @classmethod
    def from_svg(cls, d: str) -> Curve:
        """SVG path data (M, L, H, V, C, S, Q, T, A, Z, absolute and relative, several subpaths)."""
        from .svg import parse_svg

        segments, breaks = parse_svg(d)
        return cls(segments, 2, breaks)

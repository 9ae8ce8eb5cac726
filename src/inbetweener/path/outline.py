"""Outlines: what a shape looks like, as contours of lines, quadratic, conic and cubic segments.

Every shape kind gives its :class:`Outline` (``shape.outline()``, :mod:`inbetweener.model.shapes`);
the renderer fills and strokes it, and the exporters write it (SVG path data for CSS, Bézier
vertices for Lottie), so every consumer draws the same geometry.  Conics are the exact quarter
ellipses of ovals and rounded corners (weight √2/2), as skia and SVG arcs draw them; formats without
them get quadratics (a conic halved twice, each half's control point kept: skia's own conversion).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_TAKES = {"L": 1, "Q": 2, "K": 2, "C": 3}  # the points each verb adds: line, quadratic, conic, cubic
QUARTER = float(np.float32(np.sqrt(0.5)))  # a quarter ellipse's conic weight (as skia stores it)


@dataclass(frozen=True, eq=False)
class Contour:
    """A start point and the segments that follow it: ``verbs`` (``L`` line, ``Q`` quadratic, ``K``
    conic, ``C`` cubic), ``points`` (the start, then each verb's points: 1, 2, 2 or 3), ``weights``
    (one per conic) and whether the contour is ``closed``."""

    verbs: tuple[str, ...]
    points: np.ndarray
    weights: tuple[float, ...] = ()
    closed: bool = True

    def segments(self):
        """(verb, points including the segment's start, weight or None) of every segment."""
        at, k = 0, 0
        for verb in self.verbs:
            n = _TAKES[verb]
            w = None
            if verb == "K":
                w, k = self.weights[k], k + 1
            yield verb, self.points[at : at + n + 1], w
            at += n

    @property
    def is_polygon(self) -> bool:
        return all(v == "L" for v in self.verbs)


@dataclass(frozen=True, eq=False)
class Outline:
    """A shape's contours in its own coordinates (x right, y down, centred on the object's origin)."""

    contours: tuple[Contour, ...]

    # ---------------------------------------------------------------- made from
    @classmethod
    def polygon(cls, points) -> Outline:
        """A closed polygon through ``points`` (N, 2)."""
        p = np.asarray(points, dtype=float)
        return cls((Contour(("L",) * (len(p) - 1), p, (), True),))

    @classmethod
    def rect(cls, width: float, height: float, radius: float = 0.0) -> Outline:
        """A rectangle centred on the origin, its corners rounded by quarter circles of ``radius`` (at
        most half the shorter side), in the order skia draws one: from the top-left corner clockwise, or
        rounded, from the left side's lower end up."""
        w, h = float(width) / 2, float(height) / 2
        r = min(max(float(radius), 0.0), w, h)
        if r <= 0:
            return cls.polygon([[-w, -h], [w, -h], [w, h], [-w, h]])
        pts = [
            [-w, h - r],
            [-w, -h + r], [-w, -h], [-w + r, -h],  # up the left side, round the top-left corner
            [w - r, -h], [w, -h], [w, -h + r],
            [w, h - r], [w, h], [w - r, h],
            [-w + r, h], [-w, h], [-w, h - r],
        ]  # fmt: skip
        return cls((Contour(("L", "K") * 4, np.array(pts, dtype=float), (QUARTER,) * 4, True),))

    @classmethod
    def ellipse(cls, width: float, height: float) -> Outline:
        """An ellipse centred on the origin: four conic quarters from its rightmost point, clockwise
        (y down), as skia draws an oval."""
        a, b = float(width) / 2, float(height) / 2
        pts = [[a, 0], [a, b], [0, b], [-a, b], [-a, 0], [-a, -b], [0, -b], [a, -b], [a, 0]]
        return cls((Contour(("K",) * 4, np.array(pts, dtype=float), (QUARTER,) * 4, True),))

    @classmethod
    def svg(cls, d: str) -> Outline:
        """SVG path data through inbetweener's own parser: cubics stay cubics (lines too, as cubics
        whose handles lie on them), arcs become lines every 3° (no chord is visible); each subpath a
        contour, left open as the data leaves it (a fill closes it)."""
        from ..curves.piecewise import power_to_bernstein
        from .chain import Arc
        from .svg import parse_svg

        segments, starts = parse_svg(d)
        contours, verbs, pts = [], [], []
        for k, seg in enumerate(segments):
            if isinstance(seg, Arc):
                n = max(2, int(np.ceil(abs(np.degrees(seg.sweep)) / 3)))
                th = seg.theta0 + seg.sweep * np.linspace(0, 1, n + 1)
                p = seg.center + np.outer(np.cos(th), seg.a) + np.outer(np.sin(th), seg.b)
                seg_verbs = ["L"] * n
            else:
                p = power_to_bernstein(seg)
                seg_verbs = ["C"]
            if k in starts:
                if verbs:
                    contours.append(Contour(tuple(verbs), np.array(pts, dtype=float), (), False))
                verbs, pts = [], [p[0]]
            verbs += seg_verbs
            pts += list(p[1:])
        if verbs:
            contours.append(Contour(tuple(verbs), np.array(pts, dtype=float), (), False))
        return cls(tuple(contours))

    # ---------------------------------------------------------------- what it is
    def bounds(self) -> tuple[float, float, float, float] | None:
        """(left, top, right, bottom) of the control points (a conic's and a curve's hull holds it)."""
        if not self.contours:
            return None
        p = np.concatenate([c.points for c in self.contours])
        return float(p[:, 0].min()), float(p[:, 1].min()), float(p[:, 0].max()), float(p[:, 1].max())

    def without_conics(self) -> Outline:
        """The same outline with each conic as four quadratics (for formats without conics)."""
        out = []
        for c in self.contours:
            verbs, pts = [], [c.points[0]]
            for verb, p, w in c.segments():
                if verb == "K":
                    for q0, q1, q2 in conic_to_quads(p[0], p[1], p[2], w):
                        verbs.append("Q")
                        pts += [q1, q2]
                else:
                    verbs.append(verb)
                    pts += list(p[1:])
            out.append(Contour(tuple(verbs), np.array(pts, dtype=float), (), c.closed))
        return Outline(tuple(out))

    def svg_d(self, number=lambda x: f"{float(x):.9g}") -> str:
        """SVG path data (conics as quadratics)."""
        parts = []
        for c in self.without_conics().contours:
            parts.append(f"M{number(c.points[0, 0])} {number(c.points[0, 1])}")
            for verb, p, _ in c.segments():
                parts.append(verb + " ".join(f"{number(x)} {number(y)}" for x, y in p[1:]))
            if c.closed:
                parts.append("Z")
        return " ".join(parts)

    def cubic_contours(self) -> list[tuple[np.ndarray, bool]]:
        """Each contour as cubic Bézier control points (1 + 3k, 2) — lines and quadratics raised to
        cubics, conics through quadratics — and whether it is closed (Lottie's paths are cubic)."""
        out = []
        for c in self.without_conics().contours:
            pts = [c.points[0]]
            for verb, p, _ in c.segments():
                if verb == "L":
                    pts += [p[0], p[1], p[1]]
                elif verb == "Q":
                    pts += [p[0] + 2 / 3 * (p[1] - p[0]), p[2] + 2 / 3 * (p[1] - p[2]), p[2]]
                else:
                    pts += list(p[1:])
            out.append((np.array(pts, dtype=float), c.closed))
        return out


def conic_to_quads(p0, p1, p2, w: float, pow2: int = 2) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """A rational quadratic (conic) as 2**pow2 quadratics: halved at its middle ``pow2`` times, each
    piece's control point kept (skia's ``ConvertConicToQuads``)."""
    pieces = [(np.asarray(p0, float), np.asarray(p1, float), np.asarray(p2, float), float(w))]
    for _ in range(pow2):
        halves = []
        for a, b, c, wk in pieces:
            # the conic's middle point and the two halves' weights (de Casteljau on the homogeneous form)
            scale = 1 / (1 + wk)
            mid = (a + 2 * wk * b + c) * scale / 2
            b0, b1 = (a + wk * b) * scale, (wk * b + c) * scale
            wh = np.sqrt((1 + wk) / 2)
            halves += [(a, b0, mid, wh), (mid, b1, c, wh)]
        pieces = halves
    return [(a, b, c) for a, b, c, _ in pieces]

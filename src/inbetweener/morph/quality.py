"""Measures of an in-between's quality, for reports and for tests where the right answer is known.

- ghosting: the share of edges of one warped image that lie within 1 px of edges of the other —
  near 1 when the two warps agree (a good morph), near 0 for a cross-dissolve of moved features;
- folds: the fraction of pixels where a warp map folds over (Jacobian determinant <= 0);
- shapes: the area of an in-between against the linear interpolation of the two areas, and how
  many pairs of its edges cross.
"""

from __future__ import annotations

import numpy as np

from . import image as im
from . import shape as sh


def edges(img: np.ndarray) -> np.ndarray:
    """Canny edges (H, W) bool of an image in [0, 1] (its luma; alpha ignored)."""
    import cv2

    rgb = img[..., :3] if img.shape[-1] >= 3 else np.repeat(img[..., :1], 3, axis=-1)
    luma = rgb @ np.array([0.2126, 0.7152, 0.0722])
    return cv2.Canny(np.round(np.clip(luma, 0, 1) * 255).astype(np.uint8), 50, 150) > 0


def edge_agreement(a: np.ndarray, b: np.ndarray, tolerance: int = 1) -> float:
    """Share of the edge pixels of each image lying within ``tolerance`` px of an edge of the other
    (the mean of both directions); 1.0 when neither has edges."""
    import cv2

    ea, eb = edges(a), edges(b)
    kernel = np.ones((2 * tolerance + 1, 2 * tolerance + 1), np.uint8)
    near_a, near_b = (cv2.dilate(e.astype(np.uint8), kernel) > 0 for e in (ea, eb))
    shares = [(e & near).sum() / e.sum() for e, near in ((ea, near_b), (eb, near_a)) if e.any()]
    return float(np.mean(shares)) if shares else 1.0


def fold_fraction(coords: np.ndarray | None) -> float:
    """Fraction of pixels where the warp map (H, W, 2) folds over: Jacobian determinant <= 0."""
    if coords is None:
        return 0.0
    xu, xv = np.gradient(coords[..., 0], axis=1), np.gradient(coords[..., 0], axis=0)
    yu, yv = np.gradient(coords[..., 1], axis=1), np.gradient(coords[..., 1], axis=0)
    return float(np.mean(xu * yv - xv * yu <= 0))


def image_report(src, dst, method: str, t: float = 0.5, **options) -> dict[str, float]:
    """Ghosting (edge agreement of the two warped images) and fold fraction of the in-between at t."""
    a, b, map_a, map_b = im.warps(src, dst, t, method, **options)
    return {"edge_agreement": edge_agreement(a, b), "fold_fraction": max(fold_fraction(map_a), fold_fraction(map_b))}


def shape_report(A, B, method: str, t: float = 0.5) -> dict[str, float]:
    """Area of the in-between at t over the linear interpolation of the two areas, and the count of
    its self-intersections.  A and B are corresponding outlines."""
    mid = sh.blend(A, B, t, method)
    expected = (1 - t) * abs(sh.area(A)) + t * abs(sh.area(B))
    return {"area_ratio": float(abs(sh.area(mid)) / expected), "self_intersections": sh.self_intersections(mid)}


def strip_measures(a, b, n: int, methods, match=None) -> dict[str, dict]:
    """Per method: the in-betweens at t = i/(n+1), the worst area change relative to the linear
    interpolation of the two areas, and whether any in-between crosses itself."""
    t = np.arange(1, n + 1) / (n + 1)
    A, B = sh.correspond(a, b, match)
    area_a, area_b = abs(sh.area(A)), abs(sh.area(B))
    out = {}
    for m in methods:
        shapes = sh.blend(A, B, t, m)
        expected = (1 - t) * area_a + t * area_b
        change = np.abs(np.abs(sh.area(shapes)) - expected) / expected
        out[m] = {
            "shapes": shapes,
            "area_change": float(change.max()),
            "self_intersects": any(sh.self_intersects(s) for s in shapes),
        }
    return out

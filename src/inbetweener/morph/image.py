"""Image metamorphosis: cross-dissolve, Beier–Neely field morphing, and triangle-mesh warping.

Images are float arrays (H, W, C) in [0, 1].  ``morph(src, dst, t, method)`` returns the
in-between at t: both images warped to the in-between geometry, then dissolved.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import map_coordinates

from ..color import linear_to_srgb, srgb_to_linear
from ..errors import InputError

METHODS = ("dissolve", "field", "mesh")


def _check(src, dst):
    src, dst = np.asarray(src, dtype=float), np.asarray(dst, dtype=float)
    if src.ndim == 2:
        src = src[..., None]
    if dst.ndim == 2:
        dst = dst[..., None]
    if src.shape != dst.shape:
        raise InputError(f"the images differ in size: {list(src.shape)} and {list(dst.shape)} (resize the target to fit)")
    return src, dst


def dissolve(src, dst, t: float, linear_light: bool = False) -> np.ndarray:
    """(1 - t) src + t dst per pixel — in sRGB as the chapter writes it, or in linear light;
    with an alpha channel the colors are premultiplied first."""
    src, dst = _check(src, dst)
    a, b = src.copy(), dst.copy()
    has_alpha = a.shape[-1] == 4
    if linear_light:
        a[..., :3], b[..., :3] = srgb_to_linear(a[..., :3]), srgb_to_linear(b[..., :3])
    if has_alpha:
        a[..., :3] *= a[..., 3:]
        b[..., :3] *= b[..., 3:]
    out = (1 - t) * a + t * b
    if has_alpha:
        alpha = out[..., 3:]
        out[..., :3] = np.where(alpha > 0, out[..., :3] / np.where(alpha > 0, alpha, 1), 0.0)
    if linear_light:
        out[..., :3] = linear_to_srgb(out[..., :3])
    return np.clip(out, 0.0, 1.0)


def _sample(img: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Bilinear samples of img at pixel coordinates (x right, y down), edges clamped."""
    coords = np.stack([np.clip(y, 0, img.shape[0] - 1), np.clip(x, 0, img.shape[1] - 1)])
    return np.stack([map_coordinates(img[..., c], coords, order=1) for c in range(img.shape[-1])], axis=-1)


# --------------------------------------------------------------------------- Beier–Neely
def check_lines(lines, shape) -> np.ndarray:
    lines = np.asarray(lines, dtype=float)
    if lines.ndim != 4 or lines.shape[1:] != (2, 2, 2):
        raise InputError(f"lines must be (source line, target line) pairs of [[x1, y1], [x2, y2]], got shape {list(lines.shape)}")
    lengths = np.linalg.norm(lines[:, :, 1] - lines[:, :, 0], axis=-1)
    if np.any(lengths == 0):
        k, side = np.argwhere(lengths == 0)[0]
        raise InputError(f"line pair {k}: the {'source' if side == 0 else 'target'} line has zero length")
    h, w = shape[:2]
    outside = (lines[..., 0] < 0) | (lines[..., 0] > w - 1) | (lines[..., 1] < 0) | (lines[..., 1] > h - 1)
    if outside.any():
        k = int(np.argwhere(outside)[0][0])
        raise InputError(f"line pair {k} has a point outside the {w}x{h} image")
    return lines


def field_warp(img, lines_to, lines_from, a: float = 1.0, b: float = 2.0, p: float = 0.5) -> np.ndarray:
    """Beier and Neely (1992): the image whose lines ``lines_to`` came from ``lines_from`` in img."""
    h, w = img.shape[:2]
    y, x = np.mgrid[0:h, 0:w].astype(float)
    X = np.stack([x, y], axis=-1)
    dsum = np.zeros_like(X)
    wsum = np.zeros((h, w))
    for (P, Q), (P0, Q0) in zip(lines_to, lines_from):
        d, d0 = Q - P, Q0 - P0
        length2 = d @ d
        perp, perp0 = np.array([-d[1], d[0]]), np.array([-d0[1], d0[0]])
        rel = X - P
        u = rel @ d / length2
        v = rel @ perp / np.sqrt(length2)
        Xs = P0 + u[..., None] * d0 + v[..., None] * perp0 / np.linalg.norm(d0)
        dist = np.where(u < 0, np.linalg.norm(rel, axis=-1), np.where(u > 1, np.linalg.norm(X - Q, axis=-1), np.abs(v)))
        weight = (np.sqrt(length2) ** p / (a + dist)) ** b
        dsum += (Xs - X) * weight[..., None]
        wsum += weight
    src = X + dsum / wsum[..., None]
    return _sample(img, src[..., 0], src[..., 1])


# --------------------------------------------------------------------------- mesh
def check_points(points, shape) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 3 or pts.shape[1:] != (2, 2):
        raise InputError(f"points must be (source point, target point) pairs of [x, y], got shape {list(pts.shape)}")
    h, w = shape[:2]
    outside = (pts[..., 0] < 0) | (pts[..., 0] > w - 1) | (pts[..., 1] < 0) | (pts[..., 1] > h - 1)
    if outside.any():
        raise InputError(f"point pair {int(np.argwhere(outside)[0][0])} has a point outside the {w}x{h} image")
    return pts


def _with_corners(pts: np.ndarray, shape) -> np.ndarray:
    h, w = shape[:2]
    corners = np.array([[0, 0], [w - 1, 0], [0, h - 1], [w - 1, h - 1]], dtype=float)
    return np.concatenate([pts, np.stack([corners, corners], axis=1)])


def mesh_warp(img, tri, pts_from) -> np.ndarray:
    """Per-triangle affine warp: each pixel of a triangle of the mesh ``tri`` (a Delaunay of the
    in-between points) taken from the same triangle of ``pts_from`` (barycentric coordinates)."""
    h, w = img.shape[:2]
    y, x = np.mgrid[0:h, 0:w].astype(float)
    X = np.stack([x.ravel(), y.ravel()], axis=1)
    k = tri.find_simplex(X)
    k = np.where(k < 0, 0, k)
    T = tri.transform[k]  # barycentric coordinates of each pixel in its triangle
    bary2 = np.einsum("nij,nj->ni", T[:, :2], X - T[:, 2])
    bary = np.concatenate([bary2, 1 - bary2.sum(axis=1, keepdims=True)], axis=1)
    src = np.einsum("ni,nij->nj", bary, pts_from[tri.simplices[k]])
    return _sample(img, src[:, 0].reshape(h, w), src[:, 1].reshape(h, w))


def morph(src, dst, t: float, method: str = "dissolve", lines=None, points=None, linear_light: bool = False,
          a: float = 1.0, b: float = 2.0, p: float = 0.5) -> np.ndarray:
    """The in-between image at t (H, W, C)."""
    if method not in METHODS:
        raise InputError(f"unknown image morph method {method!r}; expected one of {', '.join(METHODS)}")
    src, dst = _check(src, dst)
    if method == "dissolve":
        return dissolve(src, dst, t, linear_light)
    if method == "field":
        if lines is None:
            raise InputError("field morphing needs line pairs (--lines)")
        L = check_lines(lines, src.shape)
        mid = (1 - t) * L[:, 0] + t * L[:, 1]
        a_img = field_warp(src, mid, L[:, 0], a, b, p)
        b_img = field_warp(dst, mid, L[:, 1], a, b, p)
        return dissolve(a_img, b_img, t, linear_light)
    if points is None:
        raise InputError("mesh morphing needs point pairs (--points)")
    from scipy.spatial import Delaunay

    P = _with_corners(check_points(points, src.shape), src.shape)
    mid = (1 - t) * P[:, 0] + t * P[:, 1]
    tri = Delaunay(mid)
    for side, name in ((0, "source"), (1, "target")):
        flips = _folds(mid, P[:, side], tri.simplices)
        if flips.size:
            raise InputError(f"triangles {flips.tolist()[:10]} fold over between the in-between mesh and the {name} image")
    a_img = mesh_warp(src, tri, P[:, 0])
    b_img = mesh_warp(dst, tri, P[:, 1])
    return dissolve(a_img, b_img, t, linear_light)


def _folds(a: np.ndarray, b: np.ndarray, tri: np.ndarray) -> np.ndarray:
    def signed(p):
        u, v = p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    return np.flatnonzero(np.sign(signed(a)) != np.sign(signed(b)))

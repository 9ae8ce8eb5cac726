"""Image metamorphosis: cross-dissolve, Beier–Neely field morphing, and triangle-mesh warping.

Images are float arrays (H, W, C) in [0, 1].  ``morph(src, dst, t, method)`` returns the
in-between at t: both images warped to the in-between geometry, then dissolved.
"""

from __future__ import annotations

import numpy as np

from ..color import linear_to_srgb, srgb_to_linear
from ..errors import InputError

METHODS = ("dissolve", "field", "mesh")


def as_float(img) -> np.ndarray:
    """An image as floats in [0, 1]: integer images (uint8, uint16, ...) scaled by their type's maximum."""
    a = np.asarray(img)
    if a.dtype.kind in "ui":
        return a.astype(float) / np.iinfo(a.dtype).max
    if a.dtype.kind == "b":
        return a.astype(float)
    return a.astype(float, copy=False)


def as_dtype(img: np.ndarray, like) -> np.ndarray:
    """A [0, 1] float image back in the dtype of ``like`` (rounded and clipped for integer types)."""
    dtype = np.asarray(like).dtype
    if dtype.kind in "ui":
        return np.clip(np.round(img * np.iinfo(dtype).max), 0, np.iinfo(dtype).max).astype(dtype)
    return img.astype(dtype) if dtype.kind == "f" else img


def _check(src, dst):
    src, dst = as_float(src), as_float(dst)
    if src.ndim == 2:
        src = src[..., None]
    if dst.ndim == 2:
        dst = dst[..., None]
    if src.shape != dst.shape:
        raise InputError(
            f"the images differ in size: {list(src.shape)} and {list(dst.shape)} (resize the target to fit)"
        )
    return src, dst


def dissolve(src, dst, t: float, linear_light: bool = False) -> np.ndarray:
    """(1 - t) src + t dst per pixel — in sRGB as the chapter writes it, or in linear light;
    with an alpha channel the colors are premultiplied first."""
    a, b = _check(src, dst)
    has_alpha = a.shape[-1] == 4
    if linear_light or has_alpha:
        a, b = a.copy(), b.copy()
    if linear_light:
        a[..., :3], b[..., :3] = srgb_to_linear(a[..., :3]), srgb_to_linear(b[..., :3])
    if has_alpha:
        a[..., :3] *= a[..., 3:]
        b[..., :3] *= b[..., 3:]
    out = a * (1 - t)
    out += b * t
    if has_alpha:
        alpha = out[..., 3:]
        out[..., :3] = np.where(alpha > 0, out[..., :3] / np.where(alpha > 0, alpha, 1), 0.0)
    if linear_light:
        out[..., :3] = linear_to_srgb(out[..., :3])
    return np.clip(out, 0.0, 1.0, out=out)


def remap(img: np.ndarray, coords: np.ndarray) -> np.ndarray:
    """img sampled bilinearly at ``coords`` (H', W', 2) pixel coordinates (x right, y down), edges
    clamped.  OpenCV ``remap`` rounds sub-pixel positions to 1/32 px, which is far below what shows."""
    import cv2

    out = cv2.remap(
        np.ascontiguousarray(img),
        np.ascontiguousarray(coords[..., 0], dtype=np.float32),
        np.ascontiguousarray(coords[..., 1], dtype=np.float32),
        cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_REPLICATE,
    )
    return out.reshape(coords.shape[:2] + img.shape[2:])


def _grid(n: int, step: int) -> np.ndarray:
    """Node positions, in pixels, of a coarse grid whose cells are ``step`` px wide and whose nodes sit at
    cell centres, with one extra cell beyond each edge so that interpolation never extrapolates."""
    return (np.arange(-(-n // step) + 2) + 0.5) * step - 0.5 - step


def upsample(coarse: np.ndarray, step: int, h: int, w: int) -> np.ndarray:
    """A map known at the nodes of ``_grid``, bilinearly interpolated to every pixel (OpenCV resize, whose
    pixel-centre convention lands on the nodes): exact for affine maps, and the warps are smooth."""
    import cv2

    ny, nx = coarse.shape[:2]
    fine = cv2.resize(coarse.astype(np.float32), (nx * step, ny * step), interpolation=cv2.INTER_LINEAR)
    return fine[step : step + h, step : step + w]


def _inside(pairs: np.ndarray, shape, what: str) -> None:
    """Every point (..., 2) of the correspondences within the image, else an error naming the first pair out."""
    h, w = shape[:2]
    x, y = pairs[..., 0], pairs[..., 1]
    outside = (x < 0) | (x > w - 1) | (y < 0) | (y > h - 1)
    if outside.any():
        raise InputError(f"{what} {int(np.argwhere(outside)[0][0])} has a point outside the {w}x{h} image")


# --------------------------------------------------------------------------- Beier–Neely
def check_lines(lines, shape) -> np.ndarray:
    lines = np.asarray(lines, dtype=float)
    if lines.ndim != 4 or lines.shape[1:] != (2, 2, 2):
        raise InputError(
            f"lines must be (source line, target line) pairs of [[x1, y1], [x2, y2]], got shape {list(lines.shape)}"
        )
    lengths = np.linalg.norm(lines[:, :, 1] - lines[:, :, 0], axis=-1)
    if np.any(lengths == 0):
        k, side = np.argwhere(lengths == 0)[0]
        raise InputError(f"line pair {k}: the {'source' if side == 0 else 'target'} line has zero length")
    _inside(lines, shape, "line pair")
    return lines


def field_at(X: np.ndarray, lines_to, lines_from, a: float = 1.0, b: float = 2.0, p: float = 0.5) -> np.ndarray:
    """Beier and Neely (1992), all line pairs at once: for points X (..., 2) of the image whose
    lines are ``lines_to``, where they came from in the image whose lines are ``lines_from``."""
    (px, py), (dx, dy) = lines_to[:, 0].T, (lines_to[:, 1] - lines_to[:, 0]).T  # each (L,)
    (p0x, p0y), (d0x, d0y) = lines_from[:, 0].T, (lines_from[:, 1] - lines_from[:, 0]).T
    length, length0 = np.hypot(dx, dy), np.hypot(d0x, d0y)
    rx, ry = X[..., 0, None] - px, X[..., 1, None] - py  # (..., L)
    u = (rx * dx + ry * dy) / length**2  # along the line, 0 at P and 1 at Q
    v = (ry * dx - rx * dy) / length  # signed distance from the line, in pixels
    dist = np.where(u < 0, np.hypot(rx, ry), np.where(u > 1, np.hypot(rx - dx, ry - dy), np.abs(v)))
    weight = length**p / (a + dist)
    weight = weight * weight if b == 2 else weight**b
    wsum = weight.sum(axis=-1)
    sx = p0x + u * d0x - v * d0y / length0
    sy = p0y + u * d0y + v * d0x / length0
    return np.stack([(sx * weight).sum(axis=-1) / wsum, (sy * weight).sum(axis=-1) / wsum], axis=-1)


def field_map(shape, lines_to, lines_from, a: float = 1.0, b: float = 2.0, p: float = 0.5, step: int = 4) -> np.ndarray:
    """Source coordinates (H, W, 2) of every pixel under the Beier–Neely field, evaluated on a grid
    of nodes ``step`` px apart (1: every pixel) and interpolated between them."""
    h, w = shape[:2]
    if step <= 1:
        return field_at(
            np.stack(np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float)), axis=-1),
            lines_to,
            lines_from,
            a,
            b,
            p,
        )
    X = np.stack(np.meshgrid(_grid(w, step), _grid(h, step)), axis=-1)
    return upsample(field_at(X, lines_to, lines_from, a, b, p), step, h, w)


def field_warp(img, lines_to, lines_from, a: float = 1.0, b: float = 2.0, p: float = 0.5, step: int = 4) -> np.ndarray:
    """The image whose lines ``lines_to`` came from ``lines_from`` in img."""
    return remap(img, field_map(img.shape, lines_to, lines_from, a, b, p, step))


# --------------------------------------------------------------------------- mesh
def check_points(points, shape) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 3 or pts.shape[1:] != (2, 2):
        raise InputError(f"points must be (source point, target point) pairs of [x, y], got shape {list(pts.shape)}")
    _inside(pts, shape, "point pair")
    return pts


def _with_corners(pts: np.ndarray, shape) -> np.ndarray:
    h, w = shape[:2]
    corners = np.array([[0, 0], [w - 1, 0], [0, h - 1], [w - 1, h - 1]], dtype=float)
    return np.concatenate([pts, np.stack([corners, corners], axis=1)])


def _affines(tri_pts: np.ndarray, from_pts: np.ndarray) -> np.ndarray:
    """(T, 2, 3) affine maps taking each triangle of tri_pts (T, 3, 2) onto the same one of from_pts."""
    Xh = np.concatenate([tri_pts, np.ones(tri_pts.shape[:2] + (1,))], axis=-1)  # (T, 3, 3)
    return np.linalg.solve(Xh, from_pts).transpose(0, 2, 1)


def triangle_index(tri, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """For every pixel centre (x, y grids), the Delaunay triangle that holds it: triangles rasterised
    by OpenCV, then the few pixels whose barycentric coordinates disagree (along edges) re-located exactly."""
    import cv2

    index = np.full(x.shape, -1, dtype=np.int32)
    for k, simplex in enumerate(tri.simplices):
        cv2.fillConvexPoly(index, np.round(tri.points[simplex] * 16).astype(np.int32), k, lineType=cv2.LINE_8, shift=4)
    k = np.maximum(index, 0)
    T = tri.transform.reshape(len(tri.transform), 6)  # rows of the inverse 2x2, then the offset
    dx, dy = x - T[:, 4][k], y - T[:, 5][k]
    b0 = T[:, 0][k] * dx + T[:, 1][k] * dy
    b1 = T[:, 2][k] * dx + T[:, 3][k] * dy
    eps = 1e-9
    bad = (index < 0) | (b0 < -eps) | (b1 < -eps) | (b0 + b1 > 1 + eps)
    if bad.any():
        k[bad] = np.maximum(tri.find_simplex(np.stack([x[bad], y[bad]], axis=1)), 0)
    return k


def mesh_maps(shape, tri, *pts_from) -> list[np.ndarray]:
    """Source coordinates (H, W, 2) of every pixel under the piecewise-affine warp taking each
    triangle of the mesh ``tri`` (a Delaunay of the in-between points) to the same one of each of
    ``pts_from``; the pixels are located in the mesh once for all of them."""
    y, x = np.mgrid[0 : shape[0], 0 : shape[1]].astype(float)
    k = triangle_index(tri, x, y)
    maps = []
    for pts in pts_from:
        M = _affines(tri.points[tri.simplices], pts[tri.simplices]).reshape(-1, 6)
        maps.append(
            np.stack(
                [M[:, 0][k] * x + M[:, 1][k] * y + M[:, 2][k], M[:, 3][k] * x + M[:, 4][k] * y + M[:, 5][k]], axis=-1
            )
        )
    return maps


def warps(
    src,
    dst,
    t: float,
    method: str = "field",
    lines=None,
    points=None,
    a: float = 1.0,
    b: float = 2.0,
    p: float = 0.5,
    step: int = 4,
):
    """Both images warped to the in-between geometry at t, and the two maps used (source
    coordinates per pixel, or None for a dissolve): (src_warped, dst_warped, map_src, map_dst)."""
    if method not in METHODS:
        raise InputError(f"unknown image morph method {method!r}; expected one of {', '.join(METHODS)}")
    src, dst = _check(src, dst)
    if method == "dissolve":
        return src, dst, None, None
    if method == "field":
        if lines is None:
            raise InputError("field morphing needs line pairs", "lines")
        L = check_lines(lines, src.shape)
        mid = (1 - t) * L[:, 0] + t * L[:, 1]
        maps = [field_map(src.shape, mid, L[:, side], a, b, p, step) for side in (0, 1)]
    else:
        if points is None:
            raise InputError("mesh morphing needs point pairs", "points")
        from scipy.spatial import Delaunay

        P = _with_corners(check_points(points, src.shape), src.shape)
        mid = (1 - t) * P[:, 0] + t * P[:, 1]
        try:
            tri = Delaunay(mid)
        except Exception as e:  # scipy's QhullError: repeated or collinear points
            raise InputError(f"the point pairs cannot be triangulated ({type(e).__name__})", "points") from None
        for side, name in ((0, "source"), (1, "target")):
            flips = _folds(mid, P[:, side], tri.simplices)
            if flips.size:
                raise InputError(
                    f"triangles {flips.tolist()[:10]} fold over between the in-between mesh and the {name} image"
                )
        maps = mesh_maps(src.shape, tri, P[:, 0], P[:, 1])
    return remap(src, maps[0]), remap(dst, maps[1]), maps[0], maps[1]


def morph(
    src,
    dst,
    t: float,
    method: str = "dissolve",
    lines=None,
    points=None,
    linear_light: bool = False,
    a: float = 1.0,
    b: float = 2.0,
    p: float = 0.5,
    step: int = 4,
) -> np.ndarray:
    """The in-between image at t (H, W, C): both images warped to the in-between geometry, then dissolved.

    Images as users hold them: floats in [0, 1], or integers (uint8, uint16) scaled by their type's
    maximum; the result has the source's dtype."""
    a_img, b_img, _, _ = warps(src, dst, t, method, lines, points, a, b, p, step)
    out = dissolve(a_img, b_img, t, linear_light)
    return as_dtype(out if np.ndim(src) == 3 else out[..., 0], src)


def _folds(a: np.ndarray, b: np.ndarray, tri: np.ndarray) -> np.ndarray:
    def signed(p):
        u, v = p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    return np.flatnonzero(np.sign(signed(a)) != np.sign(signed(b)))

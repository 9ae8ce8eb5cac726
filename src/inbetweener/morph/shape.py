"""Shape blending: the in-betweens of two outlines (closed polygons, (N, 2) vertex arrays).

* ``linear``: B_i = (1 - t) A_i + t E_i, the chapter's per-vertex formula (star -> sword).
* ``intrinsic``: edge lengths and edge directions interpolated, the polygon closed by the
  least change of edge lengths (Sederberg, Gao, Wang and Mu 1993); rotating shapes keep
  their size instead of shrinking through the middle.
* ``arap``: as-rigid-as-possible (Alexa, Cohen-Or and Levin 2000): each triangle's affine map
  split by polar decomposition into a rotation (interpolated by angle) and a stretch
  (interpolated linearly), and the vertex positions that best fit all triangles solved by
  least squares (the sparse normal matrix is factored once per pair).

Correspondence: equal counts and no ``match`` pair vertex i with vertex i; ``match="auto"``
(always when counts differ) resamples both outlines by arc length to a common count and picks
the start vertex and direction with the least total squared distance.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

METHODS = ("linear", "intrinsic", "arap")


def as_outline(p, name: str = "outline") -> np.ndarray:
    p = np.asarray(p, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) < 3:
        raise InputError(f"{name} must be at least 3 points (N, 2), got shape {list(p.shape)}")
    if not np.all(np.isfinite(p)):
        raise InputError(f"{name} has a NaN or infinite point")
    return p


def resample(p: np.ndarray, n: int) -> np.ndarray:
    """n points around the closed outline p, starting at p[0], the same polygon: every vertex of p is
    kept and the n - len(p) new points are spread along the edges by their lengths (with fewer points
    than vertices, n points at equal arc-length steps)."""
    closed = np.vstack([p, p[:1]])
    lengths = np.linalg.norm(np.diff(closed, axis=0), axis=1)
    if not lengths.sum() > 0:
        raise InputError("an outline of zero length")
    m = len(p)
    if n < m:
        return resample_open(closed, n)
    # new points per edge by its length, the rest to the largest remainders (rounded, ties by edge order,
    # so that congruent outlines get the same distribution)
    share = np.round((n - m) * lengths / lengths.sum(), 9)
    extra = np.floor(share).astype(int)
    extra[np.argsort(-(share - extra), kind="stable")[: n - m - extra.sum()]] += 1
    out = []
    for i in range(m):
        f = np.arange(extra[i] + 1)[:, None] / (extra[i] + 1)
        out.append(closed[i] + f * (closed[i + 1] - closed[i]))
    return np.vstack(out)


def match(a: np.ndarray, b: np.ndarray, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Resample both to n points and rotate/reverse b's order to fit a best (least squares)."""
    n = n or max(len(a), len(b))
    ra, rb = resample(a, n), resample(b, n)
    best = None
    same_turn = [c for c in (rb, rb[::-1]) if np.sign(area(c)) == np.sign(area(ra))]
    for cand in same_turn or (rb, rb[::-1]):
        # Σ|a_i - b_{i+k}|² for every k at once: a circular cross-correlation by FFT
        corr = sum(np.real(np.fft.ifft(np.fft.fft(ra[:, c]).conj() * np.fft.fft(cand[:, c]))) for c in range(2))
        k = int(np.argmax(corr))
        cost = np.sum(ra**2) + np.sum(cand**2) - 2 * corr[k]
        if best is None or cost < best[0] - 1e-12:
            best = (cost, np.roll(cand, -k, axis=0))
    return ra, best[1]


def correspond(a, b, match_mode=None, pairs=None) -> tuple[np.ndarray, np.ndarray]:
    a, b = as_outline(a, "A"), as_outline(b, "B")
    if pairs is not None:
        return _by_pairs(a, b, np.asarray(pairs, dtype=int))
    if match_mode not in (None, "index", "auto"):
        raise InputError(f"unknown match {match_mode!r}; expected None, 'index' or 'auto'")
    if match_mode == "index" and len(a) != len(b):
        raise InputError(
            f"matching by index needs the same vertex count, but A has {len(a)} and B {len(b)}; "
            "'auto' resamples and aligns them",
            "match",
        )
    if match_mode == "auto" or len(a) != len(b):
        return match(a, b)
    return a, b


def _by_pairs(a, b, pairs):
    """Corresponding vertex pairs (i in A, j in B): the arcs between them resampled to equal counts."""
    if pairs.ndim != 2 or pairs.shape[1] != 2 or len(pairs) < 1:
        raise InputError("correspondences must be a list of [i, j] vertex index pairs")
    if pairs[:, 0].max() >= len(a) or pairs[:, 1].max() >= len(b) or pairs.min() < 0:
        raise InputError("a correspondence names a vertex that does not exist")
    out_a, out_b = [], []
    k = max(len(a), len(b))
    per = max(2, k // len(pairs))
    for (i0, j0), (i1, j1) in zip(pairs, np.roll(pairs, -1, axis=0)):
        arc_a = _arc(a, i0, i1)
        arc_b = _arc(b, j0, j1)
        out_a.append(resample_open(arc_a, per))
        out_b.append(resample_open(arc_b, per))
    return np.vstack(out_a), np.vstack(out_b)


def _arc(p, i0, i1):
    idx = [i0]
    i = i0
    while True:
        i = (i + 1) % len(p)
        idx.append(i)
        if i == i1:
            break
    return p[idx]


def resample_open(p, n):
    """n points of the open polyline p at equal arc-length steps, excluding its last point."""
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    targets = np.arange(n) * s[-1] / n
    return np.stack([np.interp(targets, s, p[:, k]) for k in range(2)], axis=1)


# --------------------------------------------------------------------------- blending
def blend(a, b, t, method: str = "linear", match=None, pairs=None) -> np.ndarray:
    """The outline at t (scalar: (N, 2); array of t: (len(t), N, 2))."""
    if method not in METHODS:
        raise InputError(f"unknown shape blending method {method!r}; expected one of {', '.join(METHODS)}")
    A, B = correspond(a, b, match, pairs)
    tt = np.atleast_1d(np.asarray(t, dtype=float))
    if method == "linear":
        out = (1 - tt)[:, None, None] * A + tt[:, None, None] * B
    elif method == "intrinsic":
        out = np.stack([_intrinsic(A, B, x) for x in tt])
    else:
        out = ARAP(A, B)(tt)
    return out[0] if np.ndim(t) == 0 else out


def _intrinsic(A, B, t):
    if np.sign(area(A)) != np.sign(area(B)):
        raise InputError(
            "intrinsic blending needs both outlines turning the same way (both counter-clockwise or both "
            "clockwise); reverse one, or use match='auto'"
        )
    ea, eb = np.roll(A, -1, 0) - A, np.roll(B, -1, 0) - B
    la, lb = np.linalg.norm(ea, axis=1), np.linalg.norm(eb, axis=1)
    pa, pb = np.arctan2(ea[:, 1], ea[:, 0]), np.arctan2(eb[:, 1], eb[:, 0])
    # edge directions: interpolate each turn the shorter way, keeping the sequence continuous
    dpa, dpb = np.diff(np.unwrap(pa)), np.diff(np.unwrap(pb))
    start = pa[0] + _wrap(pb[0] - pa[0]) * t
    phi = start + np.concatenate([[0.0], np.cumsum((1 - t) * dpa + t * dpb)])
    length = (1 - t) * la + t * lb
    d = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    # close the polygon with the least weighted change of lengths: ΔL_i = -L_i² d_i·λ
    w = np.maximum(length, 1e-12) ** 2
    gap = (length[:, None] * d).sum(axis=0)
    m = np.einsum("i,ij,ik->jk", w, d, d)
    lam = np.linalg.lstsq(m, gap, rcond=None)[0]
    length = length - w * (d @ lam)
    edges = length[:, None] * d
    pts = np.vstack([[0.0, 0.0], np.cumsum(edges, axis=0)[:-1]])
    centroid = (1 - t) * A.mean(axis=0) + t * B.mean(axis=0)
    return pts - pts.mean(axis=0) + centroid


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


class ARAP:
    """As-rigid-as-possible interpolation of two corresponding outlines, prefactored once."""

    def __init__(self, A: np.ndarray, B: np.ndarray):
        from scipy.sparse import coo_matrix, csr_matrix, vstack
        from scipy.sparse.linalg import factorized

        self.A, self.B = A, B
        self.tris = triangulate(A)
        n = len(A)
        rows, cols, vals = [], [], []
        self._local = []
        for k, (i, j, m) in enumerate(self.tris):
            P = np.stack([A[j] - A[i], A[m] - A[i]], axis=1)  # 2x2 edge matrix of the source triangle
            Q = np.stack([B[j] - B[i], B[m] - B[i]], axis=1)
            Pinv = np.linalg.inv(P)
            M = Q @ Pinv  # the triangle's affine map
            u, s, vt = np.linalg.svd(M)
            r = u @ vt
            if np.linalg.det(r) < 0:
                u[:, -1] *= -1
                r = u @ vt
            S = r.T @ M  # M = R S, S symmetric
            angle = np.arctan2(r[1, 0], r[0, 0])
            self._local.append((angle, S))
            # the fitted map of the in-between triangle is X Pinv, X = [x_j - x_i, x_l - x_i]:
            # rows of Pinv give the linear map from vertex positions to its columns
            g = np.zeros((2, 3))
            g[:, 1] = Pinv[0]
            g[:, 2] = Pinv[1]
            g[:, 0] = -Pinv[0] - Pinv[1]
            for col in range(2):
                for v, idx in enumerate((i, j, m)):
                    rows.append(2 * k + col)
                    cols.append(idx)
                    vals.append(g[col, v])
        self._G = coo_matrix((vals, (rows, cols)), shape=(2 * len(self.tris), n)).tocsr()
        # one more row pins the translation: the centroid moves linearly
        anchor = csr_matrix(np.full((1, n), 1.0 / n))
        self._Gx = vstack([self._G, anchor]).tocsr()
        try:
            self._solve = factorized((self._Gx.T @ self._Gx).tocsc())
        except RuntimeError:  # "Factor is exactly singular": some vertex is in no kept triangle
            raise InputError(
                "the outline cannot be morphed as-rigid-as-possible: its triangles leave a vertex out "
                "(is it self-intersecting?)"
            ) from None

    def __call__(self, t) -> np.ndarray:
        out = []
        for x in np.atleast_1d(t):
            targets = []
            for angle, S in self._local:
                c, s = np.cos(x * angle), np.sin(x * angle)
                Rt = np.array([[c, -s], [s, c]])
                targets.append(Rt @ ((1 - x) * np.eye(2) + x * S))
            T = np.array(targets)  # (m, 2, 2): rows of the fitted maps must equal these
            centroid = (1 - x) * self.A.mean(axis=0) + x * self.B.mean(axis=0)
            xy = []
            for dim in range(2):
                rhs = np.concatenate([T[:, dim, :].reshape(-1), [centroid[dim]]])
                xy.append(self._solve(self._Gx.T @ rhs))
            out.append(np.stack(xy, axis=1))
        return np.array(out)


def triangulate(p: np.ndarray) -> np.ndarray:
    """Triangles of the polygon p: Delaunay of its vertices, kept where inside the outline."""
    from scipy.spatial import Delaunay

    try:
        tri = Delaunay(p).simplices
    except Exception as e:  # scipy's QhullError: all points on a line, or repeated
        raise InputError(
            f"the outline cannot be triangulated ({type(e).__name__}: its points are degenerate)"
        ) from None
    tri = tri[inside(p, p[tri].mean(axis=1))]
    if len(tri) == 0:
        raise InputError("the outline could not be triangulated")
    # orient counter-clockwise
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    tri[cross < 0] = tri[cross < 0][:, [0, 2, 1]]
    return tri


def inside(polygon: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Which points lie inside the closed polygon (even–odd rule: a ray to +x crosses its edges an odd
    number of times), all points against all edges at once."""
    a = np.asarray(polygon, dtype=float)
    b = np.roll(a, -1, axis=0)
    x, y = (np.asarray(points, dtype=float)[:, None, k] for k in (0, 1))
    straddles = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        cross_x = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (straddles & (x < cross_x)).sum(axis=1) % 2 == 1


# --------------------------------------------------------------------------- measures
def area(p: np.ndarray) -> np.ndarray:
    """Signed area (shoelace) of outlines (..., N, 2)."""
    x, y = p[..., 0], p[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y, axis=-1)


def self_intersects(p: np.ndarray) -> bool:
    """True if two non-adjacent edges of the closed outline cross."""
    return self_intersections(p) > 0


def self_intersections(p: np.ndarray) -> int:
    """How many pairs of non-adjacent edges of the closed outline cross."""
    a, b = p, np.roll(p, -1, axis=0)
    n = len(p)
    i, j = np.triu_indices(n, 2)
    keep = ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]

    def orient(p1, p2, p3):
        return np.sign((p2[:, 0] - p1[:, 0]) * (p3[:, 1] - p1[:, 1]) - (p2[:, 1] - p1[:, 1]) * (p3[:, 0] - p1[:, 0]))

    o1, o2 = orient(a[i], b[i], a[j]), orient(a[i], b[i], b[j])
    o3, o4 = orient(a[j], b[j], a[i]), orient(a[j], b[j], b[i])
    return int(np.count_nonzero((o1 * o2 < 0) & (o3 * o4 < 0)))


def star(points: int = 8, outer: float = 2.0, inner: float = 0.8) -> np.ndarray:
    """The chapter's star: 2·points vertices A_0..A_15, alternately on two circles."""
    a = np.pi / 2 + np.arange(2 * points) * np.pi / points
    r = np.where(np.arange(2 * points) % 2 == 0, outer, inner)
    return np.c_[r * np.cos(a), r * np.sin(a)]


def sword() -> np.ndarray:
    """The chapter's sword: 16 vertices E_0..E_15 (blade tip first, then round the hilt)."""
    # counter-clockwise like the star: from the tip down the left side, back up the right
    return np.array(
        [
            [0, 2.6],
            [-0.25, 2.2],
            [-0.25, 0.2],
            [-1.0, 0.2],
            [-1.0, -0.1],
            [-0.25, -0.1],
            [-0.25, -1.1],
            [-0.15, -1.3],
            [0, -1.6],
            [0.15, -1.3],
            [0.25, -1.1],
            [0.25, -0.1],
            [1.0, -0.1],
            [1.0, 0.2],
            [0.25, 0.2],
            [0.25, 2.2],
        ],
        dtype=float,
    )


EXAMPLES = {"star": star, "sword": sword}


def blend_curves(P, Q, t, fit: str = "catmull-rom"):
    """The chapter's curve in-between: R_i = (1 - t) P_i + t Q_i, then the same fit as the keys.

    P and Q are the two key curves' points (control points for ``bezier``/``bspline``, points
    the curve passes through for ``catmull-rom``); returns the :class:`~inbetweener.path.Curve`
    fitted to R.
    """
    from ..path import Curve

    P, Q = np.asarray(P, dtype=float), np.asarray(Q, dtype=float)
    if P.shape != Q.shape:
        raise InputError(f"the two curves need the same number of points, got {len(P)} and {len(Q)}")
    R = (1 - t) * P + t * Q
    if fit == "catmull-rom":
        return Curve.catmull_rom(R, alpha=0.5)
    if fit == "bezier":
        return Curve.bezier(R, 3)
    if fit == "bspline":
        return Curve.bspline(R)
    raise InputError(f"unknown curve fit {fit!r}; expected 'catmull-rom', 'bezier' or 'bspline'")

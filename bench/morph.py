"""Image morphing: field (Beier–Neely) and mesh morphs of a 1024x1024 RGB pair, one in-between.

Field: 20 line pairs.  Ours evaluates the warp on a coarse grid of cell centres, upsamples it and
samples with OpenCV ``remap``; the peer is the way it is usually written, full resolution in numpy
with a Python loop over the line pairs and scipy ``map_coordinates``.  Mesh: 100 point pairs plus the
corners; the peer is scikit-image ``PiecewiseAffineTransform`` + ``warp``.  Both then dissolve.
Prints times, speed ratios and the PSNR of ours against the peer's image.
Run: `.venv/bin/python bench/morph.py`.
"""

from __future__ import annotations

import os
import sys

import numpy as np
from scipy.ndimage import gaussian_filter, map_coordinates

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
sys.path.insert(0, os.path.dirname(__file__))
from inbetweener.morph import image  # noqa: E402
from timing import best_times  # noqa: E402

SIZE, LINES, POINTS, T = 1024, 20, 100, 0.5


def test_image(rng) -> np.ndarray:
    """A photograph stand-in: smooth shading, hard-edged shapes and fine texture."""
    import cv2

    y, x = np.mgrid[0:SIZE, 0:SIZE] / SIZE
    img = np.stack([0.5 + 0.3 * np.sin(3 * x + c) * np.cos(2 * y - c) for c in range(3)], axis=-1)
    canvas = (img * 255).astype(np.uint8)
    for _ in range(60):
        color = tuple(int(c) for c in rng.integers(0, 256, 3))
        centre = tuple(int(c) for c in rng.integers(0, SIZE, 2))
        if rng.random() < 0.5:
            cv2.circle(canvas, centre, int(rng.integers(10, 90)), color, -1, lineType=cv2.LINE_AA)
        else:
            cv2.rectangle(
                canvas,
                centre,
                tuple(int(c) for c in np.add(centre, rng.integers(-120, 120, 2))),
                color,
                -1,
                lineType=cv2.LINE_AA,
            )
    img = canvas / 255.0 + gaussian_filter(rng.normal(0, 0.08, (SIZE, SIZE, 3)), (1.2, 1.2, 0))
    return np.clip(img, 0, 1)


def psnr(a, b) -> float:
    return float(10 * np.log10(1.0 / np.mean((a - b) ** 2)))


def field_warp_loop(img, lines_to, lines_from, a=1.0, b=2.0, p=0.5):
    """Beier–Neely as it is usually written: every pixel, one line pair at a time."""
    h, w = img.shape[:2]
    y, x = np.mgrid[0:h, 0:w].astype(float)
    X = np.stack([x, y], axis=-1)
    dsum, wsum = np.zeros_like(X), np.zeros((h, w))
    for (P, Q), (P0, Q0) in zip(lines_to, lines_from):
        d, d0 = Q - P, Q0 - P0
        perp, perp0 = np.array([-d[1], d[0]]), np.array([-d0[1], d0[0]])
        rel = X - P
        u = rel @ d / (d @ d)
        v = rel @ perp / np.linalg.norm(d)
        Xs = P0 + u[..., None] * d0 + v[..., None] * perp0 / np.linalg.norm(d0)
        dist = np.where(u < 0, np.linalg.norm(rel, axis=-1), np.where(u > 1, np.linalg.norm(X - Q, axis=-1), np.abs(v)))
        weight = (np.linalg.norm(d) ** p / (a + dist)) ** b
        dsum += (Xs - X) * weight[..., None]
        wsum += weight
    src = X + dsum / wsum[..., None]
    coords = np.stack([src[..., 1], src[..., 0]])
    return np.stack(
        [map_coordinates(img[..., c], coords, order=1, mode="nearest") for c in range(img.shape[-1])], axis=-1
    )


def field_peer(src, dst, lines):
    mid = (1 - T) * lines[:, 0] + T * lines[:, 1]
    return (1 - T) * field_warp_loop(src, mid, lines[:, 0]) + T * field_warp_loop(dst, mid, lines[:, 1])


def mesh_peer(src, dst, points):
    from skimage.transform import PiecewiseAffineTransform, warp

    corners = np.array([[0, 0], [SIZE - 1, 0], [0, SIZE - 1], [SIZE - 1, SIZE - 1]], dtype=float)
    P = np.concatenate([points, np.stack([corners, corners], axis=1)])
    mid = (1 - T) * P[:, 0] + T * P[:, 1]
    out = []
    for side, img in ((0, src), (1, dst)):
        tform = PiecewiseAffineTransform.from_estimate(mid, P[:, side])  # in-between coordinates -> input ones
        out.append(warp(img, tform, order=1, mode="edge"))
    return (1 - T) * out[0] + T * out[1]


def main() -> None:
    rng = np.random.default_rng(0)
    src, dst = test_image(rng), test_image(rng)

    # features that move by a smooth deformation (a turn, a scale and a swirl of up to ~40 px), as in a real pair
    def deform(p):
        c = p - SIZE / 2
        angle = 0.05 + 0.0002 * np.linalg.norm(c, axis=-1)
        r = np.stack([np.cos(angle), -np.sin(angle), np.sin(angle), np.cos(angle)], axis=-1).reshape(
            p.shape[:-1] + (2, 2)
        )
        return np.clip(SIZE / 2 + 0.95 * np.einsum("...ij,...j->...i", r, c), 0, SIZE - 1)

    starts = rng.uniform(100, SIZE - 100, (LINES, 2))
    ends = np.clip(starts + rng.normal(0, 60, (LINES, 2)), 0, SIZE - 1)
    a_lines = np.stack([starts, ends], axis=1)
    lines = np.stack([a_lines, deform(a_lines)], axis=1)
    a_points = np.concatenate([rng.uniform(120, SIZE - 120, (POINTS, 2))])
    points = np.stack([a_points, deform(a_points)], axis=1)

    print(f"image morph, {SIZE}x{SIZE} RGB, one in-between at t = {T}")
    for label, ours, peer, peer_name in (
        (
            f"field, {LINES} line pairs",
            lambda: image.morph(src, dst, T, "field", lines=lines),
            lambda: field_peer(src, dst, lines),
            "numpy loop over lines, full resolution",
        ),
        (
            f"mesh, {POINTS} point pairs",
            lambda: image.morph(src, dst, T, "mesh", points=points),
            lambda: mesh_peer(src, dst, points),
            "scikit-image PiecewiseAffineTransform + warp",
        ),
    ):
        t_ours, t_peer = best_times(ours, peer, 3)
        quality = psnr(ours(), peer())
        print(
            f"  {label:24s} ours {t_ours * 1e3:8.1f} ms   peer {t_peer * 1e3:8.1f} ms ({peer_name})"
            f"   speed ratio {t_peer / t_ours:6.1f}x   PSNR {quality:5.1f} dB"
        )


if __name__ == "__main__":
    main()

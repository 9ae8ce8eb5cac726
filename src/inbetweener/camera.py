"""The perspective camera and the projection of planar cards (leaves, petals, playing cards).

World coordinates are right-handed with y up (as in glTF and three.js).  The camera looks from
``eye`` toward ``target``; in camera coordinates x points right, y down and z forward (depth), so
that a point projects to the canvas pixel (cx + f x/z, cy + f y/z) with f = (H/2) / tan(fov/2)
(``fov`` is the vertical field of view).  A card is a planar shape drawn in its local (x right,
y down) coordinates, placed by a position p, a rotation R and a scale (sx, sy): the local point
(x, y) sits at p + R (sx x, -sy y, 0).  Its image is the homography H = K [V R e1 sx, -V R e2 sy,
V (p - eye)], which skia draws exactly (a 3x3 canvas matrix).
"""

from __future__ import annotations

import numpy as np

from .errors import InputError


def view_matrix(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """Rows right, down, forward: the rotation taking world directions into camera coordinates."""
    eye, target, up = (np.asarray(v, dtype=float) for v in (eye, target, up))
    forward = target - eye
    if np.linalg.norm(forward) == 0:
        raise InputError("the camera's position and look_at coincide")
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-12:
        raise InputError("the camera looks along its up vector; choose another 'up'")
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    return np.stack([right, down, forward])


def intrinsics(fov_degrees: float, width: float, height: float) -> np.ndarray:
    """K for a vertical field of view, principal point at the canvas centre."""
    if not 0 < fov_degrees < 180:
        raise InputError(f"the camera's fov must be between 0 and 180 degrees, got {fov_degrees:g}")
    f = (height / 2) / np.tan(np.radians(fov_degrees) / 2)
    return np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1.0]])


def project(points, K, V, eye) -> tuple[np.ndarray, np.ndarray]:
    """World points (..., 3) -> canvas pixels (..., 2) and their depths (...)."""
    cam = (np.asarray(points, dtype=float) - eye) @ V.T
    uvw = cam @ K.T
    return uvw[..., :2] / uvw[..., 2:], cam[..., 2]


def card_homography(K, V, eye, position, R, scale=(1.0, 1.0)) -> np.ndarray:
    """The 3x3 matrix taking a card's local (x, y, 1) to homogeneous canvas pixels; with positions
    (..., 3), rotations (..., 3, 3) and scales (..., 2) it gives (..., 3, 3), one per card (and K,
    V, eye may be stacked too: one camera per frame)."""
    position, R = np.asarray(position, dtype=float), np.asarray(R, dtype=float)
    scale = np.broadcast_to(np.asarray(scale, dtype=float), position.shape[:-1] + (2,))
    VR = V @ R  # (..., 3, 3): the card's axes in camera coordinates
    offset = np.einsum("...ij,...j->...i", V, position - eye)
    M = np.stack([VR[..., :, 0] * scale[..., :1], -VR[..., :, 1] * scale[..., 1:], offset], axis=-1)
    return K @ M


def card_normal(R) -> np.ndarray:
    """The card's front normal in world coordinates (toward its viewer when it is seen face-on)."""
    return np.asarray(R)[..., :, 2]

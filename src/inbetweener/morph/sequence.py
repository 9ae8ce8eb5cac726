"""Image in-betweens as a user asks for them: two image files, their correspondences from a file,
n frames at t = i/(n+1), as uint8 images ready to write."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..fileio import read_document
from . import image


def read_correspondences(path: str | Path, name: str, shape: tuple) -> np.ndarray:
    """``{"lines": [...]}`` (Beier–Neely line pairs) or ``{"points": [...]}`` (mesh point pairs) from a
    JSON or YAML file, checked against an image of ``shape``."""
    doc = read_document(path)
    if not isinstance(doc, dict) or name not in doc:
        raise InputError(f"expected {{'{name}': [...]}}", file=str(path))
    try:
        value = np.asarray(doc[name], dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected nested lists of numbers", file=str(path)) from None
    try:
        (image.check_lines if name == "lines" else image.check_points)(value, shape)
    except InputError as e:  # an InputError is a ValueError too: kept apart from the parse above
        raise e.at(name, file=str(path)) from None
    return value


def matched_pair(src: np.ndarray, dst: np.ndarray, fit: bool = False, dst_name: str | None = None):
    """The two images with the same channels, and (with ``fit``) the target resized to the source."""
    if src.shape[-1] != dst.shape[-1]:
        keep = min(src.shape[-1], dst.shape[-1])
        src, dst = src[..., :keep], dst[..., :keep]
    if src.shape != dst.shape:
        if not fit:
            raise InputError(f"the images differ in size ({src.shape[1]}x{src.shape[0]} and {dst.shape[1]}x{dst.shape[0]}); "
                             "the target can be resized to the source", "fit", file=dst_name)
        from PIL import Image

        im = Image.fromarray((dst * 255).round().astype(np.uint8)).resize((src.shape[1], src.shape[0]), Image.LANCZOS)
        dst = np.asarray(im, dtype=float) / 255.0
    return src, dst


def inbetween_images(src: np.ndarray, dst: np.ndarray, n: int, method: str = "dissolve", lines=None, points=None,
                     linear_light: bool = False) -> list[np.ndarray]:
    """The n in-betweens at t = i/(n+1) as uint8 images (the chapter's sequence, ends excluded)."""
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise InputError(f"expected at least 1 in-between, got {n!r}", "n")
    t = np.arange(1, n + 1) / (n + 1)
    frames = [image.morph(src, dst, x, method, lines=lines, points=points, linear_light=linear_light) for x in t]
    return [(f * 255).round().astype(np.uint8).squeeze() for f in frames]

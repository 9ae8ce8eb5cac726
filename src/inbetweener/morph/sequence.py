"""Image in-betweens as a user asks for them: two image files, their correspondences from a file,
n frames at t = i/(n+1), as uint8 images ready to write."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..fileio import read_document
from . import image


def read_outline(source: str, path_id: str | None = None, samples: int = 64) -> np.ndarray:
    """An outline (N, 2) from ``star`` / ``sword`` (the chapter's), an .svg file (its first <path>, or
    the one with id ``path_id``, sampled at ``samples`` points at equal distances), or a JSON / YAML
    file of points, ``{"points": [...]}`` or ``{"svg": path data}``."""
    from ..path import Curve
    from . import shape as sh

    if source in sh.EXAMPLES:
        return sh.EXAMPLES[source]()
    try:
        if Path(source).suffix.lower() == ".svg":
            return Curve.from_svg(_svg_path_data(source, path_id)).outline(samples)
        doc = read_document(source)
        if isinstance(doc, dict) and "svg" in doc:
            return Curve.from_svg(doc["svg"]).outline(int(doc.get("samples", samples)))
        return sh.as_outline(doc["points"] if isinstance(doc, dict) else doc)
    except (KeyError, TypeError, ValueError) as e:
        if isinstance(e, InputError):
            raise e.at(file=source) from None
        raise InputError(
            "expected a list of [x, y] points, {'points': [...]} or {'svg': path data}", file=source
        ) from None


def _svg_path_data(file: str, path_id: str | None) -> str:
    """The ``d`` of an SVG document's first <path> (or the one whose id is ``path_id``)."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.parse(file).getroot()
    except FileNotFoundError:
        raise InputError("no such file", file=file) from None
    except ET.ParseError as e:
        raise InputError(f"not an SVG document: {e}", file=file) from None
    paths = [el for el in root.iter() if el.tag.rsplit("}", 1)[-1] == "path" and el.get("d")]
    if path_id is not None:
        paths = [el for el in paths if el.get("id") == path_id]
    if not paths:
        raise InputError(f"no <path> with id {path_id!r}" if path_id else "the SVG has no <path> with data", file=file)
    return paths[0].get("d")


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
            raise InputError(
                f"the images differ in size ({src.shape[1]}x{src.shape[0]} and {dst.shape[1]}x{dst.shape[0]}); "
                "the target can be resized to the source",
                "fit",
                file=dst_name,
            )
        from PIL import Image

        im = Image.fromarray((dst * 255).round().astype(np.uint8)).resize((src.shape[1], src.shape[0]), Image.LANCZOS)
        dst = np.asarray(im, dtype=float) / 255.0
    return src, dst


def inbetween_images(
    src: np.ndarray,
    dst: np.ndarray,
    n: int,
    method: str = "dissolve",
    lines=None,
    points=None,
    linear_light: bool = False,
) -> list[np.ndarray]:
    """The n in-betweens at t = i/(n+1) as uint8 images (the chapter's sequence, ends excluded)."""
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise InputError(f"expected at least 1 in-between, got {n!r}", "n")
    t = np.arange(1, n + 1) / (n + 1)
    frames = [image.morph(src, dst, x, method, lines=lines, points=points, linear_light=linear_light) for x in t]
    return [(f * 255).round().astype(np.uint8).squeeze() for f in frames]

"""Drawing a scene's frame with skia: shapes with their animated transform, fill, stroke, opacity.

Coordinates are the scene's (x right, y down, in canvas units); an object is placed by
translate(position) · rotate(rotation°) · scale(scale) · translate(-anchor).
"""

from __future__ import annotations

import numpy as np

from ..color import parse_color
from ..errors import InputError

SHAPE_KINDS = ("rect", "ellipse", "polygon", "regular", "star", "path", "image")


def _skia():
    import skia

    return skia


def shape_path(shape: dict, outline: np.ndarray | None = None):
    """The skia.Path of a shape description in its local coordinates."""
    skia = _skia()
    p = skia.Path()
    if outline is not None:
        pts = np.asarray(outline, dtype=float)
        p.addPoly([skia.Point(float(x), float(y)) for x, y in pts], True)
        return p
    kind = shape.get("kind", "rect")
    if kind == "rect":
        w, h = float(shape.get("width", 100)), float(shape.get("height", 100))
        r = float(shape.get("radius", 0))
        rect = skia.Rect.MakeXYWH(-w / 2, -h / 2, w, h)
        p.addRRect(skia.RRect.MakeRectXY(rect, r, r)) if r else p.addRect(rect)
    elif kind == "ellipse":
        w, h = float(shape.get("width", 100)), float(shape.get("height", shape.get("width", 100)))
        p.addOval(skia.Rect.MakeXYWH(-w / 2, -h / 2, w, h))
    elif kind in ("regular", "star"):
        n = int(shape.get("sides", 5))
        r = float(shape.get("radius", 50))
        inner = float(shape.get("inner", r / 2)) if kind == "star" else r
        count = 2 * n if kind == "star" else n
        a = -np.pi / 2 + np.arange(count) * 2 * np.pi / count
        rad = np.where(np.arange(count) % 2 == 0, r, inner) if kind == "star" else np.full(count, r)
        p.addPoly([skia.Point(float(x), float(y)) for x, y in zip(rad * np.cos(a), rad * np.sin(a))], True)
    elif kind == "polygon":
        p.addPoly([skia.Point(float(x), float(y)) for x, y in shape["points"]], True)
    elif kind == "path":
        parsed = skia.Path.FromSVGString(shape["svg"])
        if parsed is None:
            raise InputError("skia could not read the SVG path data")
        p = parsed
    else:
        raise InputError(f"unknown shape kind {kind!r}; expected one of {', '.join(SHAPE_KINDS)}")
    return p


def _color(value, opacity: float):
    skia = _skia()
    rgba = np.clip(np.asarray(value if not isinstance(value, str) else parse_color(value), dtype=float), 0, 1)
    if rgba.shape[-1] == 3:
        rgba = np.append(rgba, 1.0)
    return skia.Color4f(float(rgba[0]), float(rgba[1]), float(rgba[2]), float(rgba[3] * opacity))


def _draw_image(canvas, obj, shape, t, opacity):
    """A sprite centred on the object's origin (or the blend of its morph track), scaled to width/height."""
    skia = _skia()
    from ..morph.imagetrack import load_image

    morph = obj.tracks.get("morph")
    pixels = morph.frame(t) if morph is not None and hasattr(morph, "frame") else load_image(shape["src"])
    rgba = np.ascontiguousarray((np.clip(pixels, 0, 1) * 255).round().astype(np.uint8))
    h, w = rgba.shape[:2]
    img = skia.Image.fromarray(rgba, colorType=skia.ColorType.kRGBA_8888_ColorType, alphaType=skia.AlphaType.kUnpremul_AlphaType)
    dw, dh = float(shape.get("width", w)), float(shape.get("height", shape.get("width", w) * h / w))
    paint = skia.Paint(AntiAlias=True, Alphaf=opacity)
    canvas.drawImageRect(img, skia.Rect.MakeXYWH(-dw / 2, -dh / 2, dw, dh), skia.SamplingOptions(skia.FilterMode.kLinear), paint)


def draw_frame(scene, t: float, scale: float = 1.0) -> np.ndarray:
    """The frame at time t as an (H, W, 4) uint8 RGBA array (straight alpha)."""
    skia = _skia()
    canvas_spec = scene.canvas
    width, height = int(round(canvas_spec["width"] * scale)), int(round(canvas_spec["height"] * scale))
    surface = skia.Surface(width, height)
    canvas = surface.getCanvas()
    canvas.clear(_color(canvas_spec.get("background", "#ffffff"), 1.0))
    canvas.scale(scale, scale)
    tt = np.array([t])
    drawn = []
    for obj in scene.objects:
        if obj.shape is None:
            continue
        props = {name: tr(tt)[0] for name, tr in obj.tracks.items()}
        drawn.append((float(props.get("z", obj.shape.get("z", 0))), obj, props))
    for _, obj, props in sorted(drawn, key=lambda d: d[0]):
        shape = obj.shape
        position = np.asarray(props.get("position", shape.get("position", [0, 0])), dtype=float)
        rotation = float(props.get("rotation", shape.get("rotation", 0)))
        sc = np.broadcast_to(np.asarray(props.get("scale", shape.get("scale", 1)), dtype=float), (2,))
        anchor = np.asarray(props.get("anchor", shape.get("anchor", [0, 0])), dtype=float)
        opacity = float(np.clip(props.get("opacity", shape.get("opacity", 1)), 0, 1))
        canvas.save()
        canvas.translate(float(position[0]), float(position[1]))
        canvas.rotate(rotation)
        canvas.scale(float(sc[0]), float(sc[1]))
        canvas.translate(float(-anchor[0]), float(-anchor[1]))
        if shape.get("kind") == "image":
            _draw_image(canvas, obj, shape, t, opacity)
            canvas.restore()
            continue
        path = shape_path(shape, props.get("outline"))
        fill = props.get("fill", shape.get("fill", "#3366cc"))
        if fill is not None:
            canvas.drawPath(path, skia.Paint(Color4f=_color(fill, opacity), AntiAlias=True, Style=skia.Paint.kFill_Style))
        stroke = props.get("stroke", shape.get("stroke"))
        width_s = float(props.get("stroke_width", shape.get("stroke_width", 0)))
        if stroke is not None and width_s > 0:
            paint = skia.Paint(Color4f=_color(stroke, opacity), AntiAlias=True, Style=skia.Paint.kStroke_Style, StrokeWidth=width_s)
            canvas.drawPath(path, paint)
        canvas.restore()
    image = surface.makeImageSnapshot()
    return image.toarray(colorType=skia.ColorType.kRGBA_8888_ColorType, alphaType=skia.AlphaType.kUnpremul_AlphaType)

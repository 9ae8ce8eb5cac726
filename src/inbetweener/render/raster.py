"""Drawing a scene's frame with skia: shapes, sprites, text and groups, flat or as cards in 3-D.

Flat objects use the scene's canvas coordinates (x right, y down); an object is placed by
translate(position) · rotate(rotation°) · scale(scale) · translate(-anchor), and a child of a
group by its parent's placement followed by its own.  Siblings are drawn in order of ``z``
(ties: file order).  An object with a 3-D ``position`` or an ``orientation`` track is a *card*:
its shape lies in a plane of the world and is drawn through the camera's projective transform
(see :mod:`.camera`).  Cards are depth-sorted back to front and drawn as one layer at z = 0
among the top-level flat objects.  A group with opacity < 1 is composited as one layer, as in SVG.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .. import camera as cam
from ..channels.protocol import Channel
from ..color import is_gradient, parse_color
from ..errors import InputError
from ..lru import LRU
from ..rotation.convert import to_matrix
from ..scene.compile import is_card


def _skia():
    import skia

    return skia


@lru_cache(maxsize=1)
def typeface():
    """The bundled DejaVu Sans, for labels drawn beside frames (a contact sheet's)."""
    from ..path.glyphs import FONT

    # through a font manager of no system fonts: skia's default one starts its bundled fontconfig,
    # which reads the system's configuration and warns on newer syntax ("unknown element reset-dirs")
    return _skia().FontMgr.New_Custom_Empty().makeFromFile(str(FONT))


def skia_path(outline):
    """The skia.Path of an Outline (see :mod:`inbetweener.path.outline`)."""
    skia = _skia()
    p = skia.Path()
    for c in outline.contours:
        if c.is_polygon and c.closed:  # the usual: one call
            p.addPoly([skia.Point(float(x), float(y)) for x, y in c.points], True)
            continue
        p.moveTo(float(c.points[0, 0]), float(c.points[0, 1]))
        for verb, q, w in c.segments():
            if verb == "L":
                p.lineTo(float(q[1, 0]), float(q[1, 1]))
            elif verb == "C":
                p.cubicTo(*(float(v) for v in q[1:].ravel()))
            elif verb == "Q":
                p.quadTo(*(float(v) for v in q[1:].ravel()))
            else:
                p.conicTo(*(float(v) for v in q[1:].ravel()), float(w))
        if c.closed:
            p.close()
    return p


def shape_path(shape, outline: np.ndarray | None = None):
    """The skia.Path of a shape (a :mod:`inbetweener.model.shapes` model) in its local coordinates,
    from an animated outline (N, 2) when given, else the shape's own (None for images and groups)."""
    from ..path.outline import Outline

    geometry = Outline.polygon(outline) if outline is not None else shape.outline()
    return None if geometry is None else skia_path(geometry)


@lru_cache(maxsize=1024)
def _parsed(text: str) -> tuple[float, ...]:
    return tuple(float(c) for c in parse_color(text))


def _rgba(value, opacity: float = 1.0, shade: float = 1.0) -> tuple[float, float, float, float]:
    c = _parsed(value) if isinstance(value, str) else [min(max(float(x), 0.0), 1.0) for x in np.ravel(value)]
    a = c[3] if len(c) > 3 else 1.0
    return (c[0] * shade, c[1] * shade, c[2] * shade, a * opacity)


def _paint(value, opacity: float, shade: float = 1.0, **kw):
    skia = _skia()
    return skia.Paint(Color4f=skia.Color4f(*_rgba(value, opacity, shade)), AntiAlias=True, **kw)


# (id(key object), extra) -> (key object, value); the key objects are kept alive (so an id is never
# reused while cached), so the cache is bounded
_CACHE = LRU(512)


def _cached(key_object, extra, make):
    key = (id(key_object), extra)
    hit = _CACHE.get(key)
    if hit is None or hit[0] is not key_object:
        hit = _CACHE.put(key, (key_object, make()))
    return hit[1]


def static_path(shape):
    """shape_path of a shape without an animated outline, built once."""
    return _cached(shape, None, lambda: shape_path(shape))


MAX_PIXELS = 1 << 26  # of one frame (67 Mpx: 8K is 33)


def frame_size(scene, scale: float = 1.0) -> tuple[int, int]:
    """Width and height in pixels of the scene's frames at ``scale`` (at least 1 x 1, at most MAX_PIXELS)."""
    w, h = max(1, int(round(scene.canvas.width * scale))), max(1, int(round(scene.canvas.height * scale)))
    if w * h > MAX_PIXELS:
        raise InputError(
            f"a frame of {w}x{h} pixels is larger than the {MAX_PIXELS:,} pixels a frame may have", "scale"
        )
    return w, h


def transparent(scene) -> bool:
    """Whether the canvas's background lets anything through (a color with alpha < 1)."""
    spec = scene.canvas.background
    return any(_rgba(c)[3] < 1 for c in (spec if is_gradient(spec) else [spec]))


def _background(scene, scale: float) -> np.ndarray:
    """The canvas before anything is drawn, (H, W, 4) premultiplied RGBA, made once per size: a color,
    or for a list of colors a vertical gradient from the top down."""
    skia = _skia()
    spec = scene.canvas.background

    def make():
        w, h = frame_size(scene, scale)
        pixels = np.zeros((h, w, 4), np.uint8)
        surface = skia.Surface(
            pixels, colorType=skia.ColorType.kRGBA_8888_ColorType, alphaType=skia.AlphaType.kPremul_AlphaType
        )
        canvas = surface.getCanvas()
        if is_gradient(spec):
            colors = [skia.Color4f(*_rgba(c)).toColor() for c in spec]
            shader = skia.GradientShader.MakeLinear([skia.Point(0, 0), skia.Point(0, h)], colors)
            canvas.drawPaint(skia.Paint(Shader=shader))
        else:
            canvas.clear(skia.Color4f(*_rgba(spec)))
        surface.flushAndSubmit()
        pixels.setflags(write=False)
        return pixels

    return _cached(spec, frame_size(scene, scale), make)


def _draw_image(canvas, obj, shape, t, opacity):
    """A sprite centred on the object's origin (or the blend of its morph track), at the shape's size."""
    skia = _skia()
    from ..fileio import read_rgba as load_image

    morph: Channel | None = obj.tracks.get("morph")
    pixels = morph.frame(t) if morph is not None and morph.kind == "image" else load_image(shape.src)
    rgba = np.ascontiguousarray((np.clip(pixels, 0, 1) * 255).round().astype(np.uint8))
    h, w = rgba.shape[:2]
    img = skia.Image.fromarray(
        rgba, colorType=skia.ColorType.kRGBA_8888_ColorType, alphaType=skia.AlphaType.kUnpremul_AlphaType
    )
    dw, dh = shape.size(w, h)
    paint = skia.Paint(AntiAlias=True, Alphaf=opacity)
    canvas.drawImageRect(
        img, skia.Rect.MakeXYWH(-dw / 2, -dh / 2, dw, dh), skia.SamplingOptions(skia.FilterMode.kLinear), paint
    )


class _Frame:
    """Frame ``i`` of a batch: the baked arrays of every property (see
    :func:`inbetweener.scene.bake_batch`), read at row i, and the camera if there is one."""

    def __init__(self, scene, t: float, batch: dict, i: int, camera: dict | None, window: dict):
        self.t, self.batch, self.i = t, batch, i
        self.window = (
            window  # shared by the frames evaluated together: {"frames": [...]}, and what is computed for all of them
        )
        self.paths: dict = {}  # skia paths by object id, see _path_of
        self.camera = None
        if camera is not None:
            eye = camera["position"][i]
            V = cam.view_matrix(eye, camera["look_at"][i], camera["up"][i])
            K = cam.intrinsics(float(camera["fov"][i]), scene.canvas.width, scene.canvas.height)
            self.camera = (K, V, eye)

    @staticmethod
    def at(scene, times) -> list[_Frame]:
        """Frames at many times, every channel evaluated once over all of them (array in, array out)."""
        from ..scene.bake import bake_batch, bake_camera

        tt = np.asarray(times, dtype=float)
        batch = bake_batch(scene, tt)
        camera = bake_camera(scene, tt)
        window: dict = {}
        window["frames"] = [_Frame(scene, float(t), batch, i, camera, window) for i, t in enumerate(tt)]
        return window["frames"]

    def has(self, obj, name: str) -> bool:
        return name in self.batch[obj.id]

    def get(self, obj, name: str):
        """The property at this frame: its channel's value, else the shape's static value."""
        values = self.batch[obj.id].get(name)
        return values[self.i] if values is not None else getattr(obj.shape, name)


def _draw_object(canvas, scene, frame: _Frame, obj, flat: bool = True, shade: float = 1.0, back: bool = False) -> None:
    """The object in its parent's coordinates, then its children (sorted by z) in its own.  Cards are
    drawn with flat=False (their placement is the projective transform), a shading factor, and
    whether it is their back that faces the camera."""
    # plain floats here, not small numpy arrays: this runs for every object of every frame
    skia = _skia()
    shape = obj.shape
    opacity = min(max(float(frame.get(obj, "opacity")), 0.0), 1.0)
    rotation = float(frame.get(obj, "rotation"))
    canvas.save()
    if flat:
        x, y = _pair(frame.get(obj, "position"))
        canvas.translate(x, y)
    canvas.rotate(rotation)
    if flat:
        canvas.scale(*_pair(frame.get(obj, "scale")))
    ax, ay = _pair(frame.get(obj, "anchor"))
    canvas.translate(-ax, -ay)
    children = _cached(
        scene, ("drawn children", obj.id), lambda: [c for c in scene.children(obj.id) if c.shape is not None]
    )
    layered = bool(children) and opacity < 1
    if layered:  # the group fades as a whole: children composited together, then faded
        canvas.saveLayer(None, skia.Paint(Alphaf=opacity))
    own = 1.0 if layered else opacity
    if shape.kind == "image":
        _draw_image(canvas, obj, shape, frame.t, own)
    elif (path := _path_of(obj, frame)) is not None:  # every kind with an outline, text included
        fill = frame.get(obj, "fill")
        if back and shape.back is not None:
            fill = shape.back
        if fill is not None:
            canvas.drawPath(path, _paint(fill, own, shade, Style=skia.Paint.kFill_Style))
        stroke = frame.get(obj, "stroke")
        width = float(frame.get(obj, "stroke_width"))
        if stroke is not None and width > 0:
            canvas.drawPath(path, _paint(stroke, own, shade, Style=skia.Paint.kStroke_Style, StrokeWidth=width))
    for child in sorted(children, key=lambda c: float(frame.get(c, "z"))):
        _draw_object(canvas, scene, frame, child)
    if layered:
        canvas.restore()
    canvas.restore()


def _pair(v) -> tuple[float, float]:
    """A number or the first two of a vector, as two floats (a scale of 2 is (2, 2))."""
    if isinstance(v, (list, tuple)) or (isinstance(v, np.ndarray) and v.ndim):  # the usual: no np.ndim per call
        return float(v[0]), float(v[1])
    return float(v), float(v)


def _path_of(obj, frame: _Frame):
    """The object's skia.Path at this frame: from its animated outline (an ``outline`` track, or
    ``morph``, the same thing by the morph's name), else its static shape, built once.  Paths are
    kept for the frame too, since cards ask for their bounds before they are drawn."""
    if obj.id not in frame.paths:
        name = "outline" if frame.has(obj, "outline") else "morph"
        value = frame.get(obj, name) if frame.has(obj, name) else None
        frame.paths[obj.id] = (
            shape_path(obj.shape, value) if value is not None and np.ndim(value) == 2 else static_path(obj.shape)
        )
    return frame.paths[obj.id]


def _card_transforms(frame: _Frame, cards: list) -> list:
    """For each card: its homography (skia.Matrix), depth, shading factor and whether its back faces
    the camera; None for a card any of which is behind the camera.  Computed for all the frames
    evaluated with this one at once (see :func:`_place_cards`)."""
    placed = frame.window.get("cards")
    if placed is None:
        placed = frame.window["cards"] = _place_cards(frame.window["frames"], cards)
    return placed[frame.i]


def _place_cards(frames: list[_Frame], cards: list) -> list[list]:
    """:func:`_card_transforms` of every frame of ``frames`` (one evaluation), as arrays (frames, cards, ...)."""
    skia = _skia()
    if not cards:
        return [[] for _ in frames]
    if frames[0].camera is None:
        raise InputError(
            f"object {cards[0].id!r} is a card in 3-D (a 3-D position or an orientation); the scene needs a 'camera'"
        )
    T = len(frames)
    K, V, eye = (np.stack([f.camera[j] for f in frames]) for j in range(3))  # (T, 3, 3), (T, 3, 3), (T, 3)
    K, V, eye = K[:, None], V[:, None], eye[:, None]  # against (T, C, ...)
    positions = np.stack([_card_positions(o, frames) for o in cards], axis=1)  # (T, C, 3)
    R = to_matrix(np.stack([_card_quaternions(o, frames) for o in cards], axis=1))
    scales = np.stack([_card_scales(o, frames) for o in cards], axis=1)
    H = cam.card_homography(K, V, eye, positions, R, scales)  # (T, C, 3, 3)
    lo, t, r, b = np.moveaxis(np.stack([_card_bounds(o, frames) for o in cards], axis=1), -1, 0)  # each (T, C)
    one = np.ones_like(lo)
    corners = np.stack(
        [np.stack(c, axis=-1) for c in ((lo, t, one), (r, t, one), (lo, b, one), (r, b, one))], axis=-2
    )  # (T, C, 4, 3)
    w = np.einsum("...ij,...kj->...ki", H, corners)[..., 2]
    depth = np.einsum("...j,...j->...", positions - eye, V[..., 2, :])
    to_camera = eye - positions
    facing = np.einsum("...i,...i->...", cam.card_normal(R), to_camera) / np.maximum(
        np.linalg.norm(to_camera, axis=-1), 1e-12
    )
    strength = np.array([float(o.shape.shade) for o in cards])
    shade = 1 - strength + strength * np.abs(facing)
    behind = (w <= 1e-6 * K[..., 0, 0, None]).any(axis=-1)  # some of the card is behind the camera
    scale22 = H[..., 2, 2, None, None]
    m = (
        np.where(np.abs(scale22) > 1e-12, H / np.where(scale22 == 0, 1.0, scale22), H)
        .reshape(T, len(cards), 9)
        .tolist()
    )
    depth, shade, back, behind = depth.tolist(), shade.tolist(), (facing < 0).tolist(), behind.tolist()
    return [
        [
            None if behind[i][k] else (skia.Matrix.MakeAll(*m[i][k]), depth[i][k], shade[i][k], back[i][k])
            for k in range(len(cards))
        ]
        for i in range(T)
    ]


def _card_positions(obj, frames: list[_Frame]) -> np.ndarray:
    """A card's position at every frame, (T, 3): its track's or its shape's; the origin of the world
    where neither gives one."""
    f, T = frames[0], len(frames)
    if f.has(obj, "position"):
        p = np.asarray(f.batch[obj.id]["position"], dtype=float)
        ok = p.shape == (T, 3)
    else:
        p = np.asarray(
            f.get(obj, "position") if "position" in obj.shape.model_fields_set else (0.0, 0.0, 0.0), dtype=float
        )
        ok = p.shape == (3,)
    if not ok:
        raise InputError(f"object {obj.id!r}: a card's position must be [x, y, z]")
    return np.broadcast_to(p, (T, 3))


def _card_quaternions(obj, frames: list[_Frame]) -> np.ndarray:
    """A card's orientation at every frame, (T, 4) quaternions; none is the identity."""
    f = frames[0]
    q = f.batch[obj.id]["orientation"] if f.has(obj, "orientation") else f.get(obj, "orientation")
    return np.broadcast_to(np.asarray([1.0, 0, 0, 0] if q is None else q, dtype=float), (len(frames), 4))


def _card_scales(obj, frames: list[_Frame]) -> np.ndarray:
    """A card's scale at every frame as (sx, sy), (T, 2): a number scales both (see :func:`_pair`)."""
    f = frames[0]
    if not f.has(obj, "scale"):
        return np.broadcast_to(np.array(_pair(f.get(obj, "scale"))), (len(frames), 2))
    v = np.asarray(f.batch[obj.id]["scale"], dtype=float).reshape(len(frames), -1)
    return v[:, [0, 0]] if v.shape[1] == 1 else v[:, :2]


def _card_bounds(obj, frames: list[_Frame]) -> np.ndarray:
    """The card's outline's bounds (left, top, right, bottom) at every frame, (T, 4): once for a static shape."""
    if frames[0].has(obj, "outline") or frames[0].has(obj, "morph"):
        return np.array([_bounds(_path_of(obj, f)) for f in frames])
    return np.broadcast_to(np.array(_bounds(_path_of(obj, frames[0]))), (len(frames), 4))


def _bounds(path) -> tuple:
    if path is None:
        return (-50.0, -50.0, 50.0, 50.0)
    r = path.getBounds()
    return (r.left(), r.top(), r.right(), r.bottom())


def draw_frame(scene, t: float, scale: float = 1.0, motion_blur: int = 1, shutter: float = 0.5) -> np.ndarray:
    """The frame at time t as an (H, W, 4) uint8 RGBA array (straight alpha).  With motion_blur = N > 1,
    the mean of N renders at sub-frame times spread over ``shutter`` frames centred on t."""
    return draw_frames(scene, [t], scale, motion_blur, shutter)[0]


def draw_frames(scene, times, scale: float = 1.0, motion_blur: int = 1, shutter: float = 0.5) -> list[np.ndarray]:
    """draw_frame at each of ``times``; the tracks are evaluated once for all of them."""
    return list(iter_frames(scene, times, scale, motion_blur, shutter))


def iter_frames(scene, times, scale: float = 1.0, motion_blur: int = 1, shutter: float = 0.5):
    """draw_frames one frame at a time: a caller that converts each frame (to yuv420p) and lets it go
    draws the next one into the same memory, not into fresh pages."""
    for sub in evaluate_frames(scene, times, motion_blur, shutter):
        yield draw_evaluated(scene, sub, scale)


def evaluate_frames(scene, times, motion_blur: int = 1, shutter: float = 0.5) -> list[list[_Frame]]:
    """Every channel evaluated once over all ``times`` (array in, array out): for each time, its
    sub-frames to draw (one, or with motion_blur = N > 1 N spread over ``shutter`` frames centred on it)."""
    n = max(1, int(motion_blur))
    offsets = ((np.arange(n) + 0.5) / n - 0.5) * shutter / scene.fps if n > 1 else np.zeros(1)
    sub = (np.asarray(times, dtype=float)[:, None] + offsets).ravel()
    frames = _Frame.at(scene, sub)
    return [frames[k * n : (k + 1) * n] for k in range(len(times))]


def draw_evaluated(scene, sub: list[_Frame], scale: float = 1.0) -> np.ndarray:
    """One frame from its evaluated sub-frames (see :func:`evaluate_frames`): drawn, or the mean of
    their drawings (premultiplied) for motion blur."""
    if len(sub) == 1:
        return _draw(scene, sub[0], scale)
    acc = None
    for frame in sub:
        img = _draw(scene, frame, scale).astype(np.float64)
        img[..., :3] *= img[..., 3:] / 255.0  # average premultiplied colors
        acc = img if acc is None else acc + img
    acc /= len(sub)
    alpha = acc[..., 3:]
    acc[..., :3] = np.where(alpha > 0, acc[..., :3] * 255.0 / np.maximum(alpha, 1e-9), 0)
    return np.clip(np.round(acc), 0, 255).astype(np.uint8)


def _split_cards(scene) -> tuple[list, list]:
    """The top-level objects to draw: the flat ones and the cards, each in file order."""
    top = [o for o in scene.children(None) if o.shape is not None]
    return [o for o in top if not is_card(o)], [o for o in top if is_card(o)]


def _draw(scene, frame: _Frame, scale: float) -> np.ndarray:
    skia = _skia()
    # skia draws straight into this array (premultiplied RGBA), which starts as the background
    pixels = _background(scene, scale).copy()
    surface = skia.Surface(
        pixels, colorType=skia.ColorType.kRGBA_8888_ColorType, alphaType=skia.AlphaType.kPremul_AlphaType
    )
    canvas = surface.getCanvas()
    canvas.scale(scale, scale)
    flat, cards = _cached(scene, "layers", lambda: _split_cards(scene))
    placed = [(tf, o) for tf, o in zip(_card_transforms(frame, cards), cards) if tf is not None]
    placed.sort(key=lambda item: -item[0][1])  # far to near
    layers = [(float(frame.get(o, "z")), 0, i, o) for i, o in enumerate(flat)]
    layers.append((0.0, 1, 0, None))  # the cards' layer, above flat objects of z = 0
    for z, _, _, obj in sorted(layers, key=lambda item: item[:3]):
        if obj is not None:
            _draw_object(canvas, scene, frame, obj)
            continue
        for (matrix, _, shade, back), card in placed:
            canvas.save()
            canvas.concat(matrix)
            _draw_object(canvas, scene, frame, card, flat=False, shade=shade, back=back)
            canvas.restore()
    surface.flushAndSubmit()
    del canvas, surface
    if not _cached(scene.canvas.background, "transparent", lambda: transparent(scene)):
        return pixels  # drawn over an opaque background (source-over only), every pixel stays opaque
    alpha = pixels[..., 3]
    if (alpha < 255).any():  # a background that is not opaque: back to straight alpha where it shows
        seen = (alpha > 0) & (alpha < 255)
        a = alpha[seen].astype(np.float64)[:, None]
        pixels[seen, :3] = np.clip(np.round(pixels[seen, :3] * 255.0 / a), 0, 255).astype(np.uint8)
    return pixels

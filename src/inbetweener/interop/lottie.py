"""A 2-D scene as a Lottie animation (``export SCENE -o anim.json``, plain JSON).

Each drawn object becomes a shape layer (children parented to their group's layer): its outline as
Lottie paths (lines and cubic Béziers; conics and quadratics raised to cubics), fill and stroke, and
the transform ``ks`` — anchor, position, rotation (degrees), scale (percent), opacity (0–100) —,
which Lottie applies as T(position) · R(rotation) · S(scale) · T(-anchor), our own placement.
Keyframes carry the segment's easing as Lottie's normalized handles (``o``/``i``): straight segments,
CSS easings and the Bézier and cubic-in-time segments of number tracks exactly (one easing per
property: scalar, also on position, as Lottie wants for spatial keys), holds as ``h: 1``.  Lottie
has no extrapolation and eases vectors as a whole, so the rest — vectors' curves, eases on curves,
paths, other color spaces, handles that span the whole interval (lottie-web's solver is off by up
to 8e-2 there) — is resampled within the tolerance, as linear keyframes.
"""

from __future__ import annotations

import re

import numpy as np

from ..channels.protocol import Channel
from ..easing import CSS_KEYWORDS
from ..errors import InputError
from .keyframes import keyed, require_flat, standard_easing
from .resample import resample_track

VERSION = "5.7.0"
NAMED = {**CSS_KEYWORDS, "linear": (0.0, 0.0, 1.0, 1.0)}
# a shape group's own transform, which ours never moves (the layer's ks places it)
_UNMOVED = {
    "ty": "tr",
    "p": {"a": 0, "k": [0, 0]},
    "a": {"a": 0, "k": [0, 0]},
    "s": {"a": 0, "k": [100, 100]},
    "r": {"a": 0, "k": 0},
    "o": {"a": 0, "k": 100},
}
_BEZIER = re.compile(r"^cubic-bezier\(([^,]+),([^,]+),([^,]+),([^)]+)\)$")


def _handles(easing: str):
    """(hold?, (x1, y1, x2, y2)) of a standard easing, or None where Lottie cannot hold it exactly."""
    if easing == "steps(1, end)":
        return True, None
    e = easing.replace(" ", "")
    if e in NAMED:
        h = NAMED[e]
    else:
        m = _BEZIER.match(e)
        if not m:
            return None
        h = tuple(float(x) for x in m.groups())
    if h[0] > 0.9 and h[2] < 0.1:
        return None  # lottie-web's solver strays where the handles span the whole interval
    return False, h


def _lottie_value(prop: str, v) -> list[float]:
    v = np.asarray(v, dtype=float).reshape(-1)
    if prop == "p" or prop == "a":
        return [float(v[0]), float(v[1]), 0.0]
    if prop == "s":
        s = np.broadcast_to(v, (2,)) if v.size == 1 else v[:2]
        return [float(s[0] * 100), float(s[1] * 100), 100.0]
    if prop == "o":
        return [float(v[0] * 100)]
    if prop == "c":
        return [float(x) for x in np.clip(v[:4], 0, 1)]
    return [float(v[0])]


def _static(value: list[float]) -> dict:
    """A property that does not move: a number for scalar ones (rotation, opacity), else the list."""
    return {"a": 0, "k": value[0] if len(value) == 1 else value}


def _keyframes(tr: Channel, prop: str, fps: float, duration: float, tolerance: float):
    """(animated property, exact?, worst error)."""
    t = np.asarray(tr.times, dtype=float)
    form = keyed(tr)
    if form is not None:
        inner, values = form
        forms = [standard_easing(inner, i) for i in range(len(t) - 1)]
        forms = [_handles(f) if f is not None else None for f in forms]
        if all(f is not None for f in forms):
            keys = []
            for i in range(len(t)):
                k = {"t": float(t[i] * fps), "s": _lottie_value(prop, values[i])}
                if i < len(forms):
                    hold, h = forms[i]
                    if hold:
                        k["h"] = 1
                    else:
                        k["o"], k["i"] = {"x": [h[0]], "y": [h[1]]}, {"x": [h[2]], "y": [h[3]]}
                keys.append(k)
            return ({"a": 1, "k": keys} if len(keys) > 1 else _static(keys[0]["s"])), True, None

    times, vals, worst = resample_track(tr, duration, fps, tolerance)
    keys = [
        {"t": float(a * fps), "s": _lottie_value(prop, v), "o": {"x": [0.0], "y": [0.0]}, "i": {"x": [1.0], "y": [1.0]}}
        for a, v in zip(times, vals)
    ]
    keys[-1].pop("o")
    keys[-1].pop("i")
    return {"a": 1, "k": keys}, False, worst


def _fate(prop: dict, exact: bool, worst) -> tuple:
    """How a track went into an animated property, for the report: (how, keys, worst error)."""
    return "exact" if exact else "resampled", len(prop["k"]) if prop["a"] else 1, worst


def _contours(outline) -> list[dict]:
    """Lottie bezier shapes ({c, v, i, o}) of an Outline: one per contour, every segment a cubic."""
    out = []
    for pts, closed in outline.cubic_contours():
        v = pts[0::3]
        o = [list(pts[3 * j + 1] - pts[3 * j]) for j in range(len(v) - 1)] + [[0.0, 0.0]]
        i = [[0.0, 0.0]] + [list(pts[3 * j + 2] - pts[3 * j + 3]) for j in range(len(v) - 1)]
        if closed and len(v) > 1 and np.allclose(v[-1], v[0]):  # the closing point repeats the first
            i[0] = i.pop()
            v, o = v[:-1], o[:-1]
        if len(v) > 1:
            out.append({"c": bool(closed), "v": [list(map(float, p)) for p in v], "i": i, "o": o})
    return out


class _Product:
    """Opacities multiplied: the object's own and its groups' (tracks or numbers), as a track."""

    def __init__(self, factors):
        self.factors = factors
        self.times = np.unique(np.concatenate([np.asarray(f.times, float) for f in factors if callable(f)]))

    def __call__(self, t):
        out = np.ones(len(t))
        for f in self.factors:
            out = out * (np.asarray(f(t), float).reshape(-1) if callable(f) else f)
        return out


def _faded(own, groups, fps, duration, tolerance):
    """The opacity property of an object inside faded groups, and its report line (or None)."""
    constant = float(np.prod([g for g in groups if not callable(g)]))
    moving = [g for g in groups if callable(g)]
    if not callable(own) and not moving:
        return _static([own * constant * 100]), None
    if callable(own) and not moving:  # the groups' fade is a constant: the keys scale, their easing stays
        prop, exact, worst = _keyframes(own, "o", fps, duration, tolerance)
        for k in prop["k"] if prop["a"] else []:
            k["s"] = [v * constant for v in k["s"]]
        if not prop["a"]:
            prop["k"] = prop["k"] * constant
        return prop, _fate(prop, exact, worst)
    prop, _, worst = _keyframes(_Product([own, *moving, constant]), "o", fps, duration, tolerance)
    return prop, ("resampled", len(prop["k"]), worst)


def _sprite(o, shape, index, ks, frames, assets, report) -> list[dict]:
    """A sprite: the picture embedded as a PNG asset, on an image layer scaled to the shape's width
    and height and centred, below a null layer that carries the object's transform."""
    import base64

    from ..fileio import png_bytes
    from ..fileio import read_rgba as load_image

    if "morph" in o.tracks:
        report.append((o.id, "morph", "not in Lottie", len(o.tracks["morph"].times), None))
    pixels = load_image(shape.src)
    h, w = pixels.shape[:2]
    dw, dh = shape.size(w, h)
    data = base64.b64encode(png_bytes((np.clip(pixels, 0, 1) * 255).round().astype(np.uint8))).decode()
    ref = f"image_{len(assets)}"
    assets.append({"id": ref, "w": w, "h": h, "u": "", "p": f"data:image/png;base64,{data}", "e": 1})
    # a parent passes its transform on, not its opacity: that goes on the picture itself
    holder = {
        "ddd": 0,
        "ind": index[o.id],
        "ty": 3,
        "nm": o.id,
        "sr": 1,
        "ip": 0,
        "op": frames,
        "st": 0,
        "bm": 0,
        "ks": {**ks, "o": _static([100.0])},
        "ao": 0,
    }
    if o.parent is not None:
        holder["parent"] = index[o.parent]
    picture = {
        "ddd": 0,
        "ind": 100000 + index[o.id],
        "ty": 2,
        "nm": f"{o.id} picture",
        "refId": ref,
        "sr": 1,
        "ip": 0,
        "op": frames,
        "st": 0,
        "bm": 0,
        "ao": 0,
        "parent": index[o.id],
        "ks": {
            "p": _static([-dw / 2, -dh / 2, 0.0]),
            "a": _static([0.0, 0.0, 0.0]),
            "s": _static([dw / w * 100, dh / h * 100, 100.0]),
            "r": _static([0.0]),
            "o": ks["o"],
        },
    }
    return [holder, picture]


def _background(scene, frames: float) -> dict:
    """The canvas's background as the bottom layer: a rectangle filled with its color, or with its
    top-to-bottom gradient."""
    from ..color import is_gradient, parse_color

    w, h = float(scene.canvas.width), float(scene.canvas.height)
    spec = scene.canvas.background
    if is_gradient(spec):
        colors = [np.asarray(parse_color(c), float) for c in spec]
        stops = []
        for k, c in enumerate(colors):
            stops += [k / (len(colors) - 1), *map(float, c[:3])]
        paint = {
            "ty": "gf",
            "nm": "background",
            "o": {"a": 0, "k": 100},
            "r": 1,
            "t": 1,
            "s": {"a": 0, "k": [w / 2, 0]},
            "e": {"a": 0, "k": [w / 2, h]},
            "g": {"p": len(colors), "k": {"a": 0, "k": stops}},
        }
    else:
        c = np.asarray(parse_color(spec), float)
        paint = {
            "ty": "fl",
            "nm": "background",
            "c": {"a": 0, "k": [float(x) for x in c[:4]]},
            "o": {"a": 0, "k": float(c[3] * 100) if len(c) > 3 else 100.0},
            "r": 1,
        }
    rect = {
        "ty": "rc",
        "nm": "canvas",
        "p": {"a": 0, "k": [w / 2, h / 2]},
        "s": {"a": 0, "k": [w, h]},
        "r": {"a": 0, "k": 0},
    }
    return {
        "ddd": 0,
        "ind": 0,
        "ty": 4,
        "nm": "background",
        "sr": 1,
        "ip": 0,
        "op": frames,
        "st": 0,
        "bm": 0,
        "ao": 0,
        "ks": {
            "p": _static([0.0, 0.0, 0.0]),
            "a": _static([0.0, 0.0, 0.0]),
            "s": _static([100.0, 100.0, 100.0]),
            "r": _static([0.0]),
            "o": _static([100.0]),
        },
        "shapes": [{"ty": "gr", "nm": "background", "it": [rect, paint, _UNMOVED]}],
    }


def export_lottie(scene, tolerance: float = 1e-4) -> tuple[dict, list]:
    """The Lottie document of a 2-D ``scene`` and a report: (object, track, how, keys, worst error)."""
    from ..color import parse_color

    if not tolerance > 0:
        raise InputError(f"the tolerance must be positive, got {tolerance!r}", "tolerance")
    require_flat(scene, "Lottie layers lie in one plane")
    fps, duration = scene.fps, scene.duration
    frames = float(round(duration * fps))
    index = {o.id: k + 1 for k, o in enumerate(scene.objects)}
    layers, report, assets = [], [], []
    props = {"position": "p", "anchor": "a", "scale": "s", "rotation": "r", "opacity": "o"}
    objects = {o.id: o for o in scene.objects}

    def own_opacity(o):
        if "opacity" in o.tracks:
            return o.tracks["opacity"]
        v = getattr(o.shape, "opacity", None) if o.shape is not None else None
        return 1.0 if v is None else float(v)

    for o in scene.objects:
        shape = o.shape
        ks = {}
        # Lottie's parents pass on their transform, not their opacity: a group's fade goes to its members
        faded, p = [], o.parent
        while p is not None:
            faded.append(own_opacity(objects[p]))
            p = objects[p].parent
        for name, key in props.items():
            if name == "opacity" and faded and any(callable(f) or f != 1.0 for f in faded):
                ks[key], how = _faded(own_opacity(o), faded, fps, duration, tolerance)
                if how is not None:
                    report.append((o.id, "opacity", how[0], how[1], how[2]))
            elif name in o.tracks:
                ks[key], exact, worst = _keyframes(o.tracks[name], key, fps, duration, tolerance)
                report.append((o.id, name, *_fate(ks[key], exact, worst)))
            else:
                default = {"p": (0, 0), "a": (0, 0), "s": 1.0, "r": 0.0, "o": 1.0}[key]
                value = getattr(shape, name, None) if shape is not None else None
                ks[key] = _static(_lottie_value(key, default if value is None else value))
        items = []
        if shape is not None and shape.kind == "image":
            layers.extend(_sprite(o, shape, index, ks, frames, assets, report))
            continue
        outline = shape.outline() if shape is not None else None
        if outline is not None:
            for c in _contours(outline):
                items.append({"ty": "sh", "nm": "outline", "ks": {"a": 0, "k": c}})
            for paint, ty in (("fill", "fl"), ("stroke", "st")):
                if paint in o.tracks:
                    color, exact, worst = _keyframes(o.tracks[paint], "c", fps, duration, tolerance)
                    report.append((o.id, paint, *_fate(color, exact, worst)))
                elif getattr(shape, paint, None) is not None:
                    color = {"a": 0, "k": _lottie_value("c", parse_color(getattr(shape, paint)))}
                else:
                    continue
                item = {"ty": ty, "nm": paint, "c": color, "o": {"a": 0, "k": 100}}
                if ty == "fl":
                    item["r"] = 1
                else:
                    item.update(w={"a": 0, "k": float(shape.stroke_width)}, lc=1, lj=1, ml=4)  # butt, miter 4: skia's
                items.append(item)
        items.append(_UNMOVED)
        for name in o.tracks:
            if name not in props and name not in ("fill", "stroke"):
                report.append((o.id, name, "not in Lottie", len(o.tracks[name].times), None))
        layer = {
            "ddd": 0,
            "ind": index[o.id],
            "ty": 4,
            "nm": o.id,
            "sr": 1,
            "ip": 0,
            "op": frames,
            "st": 0,
            "bm": 0,
            "ks": ks,
            "ao": 0,
            "shapes": [{"ty": "gr", "nm": o.id, "it": items}],
        }
        if o.parent is not None:
            layer["parent"] = index[o.parent]
        layers.append(layer)
    layers.reverse()  # Lottie draws its first layer on top; our later objects are drawn over earlier ones
    layers.append(_background(scene, frames))  # and its last at the bottom
    doc = {
        "v": VERSION,
        "fr": fps,
        "ip": 0,
        "op": frames,
        "w": int(scene.canvas.width),
        "h": int(scene.canvas.height),
        "nm": scene.model.name if scene.model is not None and scene.model.name else "inbetweener",
        "ddd": 0,
        "assets": assets,
        "layers": layers,
    }
    return doc, report

"""A 2-D scene for the web: ``export SCENE -o page.html`` (a self-contained page that plays the scene
with the Web Animations API on SVG elements) or ``-o anim.css`` (``@keyframes`` per object and
property, with the SVG it animates).

Our placement T(position) · R(rotation°) · S(scale) · T(-anchor) is exactly CSS's individual
transform properties, applied in that order: ``translate``, ``rotate``, ``scale`` and ``transform:
translate(-anchor)``; ``opacity``, ``fill`` and ``stroke`` are animated as themselves.  Each track
becomes keyframes at its keys, the easing of each keyframe the segment leaving it: ``linear``,
``steps(1, end)`` for holds, a CSS easing as itself, a Bézier segment (Blender handles) or a cubic in
time (Hermite-form modes) of a number track as the ``cubic-bezier()`` it is, any other segment of a
number track (a Penner ease, free handles) as a ``linear()`` easing with enough stops to stay within
the tolerance.  Anything else — a vector's Bézier or spline segments (CSS eases a property as a whole), eases on
curves, paths,
colors interpolated in another space, extrapolation past the keys — is resampled: straight pieces
within the tolerance (:mod:`.resample`), keyframes with linear easing.  An object on a 2-D path
of cubic pieces moves by ``offset-path: path()``, its ``offset-distance`` the arc length travelled
and its ``offset-rotate`` our heading (Chromium measures paths only to skia's half a pixel).
"""

from __future__ import annotations

import html
import json
import re

import numpy as np

from ..channels.protocol import Channel
from ..errors import InputError
from .keyframes import keyed, number_text, require_flat, standard_easing
from .resample import resample, resample_track

PROPERTIES = {
    "position": "translate",
    "rotation": "rotate",
    "scale": "scale",
    "anchor": "transform",
    "opacity": "opacity",
    "fill": "fill",
    "stroke": "stroke",
}


def _value_css(prop: str, v) -> str:
    v = np.asarray(v, dtype=float).reshape(-1)
    if prop == "translate":
        return f"{number_text(v[0])}px {number_text(v[1])}px"
    if prop == "rotate":
        return f"{number_text(v[0])}deg"
    if prop == "scale":
        return f"{number_text(v[0])}" if v.size == 1 else f"{number_text(v[0])} {number_text(v[1])}"
    if prop == "transform":
        return f"translate({number_text(-v[0])}px, {number_text(-v[1])}px)"
    if prop in ("fill", "stroke"):
        r, g, b = (np.clip(v[:3], 0, 1) * 255).tolist()
        a = float(v[3]) if v.size > 3 else 1.0
        return f"rgba({number_text(r)}, {number_text(g)}, {number_text(b)}, {number_text(a)})"
    return number_text(v[0])


def keyframes(tr: Channel, prop: str, duration: float, fps: float, tolerance: float):
    """(keyframes [{offset, easing, prop: value}], exact?, worst error) of a track over [0, duration]."""
    t = np.asarray(tr.times, dtype=float)
    form = keyed(tr)
    plain = form is not None and t[0] >= 0 and t[-1] <= duration  # keyframe offsets lie in [0, 1]
    inner, values = form if plain else (None, None)
    easings = [standard_easing(inner, i) for i in range(len(t) - 1)] if plain else [None]
    approximate = False
    if plain and inner.value_shape == () and None in easings:  # a number's other segments: linear() easings
        easings = [e if e is not None else _linear_easing(tr, inner, i, fps, tolerance) for i, e in enumerate(easings)]
        approximate = all(e is not None for e in easings)
    if plain and all(e is not None for e in easings):
        frames = []
        if t[0] > 0:
            frames.append({"offset": 0.0, "easing": "linear", prop: _value_css(prop, values[0])})
        for i in range(len(t)):
            frames.append(
                {
                    "offset": float(t[i] / duration),
                    "easing": easings[i] if i < len(easings) else "linear",
                    prop: _value_css(prop, values[i]),
                }
            )
        if t[-1] < duration:
            frames.append({"offset": 1.0, "easing": "linear", prop: _value_css(prop, values[-1])})
        if approximate:
            return frames, "linear()", None
        return frames, True, None

    frames, worst = _resampled(tr, duration, fps, tolerance, prop, lambda v: _value_css(prop, v))
    return frames, False, worst


def _resampled(tr, duration: float, fps: float, tolerance: float, key: str, css):
    """(keyframes with linear easing at the straight pieces of :func:`.resample_track`, worst error);
    ``key``: the keyframes' property name, ``css``: a value's text."""
    times, values, worst = resample_track(tr, duration, fps, tolerance)
    return [{"offset": float(a / duration), "easing": "linear", key: css(v)} for a, v in zip(times, values)], worst


def _linear_easing(tr, d, i: int, fps: float, tolerance: float) -> str | None:
    """CSS ``linear()`` with enough stops that segment ``i`` of a number channel ``tr`` (described by
    ``d``) stays within the tolerance (of the track's range), or None when the segment starts and ends
    at one value."""
    t0, t1 = float(d.times[i]), float(d.times[i + 1])
    v0, v1 = float(d.values[i, 0]), float(d.values[i + 1, 0])
    if v1 == v0:
        return None
    span = max(float(np.ptp(d.values)), 1e-12)

    def progress(s):
        return ((np.asarray(tr(s), dtype=float).reshape(-1) - v0) / (v1 - v0))[:, None]

    times, p, _ = resample(
        progress, t0, t1, max(fps, 8 / (t1 - t0)), tolerance * span / abs(v1 - v0), np.array([t0, t1])
    )
    stops = ", ".join(f"{number_text(q[0])} {number_text(100 * (a - t0) / (t1 - t0))}%" for a, q in zip(times, p))
    return f"linear({stops})"


class _Distance:
    """The distance travelled along a path at t (arc length), as a track."""

    def __init__(self, path, motion):
        self.path, self.motion = path, motion
        self.times = np.asarray(motion.speed.times if hasattr(motion.speed, "times") else [0.0], dtype=float)

    def __call__(self, t):
        return self.path.arc_length(self.motion.parameter(np.asarray(t, dtype=float)))


def _motion_path(o):
    """(SVG path data, the path's curve and motion) when ``o`` moves along a 2-D path that CSS can take
    as ``offset-path``: cubic pieces (no arcs), and no animated scale or anchor (CSS applies those
    before the motion path; ours after).  Else None."""
    tr = o.tracks.get("position")
    params = tr.describe().params if tr is not None else {}
    curve = params.get("curve")
    if curve is None or curve.dim != 2 or curve.is_arc.any() or "scale" in o.tracks or "anchor" in o.tracks:
        return None
    c = curve.poly  # power coefficients per segment: p(v) = c0 + c1 v + c2 v² + c3 v³
    starts = set(curve.subpath_starts)
    parts = []
    for i in range(curve.n_segments):
        p0, p1 = c[0, i], c[0, i] + c[1, i] / 3
        p2, p3 = c[0, i] + (2 * c[1, i] + c[2, i]) / 3, c[:, i].sum(axis=0)
        if i in starts:
            parts.append(f"M{number_text(p0[0])} {number_text(p0[1])}")
        parts.append("C" + " ".join(f"{number_text(x)} {number_text(y)}" for x, y in (p1, p2, p3)))
    return " ".join(parts), curve, params["motion"]


def _color(value) -> str | None:
    if value is None:
        return None
    from ..color import parse_color

    c = np.asarray(parse_color(value), dtype=float)
    return _value_css("fill", c)


def plan(scene, tolerance: float = 1e-4):
    """(svg markup, animations [{id, property, keyframes}], report [(object, track, how, keys, worst)])."""
    if not tolerance > 0:
        raise InputError(f"the tolerance must be positive, got {tolerance!r}", "tolerance")
    require_flat(scene, "CSS and the Web Animations API place elements in the page's plane")
    duration, fps = scene.duration, scene.fps
    animations, report = [], []
    ids = {o.id: f"o{k}" for k, o in enumerate(scene.objects)}

    def element(o) -> str:
        shape = o.shape
        style = []
        motion = motions.get(o.id)
        if motion is not None:  # the heading is animated as offset-rotate: ours, not Chromium's measured tangent
            style += [f"offset-path: path('{motion[0]}')", "offset-rotate: 0deg", "offset-anchor: 0px 0px"]
        for name, prop in PROPERTIES.items():
            if name in o.tracks or (motion is not None and name in ("position", "scale", "anchor")):
                continue
            v = getattr(shape, name, None) if shape is not None else None
            if v is None:
                continue
            if name in ("fill", "stroke"):
                style.append(f"{prop}: {_color(v)}")
            elif name == "anchor" and not np.any(np.asarray(v, float)):
                continue
            else:
                style.append(f"{prop}: {_value_css(prop, v)}")
        if motion is not None:  # after the motion path, as ours: the static scale, then the anchor
            sc = np.broadcast_to(np.asarray(getattr(shape, "scale", 1.0) or 1.0, float).reshape(-1), (2,))
            an = np.asarray(getattr(shape, "anchor", (0, 0)) or (0, 0), float)
            style.append(
                f"transform: scale({number_text(sc[0])}, {number_text(sc[1])}) "
                f"translate({number_text(-an[0])}px, {number_text(-an[1])}px)"
            )
        if shape is not None and shape.kind != "group":
            if getattr(shape, "fill", None) is None:
                style.append("fill: none")
            if getattr(shape, "stroke", None) is not None and "stroke_width" not in o.tracks:
                style.append(f"stroke-width: {number_text(shape.stroke_width)}")
        inner = ""
        outline = shape.outline() if shape is not None else None
        if outline is not None:  # text too: its glyphs' outlines, placed as the renderer places them
            label = f' aria-label="{html.escape(str(shape.text))}"' if shape.kind == "text" else ""
            inner = f'<path d="{outline.svg_d(number_text)}"{label}/>'

        kids = "".join(
            element(c) for c in sorted(scene.children(o.id), key=lambda c: float(getattr(c.shape, "z", 0) or 0))
        )
        return f'<g id="{ids[o.id]}" data-object="{html.escape(o.id)}" style="{"; ".join(style)}">{inner}{kids}</g>'

    motions = {o.id: m for o in scene.objects if (m := _motion_path(o)) is not None}
    for o in scene.objects:
        motion = motions.get(o.id)
        if motion is not None:
            frames, worst = _resampled(
                _Distance(motion[1], motion[2]),
                duration,
                fps,
                tolerance,
                "offsetDistance",
                lambda v: f"{number_text(v[0])}px",
            )
            animations.append(
                {
                    "id": ids[o.id],
                    "object": o.id,
                    "track": "position",
                    "property": "offset-distance",
                    "keyframes": frames,
                }
            )
            report.append((o.id, "position", "offset-path", len(frames), worst))
        for name, tr in o.tracks.items():
            if motion is not None and name == "position":
                continue
            if motion is not None and name == "rotation":  # after the motion path's translation, as ours
                frames, worst = _resampled(
                    tr, duration, fps, tolerance, "offsetRotate", lambda v: f"{number_text(v[0])}deg"
                )
                animations.append(
                    {"id": ids[o.id], "object": o.id, "track": name, "property": "offset-rotate", "keyframes": frames}
                )
                report.append((o.id, name, "offset-rotate", len(frames), worst))
                continue
            prop = PROPERTIES.get(name)
            if prop is None:
                report.append((o.id, name, "not in CSS", len(tr.times), None))
                continue
            frames, exact, worst = keyframes(tr, prop, duration, fps, tolerance)
            animations.append({"id": ids[o.id], "object": o.id, "track": name, "property": prop, "keyframes": frames})
            how = exact if isinstance(exact, str) else "exact" if exact else "resampled"
            report.append((o.id, name, how, len(frames), worst))
    w, h = scene.canvas.width, scene.canvas.height
    top = "".join(element(o) for o in scene.children(None))
    svg = (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{number_text(w)}" height="{number_text(h)}" '
        f'viewBox="0 0 {number_text(w)} {number_text(h)}">'
        f"{top}</svg>"
    )
    return svg, animations, report


def page(scene, tolerance: float = 1e-4) -> tuple[str, list]:
    """A self-contained HTML page that plays ``scene`` once, held at its end (Web Animations API)."""
    svg, animations, report = plan(scene, tolerance)
    data = json.dumps({"duration": scene.duration * 1000, "animations": animations}, separators=(",", ":"))
    # in a function: no global names, so the page can be loaded into a document again (document.write)
    script = (
        "(() => {\n  const spec = " + data.replace("</", "<\\/") + ";\n"
        "  for (const a of spec.animations) {\n"
        "    document.getElementById(a.id).animate(a.keyframes, {duration: spec.duration, fill: 'both'});\n"
        "  }\n})();\n"
    )
    title = html.escape(scene.model.name if scene.model is not None and scene.model.name else "inbetweener")
    text = (
        f'<!doctype html>\n<html><head><meta charset="utf-8"><title>{title}</title>'
        "<style>body{margin:0} svg *{transform-box:view-box}</style></head>\n"
        f"<body>{svg}\n<script>\n{script}</script></body></html>\n"
    )
    return text, report


def stylesheet(scene, tolerance: float = 1e-4) -> tuple[str, list]:
    """``@keyframes`` per object and property, the rules that run them (``#o0`` ...), and, in a
    comment, the SVG markup they animate."""
    svg, animations, report = plan(scene, tolerance)
    lines = [
        f"/* inbetweener: {len(animations)} animations over {scene.duration:g} s; the SVG they animate:\n"
        f"{svg.replace('*/', '* /')}\n*/",
        "svg * { transform-box: view-box; }",
    ]
    rules: dict = {}
    for k, a in enumerate(animations):
        name = f"{a['id']}-{a['property']}-{k}"
        body = []
        key = re.sub(r"-(\w)", lambda m: m.group(1).upper(), a["property"])  # WAAPI's name: offsetDistance
        for fr in a["keyframes"]:
            body.append(
                f"  {number_text(fr['offset'] * 100)}% {{ {a['property']}: {fr[key]}; "
                f"animation-timing-function: {fr['easing']}; }}"
            )
        lines.append(f"@keyframes {name} {{\n" + "\n".join(body) + "\n}")
        rules.setdefault(a["id"], []).append(f"{name} {number_text(scene.duration)}s linear both")
    for ident, runs in rules.items():
        lines.append(f"#{ident} {{ animation: {', '.join(runs)}; }}")
    return "\n".join(lines) + "\n", report

"""Hypothesis strategies for scene documents: valid scenes of every track and shape kind, and
mutations of them that change a value's JSON type, drop a field or add an unknown one."""

from __future__ import annotations

import copy

from hypothesis import strategies as st

EASES = [
    None,
    "linear",
    "ease-in-out",
    "cubic-bezier(0.42, 0, 0.58, 1)",
    "steps(3, end)",
    "back-in",
    "elastic-out",
    "linear(0, 0.25 50%, 1)",
]
MODES = ["step", "linear", "bezier", "catmull-rom", "natural", "monotone", "bspline", "cardinal", "kochanek-bartels"]
EXTRAPOLATIONS = ["constant", "linear", "cycle", "cycle-offset", "ping-pong", {"before": "linear", "after": "cycle"}]
COLORS = [
    "#ff8800",
    "#0af",
    "rgb(10, 20, 30)",
    "hsl(120, 50%, 50%)",
    [0.1, 0.2, 0.3],
    [0.5, 0.5, 0.5, 0.5],
    "rebeccapurple",
]
SVG = ["M 0 0 L 10 0 L 10 10 Z", "M -20 -10 C 0 -30 20 -30 20 0 S 0 30 -20 10 Z", "M0,0 h 10 v 10 h -10 z"]

numbers = st.one_of(st.integers(-1000, 1000), st.floats(-1000, 1000, allow_nan=False).map(lambda x: round(x, 3)))
positive = st.one_of(st.integers(1, 500), st.floats(0.01, 500).map(lambda x: round(x, 3)))


def _value(shape):
    if shape == "scalar":
        return numbers
    if shape == "color":
        return st.sampled_from(COLORS)
    if shape == "color-string":  # a data track is a color track when its keys are color strings
        return st.sampled_from([c for c in COLORS if isinstance(c, str)])
    return st.lists(numbers, min_size=shape, max_size=shape)


@st.composite
def value_track(draw, shape="scalar"):
    n = draw(st.integers(1, 5))
    times = sorted(draw(st.sets(st.integers(0, 100), min_size=n, max_size=n)))
    keys = []
    for i, t in enumerate(times):
        k = {"t": t / 10, "v": draw(_value(shape))}
        last = i == n - 1
        if not last and draw(st.booleans()):
            ease = draw(st.sampled_from(EASES))
            if ease is not None:
                k["ease"] = ease
        if not last and "color" not in str(shape) and draw(st.booleans()):
            k["interpolation"] = draw(st.sampled_from(MODES))
        keys.append(k)
    track = {"keys": keys}
    if draw(st.booleans()):
        track["interpolation"] = draw(
            st.sampled_from(MODES if "color" not in str(shape) else ["linear", "step", "natural"])
        )
    if draw(st.booleans()):
        track["extrapolation"] = draw(st.sampled_from(EXTRAPOLATIONS))
    if shape in ("color", "color-string") and draw(st.booleans()):
        track["space"] = draw(st.sampled_from(["srgb", "oklab", "oklch", "linear-srgb"]))
    return track


@st.composite
def orientation_track(draw):
    n = draw(st.integers(1, 4))
    times = sorted(draw(st.sets(st.integers(0, 50), min_size=n, max_size=n)))
    angles = st.lists(st.integers(-170, 170), min_size=3, max_size=3)
    track = {"type": "orientation", "keys": [{"t": t / 10, "euler": draw(angles)} for t in times]}
    if draw(st.booleans()):
        track["interpolation"] = draw(st.sampled_from(["slerp", "squad", "nlerp"]))
    return track


@st.composite
def shape(draw):
    kind = draw(st.sampled_from(["rect", "ellipse", "regular", "star", "polygon", "path", "text", None]))
    out = {} if kind is None else {"kind": kind}
    if kind in (None, "rect", "ellipse") and draw(st.booleans()):
        out["width"] = draw(positive)
    if kind in ("regular", "star"):
        out["sides"] = draw(st.integers(3, 12))
        out["radius"] = draw(positive)
    if kind == "polygon":
        out["points"] = [[0, 0], [draw(positive), 0], [0, draw(positive)]]
    if kind == "path":
        out["svg"] = draw(st.sampled_from(SVG))
    if kind == "text":
        out["text"] = draw(st.text(st.characters(codec="ascii", categories=["L", "N"]), min_size=1, max_size=8))
    if draw(st.booleans()):
        out["fill"] = draw(st.sampled_from(COLORS))
    if draw(st.booleans()):
        out["opacity"] = draw(st.floats(0, 1).map(lambda x: round(x, 2)))
    return out


@st.composite
def scene(draw):
    doc = {"inbetweener": 1}
    if draw(st.booleans()):
        doc["fps"] = draw(st.sampled_from([24, 25, 30, 29.97, 60]))
    if draw(st.booleans()):
        doc["duration"] = draw(positive)
    if draw(st.booleans()):
        doc["canvas"] = {
            "width": draw(st.integers(16, 640)),
            "height": draw(st.integers(16, 360)),
            "background": draw(st.sampled_from(COLORS + [["#000000", "#ffffff"]])),
        }
    objects = []
    for i in range(draw(st.integers(0, 3))):
        o = {"id": f"o{i}"}
        tracks = {}
        if draw(st.booleans()):  # drawn: tracks named for the shape's properties
            o["shape"] = draw(shape())
            for name, kind in (("position", 2), ("rotation", "scalar"), ("opacity", "scalar"), ("fill", "color")):
                if name == "fill" and o["shape"].get("kind") == "text":
                    continue
                if draw(st.booleans()):
                    tracks[name] = draw(value_track(kind))
        else:  # data: any names and kinds
            for name in draw(st.sets(st.sampled_from(["x", "y", "tint", "spin", "v3"]), max_size=3)):
                kind = {"tint": "color-string", "v3": 3}.get(name, "scalar")
                tracks[name] = draw(orientation_track()) if name == "spin" else draw(value_track(kind))
        if tracks or draw(st.booleans()):
            o["tracks"] = tracks
        objects.append(o)
    if objects or draw(st.booleans()):
        doc["objects"] = objects
    return doc


def document_paths(node, path=()):
    """Every (path, value) inside a document."""
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from document_paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from document_paths(v, path + (i,))


def _other_type(v):
    if isinstance(v, bool):
        return "yes"
    if isinstance(v, (int, float)):
        return "7"
    if isinstance(v, str):
        return 7
    if isinstance(v, list):
        return {"a": 1}
    if isinstance(v, dict):
        return [1]
    return 1


@st.composite
def mutated_scene(draw):
    """A valid scene with one structural change: a value of another JSON type, a dropped field or an
    unknown field (never a same-type change that only the loader's semantic checks could see)."""
    doc = draw(scene())
    spots = [p for p, _ in document_paths(doc) if p]
    how = draw(st.sampled_from(["retype", "drop", "add"]))
    out = copy.deepcopy(doc)
    if not spots:
        how = "add"
    if how == "add":
        dicts = [p for p, v in document_paths(out) if isinstance(v, dict)]
        where = draw(st.sampled_from(dicts))
        node = _get(out, where)
        node["zzz_unknown"] = 1
        return out
    where = draw(st.sampled_from(spots))
    parent, last = _get(out, where[:-1]), where[-1]
    if how == "drop":
        if isinstance(parent, dict):
            del parent[last]
        else:
            parent[last] = _other_type(parent[last])
    else:
        parent[last] = _other_type(parent[last])
    return out


def _get(doc, path):
    for p in path:
        doc = doc[p]
    return doc

"""Reading scene files (version 1): JSON or YAML in, tracks out, with errors that name the path.

Every field is checked here, before a track is built, so a mistake is reported as
``scene.json: objects[0].tracks.y.keys[1].ease: <what was expected>``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml

from ..channels import registry
from ..color import ColorTrack, is_color, is_gradient, parse_color
from ..errors import InputError
from ..rotation.keys import KEY_FORMS, key_quaternion, keyed_turn
from ..rotation.track import MODES as ORIENTATION_MODES
from ..rotation.track import OrientationTrack
from ..track import SMOOTHINGS, Handle, Key, Track, extrapolation_pair

SCENE_VERSION = 1

_TRACK_FIELDS = {
    "keys", "interpolation", "extrapolation", "ease", "alpha", "tension", "continuity", "bias",
    "slopes", "bspline", "smoothing", "angle", "wrap", "space", "hue", "back", "amplitude", "period",
}
_KEY_FIELDS = {
    "t", "v", "interpolation", "ease", "handles", "tangent", "in_tangent", "out_tangent",
    "tension", "continuity", "bias", "control", "back", "amplitude", "period",
}
_HANDLE_FIELDS = {"type", "dt", "dv"}
_ORIENTATION_TRACK_FIELDS = {
    "type", "keys", "interpolation", "extrapolation", "ease", "order", "degrees", "bspline", "tension", "continuity", "bias",
}
_ORIENTATION_KEY_FIELDS = {"t", "euler", "order", "degrees", "quat", "matrix", "axis", "angle", "ease"}
_SCENE_FIELDS = {"inbetweener", "fps", "duration", "objects", "name", "$schema", "canvas", "camera"}
_OBJECT_FIELDS = {"id", "tracks", "path", "shape", "children"}
_CANVAS_FIELDS = {"width", "height", "background", "fps", "duration"}
_CAMERA_FIELDS = {"position", "look_at", "fov", "up"}
_SHAPE_FIELDS = {"kind", "width", "height", "radius", "inner", "sides", "points", "svg", "fill", "stroke", "stroke_width",
                 "position", "rotation", "scale", "anchor", "opacity", "z", "src", "text", "size", "align", "back", "shade",
                 "orientation"}
SHAPE_KINDS = ("rect", "ellipse", "polygon", "regular", "star", "path", "image", "text", "group")
_PATH_FIELDS = {"svg", "points", "curve", "alpha", "speed", "velocity", "progress", "orient", "offset_angle", "up", "bank", "outside"}
_CURVES = ("polyline", "catmull-rom", "bspline", "bezier", "quadratic-bezier")


@dataclass(frozen=True)
class SceneObject:
    """An animated object: an id, its named tracks, and (to be drawn) a shape with static style."""

    id: str
    tracks: dict[str, Any]
    shape: dict | None = None
    parent: str | None = None  # the id of the group it moves with (its transform is relative to the parent's)


@dataclass(frozen=True)
class Scene:
    """A loaded scene: frame rate, duration and objects, each with its tracks."""

    fps: float
    duration: float
    objects: tuple[SceneObject, ...]
    source: str | None = None
    canvas: dict = field(default_factory=lambda: {"width": 640, "height": 360, "background": "#ffffff"})
    raw: dict = field(default_factory=dict, repr=False, compare=False)
    camera: dict | None = None  # position, look_at, fov: constants or tracks; up: a constant

    def children(self, parent: str | None) -> list[SceneObject]:
        """The objects whose parent is ``parent`` (None: the top level), in file order."""
        return self._children.get(parent, [])

    @cached_property
    def _children(self) -> dict:
        out: dict = {}
        for o in self.objects:
            out.setdefault(o.parent, []).append(o)
        return out

    def frame_times(self, fps: float | None = None) -> np.ndarray:
        """Times of frames 0, 1/fps, ..., duration (the last frame included when it falls on one)."""
        fps = self.fps if fps is None else fps
        n = int(math.floor(self.duration * fps + 1e-9)) + 1
        return np.arange(n) / fps


# --------------------------------------------------------------------------- reading
def read_document(path: str | Path) -> Any:
    """Parse a JSON or YAML file; syntax errors become one-line InputErrors with line and column."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read the file: {e}", file=str(path)) from None
    if p.suffix.lower() in (".yaml", ".yml"):
        try:
            return yaml.safe_load(text)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            where = f"line {mark.line + 1} column {mark.column + 1}: " if mark else ""
            problem = getattr(e, "problem", None) or str(e).splitlines()[0]
            raise InputError(f"{where}YAML syntax error: {problem}", file=str(path)) from None
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as e:
        raise InputError(f"line {e.lineno} column {e.colno}: JSON syntax error: {e.msg}", file=str(path)) from None
    except InputError as e:
        raise e.at(file=str(path)) from None


def _reject_constant(name: str):
    raise InputError(f"{name} is not a valid number (values must be finite)")


def load_scene(source: str | Path | Mapping) -> Scene:
    """Load a scene from a file path or an already-parsed mapping."""
    if isinstance(source, Mapping):
        doc, name = dict(source), None
    else:
        name = str(source)
        doc = read_document(source)
    try:
        return _scene(doc, name)
    except InputError as e:
        raise e.at(file=name) from None


# --------------------------------------------------------------------------- checking
def _unknown(d: Mapping, allowed: set, path: str) -> None:
    for k in d:
        if k not in allowed:
            raise InputError(f"unknown field {k!r}; expected one of {', '.join(sorted(allowed))}", _join(path, str(k)))


def _join(path: str, name: str) -> str:
    return f"{path}.{name}" if path else name


def _mapping(x, path: str, what: str) -> Mapping:
    if not isinstance(x, Mapping):
        raise InputError(f"expected {what}, got {_kind(x)}", path)
    return x


def _record(x, path: str, what: str, allowed: set, required: tuple = ()) -> Mapping:
    """A JSON object with only ``allowed`` fields and every ``required`` one."""
    x = _mapping(x, path, what)
    _unknown(x, allowed, path)
    for name in required:
        if name not in x:
            raise InputError(f"missing field {name!r}", _join(path, name))
    return x


def _kind(x) -> str:
    return {dict: "an object", list: "a list", str: "a string", bool: "a boolean", type(None): "null"}.get(
        type(x), type(x).__name__
    )


def _number(x, path: str, positive: bool = False) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(f"expected a number, got {_kind(x)}", path)
    if not math.isfinite(x):
        raise InputError("expected a finite number", path)
    if positive and x <= 0:
        raise InputError(f"expected a positive number, got {x:g}", path)
    return float(x)


def _string(x, path: str, choices=None) -> str:
    if not isinstance(x, str):
        raise InputError(f"expected a string, got {_kind(x)}", path)
    if choices is not None and x not in choices:
        raise InputError(f"unknown value {x!r}; expected one of {', '.join(choices)}", path)
    return x


def _color(value: Any, path: str) -> None:
    """A color the renderer can read, else an error at ``path``."""
    try:
        parse_color(value)
    except InputError as e:
        raise e.at(path) from None


def _asset(path_text: Any, where: str, base: Path) -> str:
    """An asset path, relative to the scene file, that must exist."""
    p = base / _string(path_text, where)
    if not p.exists():
        raise InputError(f"missing asset {str(p)!r}", where)
    return str(p)


def _scene(doc: Any, name: str | None) -> Scene:
    base = Path(name).parent if name else Path(".")
    doc = _mapping(doc, "", "a scene object at the top level")
    _unknown(doc, _SCENE_FIELDS, "")
    if "inbetweener" not in doc:
        raise InputError(f"missing field 'inbetweener' (the scene format version, {SCENE_VERSION})", "inbetweener")
    if doc["inbetweener"] != SCENE_VERSION or isinstance(doc["inbetweener"], bool):
        raise InputError(f"unsupported scene version {doc['inbetweener']!r}; expected {SCENE_VERSION}", "inbetweener")
    objects_raw = doc.get("objects", [])
    if not isinstance(objects_raw, list):
        raise InputError(f"expected a list of objects, got {_kind(objects_raw)}", "objects")
    if isinstance(doc.get("canvas"), Mapping):  # the canvas may carry the frame rate and duration too
        for key in ("fps", "duration"):
            if key in doc["canvas"]:
                if key in doc and doc[key] != doc["canvas"][key]:
                    raise InputError(f"the canvas says {key} {doc['canvas'][key]!r} but the scene says {doc[key]!r}", f"canvas.{key}")
                doc = {**doc, key: doc["canvas"][key]}
                _number(doc[key], f"canvas.{key}", positive=True)
    fps = _number(doc.get("fps", 30), "fps", positive=True)
    objects: list[SceneObject] = []
    seen: set[str] = set()
    last_key = [0.0]
    scene_duration = doc["duration"] if isinstance(doc.get("duration"), (int, float)) and doc["duration"] > 0 else 1.0
    for i, o in enumerate(objects_raw):
        _object(o, f"objects[{i}]", None, base, float(scene_duration), objects, seen, last_key)
    last_key = last_key[0]
    duration = _number(doc["duration"], "duration", positive=True) if "duration" in doc else max(last_key, 1.0 / fps)
    canvas = {"width": 640, "height": 360, "background": "#ffffff"}
    if "canvas" in doc:
        c = _record(doc["canvas"], "canvas", "a canvas object with width and height", _CANVAS_FIELDS)
        for key in ("width", "height"):
            if key in c:
                canvas[key] = _number(c[key], f"canvas.{key}", positive=True)
        if "background" in c:
            bg = c["background"]
            gradient = is_gradient(bg)
            for k, color in enumerate(bg if gradient else [bg]):
                _color(color, f"canvas.background[{k}]" if gradient else "canvas.background")
            canvas["background"] = bg
    camera = _camera(doc["camera"], base) if "camera" in doc else None
    return Scene(fps, duration, tuple(objects), source=name, raw=dict(doc), canvas=canvas, camera=camera)


def _object(o, path: str, parent: str | None, base: Path, scene_duration: float, objects: list, seen: set, last_key: list):
    """Check one object (and, depth first, its children) and append it to ``objects``."""
    o = _record(o, path, "an object with 'id' and 'tracks'", _OBJECT_FIELDS, ("id",))
    oid = _string(o["id"], _join(path, "id"))
    if oid in seen:
        raise InputError(f"duplicate object id {oid!r}", _join(path, "id"))
    seen.add(oid)
    tracks_raw = _mapping(o.get("tracks", {}), _join(path, "tracks"), "an object of named tracks")
    tracks = {}
    for tname, spec in tracks_raw.items():
        tpath = f"{path}.tracks.{tname}"
        try:
            tracks[str(tname)] = build_track(spec, tpath, base)
        except InputError as e:
            raise (e if e.path.startswith(tpath) else e.at(tpath)) from None
        last_key[0] = max(last_key[0], float(tracks[str(tname)].times[-1]))
    if "path" in o:
        ppath = _join(path, "path")
        channels = build_path(o["path"], ppath, scene_duration)
        for cname in channels:
            if cname in tracks:
                raise InputError(f"the path makes '{cname}'; the object also has a '{cname}' track", _join(path, f"tracks.{cname}"))
        tracks.update(channels)
    shape = _shape(o["shape"], _join(path, "shape"), tracks, base) if "shape" in o else None
    children = o.get("children", [])
    if not isinstance(children, list):
        raise InputError(f"expected a list of objects, got {_kind(children)}", _join(path, "children"))
    if children and shape is None:
        shape = {"kind": "group"}
    objects.append(SceneObject(oid, tracks, shape, parent))
    for j, child in enumerate(children):
        _object(child, f"{path}.children[{j}]", oid, base, scene_duration, objects, seen, last_key)


def _shape(raw, path: str, tracks: dict, base: Path) -> dict:
    shape = dict(_record(raw, path, "a shape object with 'kind'", _SHAPE_FIELDS))
    kind = _string(shape.get("kind", "rect"), _join(path, "kind"), SHAPE_KINDS)
    if kind == "image":
        if "src" not in shape and "morph" not in tracks:
            raise InputError("an image needs 'src' (or a 'morph' track)", _join(path, "src"))
        if "src" in shape:
            from ..morph.imagetrack import load_image

            shape["src"] = _asset(shape["src"], _join(path, "src"), base)
            try:
                load_image(shape["src"])  # read now: a broken file is reported here, not in a render worker
            except InputError as e:
                raise InputError(e.message, _join(path, "src")) from None
    if "morph" in tracks:
        from ..morph.imagetrack import ImageMorphTrack
        from ..morph.track import ShapeTrack

        want, what = (ImageMorphTrack, "an 'image-morph' track") if kind == "image" else (ShapeTrack, "a 'shape' track of outlines")
        if not isinstance(tracks["morph"], want):
            raise InputError(f"the 'morph' of a {kind} must be {what}", path.rsplit(".", 1)[0] + ".tracks.morph")
    required = {"polygon": "points", "path": "svg", "text": "text"}
    if kind in required and required[kind] not in shape:
        raise InputError(f"a {kind} shape needs {required[kind]!r}", _join(path, required[kind]))
    if kind == "text":
        _string(shape["text"], _join(path, "text"))
    for key in ("width", "height", "radius", "size"):
        if key in shape:
            _number(shape[key], _join(path, key), positive=True)
    if "shade" in shape and not 0 <= _number(shape["shade"], _join(path, "shade")) <= 1:
        raise InputError("expected a shading strength in [0, 1]", _join(path, "shade"))
    if "align" in shape:
        _string(shape["align"], _join(path, "align"), ("left", "center", "right"))
    for key in ("fill", "stroke", "back"):
        if shape.get(key) is not None:
            _color(shape[key], _join(path, key))
    return shape


def _camera(raw, base: Path) -> dict:
    """The perspective camera: position, look_at (3-vectors or tracks), fov (degrees, or a track), up."""
    c = _record(raw, "camera", "a camera object with position, look_at and fov", _CAMERA_FIELDS)
    out = {"position": np.array([0.0, 0.0, 1000.0]), "look_at": np.zeros(3), "fov": 40.0, "up": np.array([0.0, 1.0, 0.0])}
    for key in ("position", "look_at", "up", "fov"):
        if key not in c:
            continue
        where = f"camera.{key}"
        if isinstance(c[key], Mapping) and key != "up":
            out[key] = build_track(c[key], where, base)
        elif key == "fov":
            out[key] = _number(c[key], where, positive=True)
        else:
            v = c[key]
            if not (isinstance(v, list) and len(v) == 3):
                raise InputError(f"expected [x, y, z], got {_kind(v)}", where)
            out[key] = np.array([_number(x, f"{where}[{k}]") for k, x in enumerate(v)])
    return out


def _handle(h: Any, path: str) -> Handle:
    h = _record(h, path, "a handle object with 'type' (and 'dt', 'dv' for free/aligned)", _HANDLE_FIELDS)
    htype = _string(h.get("type", "auto-clamped"), _join(path, "type"), ("free", "aligned", "vector", "auto", "auto-clamped"))
    dt = _number(h["dt"], _join(path, "dt")) if "dt" in h else None
    try:
        return Handle(htype, dt, h.get("dv"))
    except InputError as e:
        raise e.at(path) from None


def _key(k: Any, path: str, track_mode: str) -> Key:
    k = _record(k, path, "a key object with 't' and 'v'", _KEY_FIELDS, ("t", "v"))
    t = _number(k["t"], _join(path, "t"))
    mode = k.get("interpolation")
    if mode is not None:
        _string(mode, _join(path, "interpolation"), registry.names())
    ease = k.get("ease")
    if ease is not None:
        _string(ease, _join(path, "ease"))
    left = right = None
    if "handles" in k:
        hp = _join(path, "handles")
        hs = _mapping(k["handles"], hp, "an object with 'left' and/or 'right'")
        _unknown(hs, {"left", "right"}, hp)
        if (mode or track_mode) != "bezier" and "right" in hs:
            raise InputError(
                f"a right handle belongs to a bezier segment, but this key's interpolation is {mode or track_mode!r}",
                _join(hp, "right"),
            )
        left = _handle(hs["left"], _join(hp, "left")) if "left" in hs else None
        right = _handle(hs["right"], _join(hp, "right")) if "right" in hs else None
    extra = {}
    for name in ("tension", "continuity", "bias", "back", "amplitude", "period"):
        if name in k:
            extra[name] = _number(k[name], _join(path, name))
    for name in ("tangent", "in_tangent", "out_tangent", "control"):
        if name in k:
            extra[name] = k[name]
    return Key(t, k["v"], interpolation=mode, ease=ease, left=left, right=right, **extra)


def build_path(spec: Any, path: str, duration: float = 1.0) -> dict:
    """The channels (position, rotation or orientation) of an object moving along a path.

    Without a speed curve the object travels the whole path at constant speed over ``duration``
    (the scene's); a preset without its own duration uses it too.
    """
    from ..path import Path
    from ..path.motion import path_channels
    from ..path.speed import PathMotion, Scaled, integrate_velocity, preset

    spec = _record(spec, path, "a path object with 'svg' or 'points'", _PATH_FIELDS)
    try:
        if "svg" in spec:
            curve = Path.from_svg(_string(spec["svg"], _join(path, "svg")))
        elif "points" in spec:
            kind = _string(spec.get("curve", "catmull-rom"), _join(path, "curve"), _CURVES)
            pts = spec["points"]
            if kind == "polyline":
                curve = Path.polyline(pts)
            elif kind == "catmull-rom":
                curve = Path.catmull_rom(pts, _number(spec.get("alpha", 0.5), _join(path, "alpha")))
            elif kind == "bspline":
                curve = Path.bspline(pts)
            else:
                curve = Path.bezier(pts, 3 if kind == "bezier" else 2)
        else:
            raise InputError("a path needs 'svg' (path data) or 'points'")
    except InputError as e:
        raise e.at(_join(path, "svg" if "svg" in spec else "points")) from None
    curve = curve.with_tolerance(1e-9)  # far below a pixel, and every render worker builds the tables again
    progress = _string(spec.get("progress", "distance"), _join(path, "progress"), ("distance", "normalized", "parameter"))
    if "speed" in spec and "velocity" in spec:
        raise InputError("give either 'speed' or 'velocity', not both", _join(path, "velocity"))
    if "velocity" in spec:
        vtrack = build_track(spec["velocity"], _join(path, "velocity"))
        speed = integrate_velocity(vtrack, float(vtrack.times[0]))
        if progress != "distance":
            raise InputError("a velocity curve integrates to a distance: 'progress' must be 'distance'", _join(path, "progress"))
    else:
        sp = spec.get("speed", {"preset": "linear", "duration": None})
        if isinstance(sp, Mapping) and "preset" in sp:
            sp = _record(sp, _join(path, "speed"), "a speed preset", {"preset", "duration", "profile", "accel"}, ("preset",))
            preset_duration = sp.get("duration")
            try:
                prog = preset(sp["preset"], _number(preset_duration, _join(path, "speed.duration"), positive=True) if preset_duration is not None else duration,
                              sp.get("profile", "sine"), float(sp.get("accel", 0.25)))
            except InputError as e:
                raise e.at(_join(path, "speed")) from None
            total = curve.length if progress == "distance" else (curve.domain[1] if progress == "parameter" else 1.0)
            speed = Scaled(prog, total)
        else:
            speed = build_track(sp, _join(path, "speed"))
    motion = PathMotion(curve, speed, progress, _string(spec.get("outside", "clamp"), _join(path, "outside"), ("clamp", "error")))
    orient = _string(spec["orient"], _join(path, "orient"), ("tangent", "frenet", "rmf")) if "orient" in spec else None
    try:
        return path_channels(curve, motion, orient, _number(spec.get("offset_angle", 0), _join(path, "offset_angle")),
                             spec.get("up", (0.0, 0.0, 1.0)), _number(spec.get("bank", 0), _join(path, "bank")))
    except InputError as e:
        raise e.at(path) from None


_SHAPE_TRACK_FIELDS = {"type", "keys", "method", "match", "ease"}
_SHAPE_KEY_FIELDS = {"t", "points", "svg", "samples", "ease"}


def build_shape_track(spec: Mapping, path: str = ""):
    """A shape track: keys are outlines (points or SVG path data), blended by ``method``."""
    from ..morph.track import ShapeTrack
    from ..path import Path as Curve

    _unknown(spec, _SHAPE_TRACK_FIELDS, path)
    keys_raw = spec.get("keys")
    if not isinstance(keys_raw, list) or not keys_raw:
        raise InputError("expected a non-empty list of keys", _join(path, "keys"))
    times, outlines, eases = [], [], []
    track_ease = _string(spec["ease"], _join(path, "ease")) if "ease" in spec else None
    for i, k in enumerate(keys_raw):
        kp = f"{_join(path, 'keys')}[{i}]"
        k = _record(k, kp, "a key with 't' and 'points' or 'svg'", _SHAPE_KEY_FIELDS, ("t",))
        times.append(_number(k["t"], _join(kp, "t")))
        try:
            if "svg" in k:
                n = int(_number(k.get("samples", 64), _join(kp, "samples"), positive=True))
                outlines.append(Curve.from_svg(_string(k["svg"], _join(kp, "svg"))).unit_speed(n + 1)[:-1])
            elif "points" in k:
                outlines.append(k["points"])
            else:
                raise InputError("a shape key needs 'points' or 'svg'")
        except InputError as e:
            raise e.at(kp) from None
        eases.append(_string(k["ease"], _join(kp, "ease")) if "ease" in k else track_ease)
    match = spec.get("match")
    if match not in (None, "index", "auto"):
        raise InputError(f"unknown match {match!r}; expected 'index' or 'auto'", _join(path, "match"))
    try:
        return ShapeTrack(times, outlines, _string(spec.get("method", "linear"), _join(path, "method")), match, eases[:-1])
    except InputError as e:
        raise e.at(path) from None


def _is_orientation(spec: Mapping) -> bool:
    if spec.get("type") == "orientation":
        return True
    keys = spec.get("keys")
    return isinstance(keys, list) and any(isinstance(k, Mapping) and any(f in k for f in KEY_FORMS) for k in keys)


def build_orientation_track(spec: Mapping, path: str = "") -> OrientationTrack:
    """An orientation track: keys as Euler angles, quaternions, matrices or axis–angle."""
    _unknown(spec, _ORIENTATION_TRACK_FIELDS, path)
    if spec.get("type", "orientation") != "orientation":
        raise InputError(f"unknown track type {spec['type']!r}; expected 'orientation'", _join(path, "type"))
    keys_raw = spec.get("keys")
    if not isinstance(keys_raw, list) or not keys_raw:
        raise InputError("expected a non-empty list of keys", _join(path, "keys"))
    mode = _string(spec.get("interpolation", "slerp"), _join(path, "interpolation"), ORIENTATION_MODES)
    order = spec.get("order", "YXZ")
    degrees = spec.get("degrees", True)
    if not isinstance(degrees, bool):
        raise InputError(f"expected true or false, got {_kind(degrees)}", _join(path, "degrees"))
    times, quats, turns, eases = [], [], [], []
    track_ease = _string(spec["ease"], _join(path, "ease")) if "ease" in spec else None
    for i, k in enumerate(keys_raw):
        kp = f"{_join(path, 'keys')}[{i}]"
        k = _record(k, kp, "a key object with 't' and one of euler, quat, matrix, axis", _ORIENTATION_KEY_FIELDS, ("t",))
        times.append(_number(k["t"], _join(kp, "t")))
        q, turn = key_quaternion(k, order, degrees, kp)
        quats.append(q)
        turns.append(turn)
        eases.append(_string(k["ease"], _join(kp, "ease")) if "ease" in k else track_ease)
    spins = np.full((max(len(times) - 1, 0), 3), np.nan)
    for i in range(len(times) - 1):
        v = keyed_turn(turns[i], turns[i + 1])
        if v is not None:
            spins[i] = v
    try:
        extrapolation = extrapolation_pair(spec.get("extrapolation", "constant"))
        return OrientationTrack(
            times, np.array(quats), mode, eases=eases[:-1], extrapolation=extrapolation, spins=spins,
            bspline_fit=spec.get("bspline", "approximating"), euler_order=order if isinstance(order, str) else "YXZ",
            **{name: _number(spec[name], _join(path, name)) for name in ("tension", "continuity", "bias") if name in spec},
        )
    except InputError as e:
        raise e.at(path) from None


def build_image_morph_track(spec: Mapping, path: str, base: Path):
    """An image morph: ``images`` (files), ``method``, and a value track 0 -> n-1 as ``keys``."""
    from ..morph.imagetrack import ImageMorphTrack

    _unknown(spec, {"type", "images", "method", "lines", "points", "keys", "interpolation", "ease", "extrapolation"}, path)
    imgs = spec.get("images")
    if not isinstance(imgs, list) or len(imgs) < 2:
        raise InputError("expected a list of at least two image files", _join(path, "images"))
    files = [_asset(p, f"{_join(path, 'images')}[{i}]", base) for i, p in enumerate(imgs)]
    value = build_track({k: v for k, v in spec.items() if k in ("keys", "interpolation", "ease", "extrapolation")}, path)
    try:
        return ImageMorphTrack(value, files, spec.get("method", "dissolve"), spec.get("lines"), spec.get("points"))
    except InputError as e:
        raise e.at(path) from None


def build_track(spec: Any, path: str = "", base: Path | None = None):
    """One track from its scene description (a mapping): a Track, ColorTrack, OrientationTrack,
    ShapeTrack or ImageMorphTrack (``base``: the folder that asset paths are relative to)."""
    spec = _mapping(spec, path, "a track object with 'keys'")
    if spec.get("type") == "shape":
        return build_shape_track(spec, path)
    if spec.get("type") == "image-morph":
        return build_image_morph_track(spec, path, base or Path("."))
    if _is_orientation(spec):
        return build_orientation_track(spec, path)
    _unknown(spec, _TRACK_FIELDS, path)
    keys_raw = spec.get("keys")
    if not isinstance(keys_raw, list) or not keys_raw:
        raise InputError("expected a non-empty list of keys", _join(path, "keys"))
    mode = _string(spec.get("interpolation", "linear"), _join(path, "interpolation"), registry.names())
    keys = [_key(k, f"{_join(path, 'keys')}[{i}]", mode) for i, k in enumerate(keys_raw)]
    kwargs: dict[str, Any] = {"interpolation": mode}
    if "extrapolation" in spec:
        kwargs["extrapolation"] = spec["extrapolation"]
    if "ease" in spec:
        kwargs["ease"] = _string(spec["ease"], _join(path, "ease"))
    for name in ("alpha", "tension", "continuity", "bias", "back", "amplitude", "period"):
        if name in spec:
            kwargs[name] = _number(spec[name], _join(path, name))
    if "alpha" in kwargs and not 0 <= kwargs["alpha"] <= 1:
        raise InputError(f"expected alpha in [0, 1], got {kwargs['alpha']:g}", _join(path, "alpha"))
    if "slopes" in spec:
        s = spec["slopes"]
        if not isinstance(s, list) or len(s) != 2:
            raise InputError("expected [start_slope, end_slope]", _join(path, "slopes"))
        kwargs["slopes"] = tuple(s)
    if "bspline" in spec:
        kwargs["bspline_fit"] = _string(spec["bspline"], _join(path, "bspline"), ("approximating", "interpolating"))
    if "smoothing" in spec:
        kwargs["smoothing"] = _string(spec["smoothing"], _join(path, "smoothing"), SMOOTHINGS)
    if "angle" in spec:
        kwargs["angle"] = _string(spec["angle"], _join(path, "angle"), ("deg", "rad"))
    if "wrap" in spec:
        kwargs["wrap"] = _string(spec["wrap"], _join(path, "wrap"), ("none", "shortest"))
    colorful = "space" in spec or "hue" in spec or is_color(keys[0].v)
    try:
        if colorful:
            return ColorTrack(keys, space=spec.get("space", "srgb"), hue=spec.get("hue", "shorter"), **kwargs)
        return Track(keys, **kwargs)
    except InputError as e:
        raise e.at(path) from None

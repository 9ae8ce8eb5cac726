"""Compiling a scene model into channels: every track becomes an object that evaluates arrays.

:func:`compile_scene` takes a validated :class:`inbetweener.model.Scene` and returns a
:class:`CompiledScene` whose objects map property names to channels (:mod:`inbetweener.channels`:
value, color, orientation, shape and image channels, and the channels of motion along a path).
What the model's types cannot check (key times that must increase, a field of another mode, a card
without a camera, a sprite that does not decode) is checked here, so that everything that can fail
fails at load.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .. import model as m
from ..channels.protocol import Channel
from ..errors import InputError
from ..lru import LRU

MAX_FRAMES = 1_000_000  # frames of one render or bake (9 h at 30 fps)


@dataclass(frozen=True)
class CompiledObject:
    """An animated object: an id, its channels by property name, and (to be drawn) a shape."""

    id: str
    tracks: dict[str, Channel]
    shape: m.Shape | None = None
    parent: str | None = None  # the id of the group it moves with (its transform is relative to the parent's)


@dataclass(frozen=True, eq=False)
class CompiledScene:
    """A compiled scene: frame rate, duration, canvas, camera and objects with their channels.

    ``model`` is the scene model it was compiled from (what :func:`inbetweener.dump` writes);
    ``base`` the folder its asset paths are relative to.
    """

    fps: float
    duration: float
    objects: tuple[CompiledObject, ...]
    canvas: m.Canvas
    camera: dict | None = None  # position, look_at, fov: constants or channels; up: a constant
    model: m.Scene | None = field(default=None, repr=False)
    source: str | None = None
    base: str = "."

    def children(self, parent: str | None) -> list[CompiledObject]:
        """The objects whose parent is ``parent`` (None: the top level), in file order."""
        return self._children.get(parent, [])

    @cached_property
    def _children(self) -> dict:
        out: dict = {}
        for o in self.objects:
            out.setdefault(o.parent, []).append(o)
        return out

    def frame_count(self, fps: float | None = None) -> int:
        """round(duration · fps) frames (at least one): a 2 s film at 30 fps is 60 frames, as editors count."""
        n = self.duration * (self.fps if fps is None else fps)
        if n > MAX_FRAMES:
            raise InputError(
                f"{n:.3g} frames ({self.duration:g} s at {self.fps if fps is None else fps:g} fps) are more "
                f"than the {MAX_FRAMES:,} a scene may have",
                "duration",
            )
        return max(1, int(round(n)))

    def frame_times(self, fps: float | None = None, include_end: bool = False) -> np.ndarray:
        """Frame i at i/fps, i = 0 .. frame_count - 1 (the film lasts exactly the duration; a loop does
        not repeat a frame); ``include_end`` adds the time ``duration`` itself, the last key's value."""
        fps = self.fps if fps is None else fps
        t = np.arange(self.frame_count(fps)) / fps
        return np.append(t, self.duration) if include_end and not math.isclose(t[-1], self.duration) else t


def _at(e: InputError, path: str) -> InputError:
    return e if e.path.startswith(path) else e.at(path)


def compile_scene(model: m.Scene, base: str | Path = ".", source: str | None = None) -> CompiledScene:
    """The channels of every object of ``model`` (asset paths relative to ``base``)."""
    from ..path.arclength import prepare_all

    base = Path(base)
    fps = model.frame_rate
    duration = model.duration or (model.canvas.duration if model.canvas else None)
    objects: list[CompiledObject] = []
    last_key = [0.0]
    curves: dict[str, object] = {}  # the paths objects move along, by their place in the document
    for i, o in enumerate(model.objects):
        _object(o, f"objects[{i}]", None, base, float(duration or 1.0), objects, last_key, curves)
    # their arc-length tables, all at once: render workers receive them by pickle
    prepare_all(list(curves.values()), list(curves))
    if duration is None:
        duration = max(last_key[0], 1.0 / fps)
    canvas = model.canvas or m.Canvas()
    camera = _camera(model.camera, base) if model.camera is not None else None
    scene = CompiledScene(float(fps), float(duration), tuple(objects), canvas, camera, model, source, str(base))
    scene.frame_count()  # a film of more frames than a render may have is refused now
    if camera is None:
        for i, o in enumerate(model.objects):
            obj = next(c for c in objects if c.id == o.id)
            if is_card(obj):
                raise InputError(
                    f"object {o.id!r} is a card in 3-D (a 3-D position or an orientation); the scene needs a 'camera'",
                    f"objects[{i}]",
                )
    return scene


def is_card(obj: CompiledObject) -> bool:
    """A planar object in 3-D (drawn through the camera): a 3-D position (track or constant) or an orientation."""
    if obj.shape is None:
        return False
    if "orientation" in obj.tracks or obj.shape.orientation is not None:
        return True
    position = obj.tracks.get("position")
    if position is not None:
        return tuple(position.value_shape) == (3,)
    return len(obj.shape.position) == 3


_TRACKS = LRU(4096)  # compiled tracks by their document: see _reused_track


def _reused_track(spec, base: Path, color: bool):
    """``build_track``, reusing the channel of an identical track document compiled before (tracks
    are immutable): a scene edited one key at a time (the studio) recompiles only the edited track.
    Tracks that read files (image morphs) are always built again."""
    if isinstance(spec, m.ImageMorphTrack):
        return build_track(spec, base, color=color)
    from ..channels import registry

    key = (spec.model_dump_json(), str(base), color, registry.version())
    hit = _TRACKS.get(key)
    return hit if hit is not None else _TRACKS.put(key, build_track(spec, base, color=color))


def _object(
    o: m.SceneObject,
    path: str,
    parent: str | None,
    base: Path,
    scene_duration: float,
    objects: list,
    last_key: list,
    curves: dict,
) -> None:
    """Compile one object (and, depth first, its children) and append it to ``objects``."""
    tracks = {}
    for tname, spec in o.tracks.items():
        tpath = f"{path}.tracks.{tname}"
        try:
            tracks[tname] = _reused_track(spec, base, o.shape is not None and tname in m.shapes.PAINT_COLORS)
        except InputError as e:
            raise _at(e, tpath) from None
        last_key[0] = max(last_key[0], float(tracks[tname].times[-1]))
    if o.path is not None:
        ppath = f"{path}.path"
        try:
            channels = build_path(o.path, scene_duration)
        except InputError as e:
            raise _at(e, ppath) from None
        for cname in channels:
            if cname in tracks:
                raise InputError(
                    f"the path makes '{cname}'; the object also has a '{cname}' track", f"{path}.tracks.{cname}"
                )
        tracks.update(channels)
        curves[ppath] = channels["position"].path
    shape = o.shape
    if shape is None and o.draws():  # a data object (nothing below it draws) stays shapeless
        shape = m.shapes.Group(kind="group")
    if shape is not None:
        shape = _shape(shape, f"{path}.shape", tracks, base)
    objects.append(CompiledObject(o.id, tracks, shape, parent))
    for j, child in enumerate(o.children):
        _object(child, f"{path}.children[{j}]", o.id, base, scene_duration, objects, last_key, curves)


def _asset(name: str, where: str, base: Path) -> str:
    """An asset path, relative to the scene file, that must exist; made absolute, so that a process
    with another working folder (a cluster's worker) finds it too."""
    p = base / name
    if not p.exists():
        raise InputError(f"missing asset {str(p)!r}", where)
    return str(p.resolve())


def _shape(shape: m.Shape, path: str, tracks: dict, base: Path) -> m.Shape:
    if shape.kind == "image":
        if shape.src is None and "morph" not in tracks:
            raise InputError("an image needs 'src' (or a 'morph' track)", f"{path}.src")
        if shape.src is not None:
            from ..fileio import read_rgba as load_image

            src = _asset(shape.src, f"{path}.src", base)
            try:
                load_image(src)  # read now: a broken file is reported here, not while drawing
            except InputError as e:
                raise InputError(e.message, f"{path}.src") from None
            shape = shape.model_copy(update={"src": src})
    if "morph" in tracks:
        want, what = (
            ("image", "an 'image-morph' track") if shape.kind == "image" else ("shape", "a 'shape' track of outlines")
        )
        if tracks["morph"].kind != want:
            raise InputError(f"the 'morph' of a {shape.kind} must be {what}", path.rsplit(".", 1)[0] + ".tracks.morph")
    return shape


def _camera(c: m.Camera, base: Path) -> dict:
    """The perspective camera: constants as arrays, animated fields as channels."""
    out = {}
    for key in ("position", "look_at", "fov", "up"):
        v = getattr(c, key)
        if isinstance(v, m.Model):
            try:
                out[key] = build_track(v, base)
            except InputError as e:
                raise _at(e, f"camera.{key}") from None
        else:
            out[key] = float(v) if key == "fov" else np.array(v, dtype=float)
    return out


# --------------------------------------------------------------------------- tracks
def build_track(spec: m.Model, base: Path | None = None, color: bool = False):
    """One channel from a track model (``base``: the folder asset paths are relative to; ``color``:
    the property is a color, whatever form its keys take)."""
    if isinstance(spec, m.ShapeTrack):
        return build_shape_track(spec)
    if isinstance(spec, m.ImageMorphTrack):
        return build_image_morph_track(spec, base or Path("."))
    if isinstance(spec, m.OrientationTrack):
        return build_orientation_track(spec)
    return build_value_track(spec, color)


def _extrapolation(spec) -> tuple[str, str]:
    """(before, after) from a track's ``extrapolation``: one name for both sides, or the pair."""
    from ..channels.segments import extrapolation_pair

    return extrapolation_pair(spec.extrapolation)


def _given(spec) -> dict:
    """A track's mode fields as the file gives them (the registry's, kept beside the model's own)."""
    return dict(spec.__pydantic_extra__ or {})


def build_value_track(spec: m.ValueTrack, color: bool = False):
    """A ValueChannel (numbers, vectors, angles) or a ColorChannel (for a color property, or when a
    key is a color string or a color space is given)."""
    from ..channels.color import ColorChannel
    from ..channels.value import PENNER, ValueChannel
    from ..color import is_color

    args: dict[str, Any] = dict(
        interpolation=spec.interpolation,
        extrapolation=_extrapolation(spec),
        ease=spec.ease,
        **{n: getattr(spec, n) for n in PENNER if n in spec.model_fields_set},
        **_given(spec),
    )
    asked = color or spec.space is not None or spec.hue is not None  # a color track by its property or its space
    by_key = next((i for i, k in enumerate(spec.keys) if is_color(k.v)), None)
    if asked or by_key is not None:
        try:
            return ColorChannel(spec.keys, space=spec.space or "srgb", hue=spec.hue or "shorter", **args)
        except InputError as e:
            if asked or e.path == f"keys[{by_key}].v":
                raise
            # a value that is no color, in a track that one key's color made a color track: say which
            why = f"keys[{by_key}].v is the color {spec.keys[by_key].v!r}, which makes the track a color track"
            raise InputError(f"{e.message} ({why})", e.path, e.file) from None
    return ValueChannel(spec.keys, wrap=spec.wrap, angle=spec.angle, **args)


def build_orientation_track(spec: m.OrientationTrack):
    """An orientation channel: keys as Euler angles, quaternions, matrices or axis–angle."""
    from ..channels import registry
    from ..channels.orientation import OrientationChannel
    from ..rotation.keys import euler_keys, key_quaternion, keyed_spins

    times = [float(k.t) for k in spec.keys]
    quats = turns = None
    if all(k.euler is not None and k.order is None and k.degrees is None for k in spec.keys):
        try:
            quats, turns = euler_keys([k.euler for k in spec.keys], spec.order, spec.degrees)
        except InputError:  # said again below, with the key it is about
            quats = None
    if quats is None:
        quats, turns = [], []
        for i, k in enumerate(spec.keys):
            q, turn = key_quaternion(k.dump(), spec.order, spec.degrees, f"keys[{i}]")
            quats.append(q)
            turns.append(turn)
    eases = [k.ease if k.ease is not None else spec.ease for k in spec.keys]
    per_key = {
        name: [k.get(name) for k in spec.keys]
        for name in registry.fields("key", "orientation")
        if any(k.get(name) is not None for k in spec.keys)
    }
    return OrientationChannel(
        times,
        np.array(quats),
        spec.interpolation,
        eases=eases[:-1],
        extrapolation=_extrapolation(spec),
        spins=keyed_spins(turns),
        key_fields=per_key,
        euler_order=spec.order,
        **_given(spec),
    )


def build_shape_track(spec: m.ShapeTrack):
    """A shape channel: keys are outlines (points or SVG path data), blended by ``method``."""
    from ..channels.shape import ShapeChannel
    from ..path import Curve

    outlines = []
    for i, k in enumerate(spec.keys):
        try:
            outlines.append(Curve.from_svg(k.svg).outline(k.samples) if k.svg is not None else k.points)
        except InputError as e:
            raise e.at(f"keys[{i}].svg") from None
    eases = [k.ease if k.ease is not None else spec.ease for k in spec.keys]
    return ShapeChannel(
        [k.t for k in spec.keys], outlines, spec.method, spec.match, eases[:-1], extrapolation=_extrapolation(spec)
    )


def build_image_morph_track(spec: m.ImageMorphTrack, base: Path):
    """An image morph: ``images`` (files), ``method``, and a value track 0 -> n-1 as ``keys``."""
    from ..channels.image import ImageChannel

    files = [_asset(p, f"images[{i}]", base) for i, p in enumerate(spec.images)]
    progress = build_value_track(
        m.ValueTrack(
            **{
                k: getattr(spec, k)
                for k in ("keys", "interpolation", "ease", "extrapolation")
                if k in spec.model_fields_set
            }
        )
    )
    return ImageChannel(progress, files, spec.method, spec.lines, spec.points)


def build_path(spec: m.PathSpec, duration: float = 1.0) -> dict:
    """The channels (position, rotation or orientation) of an object moving along a path.

    Without a speed curve the object travels the whole path at constant speed over ``duration``
    (the scene's); a preset without its own duration uses it too.
    """
    from ..channels.path import path_channels
    from ..path import Curve
    from ..path.speed import PathMotion, Scaled, integrate_velocity, preset

    try:
        if spec.svg is not None:
            curve = Curve.from_svg(spec.svg)
        elif spec.curve == "polyline":
            curve = Curve.polyline(spec.points)
        elif spec.curve == "catmull-rom":
            curve = Curve.catmull_rom(spec.points, spec.alpha)
        elif spec.curve == "bspline":
            curve = Curve.bspline(spec.points)
        else:
            curve = Curve.bezier(spec.points, 3 if spec.curve == "bezier" else 2)
    except InputError as e:
        raise e.at("svg" if spec.svg is not None else "points") from None
    curve = curve.with_tolerance(1e-9)  # far below a pixel; the table is built by compile_scene, with the others
    if spec.velocity is not None:
        try:
            vtrack = build_value_track(spec.velocity)
        except InputError as e:
            raise _at(e, "velocity") from None
        speed = integrate_velocity(vtrack, float(vtrack.times[0]))
    elif spec.speed is None or isinstance(spec.speed, m.SpeedPreset):
        sp = spec.speed or m.SpeedPreset(preset="linear")
        try:
            prog = preset(sp.preset, sp.duration or duration, sp.profile, float(sp.accel))
        except InputError as e:
            raise e.at("speed") from None
        total = (
            curve.length if spec.progress == "distance" else (curve.domain[1] if spec.progress == "parameter" else 1.0)
        )
        speed = Scaled(prog, total)
    else:
        try:
            speed = build_value_track(spec.speed)
        except InputError as e:
            raise _at(e, "speed") from None
    motion = PathMotion(curve, speed, spec.progress, spec.outside)
    return path_channels(curve, motion, spec.orient, float(spec.offset_angle), tuple(spec.up), float(spec.bank))

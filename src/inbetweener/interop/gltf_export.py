"""A scene's animation out as glTF 2.0 (``.glb`` / ``.gltf``): objects as nodes with TRS animation.

Flat objects (canvas coordinates, x right, y down) are nodes under a root ``canvas`` node that
flips y (scale 1, -1, 1), in the z = 0 plane: ``position`` -> translation (x, y, 0), ``rotation``°
-> a rotation about z, ``scale`` -> (sx, sy, 1), and a non-zero ``anchor`` a child node
``ID/anchor`` translated by -anchor (our placement is T·R·S·T(-anchor); glTF's is T·R·S), which
holds the object's children.  Cards (3-D objects) are nodes at the top level: ``position`` ->
translation, ``orientation`` -> rotation, an in-plane ``rotation`` a child node ``ID/spin``.
Data objects (an imported glTF's nodes) keep their ``translation``, ``rotation``, ``scale`` and
``weights``.  The camera becomes a glTF perspective camera on a node ``camera`` (position and
look_at as its translation and rotation), its ``yfov`` animated through ``KHR_animation_pointer``.  A shape
track that blends vertices (``linear``) becomes a mesh (its first outline
as a closed line) with a morph target per further key, and its weights animated.  Other tracks
(opacity, paint, other shape blends) have no place in plain glTF and are listed.

A track is written exactly where glTF can hold it: ``STEP`` for holds, ``LINEAR`` for straight
segments (and slerp), ``CUBICSPLINE`` for segments that are cubics in time (Hermite-form modes,
and Bézier segments whose handles sit at a third of the interval), rotations of a linear angle as
``LINEAR`` slerps of at most 90° each.  Anything else — easing, free Bézier handles, mixtures of
holds and curves, splines of orientations, extrapolation past the keys — is resampled over the
scene's duration: ``LINEAR`` keys at the frame rate, halved where the straight (or slerp) piece
strays more than the tolerance from the track, each piece turning at most 90°.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..channels.protocol import Channel
from ..errors import InputError
from ..rotation.quaternion import to_xyzw as _xyzw  # glTF's order
from .gltf import SUFFIXES
from .resample import MAX_TURN, resample, resample_track

TOLERANCE = 1e-4  # of the track's range (rotations: radians)


@dataclass
class Sampled:
    """One sampler and channel of the export: node, glTF path, interpolation, times and the values
    (for CUBICSPLINE (n, 3, D): in-tangent, value, out-tangent)."""

    node: int | None
    path: str
    interpolation: str
    times: np.ndarray
    values: np.ndarray
    pointer: str | None = None  # KHR_animation_pointer's target, for path "pointer"


@dataclass
class Line:
    """What became of one track: its object and name, the node and glTF path, ``exact`` or
    ``resampled``, keys before and after, and the worst error found (None: exact, float32 aside)."""

    object: str
    track: str
    target: str
    how: str
    keys_before: int
    keys_after: int
    error: float | None


# --------------------------------------------------------------------------- value tracks


def _exact_value(tr: Channel, m: np.ndarray, offset: np.ndarray):
    """``(interpolation, times, values)`` writing the value channel ``tr`` mapped by v -> m v + offset
    exactly, or None where glTF cannot hold it."""
    d = tr.describe()
    if d.kind != "value" or d.values is None:  # a path's motion: sampled
        return None
    t, n = d.times, len(d.times)
    if d.discrete or d.eased or not d.held_ends:
        return None
    vals = d.values @ m.T + offset
    if n == 1:
        return "STEP", t, vals
    modes = set(d.modes)
    if modes == {"step"}:
        return "STEP", t, vals
    if modes == {"linear"}:
        return "LINEAR", t, vals
    if "step" in modes:
        return None
    h = np.diff(t)[:, None]
    c = d.coeffs  # power coefficients in u per segment, (4, n-1, D)
    out_t = c[1] / h
    in_t = (c[1] + 2 * c[2] + 3 * c[3]) / h
    bez = ~d.cubic
    if bez.any():
        lx, ly, rx, ry = d.handles
        thirds = np.abs(rx[:-1][bez] - (t[:-1, None][bez] + h[bez] / 3)) + np.abs(
            lx[1:][bez] - (t[1:, None][bez] - h[bez] / 3)
        )
        if np.any(thirds > 1e-9 * h[bez]):
            return None  # x(u) is not linear: y(t) is no cubic
        out_t[bez] = (3 * (ry[:-1] - d.values[:-1]) / h)[bez]
        in_t[bez] = (3 * (d.values[1:] - ly[1:]) / h)[bez]
    tangents_in = np.vstack([np.zeros((1, vals.shape[1] if vals.ndim > 1 else 1)), in_t @ m.T])
    tangents_out = np.vstack([out_t @ m.T, np.zeros((1, tangents_in.shape[1]))])
    return "CUBICSPLINE", t, np.stack([tangents_in, vals, tangents_out], axis=1)


def _weights_channel(tr: Channel, duration, fps, tol):
    """A vertex-blend shape channel as morph-target weights: target j is key j + 1 minus key 0, so that
    at key j the weights are one-hot and between keys they blend two outlines as the track does —
    exactly, as LINEAR weights, unless a segment is eased."""
    from ..channels.segments import segment_coordinates

    d = tr.describe()
    k = len(d.times)

    def weights(t):
        i, u = segment_coordinates(d.times, np.clip(np.asarray(t, float), d.times[0], d.times[-1]))
        u = d.easing.eased(i, u)[0]
        w = np.zeros((len(u), k))
        w[np.arange(len(u)), i] = 1 - u
        w[np.arange(len(u)), i + 1] += u
        return w[:, 1:]

    if not d.eased:
        return "LINEAR", d.times, weights(d.times), True, None
    times, values, worst = resample(weights, 0.0, duration, fps, tol, d.times)
    return "LINEAR", times, values, False, worst


def _dimension(tr) -> int:
    shape = tr.value_shape
    return int(np.prod(shape)) if shape else 1


def _value_channel(tr: Channel, m, offset, duration, fps, tol):
    """(interpolation, times, values, exact?, worst error) of a value track, mapped."""
    exact = _exact_value(tr, m, offset)
    if exact is not None:
        return (*exact, True, None)
    times, values, worst = resample_track(tr, duration, fps, tol, m, offset)
    return "LINEAR", times, values, False, worst


def _angle_channel(tr: Channel, duration, fps, tol):
    """A rotation° track about z as quaternions (x, y, z, w): a linear angle exactly, as slerps of at most 90°."""

    def quat(deg):
        half = np.radians(np.asarray(deg, dtype=float).reshape(-1)) / 2
        return np.stack([np.cos(half), np.zeros_like(half), np.zeros_like(half), np.sin(half)], axis=-1)

    d = tr.describe()
    modes = set(d.modes) if len(d.times) > 1 else {"step"}
    plain = d.values is not None and not d.eased and d.held_ends
    if plain and modes <= {"step", "linear"} and len(modes) == 1:
        t, a = d.times, d.values[:, 0]
        if modes == {"step"}:
            return "STEP", t, _xyzw(quat(a)), True, None
        # split each segment so that no piece turns more than 90°
        times = _split(t, np.abs(np.diff(a)) / 90.0)
        return "LINEAR", times, _xyzw(quat(tr(times))), True, None
    times, values, worst = resample(lambda s: quat(tr(s)), 0.0, duration, fps, tol, tr.times, rotation=True)
    return "LINEAR", times, _xyzw(values), False, worst


def _orientation_channel(tr: Channel, duration, fps, tol):
    """An orientation channel as glTF rotations (x, y, z, w)."""
    d = tr.describe()
    if d.values is None:  # a heading along a path: sampled
        times, values, worst = resample(tr, 0.0, duration, fps, tol, np.asarray(d.times), rotation=True)
        return "LINEAR", times, _xyzw(values), False, worst
    mode = d.params["interpolation"]
    plain = not d.eased and d.held_ends and d.params["spins"] is None
    if plain and (len(d.times) == 1 or mode == "step"):
        return "STEP", d.times, _xyzw(d.values), True, None
    if plain and mode == "cubic":
        a, b = d.params["tangents"]
        v = np.stack([a, d.params["raw"], b], axis=1)
        return "CUBICSPLINE", d.times, _xyzw(v), True, None
    if plain and mode == "slerp":
        from ..rotation import quaternion as qt

        q = d.values  # canonical: each segment the short way, as glTF's LINEAR
        turns = qt.angle_between(q[:-1], q[1:])
        times = _split(d.times, turns / MAX_TURN)
        return "LINEAR", times, _xyzw(qt.canonicalize(tr(times))), True, None
    times, values, worst = resample(tr, 0.0, duration, fps, tol, d.times, rotation=True)
    return "LINEAR", times, _xyzw(values), False, worst


def _split(t: np.ndarray, quarters: np.ndarray) -> np.ndarray:
    """Key times with each interval cut into equal pieces, ``ceil(quarters)`` of them (at least one):
    rotations of at most 90° each, which a player slerps the way we do."""
    times = [t[0]]
    for k, p in enumerate(np.maximum(1, np.ceil(np.asarray(quarters) - 1e-12)).astype(int)):
        times.extend(t[k] + (t[k + 1] - t[k]) * np.arange(1, p + 1) / p)
    return np.asarray(times)


# --------------------------------------------------------------------------- the scene


def _is_card(obj) -> bool:
    from ..scene.compile import is_card

    return obj.shape is not None and is_card(obj)


def plan(scene, tolerance: float = TOLERANCE) -> tuple[list[dict], list[Sampled], list[Line]]:
    """The glTF nodes (as dicts), animation channels and report of ``scene``."""
    if not tolerance > 0:
        raise InputError(f"the tolerance must be positive, got {tolerance!r}", "tolerance")
    nodes: list[dict] = []
    channels: list[Sampled] = []
    report: list[Line] = []
    duration, fps = scene.duration, scene.fps
    flat_root = None
    attach: dict = {}  # object id -> the node its children hang from

    def add(node: dict, parent: int | None) -> int:
        nodes.append({**node, "children": []})
        k = len(nodes) - 1
        if parent is not None:
            nodes[parent]["children"].append(k)
        return k

    def animate(obj, tname, node, path, result, keys_before):
        _add(channels, report, nodes, obj.id, tname, node, path, result, keys_before)

    for obj in scene.objects:
        tracks = obj.tracks
        if obj.shape is None:  # a data object: glTF's own properties
            node = add({"name": obj.id}, attach.get(obj.parent))
            attach[obj.id] = node
            for tname, tr in tracks.items():
                if tname in ("translation", "scale") and tr.kind == "value" and _dimension(tr) == 3:
                    d = 3
                    animate(
                        obj,
                        tname,
                        node,
                        tname,
                        _value_channel(tr, np.eye(d), np.zeros(d), duration, fps, tolerance),
                        len(tr.times),
                    )
                elif tname == "rotation" and tr.kind == "orientation":
                    animate(
                        obj, tname, node, "rotation", _orientation_channel(tr, duration, fps, tolerance), len(tr.times)
                    )
                else:  # weights need the mesh, which the export does not write
                    report.append(Line(obj.id, tname, "-", "not in glTF", len(tr.times), 0, None))
            continue
        card = _is_card(obj)
        parent = attach.get(obj.parent)
        if parent is None and not card:
            if flat_root is None:
                flat_root = add({"name": "canvas", "scale": [1.0, -1.0, 1.0]}, None)
            parent = flat_root
        shape = obj.shape
        node = add({"name": obj.id}, parent)
        static = {}
        for tname in ("position", "rotation", "scale", "anchor", "orientation"):
            if tname in tracks:
                continue
            value = getattr(shape, tname, None)
            if value is not None:
                static[tname] = value
        if "position" in static:
            p = np.asarray(static["position"], float).reshape(-1)
            nodes[node]["translation"] = [float(p[0]), float(p[1]), float(p[2]) if p.size > 2 else 0.0]
        if not card and "scale" in static:
            s = np.broadcast_to(np.asarray(static["scale"], float), (2,))
            nodes[node]["scale"] = [float(s[0]), float(s[1]), 1.0]
        if card and static.get("orientation") is not None:  # (w, x, y, z)
            q = np.asarray(static["orientation"], float)
            nodes[node]["rotation"] = [float(x) for x in _xyzw(q / np.linalg.norm(q))]
        spin = node
        if card and ("rotation" in tracks or float(static.get("rotation", 0.0) or 0.0) != 0.0):
            spin = add({"name": f"{obj.id}/spin"}, node)
        if "rotation" not in tracks and float(static.get("rotation", 0.0) or 0.0) != 0.0:
            half = math.radians(float(static["rotation"])) / 2
            nodes[spin]["rotation"] = [0.0, 0.0, math.sin(half), math.cos(half)]
        anchor_static = np.asarray(static.get("anchor", (0.0, 0.0)), float).reshape(-1)
        inner = spin
        if "anchor" in tracks or np.any(anchor_static != 0):
            inner = add({"name": f"{obj.id}/anchor"}, spin)
            if "anchor" not in tracks:
                nodes[inner]["translation"] = [float(-anchor_static[0]), float(-anchor_static[1]), 0.0]
        attach[obj.id] = inner
        for tname, tr in tracks.items():
            if tname == "position":
                d = _dimension(tr)
                m = np.eye(3, d)
                animate(
                    obj,
                    tname,
                    node,
                    "translation",
                    _value_channel(tr, m, np.zeros(3), duration, fps, tolerance),
                    len(tr.times),
                )
            elif tname == "scale" and not card:
                d = _dimension(tr)
                m = np.array([[1.0], [1.0], [0.0]]) if d == 1 else np.eye(3, 2)
                animate(
                    obj,
                    tname,
                    node,
                    "scale",
                    _value_channel(tr, m, np.array([0.0, 0.0, 1.0]), duration, fps, tolerance),
                    len(tr.times),
                )
            elif tname == "rotation":
                animate(obj, tname, spin, "rotation", _angle_channel(tr, duration, fps, tolerance), len(tr.times))
            elif tname == "orientation":
                animate(obj, tname, node, "rotation", _orientation_channel(tr, duration, fps, tolerance), len(tr.times))
            elif tname == "anchor":
                m = -np.eye(3, _dimension(tr))
                animate(
                    obj,
                    tname,
                    inner,
                    "translation",
                    _value_channel(tr, m, np.zeros(3), duration, fps, tolerance),
                    len(tr.times),
                )
            elif tname == "outline" and tr.kind == "shape" and tr.describe().modes[:1] == ("linear",):
                outlines = tr.describe().values
                nodes[inner]["mesh"] = {"base": outlines[0], "targets": outlines[1:] - outlines[0]}
                animate(obj, tname, inner, "weights", _weights_channel(tr, duration, fps, tolerance), len(tr.times))
            else:
                report.append(Line(obj.id, tname, "-", "not in glTF", len(tr.times), 0, None))
    if scene.camera is not None:
        _camera(scene, nodes, channels, report, tolerance, add)
    return nodes, channels, report


def _camera(scene, nodes, channels, report, tolerance, add) -> None:
    """The scene's camera as a glTF perspective camera on a node of its own: its translation the
    camera's position, its rotation from look_at and up (glTF's cameras look down -z with y up),
    its ``yfov`` (radians) animated through ``KHR_animation_pointer`` when the fov is a track."""
    from ..camera import view_matrix
    from ..rotation import convert
    from ..rotation import quaternion as qt

    cam, duration, fps = scene.camera, scene.duration, scene.fps

    def at(key, t):
        v = cam[key]
        return (
            np.asarray(v(t), float).reshape(len(t), -1)
            if callable(v)
            else np.broadcast_to(np.asarray(v, float), (len(t), np.size(v)))
        )

    def rotation(t):
        eye, target = at("position", t), at("look_at", t)
        up = np.asarray(cam["up"], float)
        m = np.array([view_matrix(e, g, up) for e, g in zip(eye, target)])  # rows right, down, forward
        to_world = np.stack([m[:, 0], -m[:, 1], -m[:, 2]], axis=-1)  # columns: right, up, backward
        return qt.canonicalize(convert.from_matrix(to_world))

    fov0 = float(at("fov", np.zeros(1))[0, 0])
    node = add(
        {
            "name": "camera",
            "camera": 0,
            "yfov": math.radians(fov0),
            "aspect": float(scene.canvas.width) / float(scene.canvas.height),
        },
        None,
    )
    t0 = np.zeros(1)
    if callable(cam["position"]):
        animate_camera = _value_channel(cam["position"], np.eye(3), np.zeros(3), duration, fps, tolerance)
        _add(
            channels,
            report,
            nodes,
            "camera",
            "position",
            node,
            "translation",
            animate_camera,
            len(cam["position"].times),
        )
    else:
        nodes[node]["translation"] = [float(x) for x in at("position", t0)[0]]
    if callable(cam["position"]) or callable(cam["look_at"]):
        keys = np.unique(
            np.concatenate([np.asarray(cam[k].times) for k in ("position", "look_at") if callable(cam[k])])
        )
        times, values, worst = resample(rotation, 0.0, duration, fps, tolerance, keys, rotation=True)
        _add(
            channels,
            report,
            nodes,
            "camera",
            "look_at",
            node,
            "rotation",
            ("LINEAR", times, _xyzw(values), False, worst),
            len(keys),
        )
    else:
        nodes[node]["rotation"] = [float(x) for x in _xyzw(rotation(t0)[0])]
    if callable(cam["fov"]):
        result = _value_channel(cam["fov"], np.array([[math.pi / 180]]), np.zeros(1), duration, fps, tolerance)
        _add(
            channels,
            report,
            nodes,
            "camera",
            "fov",
            None,
            "pointer",
            result,
            len(cam["fov"].times),
            pointer="/cameras/0/perspective/yfov",
        )


def _add(channels, report, nodes, oid, tname, node, path, result, keys_before, pointer=None) -> None:
    interp, times, values, exact, worst = result
    channels.append(Sampled(node, path, interp, np.asarray(times, float), np.asarray(values, float), pointer))
    target = pointer if pointer else f"{nodes[node]['name']}.{path}"
    report.append(Line(oid, tname, target, f"exact {interp}" if exact else "resampled", keys_before, len(times), worst))


def export_gltf(scene, output, tolerance: float = TOLERANCE) -> list[Line]:
    """Write ``scene``'s animation to ``output`` (``.glb`` or ``.gltf``, atomically); returns the report."""
    from pathlib import Path

    import pygltflib as g

    from ..fileio import write_atomic

    out = Path(output)
    if out.suffix.lower() not in SUFFIXES:
        raise InputError(f"a glTF export is .glb or .gltf, not {out.suffix or 'a folder'!r}", "output")
    nodes, channels, report = plan(scene, tolerance)
    if not nodes:
        raise InputError("the scene has no objects to export", "objects")
    doc = g.GLTF2(asset=g.Asset(version="2.0", generator="inbetweener"), scene=0)
    blob = bytearray()

    def accessor(values: np.ndarray, minmax: bool = False) -> int:
        values = np.asarray(values, dtype="<f4").reshape(len(values), -1)
        while len(blob) % 4:
            blob.append(0)
        data = values.tobytes()
        doc.bufferViews.append(g.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data)))
        blob.extend(data)
        acc = g.Accessor(
            bufferView=len(doc.bufferViews) - 1,
            componentType=5126,
            count=len(values),
            type={1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}[values.shape[1]],
        )
        if minmax:
            acc.min, acc.max = [float(x) for x in values.min(axis=0)], [float(x) for x in values.max(axis=0)]
        doc.accessors.append(acc)
        return len(doc.accessors) - 1

    for n in nodes:
        doc.nodes.append(
            g.Node(
                name=n["name"],
                children=n["children"] or [],
                translation=n.get("translation"),
                rotation=n.get("rotation"),
                scale=n.get("scale"),
                camera=n.get("camera"),
            )
        )
        if "mesh" in n:  # an outline and its morph targets, as a closed line
            base, targets = n["mesh"]["base"], n["mesh"]["targets"]

            def xyz(a):
                return np.hstack([a, np.zeros((len(a), 1))])

            prim = g.Primitive(
                attributes=g.Attributes(POSITION=accessor(xyz(base), minmax=True)),
                mode=2,
                targets=[{"POSITION": accessor(xyz(d), minmax=True)} for d in targets],
            )
            doc.meshes.append(g.Mesh(primitives=[prim], weights=[0.0] * len(targets)))
            doc.nodes[-1].mesh = len(doc.meshes) - 1
        if "camera" in n:
            doc.cameras = [
                g.Camera(
                    type="perspective", perspective=g.Perspective(yfov=n["yfov"], aspectRatio=n["aspect"], znear=0.01)
                )
            ]
    children = {c for n in nodes for c in n["children"]}
    doc.scenes = [g.Scene(nodes=[k for k in range(len(nodes)) if k not in children])]
    if channels:
        anim = g.Animation(
            name=scene.model.name if scene.model is not None and scene.model.name else "scene", samplers=[], channels=[]
        )
        for ch in channels:
            values = ch.values.reshape(-1, ch.values.shape[-1]) if ch.values.ndim == 3 else ch.values
            if ch.path == "weights":
                values = values.reshape(-1, 1)
            anim.samplers.append(
                g.AnimationSampler(
                    input=accessor(ch.times[:, None], minmax=True),
                    output=accessor(values),
                    interpolation=ch.interpolation,
                )
            )
            target = g.AnimationChannelTarget(node=ch.node, path=ch.path)
            if ch.pointer is not None:
                target.extensions = {"KHR_animation_pointer": {"pointer": ch.pointer}}
                doc.extensionsUsed = sorted(set(doc.extensionsUsed or []) | {"KHR_animation_pointer"})
            anim.channels.append(g.AnimationChannel(sampler=len(anim.samplers) - 1, target=target))
        doc.animations = [anim]
    doc.buffers = [g.Buffer(byteLength=len(blob))]
    doc.set_binary_blob(bytes(blob))
    if out.suffix.lower() == ".glb":
        data = b"".join(doc.save_to_bytes())
    else:
        doc.convert_buffers(g.BufferFormat.DATAURI)
        data = doc.to_json()
    write_atomic(out, data)
    return report

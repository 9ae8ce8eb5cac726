"""glTF 2.0 animations in: an animation of a ``.gltf`` / ``.glb`` file as a scene model.

Each animated node becomes an object named after the node (``node<index>`` where unnamed), inside
the objects of its animated or grouping ancestors (the node hierarchy is kept), with the tracks
``translation``, ``rotation`` (an orientation track: keys as quaternions, baked as w, x, y, z),
``scale`` and ``weights``.  Interpolation as glTF 2.0's Appendix C says: ``STEP`` holds, ``LINEAR``
lerps (rotations: slerp on the shorter arc), ``CUBICSPLINE`` is a Hermite cubic whose stored
tangents are dv/dt (the spec scales them by the key interval inside the basis, as our ``hermite``
mode does), rotations normalized after; outside the key range the value is clamped.  Accessors
may be float32 or normalized integers.  The file is read with ``pygltflib``; accessors are decoded
here, with numpy, and every defect is reported at its JSON path (``animations[0].samplers[2].output``).
"""

from __future__ import annotations

import base64
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError

SUFFIXES = (".gltf", ".glb")
PATHS = ("translation", "rotation", "scale", "weights")
MODES = {"STEP": "step", "LINEAR": "linear", "CUBICSPLINE": "hermite"}
ROTATION_MODES = {"STEP": "step", "LINEAR": "slerp", "CUBICSPLINE": "cubic"}
_COMPONENTS = {5120: (np.int8, 127.0), 5121: (np.uint8, 255.0), 5122: (np.int16, 32767.0), 5123: (np.uint16, 65535.0),
               5125: (np.uint32, None), 5126: (np.float32, None)}
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
UNIT_TOLERANCE = 1e-3  # |q| further than this from 1: a rotation key that is not unit length


@dataclass
class Imported:
    """An imported animation: the scene model, the clip's name, all clip names, and warnings."""

    model: object
    clip: str
    clips: list[str]
    warnings: list[str] = field(default_factory=list)


def read(path: str | Path):
    """The glTF document of ``path`` (``pygltflib.GLTF2``), or a located error."""
    import pygltflib

    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise InputError(f"cannot read: {e.strerror or e}", file=str(path)) from None
    try:
        if data[:4] == b"glTF":
            doc = pygltflib.GLTF2.load_from_bytes(data)
        else:
            doc = pygltflib.GLTF2.from_json(data.decode("utf-8"))
    except Exception as e:  # pygltflib raises whatever its JSON and struct parsing raise
        raise InputError(f"not a glTF 2.0 file: {str(e)[:200]}", file=str(path)) from None
    if doc.asset is None or not str(doc.asset.version or "").startswith("2."):
        raise InputError(f"glTF version {getattr(doc.asset, 'version', None)!r} is not 2.x", "asset.version", str(path))
    return doc


class _Buffers:
    """The bytes of a document's buffers: the GLB's binary chunk, data URIs, or files beside it."""

    def __init__(self, doc, path: Path):
        self.doc, self.path, self.cache = doc, path, {}

    def buffer(self, index: int, where: str) -> bytes:
        if index in self.cache:
            return self.cache[index]
        buffers = self.doc.buffers or []
        if not 0 <= index < len(buffers):
            raise InputError(f"buffer {index} does not exist ({len(buffers)} buffers)", where)
        b, bwhere = buffers[index], f"buffers[{index}]"
        if b.uri is None:
            data = self.doc.binary_blob() if index == 0 else None
            if data is None:
                raise InputError("a buffer without 'uri' must be the GLB's binary chunk", bwhere)
        elif b.uri.startswith("data:"):
            try:
                data = base64.b64decode(b.uri.split(",", 1)[1], validate=True)
            except (IndexError, ValueError):
                raise InputError("its data URI is not valid base64", f"{bwhere}.uri") from None
        else:
            from urllib.parse import unquote

            try:
                data = (self.path.parent / unquote(b.uri)).read_bytes()
            except OSError as e:
                raise InputError(f"cannot read {b.uri!r}: {e.strerror or e}", f"{bwhere}.uri") from None
        if b.byteLength is None or len(data) < b.byteLength:
            raise InputError(f"holds {len(data)} bytes, not the byteLength {b.byteLength}", bwhere)
        self.cache[index] = data
        return data

    def accessor(self, index, where: str) -> np.ndarray:
        """Accessor ``index`` as float64, (count, width); normalized integers mapped to [-1, 1] / [0, 1]."""
        accessors = self.doc.accessors or []
        if not isinstance(index, int) or not 0 <= index < len(accessors):
            raise InputError(f"accessor {index} does not exist ({len(accessors)} accessors)", where)
        a, awhere = accessors[index], f"accessors[{index}]"
        if a.componentType not in _COMPONENTS or a.type not in _WIDTHS:
            raise InputError(f"unsupported componentType {a.componentType} / type {a.type!r}", awhere)
        if a.sparse is not None:
            raise InputError("sparse accessors are not supported in animations", f"{awhere}.sparse")
        if a.bufferView is None:
            raise InputError("an animation accessor needs a bufferView", awhere)
        dtype, scale = _COMPONENTS[a.componentType]
        width, count = _WIDTHS[a.type], int(a.count or 0)
        views = self.doc.bufferViews or []
        if not 0 <= a.bufferView < len(views):
            raise InputError(f"bufferView {a.bufferView} does not exist", f"{awhere}.bufferView")
        view = views[a.bufferView]
        data = self.buffer(view.buffer, f"bufferViews[{a.bufferView}].buffer")
        start = int(view.byteOffset or 0)
        if start + int(view.byteLength or 0) > len(data):
            raise InputError(f"runs past the end of buffer {view.buffer} ({len(data)} bytes)", f"bufferViews[{a.bufferView}]")
        item = np.dtype(dtype).itemsize * width
        stride = int(view.byteStride or item)
        offset = int(a.byteOffset or 0)
        need = offset + (stride * (count - 1) + item if count else 0)
        if need > int(view.byteLength or 0):
            raise InputError(f"{count} elements at byteOffset {offset} need {need} bytes; its bufferView has "
                             f"{view.byteLength}", awhere)
        raw = np.frombuffer(data, np.uint8, count=int(view.byteLength), offset=start)
        rows = np.lib.stride_tricks.as_strided(raw[offset:], (count, item), (stride, 1)) if count else np.zeros((0, item), np.uint8)
        values = np.ascontiguousarray(rows).view(np.dtype(dtype).newbyteorder("<")).reshape(count, width).astype(float)
        if scale is not None:
            if not a.normalized:
                raise InputError("integer components in an animation must be normalized", f"{awhere}.normalized")
            values = np.maximum(values / scale, -1.0)
        if not np.all(np.isfinite(values)):
            raise InputError("holds NaN or infinite values", awhere)
        return values


def clip_names(doc) -> list[str]:
    return [a.name or f"animation{k}" for k, a in enumerate(doc.animations or [])]


def import_gltf(path: str | Path, animation: str | int | None = None, fps: float | None = None) -> Imported:
    """Animation ``animation`` (a name or an index; default the first) of the glTF file ``path``,
    as a scene model; its duration is the clip's last key time."""
    from ..scene.io import parse_scene

    path = Path(path)
    doc = read(path)
    clips = clip_names(doc)
    if not clips:
        raise InputError("has no animations", "animations", str(path))
    k = _pick(clips, animation)
    warnings: list[str] = []
    try:
        tracks, end = _tracks(doc, _Buffers(doc, path), k, warnings)
    except InputError as e:
        raise e.at(file=str(path)) from None
    nodes = doc.nodes or []
    names = _node_ids(nodes)
    parents = {c: p for p, n in enumerate(nodes) for c in (n.children or [])}
    keep = set()
    for n in tracks:  # every animated node and its ancestors
        while n is not None and n not in keep:
            keep.add(n)
            n = parents.get(n)

    def obj(n):
        o = {"id": names[n], "tracks": tracks.get(n, {})}
        kids = [obj(c) for c in (nodes[n].children or []) if c in keep]
        if kids:
            o["children"] = kids
        return o

    roots = [n for n in sorted(keep) if parents.get(n) not in keep]
    doc_scene = {"inbetweener": 1, "name": f"{path.name}: {clips[k]}", "duration": max(end, 1e-3),
                 "objects": [obj(n) for n in roots]}
    if fps is not None:
        doc_scene["fps"] = fps
    return Imported(parse_scene(doc_scene, str(path)), clips[k], clips, warnings)


def _pick(clips: list[str], animation) -> int:
    if animation is None:
        return 0
    if isinstance(animation, int) or str(animation).isdigit():
        k = int(animation)
        if 0 <= k < len(clips):
            return k
    elif animation in clips:
        return clips.index(animation)
    raise InputError(f"no animation {animation!r}; the file has {', '.join(f'{i}: {c!r}' for i, c in enumerate(clips))}",
                     "animation")


def _node_ids(nodes) -> list[str]:
    """Object ids: node names, made unique (``name``, ``name.1``), ``node<index>`` where unnamed."""
    seen: dict = {}
    out = []
    for i, n in enumerate(nodes):
        base = n.name or f"node{i}"
        name = base if base not in seen else f"{base}.{seen[base]}"
        seen[base] = seen.get(base, 0) + 1
        out.append(name)
    return out


def _tracks(doc, buffers: _Buffers, k: int, warnings: list[str]) -> tuple[dict, float]:
    """The tracks of animation ``k`` by node index, and the clip's last key time."""
    anim = doc.animations[k]
    where = f"animations[{k}]"
    samplers = anim.samplers or []
    out: dict = {}
    end = 0.0
    nodes = doc.nodes or []
    for c, channel in enumerate(anim.channels or []):
        cwhere = f"{where}.channels[{c}]"
        target = channel.target
        if target is None or target.path not in PATHS:
            if target is not None and target.path == "pointer":
                continue  # KHR_animation_pointer targets: not node properties
            raise InputError(f"unknown target path {getattr(target, 'path', None)!r}; expected one of {', '.join(PATHS)}",
                             f"{cwhere}.target.path")
        if target.node is None:
            continue  # the spec allows channels without a node (targeting extensions): nothing to animate
        if not 0 <= target.node < len(nodes):
            raise InputError(f"node {target.node} does not exist ({len(nodes)} nodes)", f"{cwhere}.target.node")
        if not isinstance(channel.sampler, int) or not 0 <= channel.sampler < len(samplers):
            raise InputError(f"sampler {channel.sampler} does not exist ({len(samplers)} samplers)", f"{cwhere}.sampler")
        s = samplers[channel.sampler]
        swhere = f"{where}.samplers[{channel.sampler}]"
        interp = s.interpolation or "LINEAR"
        if interp not in MODES:
            raise InputError(f"unknown interpolation {interp!r}; expected STEP, LINEAR or CUBICSPLINE", f"{swhere}.interpolation")
        times = buffers.accessor(s.input, f"{swhere}.input")[:, 0]
        values = buffers.accessor(s.output, f"{swhere}.output")
        n = len(times)
        if n == 0:
            raise InputError("has no keys", f"{swhere}.input")
        if np.any(np.diff(times) <= 0):
            i = int(np.flatnonzero(np.diff(times) <= 0)[0]) + 1
            raise InputError(f"key times must increase strictly, but {times[i]:g} follows {times[i - 1]:g}", f"{swhere}.input")
        per_key = 3 if interp == "CUBICSPLINE" else 1
        if target.path == "weights":
            if len(values) % (n * per_key):
                raise InputError(f"{len(values)} values are not a whole number of weights per key for {n} keys",
                                 f"{swhere}.output")
            values = values.reshape(n * per_key, -1)
        width = {"translation": 3, "rotation": 4, "scale": 3}.get(target.path, values.shape[1])
        if values.shape != (n * per_key, width):
            raise InputError(f"{len(values)} outputs of {values.shape[1]} components for {n} input times: expected "
                             f"{n * per_key} of {width} ({interp})", f"{swhere}.output")
        triples = values.reshape(n, per_key, width)
        v = triples[:, 1] if per_key == 3 else triples[:, 0]
        end = max(end, float(times[-1]))
        name = target.path
        if name == "rotation":
            track = _rotation(times, triples, interp, swhere, warnings)
        else:
            track = _value(times, v, triples, interp, name == "weights" and width == 1)
        out.setdefault(target.node, {})[name] = track
    return out, end


def _value(times, v, triples, interp: str, scalar: bool) -> dict:
    def val(x):
        return float(x[0]) if scalar else [float(c) for c in x]

    keys = []
    for i, t in enumerate(times):
        key = {"t": float(t), "v": val(v[i])}
        if interp == "CUBICSPLINE":
            key["in_tangent"], key["out_tangent"] = val(triples[i, 0]), val(triples[i, 2])
        keys.append(key)
    return {"keys": keys, "interpolation": MODES[interp]}


def _rotation(times, triples, interp: str, where: str, warnings: list[str]) -> dict:
    """An orientation track from glTF's (x, y, z, w) quaternions; keys that are not unit length are
    normalized, and said so."""
    xyzw = triples[:, 1] if interp == "CUBICSPLINE" else triples[:, 0]
    size = np.linalg.norm(xyzw, axis=1)
    if np.any(size < 1e-12):
        raise InputError(f"rotation key {int(np.argmax(size < 1e-12))} is a zero quaternion", f"{where}.output")
    off = np.abs(size - 1) > UNIT_TOLERANCE
    if off.any():
        warnings.append(f"{where}.output: {int(off.sum())} rotation key(s) not unit length (|q| from {size.min():.4g} "
                        f"to {size.max():.4g}): normalized")

    def wxyz(q):
        return [float(q[3]), float(q[0]), float(q[1]), float(q[2])]

    keys = []
    for i, t in enumerate(times):
        key = {"t": float(t), "quat": wxyz(xyzw[i])}
        if interp == "CUBICSPLINE":
            key["in_tangent"], key["out_tangent"] = wxyz(triples[i, 0]), wxyz(triples[i, 2])
        keys.append(key)
    return {"type": "orientation", "keys": keys, "interpolation": ROTATION_MODES[interp]}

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

from ..channels.segments import check_key_times
from ..errors import InputError
from ..rotation.quaternion import from_xyzw

SUFFIXES = (".gltf", ".glb")
PATHS = ("translation", "rotation", "scale", "weights")
MODES = {"STEP": "step", "LINEAR": "linear", "CUBICSPLINE": "hermite"}
ROTATION_MODES = {"STEP": "step", "LINEAR": "slerp", "CUBICSPLINE": "cubic"}
_COMPONENTS = {
    5120: (np.int8, 127.0),
    5121: (np.uint8, 255.0),
    5122: (np.int16, 32767.0),
    5123: (np.uint16, 65535.0),
    5125: (np.uint32, None),
    5126: (np.float32, None),
}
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
    binary = data[:4] == b"glTF"
    if binary:  # the binary container's 12-byte header: magic, version, total length
        declared = int.from_bytes(data[8:12], "little") if len(data) >= 12 else None
        if declared is None or declared > len(data):
            raise InputError(
                f"the .glb is cut short: {len(data):,} bytes of the {declared or 12:,} its header gives", file=str(path)
            )
    try:
        if binary:
            doc = pygltflib.GLTF2.load_from_bytes(data)
        else:
            doc = pygltflib.GLTF2.from_json(data.decode("utf-8"))
    except Exception as e:  # pygltflib raises whatever its JSON and struct parsing raise
        raise InputError(f"not a glTF 2.0 file: {str(e)[:200]}", file=str(path)) from None
    if doc.asset is None or not str(doc.asset.version or "").startswith("2."):
        raise InputError(f"glTF version {getattr(doc.asset, 'version', None)!r} is not 2.x", "asset.version", str(path))
    return doc


def _whole(v, where: str, what: str = "a whole number >= 0") -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < 0:
        raise InputError(f"expected {what}, got {v!r}"[:200], where)
    return v


def _element(items, index, kind, where: str, what: str, container: str | None = None):
    """``items[index]``, which must exist and be a ``kind`` (pygltflib leaves wrong JSON types as they
    are); ``where``: the reference's path, ``container``: the list's (default ``what`` + s)."""
    items = items if isinstance(items, list) else []
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(items):
        raise InputError(f"{what} {index!r} does not exist ({len(items)} {what}s)"[:200], where)
    item = items[index]
    if not isinstance(item, kind):
        raise InputError(f"expected an object, got {item!r}"[:200], f"{container or what + 's'}[{index}]")
    return item


class _Buffers:
    """The bytes of a document's buffers: the GLB's binary chunk, data URIs, or files beside it."""

    def __init__(self, doc, path: Path):
        self.doc, self.path, self.cache = doc, path, {}

    def buffer(self, index: int, where: str) -> bytes:
        import pygltflib

        if isinstance(index, int) and index in self.cache:
            return self.cache[index]
        b = _element(self.doc.buffers, index, pygltflib.Buffer, where, "buffer")
        bwhere = f"buffers[{index}]"
        if b.uri is not None and not isinstance(b.uri, str):
            raise InputError(f"expected a URI string, got {b.uri!r}"[:200], f"{bwhere}.uri")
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
        if len(data) < _whole(b.byteLength, f"{bwhere}.byteLength"):
            raise InputError(f"holds {len(data)} bytes, not the byteLength {b.byteLength}", bwhere)
        self.cache[index] = data
        return data

    def accessor(self, index, where: str) -> np.ndarray:
        """Accessor ``index`` as float64, (count, width); normalized integers mapped to [-1, 1] / [0, 1]."""
        import pygltflib

        a = _element(self.doc.accessors, index, pygltflib.Accessor, where, "accessor")
        awhere = f"accessors[{index}]"
        if a.componentType not in _COMPONENTS or a.type not in _WIDTHS:
            raise InputError(f"unsupported componentType {a.componentType!r} / type {a.type!r}"[:200], awhere)
        if a.sparse is not None:
            raise InputError("sparse accessors are not supported in animations", f"{awhere}.sparse")
        if a.bufferView is None:
            raise InputError("an animation accessor needs a bufferView", awhere)
        dtype, scale = _COMPONENTS[a.componentType]
        width, count = _WIDTHS[a.type], _whole(a.count, f"{awhere}.count")
        view = _element(self.doc.bufferViews, a.bufferView, pygltflib.BufferView, f"{awhere}.bufferView", "bufferView")
        vwhere = f"bufferViews[{a.bufferView}]"
        data = self.buffer(view.buffer, f"{vwhere}.buffer")
        start = _whole(view.byteOffset or 0, f"{vwhere}.byteOffset")
        length = _whole(view.byteLength, f"{vwhere}.byteLength")
        if start + length > len(data):
            raise InputError(f"runs past the end of buffer {view.buffer} ({len(data)} bytes)", vwhere)
        item = np.dtype(dtype).itemsize * width
        stride = _whole(view.byteStride or item, f"{vwhere}.byteStride")
        if stride < item:
            raise InputError(f"byteStride {stride} is less than an element's {item} bytes", f"{vwhere}.byteStride")
        offset = _whole(a.byteOffset or 0, f"{awhere}.byteOffset")
        need = offset + (stride * (count - 1) + item if count else 0)
        if need > length:
            raise InputError(
                f"{count} elements at byteOffset {offset} need {need} bytes; its bufferView has {view.byteLength}",
                awhere,
            )
        raw = np.frombuffer(data, np.uint8, count=length, offset=start)
        rows = (
            np.lib.stride_tricks.as_strided(raw[offset:], (count, item), (stride, 1))
            if count
            else np.zeros((0, item), np.uint8)
        )
        values = np.ascontiguousarray(rows).view(np.dtype(dtype).newbyteorder("<")).reshape(count, width).astype(float)
        if scale is not None:
            if a.normalized is not True:
                raise InputError("integer components in an animation must be normalized", f"{awhere}.normalized")
            values = np.maximum(values / scale, -1.0)
        if not np.all(np.isfinite(values)):
            raise InputError("holds NaN or infinite values", awhere)
        return values


def clip_names(doc) -> list[str]:
    import pygltflib

    anims = doc.animations if isinstance(doc.animations, list) else []
    for k, a in enumerate(anims):
        if not isinstance(a, pygltflib.Animation):
            raise InputError(f"expected an object, got {a!r}"[:200], f"animations[{k}]")
    return [a.name if isinstance(a.name, str) and a.name else f"animation{k}" for k, a in enumerate(anims)]


def import_gltf(path: str | Path, animation: str | int | None = None, fps: float | None = None) -> Imported:
    """Animation ``animation`` (a name or an index; default the first) of the glTF file ``path``,
    as a scene model; its duration is the clip's last key time."""
    from ..model.parse import parse_scene

    path = Path(path)
    doc = read(path)
    try:
        clips = clip_names(doc)
    except InputError as e:
        raise e.at(file=str(path)) from None
    if not clips:
        raise InputError("has no animations", "animations", str(path))
    k = _pick(clips, animation)
    warnings: list[str] = []
    try:
        nodes = _nodes(doc)
        tracks, end = _tracks(doc, nodes, _Buffers(doc, path), k, warnings)
    except InputError as e:
        raise e.at(file=str(path)) from None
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
    doc_scene = {
        "inbetweener": 1,
        "name": f"{path.name}: {clips[k]}",
        "duration": max(end, 1e-3),
        "objects": [obj(n) for n in roots],
    }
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
    raise InputError(
        f"no animation {animation!r}; the file has {', '.join(f'{i}: {c!r}' for i, c in enumerate(clips))}", "animation"
    )


def _nodes(doc) -> list:
    """The document's nodes, checked: objects whose children are indices of other nodes, a tree."""
    import pygltflib

    nodes = doc.nodes if isinstance(doc.nodes, list) else []
    parent: dict = {}
    for i, n in enumerate(nodes):
        if not isinstance(n, pygltflib.Node):
            raise InputError(f"expected an object, got {n!r}"[:200], f"nodes[{i}]")
        kids = n.children or []
        if not isinstance(kids, list):
            raise InputError(f"expected a list of node indices, got {kids!r}"[:200], f"nodes[{i}].children")
        for j, c in enumerate(kids):
            if isinstance(c, bool) or not isinstance(c, int) or not 0 <= c < len(nodes) or c == i:
                raise InputError(f"node {c!r} does not exist or is the node itself"[:200], f"nodes[{i}].children[{j}]")
            if c in parent:
                raise InputError(
                    f"node {c} is a child of nodes {parent[c]} and {i}: glTF's nodes form trees",
                    f"nodes[{i}].children[{j}]",
                )
            parent[c] = i
    for c in parent:  # no cycles: every chain of parents ends
        seen, n = set(), c
        while n in parent:
            if n in seen:
                raise InputError("the nodes' children form a cycle", f"nodes[{n}].children")
            seen.add(n)
            n = parent[n]
    return nodes


def _node_ids(nodes) -> list[str]:
    """Object ids: node names, made unique (``name``, ``name.1``), ``node<index>`` where unnamed."""
    seen: dict = {}
    out = []
    for i, n in enumerate(nodes):
        base = n.name if isinstance(n.name, str) and n.name else f"node{i}"
        name = base if base not in seen else f"{base}.{seen[base]}"
        seen[base] = seen.get(base, 0) + 1
        out.append(name)
    return out


def _tracks(doc, nodes: list, buffers: _Buffers, k: int, warnings: list[str]) -> tuple[dict, float]:
    """The tracks of animation ``k`` by node index (``nodes``: the checked :func:`_nodes`), and the
    clip's last key time."""
    import pygltflib

    anim = doc.animations[k]
    where = f"animations[{k}]"
    out: dict = {}
    end = 0.0
    channels = anim.channels if isinstance(anim.channels, list) else []
    for c, channel in enumerate(channels):
        cwhere = f"{where}.channels[{c}]"
        channel = _element(channels, c, pygltflib.AnimationChannel, cwhere, "channel", f"{where}.channels")
        target = channel.target
        if not isinstance(target, pygltflib.AnimationChannelTarget) or target.path not in PATHS:
            if isinstance(target, pygltflib.AnimationChannelTarget) and target.path == "pointer":
                continue  # KHR_animation_pointer targets: not node properties
            raise InputError(
                f"unknown target path {getattr(target, 'path', None)!r}; expected one of {', '.join(PATHS)}"[:240],
                f"{cwhere}.target.path",
            )
        if target.node is None:
            continue  # the spec allows channels without a node (targeting extensions): nothing to animate
        if isinstance(target.node, bool) or not isinstance(target.node, int) or not 0 <= target.node < len(nodes):
            raise InputError(f"node {target.node!r} does not exist ({len(nodes)} nodes)"[:200], f"{cwhere}.target.node")
        s = _element(
            anim.samplers,
            channel.sampler,
            pygltflib.AnimationSampler,
            f"{cwhere}.sampler",
            "sampler",
            f"{where}.samplers",
        )
        swhere = f"{where}.samplers[{channel.sampler}]"
        interp = s.interpolation or "LINEAR"
        if not isinstance(interp, str) or interp not in MODES:
            raise InputError(
                f"unknown interpolation {interp!r}; expected STEP, LINEAR or CUBICSPLINE"[:200],
                f"{swhere}.interpolation",
            )
        times = buffers.accessor(s.input, f"{swhere}.input")[:, 0]
        values = buffers.accessor(s.output, f"{swhere}.output")
        n = len(times)
        if n == 0:
            raise InputError("has no keys", f"{swhere}.input")
        check_key_times(times, lambda i, where=f"{swhere}.input": where)
        per_key = 3 if interp == "CUBICSPLINE" else 1
        if target.path == "weights":
            if len(values) % (n * per_key):
                raise InputError(
                    f"{len(values)} values are not a whole number of weights per key for {n} keys", f"{swhere}.output"
                )
            values = values.reshape(n * per_key, -1)
        width = {"translation": 3, "rotation": 4, "scale": 3}.get(target.path, values.shape[1])
        if values.shape != (n * per_key, width):
            raise InputError(
                f"{len(values)} outputs of {values.shape[1]} components for {n} input times: expected "
                f"{n * per_key} of {width} ({interp})",
                f"{swhere}.output",
            )
        triples = values.reshape(n, per_key, width)
        end = max(end, float(times[-1]))
        name = target.path
        if name == "rotation":
            track = _rotation(times, triples, interp, swhere, warnings)
        else:
            track = _value(times, triples, interp, name == "weights" and width == 1)
        out.setdefault(target.node, {})[name] = track
    return out, end


def _keys(times, triples, interp: str, field: str, convert) -> list[dict]:
    """Keys from a sampler's (n, 1 or 3, D) outputs: ``field`` the value (converted), and for
    CUBICSPLINE the in and out tangents stored beside it."""
    cubic = interp == "CUBICSPLINE"
    keys = []
    for i, t in enumerate(times):
        key = {"t": float(t), field: convert(triples[i, 1 if cubic else 0])}
        if cubic:
            key["in_tangent"], key["out_tangent"] = convert(triples[i, 0]), convert(triples[i, 2])
        keys.append(key)
    return keys


def _value(times, triples, interp: str, scalar: bool) -> dict:
    def val(x):
        return float(x[0]) if scalar else [float(c) for c in x]

    return {"keys": _keys(times, triples, interp, "v", val), "interpolation": MODES[interp]}


def _rotation(times, triples, interp: str, where: str, warnings: list[str]) -> dict:
    """An orientation track from glTF's (x, y, z, w) quaternions; keys that are not unit length are
    normalized, and said so."""
    xyzw = triples[:, 1] if interp == "CUBICSPLINE" else triples[:, 0]
    size = np.linalg.norm(xyzw, axis=1)
    if np.any(size < 1e-12):
        raise InputError(f"rotation key {int(np.argmax(size < 1e-12))} is a zero quaternion", f"{where}.output")
    off = np.abs(size - 1) > UNIT_TOLERANCE
    if off.any():
        warnings.append(
            f"{where}.output: {int(off.sum())} rotation key(s) not unit length (|q| from {size.min():.4g} "
            f"to {size.max():.4g}): normalized"
        )

    def wxyz(q):
        return [float(c) for c in from_xyzw(q)]

    return {
        "type": "orientation",
        "keys": _keys(times, triples, interp, "quat", wxyz),
        "interpolation": ROTATION_MODES[interp],
    }

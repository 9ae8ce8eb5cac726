"""glTF test files written with pygltflib: nodes, a morph-target mesh and animations whose
samplers are given as numpy arrays (stored as float32, or as normalized integers)."""

from __future__ import annotations

import numpy as np
import pygltflib as g

TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}
INTS = {np.int8: (5120, 127), np.uint8: (5121, 255), np.int16: (5122, 32767), np.uint16: (5123, 65535)}


class Builder:
    """Accumulates one binary buffer, its views and accessors."""

    def __init__(self):
        self.doc = g.GLTF2(asset=g.Asset(version="2.0", generator="inbetweener tests"), scene=0)
        self.blob = bytearray()

    def accessor(self, values, dtype=np.float32, target=None) -> int:
        values = np.asarray(values, dtype=float)
        values = values.reshape(len(values), -1)
        if dtype is np.float32:
            raw, ctype, normalized = values.astype("<f4"), 5126, False
        else:
            ctype, scale = INTS[dtype]
            raw, normalized = np.round(values * scale).astype(np.dtype(dtype).newbyteorder("<")), True
        while len(self.blob) % 4:
            self.blob.append(0)
        data = raw.tobytes()
        self.doc.bufferViews.append(
            g.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data), target=target)
        )
        self.blob.extend(data)
        acc = g.Accessor(
            bufferView=len(self.doc.bufferViews) - 1,
            componentType=ctype,
            count=len(values),
            type=TYPES[values.shape[1]],
            normalized=normalized or None,
        )
        if dtype is np.float32 and values.shape[1] <= 4:
            acc.min, acc.max = [float(x) for x in raw.min(axis=0)], [float(x) for x in raw.max(axis=0)]
        self.doc.accessors.append(acc)
        return len(self.doc.accessors) - 1

    def morph_mesh(self, targets: int = 2) -> int:
        """A triangle with ``targets`` morph targets (each moves one vertex)."""
        pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
        p = self.accessor(pos, target=34962)
        tgs = []
        for k in range(targets):
            d = np.zeros((3, 3))
            d[k % 3, 2] = 1.0
            tgs.append({"POSITION": self.accessor(d, target=34962)})
        prim = g.Primitive(attributes=g.Attributes(POSITION=p), targets=tgs)
        self.doc.meshes.append(g.Mesh(primitives=[prim], weights=[0.0] * targets))
        return len(self.doc.meshes) - 1

    def animation(self, name, channels):
        """``channels``: (node, path, interpolation, times, values, dtype of the values)."""
        anim = g.Animation(name=name, samplers=[], channels=[])
        for node, path, interp, times, values, dtype in channels:
            anim.samplers.append(
                g.AnimationSampler(
                    input=self.accessor(np.asarray(times)[:, None]),
                    output=self.accessor(values, dtype),
                    interpolation=interp,
                )
            )
            anim.channels.append(
                g.AnimationChannel(
                    sampler=len(anim.samplers) - 1, target=g.AnimationChannelTarget(node=node, path=path)
                )
            )
        self.doc.animations.append(anim)

    def save(self, path) -> None:
        self.doc.buffers = [g.Buffer(byteLength=len(self.blob))]
        self.doc.set_binary_blob(bytes(self.blob))
        if str(path).endswith(".glb"):
            self.doc.save_binary(str(path))
        else:
            self.doc.convert_buffers(g.BufferFormat.DATAURI)
            self.doc.save_json(str(path))


def unit(q):
    q = np.asarray(q, float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def sample_file(path, seed: int = 1) -> None:
    """Every sampler kind: a hierarchy root > arm (> unnamed node with a morph mesh), LINEAR, STEP and
    CUBICSPLINE on translation, rotation, scale and weights, float32 and normalized int16 rotations."""
    rng = np.random.default_rng(seed)
    b = Builder()
    mesh = b.morph_mesh(2)
    b.doc.nodes = [g.Node(name="root", children=[1]), g.Node(name="arm", children=[2]), g.Node(mesh=mesh)]
    b.doc.scenes = [g.Scene(nodes=[0])]
    t = np.array([0.0, 0.4, 1.1, 1.5, 2.0])
    n = len(t)
    q = unit(rng.normal(size=(n, 4)))
    q[1:] *= np.sign(np.sum(q[1:] * q[:-1], axis=1))[:, None]  # one hemisphere, as exporters write
    cubic = lambda v: np.stack([rng.normal(size=v.shape), v, rng.normal(size=v.shape)], axis=1).reshape(-1, v.shape[1])  # noqa: E731
    b.animation(
        "everything",
        [
            (0, "translation", "LINEAR", t, rng.normal(size=(n, 3)), np.float32),
            (0, "rotation", "LINEAR", t, q, np.int16),
            (
                1,
                "rotation",
                "CUBICSPLINE",
                t,
                cubic(q) * np.repeat([[0.3], [1.0], [0.3]], n, axis=1).T.reshape(-1, 1),
                np.float32,
            ),
            (1, "scale", "STEP", t, 1 + rng.random((n, 3)), np.float32),
            (1, "translation", "CUBICSPLINE", t, cubic(rng.normal(size=(n, 3))), np.float32),
            (2, "rotation", "STEP", t[:3], q[:3], np.float32),
            (2, "weights", "LINEAR", t, rng.random((n * 2, 1)), np.float32),  # scalars: 2 targets per key
            (2, "scale", "CUBICSPLINE", t, cubic(1 + rng.random((n, 3))), np.float32),
        ],
    )
    b.animation("second", [(0, "translation", "STEP", t[:2], np.ones((2, 3)), np.float32)])
    b.save(path)

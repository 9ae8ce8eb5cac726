"""glTF 2.0 out: exports played by three.js agree with our bake (exact tracks to float32, resampled
ones within the tolerance), pass the Khronos validator, and import back to the original."""

from __future__ import annotations

import json

import numpy as np
import pygltflib
from test_gltf import needs_node, rotation_error, three, validate

from gltf_files import sample_file
from inbetweener import load_scene
from inbetweener.cli import main
from inbetweener.demos.falling import falling_scene
from inbetweener.interop.gltf_export import export_gltf
from inbetweener.scene import bake

SPIN = {
    "inbetweener": 1,
    "fps": 30,
    "duration": 2,
    "canvas": {"width": 200, "height": 100},
    "objects": [
        {
            "id": "wheel",
            "shape": {"kind": "rect", "width": 20, "height": 10, "anchor": [5, 2]},
            "tracks": {
                "rotation": {"keys": [{"t": 0, "v": 0}, {"t": 2, "v": 720}]},  # two turns
                "position": {
                    "keys": [{"t": 0, "v": [10, 20]}, {"t": 1, "v": [150, 40]}, {"t": 2, "v": [60, 80]}],
                    "interpolation": "catmull-rom",
                },
                "scale": {"keys": [{"t": 0, "v": 1}, {"t": 1, "v": 2}, {"t": 2, "v": 1.5}], "interpolation": "step"},
            },
        },
        {
            "id": "eased",
            "shape": {"kind": "ellipse", "width": 8, "height": 8},
            "tracks": {
                "position": {"keys": [{"t": 0, "v": [0, 0], "ease": "ease-in-out"}, {"t": 2, "v": [100, 50]}]},
                "anchor": {"keys": [{"t": 0, "v": [0, 0]}, {"t": 2, "v": [4, 4]}]},
                "opacity": {"keys": [{"t": 0, "v": 1}, {"t": 2, "v": 0}]},
            },
        },
        {
            "id": "thirds",
            "shape": {"kind": "rect", "width": 4, "height": 4},
            "tracks": {
                "position": {
                    "keys": [
                        {
                            "t": 0,
                            "v": [0, 0],
                            "interpolation": "bezier",
                            "handles": {"right": {"type": "free", "dt": 1 / 3, "dv": [10, 0]}},
                        },
                        {"t": 1, "v": [30, 30], "handles": {"left": {"type": "free", "dt": -1 / 3, "dv": [0, -10]}}},
                    ]
                }
            },
        },
    ],
}


def _expected(scene, line, times) -> np.ndarray:
    """What the exported channel of report ``line`` must play, from our bake of its source track."""
    values = np.asarray(bake(scene, times)["objects"][line.object][line.track], float)
    path = line.target.rsplit(".", 1)[1]
    if line.track in ("position", "anchor"):
        v = values.reshape(len(times), -1)
        v = np.hstack([v, np.zeros((len(times), 3 - v.shape[1]))])
        return -v if line.track == "anchor" else v
    if line.track == "scale" and path == "scale":
        v = values.reshape(len(times), -1)
        return np.hstack([np.repeat(v, 2, axis=1) if v.shape[1] == 1 else v, np.ones((len(times), 1))])
    if line.track == "rotation" and values.ndim == 1:  # degrees about z
        half = np.radians(values) / 2
        return np.stack([np.zeros_like(half), np.zeros_like(half), np.sin(half), np.cos(half)], axis=1)
    if values.ndim == 2 and values.shape[1] == 4 and path == "rotation":  # (w, x, y, z)
        return values[:, [1, 2, 3, 0]]
    return values


def _check_against_three(scene, out, report, tolerance, times):
    doc = pygltflib.GLTF2().load(str(out))
    index = {n.name: str(k) for k, n in enumerate(doc.nodes)}
    peer = three(out, times)["nodes"]
    checked = 0
    for line in report:
        if line.how == "not in glTF":
            continue
        node, path = line.target.rsplit(".", 1)
        theirs = np.asarray(peer[index[node]][path])
        want = _expected(scene, line, times)
        if path == "rotation":
            err = rotation_error(want, theirs).max()
            assert err <= (1e-5 if line.error is None else tolerance * 1.5 + 1e-6), (line, err)
        else:
            scale = max(1.0, float(np.abs(want).max()))
            err = np.abs(want - theirs).max()
            span = max(float(np.ptp(want, axis=0).max()), 1e-12)
            assert err <= (2e-6 * scale if line.error is None else tolerance * span * 1.5 + 2e-6 * scale), (line, err)
        checked += 1
    return checked


@needs_node
def test_a_2d_scene_plays_in_three_js_as_we_bake_it(tmp_path):
    scene = load_scene(SPIN)
    out = tmp_path / "spin.glb"
    report = export_gltf(scene, out)
    how = {(r.object, r.track): r.how for r in report}
    assert how[("wheel", "rotation")] == "exact LINEAR" and how[("wheel", "scale")] == "exact STEP"
    assert how[("wheel", "position")] == "exact CUBICSPLINE" and how[("thirds", "position")] == "exact CUBICSPLINE"
    assert how[("eased", "position")] == "resampled" and how[("eased", "opacity")] == "not in glTF"
    spin = next(r for r in report if r.track == "rotation")
    assert spin.keys_after == 9  # 720° as 8 slerps of 90°
    issues = validate(out)
    assert issues["numErrors"] == 0, issues["messages"]
    times = np.linspace(0, 2, 241)
    assert _check_against_three(scene, out, report, 1e-4, times) == 6


@needs_node
def test_the_falling_leaves_cards_export_within_the_tolerance(tmp_path):
    scene = load_scene(falling_scene("leaves", count=4, seed=3, duration=2.0))
    out = tmp_path / "leaves.gltf"
    report = export_gltf(scene, out, tolerance=1e-3)
    assert validate(out)["numErrors"] == 0
    assert all(r.error is not None and r.error <= 1e-3 * 1000 for r in report if r.how == "resampled")
    times = np.linspace(0, 2, 97)
    assert _check_against_three(scene, out, report, 1e-3, times) == 8


@needs_node
def test_an_imported_file_exports_exactly_and_round_trips(tmp_path):
    sample_file(tmp_path / "s.glb")
    scene = load_scene(tmp_path / "s.glb")
    report = export_gltf(scene, tmp_path / "again.glb")
    assert {r.how for r in report if r.track != "weights"} <= {"exact LINEAR", "exact STEP", "exact CUBICSPLINE"}
    assert validate(tmp_path / "again.glb")["numErrors"] == 0
    times = np.linspace(0, 2.2, 221)
    before, after = bake(scene, times)["objects"], bake(load_scene(tmp_path / "again.glb"), times)["objects"]
    for oid, tracks in before.items():
        for name, v in tracks.items():
            if name == "weights":
                continue  # the export writes no meshes, so no morph weights
            a, b = np.asarray(v), np.asarray(after[oid][name])
            if name == "rotation":
                assert rotation_error(a, b).max() < 1e-6, (oid, name)
            else:
                np.testing.assert_allclose(a, b, atol=2e-6 * max(1.0, np.abs(a).max()), err_msg=f"{oid}.{name}")


def test_a_2d_export_round_trips_within_the_tolerance(tmp_path, capsys):
    scene_file = tmp_path / "spin.json"
    scene_file.write_text(json.dumps(SPIN))
    assert main(["export", str(scene_file), "-o", str(tmp_path / "spin.glb"), "--tolerance", "1e-4"]) == 0
    out = capsys.readouterr().out
    assert "wheel.rotation" in out and "exact LINEAR" in out and "eased.position" in out and "resampled" in out
    back = load_scene(tmp_path / "spin.glb")
    times = np.linspace(0, 2, 201)
    ours, theirs = bake(load_scene(SPIN), times)["objects"], bake(back, times)["objects"]
    p = np.asarray(ours["eased"]["position"])
    np.testing.assert_allclose(
        np.asarray(theirs["eased"]["translation"])[:, :2], p, atol=1e-4 * np.ptp(p, axis=0).max() * 1.5
    )
    half = np.radians(np.asarray(ours["wheel"]["rotation"])) / 2
    want = np.stack([np.cos(half), 0 * half, 0 * half, np.sin(half)], axis=1)
    assert rotation_error(want, np.asarray(theirs["wheel"]["rotation"])).max() < 1e-6


def test_bad_export_requests_are_one_line_errors(tmp_path, capsys):
    scene_file = tmp_path / "spin.json"
    scene_file.write_text(json.dumps(SPIN))
    assert main(["export", str(scene_file), "-o", str(tmp_path / "x.txt")]) == 2
    assert "unsupported export '.txt'" in capsys.readouterr().err
    assert main(["export", str(scene_file), "-o", str(tmp_path / "x.glb"), "--tolerance", "0"]) == 2
    assert "--tolerance" in capsys.readouterr().err and not (tmp_path / "x.glb").exists()


CAMERA = {
    "inbetweener": 1,
    "fps": 30,
    "duration": 2,
    "canvas": {"width": 320, "height": 180},
    "camera": {
        "position": {"keys": [{"t": 0, "v": [0, 50, 400]}, {"t": 2, "v": [200, 20, 300]}], "interpolation": "natural"},
        "look_at": [10, 0, -5],
        "fov": {"keys": [{"t": 0, "v": 40}, {"t": 2, "v": 60}]},
    },
    "objects": [{"id": "card", "shape": {"kind": "rect", "width": 50, "height": 30, "position": [0, 0, 0]}}],
}


@needs_node
def test_the_camera_exports_as_a_gltf_camera_looking_where_ours_looks(tmp_path):
    scene = load_scene(CAMERA)
    out = tmp_path / "camera.glb"
    report = export_gltf(scene, out)
    how = {r.track: (r.how, r.target) for r in report if r.object == "camera"}
    assert how["position"][0] == "exact CUBICSPLINE" and how["look_at"][0] == "resampled"
    assert how["fov"] == ("exact LINEAR", "/cameras/0/perspective/yfov")
    issues = validate(out)
    assert issues["numErrors"] == 0, issues["messages"]
    doc = pygltflib.GLTF2().load(str(out))
    assert doc.cameras[0].type == "perspective" and doc.extensionsUsed == ["KHR_animation_pointer"]
    node = next(k for k, n in enumerate(doc.nodes) if n.camera == 0)
    times = np.linspace(0, 2, 61)
    peer = three(out, times)["nodes"][str(node)]
    eye = np.asarray(bake(scene, times)["camera"]["position"])
    np.testing.assert_allclose(peer["translation"], eye, atol=2e-6 * 400)
    # glTF's cameras look down their -z: the rotation three.js plays turns -z toward look_at, y toward up
    q = np.asarray(peer["rotation"])  # (x, y, z, w)
    x, y, z, w = q.T
    minus_z = -np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)
    want = np.array([10, 0, -5]) - eye
    want /= np.linalg.norm(want, axis=1, keepdims=True)
    angle = np.arccos(np.clip(np.sum(minus_z * want, axis=1), -1, 1))
    assert angle.max() < 1e-4 * 1.5 + 1e-6
    # and keeps the world's up up: its x axis level, its y axis upward
    right = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], axis=1)
    up = np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)], axis=1)
    assert np.abs(right[:, 1]).max() < 2e-4 and np.all(up[:, 1] > 0)
    # the yfov pointer channel holds the fov in radians
    anim = doc.animations[0]
    ch = next(c for c in anim.channels if c.target.path == "pointer")
    assert ch.target.extensions["KHR_animation_pointer"]["pointer"] == "/cameras/0/perspective/yfov"
    from inbetweener.interop.gltf import _Buffers

    sampler = anim.samplers[ch.sampler]
    buffers = _Buffers(doc, out)
    t, v = buffers.accessor(sampler.input, "input")[:, 0], buffers.accessor(sampler.output, "output")[:, 0]
    np.testing.assert_allclose(np.interp(times, t, v), np.radians(bake(scene, times)["camera"]["fov"]), rtol=1e-6)


MORPH = {
    "inbetweener": 1,
    "fps": 30,
    "duration": 2,
    "canvas": {"width": 200, "height": 200},
    "objects": [
        {
            "id": "blob",
            "shape": {"kind": "polygon", "points": [[0, 0], [10, 0], [10, 10], [0, 10]], "position": [50, 50]},
            "tracks": {
                "outline": {
                    "type": "shape",
                    "keys": [
                        {"t": 0, "points": [[0, 0], [10, 0], [10, 10], [0, 10]]},
                        {"t": 1, "points": [[-5, 0], [5, -5], [15, 5], [5, 15]], "ease": "ease-in-out"},
                        {"t": 2, "points": [[0, 0], [20, 0], [20, 5], [0, 5]]},
                    ],
                    "method": "linear",
                }
            },
        }
    ],
}


@needs_node
def test_a_vertex_blend_exports_as_morph_targets_that_three_js_blends_as_we_do(tmp_path):
    scene = load_scene(MORPH)
    out = tmp_path / "morph.glb"
    report = export_gltf(scene, out)
    line = next(r for r in report if r.track == "outline")
    assert line.how == "resampled" and line.target == "blob.weights"  # the eased segment is sampled
    assert validate(out)["numErrors"] == 0
    doc = pygltflib.GLTF2().load(str(out))
    node = next(k for k, n in enumerate(doc.nodes) if n.mesh is not None)
    times = np.linspace(0, 2, 81)
    weights = np.asarray(three(out, times)["nodes"][str(node)]["weights"])
    from inbetweener.interop.gltf import _Buffers

    prim = doc.meshes[doc.nodes[node].mesh].primitives[0]
    buffers = _Buffers(doc, out)
    base = buffers.accessor(prim.attributes.POSITION, "base")[:, :2]
    targets = np.stack([buffers.accessor(t["POSITION"], "target")[:, :2] for t in prim.targets])
    played = base + np.einsum("tk,kni->tni", weights, targets)  # what three.js draws
    ours = np.asarray(bake(scene, times)["objects"]["blob"]["outline"])
    span = np.ptp(ours.reshape(-1, 2), axis=0).max()
    assert np.abs(played - ours).max() <= 1e-4 * span * 1.5 + 1e-5
    plain = json.loads(json.dumps(MORPH))
    del plain["objects"][0]["tracks"]["outline"]["keys"][1]["ease"]
    (line,) = [r for r in export_gltf(load_scene(plain), tmp_path / "plain.glb") if r.track == "outline"]
    assert line.how == "exact LINEAR" and line.keys_after == 3  # one-hot weights at the keys blend as the track does

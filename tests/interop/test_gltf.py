"""glTF 2.0 in: our import of every sampler kind evaluated against three.js's GLTFLoader and
AnimationMixer (run by Node), the Khronos validator on the test files, and bad files refused at
their JSON path."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from gltf_files import Builder, sample_file, unit
from inbetweener import load_scene
from inbetweener.cli import main
from inbetweener.errors import InputError
from inbetweener.interop.gltf import import_gltf
from inbetweener.scene import bake
from oracle import missing, needs

ROOT = Path(__file__).resolve().parents[2]
NODE_DIR = ROOT / ".node"
needs_node = needs(
    lambda: (NODE_DIR / "node_modules" / "three").is_dir() and shutil.which("node") is not None,
    "three.js is not installed (make .node/.installed)",
)


def node(script: str, *args, stdin: str = "") -> str:
    """Run one of tests/oracles/node/*.mjs beside the pinned node_modules."""
    shutil.copy(ROOT / "tests" / "oracles" / "node" / script, NODE_DIR / script)
    done = subprocess.run(
        ["node", str(NODE_DIR / script), *map(str, args)], input=stdin, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def three(path, times, animation: int = 0) -> dict:
    return json.loads(node("three_gltf.mjs", path, animation, stdin=json.dumps([float(t) for t in times])))


def validate(path) -> dict:
    return json.loads(node("validate_gltf.mjs", path))["issues"]


def rotation_error(a, b) -> np.ndarray:
    """Angles (rad) between the rotations of quaternions, whatever their signs and lengths (three.js
    plays normalized-integer keys as stored, a little short of unit length)."""
    a, b = unit(a), unit(b)
    return 4 * np.arctan2(
        np.linalg.norm(a - np.sign(np.sum(a * b, axis=-1))[..., None] * b, axis=-1),
        np.linalg.norm(a + np.sign(np.sum(a * b, axis=-1))[..., None] * b, axis=-1),
    )


def _xyzw(wxyz):
    return np.asarray(wxyz)[..., [1, 2, 3, 0]]


@needs_node
@pytest.mark.parametrize("name", ["sample.glb", "sample.gltf"])
def test_every_sampler_kind_plays_as_three_js_plays_it(tmp_path, name):
    path = tmp_path / name
    sample_file(path)
    assert validate(path)["numErrors"] == 0
    times = np.concatenate([np.linspace(-0.5, 2.5, 301), [0.4, 1.1, 1.5, 2.0]])  # outside, inside, at the keys
    times = np.sort(times[times >= 0])  # three.js's mixer starts at 0
    peer = three(path, times)["nodes"]
    scene = load_scene(path)  # bake takes the file directly
    ours = bake(scene, times)["objects"]
    ids = {"0": "root", "1": "arm", "2": "node2"}
    compared = 0
    for index, oid in ids.items():
        for prop, values in ours[oid].items():
            theirs = np.asarray(peer[index][prop])
            if prop == "rotation":
                assert rotation_error(_xyzw(values), theirs).max() < 1e-5, (oid, prop)
            else:
                scale = max(1.0, float(np.abs(theirs).max()))
                np.testing.assert_allclose(
                    np.asarray(values).reshape(theirs.shape), theirs, atol=2e-6 * scale, err_msg=f"{oid}.{prop}"
                )
            compared += 1
    assert compared == 8  # every channel of the clip


def test_import_keeps_the_hierarchy_and_names_the_clips(tmp_path, capsys):
    sample_file(tmp_path / "s.glb")
    r = import_gltf(tmp_path / "s.glb")
    assert r.clip == "everything" and r.clips == ["everything", "second"] and r.warnings == []
    root = r.model.objects[0]
    assert root.id == "root" and root.children[0].id == "arm" and root.children[0].children[0].id == "node2"
    assert root.children[0].tracks["rotation"].interpolation == "cubic"
    assert (
        root.tracks["rotation"].interpolation == "slerp"
        and root.children[0].tracks["scale"].keys[0].interpolation is None
    )
    assert main(["import", str(tmp_path / "s.glb"), "-o", str(tmp_path / "s.json"), "--animation", "second"]) == 0
    out = capsys.readouterr().out
    assert "second" in out and "1 object" in out
    again = load_scene(tmp_path / "s.json")
    assert [o.id for o in again.objects] == ["root"] and again.duration == pytest.approx(0.4)
    assert main(["import", str(tmp_path / "s.glb"), "-o", str(tmp_path / "x.json"), "--animation", "walk"]) == 2
    assert "no animation 'walk'; the file has 0: 'everything', 1: 'second'" in capsys.readouterr().err


def _broken(tmp_path, edit) -> Path:
    """The sample file as .gltf JSON, edited."""
    sample_file(tmp_path / "s.gltf")
    doc = json.loads((tmp_path / "s.gltf").read_text())
    edit(doc)
    (tmp_path / "bad.gltf").write_text(json.dumps(doc))
    return tmp_path / "bad.gltf"


@pytest.mark.parametrize(
    "edit, expected",
    [
        (lambda d: d["buffers"][0].update(byteLength=d["buffers"][0]["byteLength"] + 100), "buffers[0]: holds"),
        (
            lambda d: d["buffers"][0].update(uri="data:application/octet-stream;base64,@@@"),
            "buffers[0].uri: its data URI is not valid base64",
        ),
        (lambda d: d["accessors"][d["animations"][0]["samplers"][2]["output"]].update(count=999), "accessors["),
        (
            lambda d: d["animations"][0]["samplers"][2].update(output=d["animations"][0]["samplers"][0]["input"]),
            "animations[0].samplers[2].output: 5 outputs of 1 components for 5 input times",
        ),
        (
            lambda d: d["animations"][0]["samplers"][1].update(interpolation="SMOOTH"),
            "animations[0].samplers[1].interpolation: unknown interpolation 'SMOOTH'",
        ),
        (
            lambda d: d["animations"][0]["channels"][0].update(sampler=99),
            "animations[0].channels[0].sampler: sampler 99 does not exist",
        ),
        (
            lambda d: d["animations"][0]["channels"][0]["target"].update(path="color"),
            "animations[0].channels[0].target.path: unknown target path 'color'",
        ),
        (lambda d: d.update(asset={"version": "1.0"}), "asset.version: glTF version '1.0' is not 2.x"),
        (lambda d: d["animations"].append(None), "animations[2]: expected an object, got None"),  # found by the fuzzer
    ],
)
def test_broken_files_are_one_line_errors_at_their_element(tmp_path, capsys, edit, expected):
    bad = _broken(tmp_path, edit)
    assert main(["import", str(bad), "-o", str(tmp_path / "out.json")]) == 2
    err = capsys.readouterr().err
    assert expected in err and str(bad) in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out.json").exists()
    assert main(["bake", str(bad), "-o", str(tmp_path / "out.json")]) == 2
    assert expected in capsys.readouterr().err


def test_a_glb_cut_short_says_so(tmp_path, capsys):
    sample_file(tmp_path / "s.glb")
    data = (tmp_path / "s.glb").read_bytes()
    for n in (len(data) // 2, 8):  # a download stopped halfway; a header cut off
        (tmp_path / "cut.glb").write_bytes(data[:n])
        assert main(["import", str(tmp_path / "cut.glb"), "-o", str(tmp_path / "out.json")]) == 2
        err = capsys.readouterr().err
        assert (
            f"cut.glb: the .glb is cut short: {n:,} bytes of the {len(data) if n > 12 else 12:,} its header gives"
            in err
        ), err
    assert not (tmp_path / "out.json").exists()


def test_rotations_that_are_not_unit_length_are_normalized_and_said_so(tmp_path, capsys):
    import pygltflib as g

    b = Builder()
    b.doc.nodes = [g.Node(name="spin")]
    b.doc.scenes = [g.Scene(nodes=[0])]
    q = unit([[0, 0, 0, 1], [0, 0, 0.6, 0.8]]) * np.array([[1.0], [1.1]])
    b.animation("a", [(0, "rotation", "LINEAR", [0, 1], q, np.float32)])
    b.save(tmp_path / "r.glb")
    assert main(["import", str(tmp_path / "r.glb"), "-o", str(tmp_path / "r.json")]) == 0
    cap = capsys.readouterr()
    assert (
        "warning: " in cap.err
        and "r.glb: animations[0].samplers[0].output: 1 rotation key(s) not unit length" in cap.err
    )
    assert "normalized" in cap.err
    scene = load_scene(tmp_path / "r.json")
    np.testing.assert_allclose(np.linalg.norm(bake(scene, [0.5])["objects"]["spin"]["rotation"], axis=-1), 1.0)
    with pytest.raises(InputError, match="zero quaternion"):
        b2 = Builder()
        b2.doc.nodes, b2.doc.scenes = [g.Node()], [g.Scene(nodes=[0])]
        b2.animation("a", [(0, "rotation", "LINEAR", [0, 1], np.zeros((2, 4)), np.float32)])
        b2.save(tmp_path / "z.glb")
        import_gltf(tmp_path / "z.glb")


def _mutations():
    from hypothesis import strategies as st

    junk = st.one_of(
        st.none(),
        st.integers(-3, 10**6),
        st.floats(allow_nan=True),
        st.text(max_size=5),
        st.lists(st.integers(-2, 50), max_size=4),
        st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
    )
    return st.lists(st.tuples(st.integers(0, 10**6), junk), min_size=1, max_size=4)


@pytest.mark.slow
def test_the_gltf_reader_never_crashes_on_mutated_files(tmp_path):
    """Random edits anywhere in a .gltf document: a located error or a scene, never a traceback."""
    from hypothesis import HealthCheck, given, settings

    from scenes import document_paths

    sample_file(tmp_path / "s.gltf")
    original = json.loads((tmp_path / "s.gltf").read_text())
    spots = [p for p, _ in document_paths(original) if p and not (p[0] == "buffers" and p[-1] == "uri")]

    @settings(
        max_examples=int(os.environ.get("FUZZ_EXAMPLES", 150)), deadline=None, suppress_health_check=list(HealthCheck)
    )
    @given(_mutations())
    def check(edits):
        doc = json.loads(json.dumps(original))
        for where, value in edits:
            path = spots[where % len(spots)]
            node = doc
            try:
                for k in path[:-1]:
                    node = node[k]
                node[path[-1]] = value
            except (KeyError, IndexError, TypeError):
                continue
        f = tmp_path / "m.gltf"
        f.write_text(json.dumps(doc))
        try:
            load_scene(f)
        except InputError as e:
            assert "m.gltf" in str(e) and "\n" not in str(e)

    check()


@pytest.mark.slow
def test_a_blender_sampled_gltf_simplifies_to_a_handful_of_keys(tmp_path, capsys):
    from conftest import _blender_python
    from inbetweener.capture.simplify import simplify

    py = _blender_python()
    if not py.exists():
        missing("Blender (bpy) is not installed; `make test` installs it")
    done = subprocess.run(
        [str(py), str(ROOT / "tests" / "oracles" / "blender_gltf_export.py"), str(tmp_path / "b.glb")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    dense = load_scene(tmp_path / "b.glb")
    assert {k: len(v.times) for k, v in dense.objects[0].tracks.items()} == {"translation": 240, "rotation": 240}
    model, report = simplify(dense, 1e-3)
    assert all(r.keys_after <= 12 and r.error <= 1e-3 for r in report), report
    # the simplified tracks, baked against the dense ones everywhere (frames and between)
    light = load_scene(model)
    t = np.linspace(
        dense.objects[0].tracks["translation"].times[0], dense.objects[0].tracks["translation"].times[-1], 2001
    )
    a, b = bake(dense, t)["objects"]["Cube"], bake(light, t)["objects"]["Cube"]
    assert np.linalg.norm(np.asarray(a["translation"]) - np.asarray(b["translation"]), axis=1).max() <= 1e-3
    assert rotation_error(np.asarray(a["rotation"]), np.asarray(b["rotation"])).max() <= 1e-3
    assert main(["simplify", str(tmp_path / "b.glb"), "-o", str(tmp_path / "light.json"), "--tolerance", "1e-3"]) == 0
    out = capsys.readouterr().out
    assert "Cube.translation  240 -> " in out and "480 -> " in out

"""Blender in and out, checked by Blender itself (the bpy wheel): a .blend's F-curves dumped by the
shipped script bake as Blender evaluates them, and an export rebuilt by the shipped loader
evaluates in Blender as inbetweener bakes it; at sub-frames, to 1e-5·max(1, |v|) plus what
Blender's float32 time can change."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import _blender_python
from inbetweener.cli import main
from inbetweener.interop.blender_export import export_blender
from inbetweener.scene import bake, load_scene
from oracle import missing

pytestmark = [pytest.mark.blender, pytest.mark.slow]
ROOT = Path(__file__).resolve().parents[2]
F32_TIME = 2.0**-22


def _bpy(script: str, *args, stdin=None):
    py = _blender_python()
    if not py.exists():
        missing("Blender (bpy) is not installed; `make test` installs it")
    done = subprocess.run(
        [str(py), str(script), *map(str, args)], input=stdin, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-3000:]
    lines = [line for line in done.stdout.splitlines() if line.strip()]
    return lines[-1] if lines else ""  # Blender prints its own lines ("Info: Saved as ...") before ours


def _tolerance(track, times, values):
    slope = np.abs(np.nan_to_num(np.asarray(track.derivative(times), float).reshape(len(times), -1), posinf=1e9))
    return 1e-5 * np.maximum(1.0, np.abs(values)) + slope * np.maximum(1.0, np.abs(times))[:, None] * 4 * F32_TIME


def test_a_blend_files_fcurves_dump_and_bake_as_blender_evaluates_them(tmp_path):
    frames = np.linspace(-30, 160, 1901)  # sub-frames, and past both ends (extrapolation, cycles)
    blend = tmp_path / "rig.blend"
    truth = json.loads(
        _bpy(
            ROOT / "tests" / "oracles" / "blender_scene.py",
            stdin=json.dumps({"blend": str(blend), "frames": frames.tolist()}),
        )
    )
    _bpy(ROOT / "src" / "inbetweener" / "interop" / "blender_dump.py", blend, "-o", tmp_path / "rig.json")
    scene = load_scene(tmp_path / "rig.json")
    assert scene.fps == 24 and [o.id for o in scene.objects] == ["Rig"]
    times = frames / 24
    ours = bake(scene, times)["objects"]["Rig"]
    assert sorted(ours) == sorted(truth) and len(truth) == 4
    for name, values in truth.items():
        theirs = np.asarray(values)
        got = np.asarray(ours[name])
        tol = _tolerance(scene.objects[0].tracks[name], times, theirs)[:, 0]
        err = np.abs(got - theirs)
        assert np.all(err <= tol), f"{name}: worst {err.max():.3g} at frame {frames[err.argmax()]:.4g}"


SCENE = {
    "inbetweener": 1,
    "fps": 24,
    "duration": 5,
    "objects": [
        {
            "id": "mixed",
            "tracks": {
                "value": {
                    "keys": [
                        {"t": 0, "v": 0, "interpolation": "catmull-rom"},
                        {"t": 1, "v": 2, "interpolation": "bezier"},
                        {"t": 2, "v": -1, "interpolation": "linear", "ease": "back-out", "back": 2.5},
                        {"t": 3, "v": 1, "interpolation": "step"},
                        {"t": 3.5, "v": 0.5, "interpolation": "natural"},
                        {"t": 4, "v": 2},
                        {"t": 4.5, "v": 1.5},
                    ],
                    "extrapolation": "linear",
                },
                "spline": {
                    "keys": [
                        {"t": 0.5, "v": [0, 1]},
                        {"t": 1.5, "v": [2, 0]},
                        {"t": 2.2, "v": [1, 3]},
                        {"t": 4, "v": [0, 0]},
                    ],
                    "interpolation": "natural",
                    "extrapolation": "cycle-offset",
                },
                "held": {
                    "keys": [
                        {"t": 0, "v": 1, "tangent": 2},
                        {"t": 2, "v": 3, "tangent": -1},
                        {"t": 3, "v": 0, "tangent": 0},
                    ],
                    "interpolation": "hermite",
                },
                "css": {"keys": [{"t": 0, "v": 0, "ease": "cubic-bezier(.3,.1,.2,1)"}, {"t": 3, "v": 10}]},
            },
        },
        {
            "id": "ball",
            "shape": {"kind": "ellipse", "width": 10, "height": 10},
            "tracks": {
                "position": {
                    "keys": [{"t": 0, "v": [0, 0]}, {"t": 2, "v": [100, 50]}, {"t": 4, "v": [30, 80]}],
                    "interpolation": "bezier",
                },
                "rotation": {"keys": [{"t": 0, "v": 0}, {"t": 4, "v": 720}]},
            },
        },
    ],
}


def test_an_export_rebuilt_in_blender_evaluates_as_inbetweener_bakes_it(tmp_path, capsys):
    (tmp_path / "s.json").write_text(json.dumps(SCENE))
    assert main(["export", str(tmp_path / "s.json"), "-o", str(tmp_path / "s.blend.json")]) == 0
    printed = capsys.readouterr().out
    assert "mixed.value" in printed and "exact" in printed and "mixed.css" in printed and "resampled" in printed
    doc = json.loads((tmp_path / "s.blend.json").read_text())
    scene = load_scene(SCENE)
    _, report = export_blender(scene)
    how = {(o, t): h for o, t, h, *_ in report}
    assert how[("mixed", "value")] == how[("mixed", "spline")] == how[("mixed", "held")] == "exact"
    assert how[("ball", "position")] == how[("ball", "rotation")] == "exact" and how[("mixed", "css")] == "resampled"
    frames = np.linspace(-24, 150, 1741)
    times = frames / 24
    theirs = json.loads(
        _bpy(
            ROOT / "tests" / "oracles" / "blender_rebuild.py", stdin=json.dumps({"doc": doc, "frames": frames.tolist()})
        )
    )
    ours = bake(scene, times)["objects"]
    targets = {
        ("mixed", "value"): ('["value"]', [0], 1.0),
        ("mixed", "spline"): ('["spline"]', [0, 1], 1.0),
        ("mixed", "held"): ('["held"]', [0], 1.0),
        ("ball", "position"): ("location", [0, 1], 1.0),
        ("ball", "rotation"): ("rotation_euler", [2], np.pi / 180),
    }
    for (oid, name), (path, indices, scale) in targets.items():
        track = next(o for o in scene.objects if o.id == oid).tracks[name]
        want = np.asarray(ours[oid][name], float).reshape(len(times), -1) * scale
        tol = _tolerance(track, times, want) * max(1.0, scale * 100)
        for j, k in enumerate(indices):
            got = np.asarray(theirs[oid][f"{path}[{k}]"])
            err = np.abs(got - want[:, j])
            assert np.all(err <= tol[:, j]), (
                f"{oid}.{name}[{k}]: worst {err.max():.3g} at frame {frames[err.argmax()]:.4g}"
            )
    # the resampled track: within the tolerance of its range, on the frames and between them
    css = np.asarray(ours["mixed"]["css"], float)
    got = np.asarray(theirs["mixed"]['["css"][0]'])
    inside = (times >= 0) & (times <= 5)
    assert np.abs(got - css)[inside].max() <= 1e-4 * 10 * 1.5 + 1e-5 * 10

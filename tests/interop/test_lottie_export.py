"""Lottie out, checked by lottie-web (npm, pinned) in Chromium: at 30 frames spread over the
animation, every layer's transform as lottie-web computes it (its final matrix, parents included,
and its position, rotation and opacity) agrees with our bake — positions to 0.05 px, angles to
1e-2 rad, opacity to 1/255 — and the export validates against the Lottie community schema."""

from __future__ import annotations

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from test_css_export import SCENE as FLAT

from inbetweener.cli import main
from inbetweener.interop.lottie import export_lottie
from inbetweener.scene import bake, load_scene
from oracle import missing

pytestmark = pytest.mark.chromium
ROOT = Path(__file__).resolve().parents[2]
LOTTIE = ROOT / ".node" / "node_modules" / "lottie-web" / "build" / "player" / "lottie.min.js"

SCENE = json.loads(json.dumps(FLAT))
SCENE["objects"].append(
    {
        "id": "arm",
        "shape": {"kind": "group", "position": [100, 100]},
        "tracks": {"rotation": {"keys": [{"t": 0, "v": 0}, {"t": 3, "v": 180}], "ease": "ease-in-out"}},
        "children": [
            {
                "id": "hand",
                "shape": {"kind": "rect", "width": 10, "height": 6, "fill": "#222222"},
                "tracks": {
                    "position": {"keys": [{"t": 0, "v": [40, 0]}, {"t": 3, "v": [60, 10]}]},
                    "scale": {
                        "keys": [{"t": 0, "v": 1}, {"t": 1.5, "v": 2}, {"t": 3, "v": 1}],
                        "interpolation": "monotone",
                    },
                },
            }
        ],
    }
)

READ = """([data, frames]) => {
  document.body.innerHTML = "<div id='c' style='width:300px;height:200px'></div>";
  const a = lottie.loadAnimation({container: document.getElementById('c'), renderer: 'svg', loop: false,
                                  autoplay: false, animationData: data});
  const out = {};
  for (const f of frames) {
    a.goToAndStop(f, true);
    for (const el of a.renderer.elements) {
      if (!el) continue;
      const m = el.finalTransform.mProp, name = el.data.nm;
      const path = el.layerElement && el.layerElement.querySelector('path[fill]');
      (out[name] ??= []).push({mat: Array.from(el.finalTransform.mat.props), p: Array.from(m.p.v), r: m.r.v, o: m.o.v,
                               fill: path ? path.getAttribute('fill') : null});
    }
  }
  a.destroy();
  return out;
}"""


def _matrix(p, deg, s, a) -> np.ndarray:
    """T(p) R(deg) S(s) T(-a), as 3 x 3."""
    c, n = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    s = np.broadcast_to(np.asarray(s, float).reshape(-1), (2,)) if np.size(s) == 1 else np.asarray(s, float)
    m = np.array([[c * s[0], -n * s[1], 0.0], [n * s[0], c * s[1], 0.0], [0, 0, 1]])
    m[:2, 2] = np.asarray(p, float)[:2] - m[:2, :2] @ np.asarray(a, float)[:2]
    return m


def _placements(scene, times) -> dict:
    """Each object's full matrix (its parents' included) at ``times``, from our bake."""
    baked = bake(scene, times)["objects"]
    out = {}
    for obj in scene.objects:
        rows = []
        for k in range(len(times)):

            def get(name, default):
                if name in baked[obj.id]:
                    return np.asarray(baked[obj.id][name][k], float)
                v = getattr(obj.shape, name, None)
                return np.asarray(default if v is None else v, float)

            m = _matrix(get("position", (0, 0)), float(get("rotation", 0.0)), get("scale", 1.0), get("anchor", (0, 0)))
            rows.append(out[obj.parent][k] @ m if obj.parent else m)
        out[obj.id] = rows
    return out


def test_lottie_web_plays_the_export_as_we_bake_it(chromium_page):
    if not LOTTIE.exists():
        missing("lottie-web is not installed (make .node/.installed)")
    scene = load_scene(SCENE)
    doc, report = export_lottie(scene)
    how = {(o, t): h for o, t, h, *_ in report}
    assert how[("ball", "rotation")] == how[("ball", "scale")] == how[("ball", "position")] == "exact"
    assert how[("hand", "scale")] == "exact" and how[("star", "anchor")] == "resampled"
    chromium_page.set_content("<!doctype html><html><body></body></html>")
    chromium_page.add_script_tag(path=str(LOTTIE))
    frames = np.linspace(0, scene.frame_count() - 1, 30)  # the film's frames: Lottie's op is exclusive, as our end
    theirs = chromium_page.evaluate(READ, [doc, frames.tolist()])
    times = frames / scene.fps
    ours = _placements(scene, times)
    baked = bake(scene, times)["objects"]
    checked_fill = False
    for obj in scene.objects:
        got = theirs[obj.id]
        for k in range(len(times)):
            m = np.asarray(got[k]["mat"])
            mat = np.array([[m[0], m[4], m[12]], [m[1], m[5], m[13]], [0, 0, 1]])
            want = ours[obj.id][k]
            assert np.abs(mat[:2, 2] - want[:2, 2]).max() < 0.05, (obj.id, times[k], mat, want)
            assert np.abs(mat[:2, :2] - want[:2, :2]).max() < 1e-2 * max(1.0, np.abs(want[:2, :2]).max()), (
                obj.id,
                times[k],
            )
        if "position" in obj.tracks:
            np.testing.assert_allclose([g["p"][:2] for g in got], baked[obj.id]["position"], atol=0.05, err_msg=obj.id)
        if "rotation" in obj.tracks:
            np.testing.assert_allclose(
                [g["r"] for g in got], np.radians(baked[obj.id]["rotation"]), atol=1e-2, err_msg=obj.id
            )
        if "opacity" in obj.tracks:
            np.testing.assert_allclose([g["o"] for g in got], baked[obj.id]["opacity"], atol=1 / 255, err_msg=obj.id)
        if "fill" in obj.tracks:  # lottie-web writes whole 0..255 levels
            fills = np.array([[float(x) for x in g["fill"][4:-1].split(",")] for g in got]) / 255
            np.testing.assert_allclose(fills, np.asarray(baked[obj.id]["fill"])[:, :3], atol=1 / 255, err_msg=obj.id)
            checked_fill = True
    assert checked_fill


@pytest.mark.slow
def test_the_export_validates_against_the_lottie_schema(tmp_path, capsys):
    from importlib import resources

    schema = json.loads((resources.files("lottie_specs") / "data" / "lottie.schema.json").read_text())
    (tmp_path / "s.json").write_text(json.dumps(SCENE))
    assert main(["export", str(tmp_path / "s.json"), "-o", str(tmp_path / "anim.json")]) == 0
    assert "Lottie" in capsys.readouterr().out
    doc = json.loads((tmp_path / "anim.json").read_text())
    errors = [e.json_path for e in jsonschema.Draft202012Validator(schema).iter_errors(doc)]
    assert errors == []
    assert [layer["nm"] for layer in doc["layers"]] == ["hand", "arm", "star", "ball", "background"]  # the first on top
    assert next(layer for layer in doc["layers"] if layer["nm"] == "hand")["parent"] == 3


def test_a_3d_scene_is_refused_for_lottie(tmp_path, capsys):
    from test_gltf_export import CAMERA

    (tmp_path / "c.json").write_text(json.dumps(CAMERA))
    assert main(["export", str(tmp_path / "c.json"), "-o", str(tmp_path / "anim.json")]) == 2
    err = capsys.readouterr().err
    assert (
        "the scene is 3-D" in err
        and "export it as glTF" in err
        and "c.json: objects:" in err
        and not (tmp_path / "anim.json").exists()
    )


RENDER = """async ([data, frames, w, h]) => {
  document.body.innerHTML = `<div id='c' style='width:${w}px;height:${h}px'></div>`;
  const a = lottie.loadAnimation({container: document.getElementById('c'), renderer: 'canvas', loop: false,
                                  autoplay: false, animationData: data,
                                  rendererSettings: {clearCanvas: true, preserveAspectRatio: 'xMidYMid meet'}});
  // embedded pictures decode asynchronously: lottie-web says DOMLoaded once they have
  if (!a.isLoaded) await new Promise((resolve) => {
    a.addEventListener('DOMLoaded', resolve); setTimeout(resolve, 5000); });
  const out = [];
  for (const f of frames) {
    a.goToAndStop(f, true);
    out.push(document.querySelector('#c canvas').toDataURL('image/png'));
  }
  a.destroy();
  return out;
}"""


def test_lottie_webs_canvas_rendering_matches_ours(chromium_page):
    import base64
    import io

    from PIL import Image

    from inbetweener.render.raster import draw_frames

    if not LOTTIE.exists():
        missing("lottie-web is not installed (make .node/.installed)")
    doc_scene = json.loads(json.dumps(SCENE))
    doc_scene["canvas"]["background"] = "#f3efe6"
    scene = load_scene(doc_scene)
    doc, _ = export_lottie(scene)
    chromium_page.set_content("<!doctype html><html><body style='margin:0'></body></html>")
    chromium_page.add_script_tag(path=str(LOTTIE))
    frames = [0, 22, 45, 67, 89]
    urls = chromium_page.evaluate(RENDER, [doc, frames, scene.canvas.width, scene.canvas.height])
    ours = draw_frames(scene, [f / scene.fps for f in frames])
    for f, url, mine in zip(frames, urls, ours):
        theirs = np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB"), float)
        assert theirs.shape == mine[..., :3].shape
        diff = np.abs(theirs - mine[..., :3].astype(float)).mean() / 255
        # and where the objects are (a mean over the whole canvas would hide a missing shape)
        bg = np.array([243, 239, 230])
        ink = (np.abs(mine[..., :3] - bg).sum(axis=-1) > 30) | (np.abs(theirs - bg).sum(axis=-1) > 30)
        assert ink.any() and np.abs(theirs - mine[..., :3])[ink].mean() <= 4, f
        assert diff <= 2 / 255, (f, diff * 255)


def test_sprites_and_text_render_in_lottie_web_as_ours(chromium_page):
    """examples/objects.json (a sprite, text, a group, shapes; not its image morph, which Lottie lacks)."""
    import base64
    import io

    from PIL import Image

    from inbetweener.render.raster import draw_frames

    if not LOTTIE.exists():
        missing("lottie-web is not installed (make .node/.installed)")
    doc_scene = json.loads((ROOT / "examples" / "objects.json").read_text())
    doc_scene["objects"] = [o for o in doc_scene["objects"] if "morph" not in o.get("tracks", {})]
    scene = load_scene(doc_scene, base=ROOT / "examples")
    doc, report = export_lottie(scene)
    assert {r[0] for r in report if r[2] == "not in Lottie"} == set()
    assert any(layer["ty"] == 2 for layer in doc["layers"]) and doc["assets"][0]["p"].startswith(
        "data:image/png;base64,"
    )
    chromium_page.set_content("<!doctype html><html><body style='margin:0'></body></html>")
    chromium_page.add_script_tag(path=str(LOTTIE))
    frames = [0, 30, 59]
    urls = chromium_page.evaluate(RENDER, [doc, frames, scene.canvas.width, scene.canvas.height])
    bg = np.array([251, 248, 241])
    for f, url, mine in zip(frames, urls, draw_frames(scene, [f / scene.fps for f in frames])):
        theirs = np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB"), float)
        mine = mine[..., :3].astype(float)
        assert np.abs(theirs - mine).mean() <= 2, f
        ink = (np.abs(mine - bg).sum(axis=-1) > 30) | (np.abs(theirs - bg).sum(axis=-1) > 30)
        assert ink.mean() > 0.05 and np.abs(theirs - mine)[ink].mean() <= 8, (f, np.abs(theirs - mine)[ink].mean())

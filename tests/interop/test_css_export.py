"""CSS and the Web Animations API out, checked in Chromium: the exported page's animations, paused
and set to a time, give the computed styles (translate, rotate, scale, opacity, fill, the anchor's
transform) that our bake gives — exact tracks to Chromium's 6 significant digits, resampled ones
within the tolerance — and the stylesheet export plays the same keyframes."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from inbetweener.cli import main
from inbetweener.interop.css import page, stylesheet
from inbetweener.scene import bake, load_scene

pytestmark = pytest.mark.chromium

SCENE = {
    "inbetweener": 1,
    "fps": 30,
    "duration": 3,
    "canvas": {"width": 300, "height": 200},
    "objects": [
        {
            "id": "ball",
            "shape": {"kind": "ellipse", "width": 20, "fill": "#e4572e"},
            "tracks": {
                "position": {
                    "keys": [
                        {"t": 0, "v": [20, 30], "ease": "cubic-bezier(.3,.1,.2,1)"},
                        {"t": 1.5, "v": [200, 120], "ease": "ease-in-out"},
                        {"t": 3, "v": [60, 150]},
                    ]
                },
                "rotation": {
                    "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 90}, {"t": 2, "v": -30}, {"t": 3, "v": 400}],
                    "interpolation": "catmull-rom",
                },
                "scale": {"keys": [{"t": 0, "v": 1}, {"t": 1, "v": 2}, {"t": 2.5, "v": 0.5}], "interpolation": "step"},
                "fill": {"keys": [{"t": 0, "v": "#ff0000"}, {"t": 3, "v": "#0000ff"}]},
                "opacity": {"keys": [{"t": 0, "v": 1, "ease": "bounce-out"}, {"t": 2, "v": 0.3}, {"t": 3, "v": 0.8}]},
            },
        },
        {
            "id": "star",
            "shape": {"kind": "star", "sides": 5, "radius": 20, "position": [150, 100], "anchor": [3, 4]},
            "tracks": {
                "opacity": {
                    "keys": [
                        {
                            "t": 0.5,
                            "v": 1,
                            "interpolation": "bezier",
                            "handles": {"right": {"type": "free", "dt": 0.4, "dv": 0.1}},
                        },
                        {"t": 2, "v": 0.2, "handles": {"left": {"type": "free", "dt": -0.2, "dv": 0.3}}},
                    ]
                },
                "anchor": {"keys": [{"t": 0, "v": [0, 0]}, {"t": 3, "v": [10, -5]}], "interpolation": "natural"},
                "position": {
                    "keys": [{"t": 0, "v": [150, 100]}, {"t": 1, "v": [120, 60]}, {"t": 3, "v": [160, 90]}],
                    "interpolation": "natural",
                },
            },
        },
    ],
}

SAMPLE = """(times) => {
  const anims = document.getAnimations();
  const out = {};
  for (const t of times) {
    for (const a of anims) { a.pause(); a.currentTime = t * 1000; }
    for (const el of document.querySelectorAll('g[data-object]')) {
      const cs = getComputedStyle(el), id = el.dataset.object;
      (out[id] ??= []).push({translate: cs.translate, rotate: cs.rotate, scale: cs.scale, opacity: cs.opacity,
                            fill: cs.fill, transform: cs.transform});
    }
  }
  return out;
}"""


def _numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)]


def _theirs(styles, track: str) -> np.ndarray:
    rows = []
    for s in styles:
        if track == "position":
            v = _numbers(s["translate"]) if s["translate"] != "none" else [0.0]
            rows.append((v + [0.0])[:2])
        elif track == "rotation":
            rows.append([_numbers(s["rotate"])[0] if s["rotate"] != "none" else 0.0])
        elif track == "scale":
            v = _numbers(s["scale"]) if s["scale"] != "none" else [1.0]
            rows.append([v[0], v[-1]])
        elif track == "opacity":
            rows.append([float(s["opacity"])])
        elif track == "fill":
            v = _numbers(s["fill"])
            rows.append([c / 255 for c in v[:3]])
        elif track == "anchor":
            m = _numbers(s["transform"]) if s["transform"] != "none" else [1, 0, 0, 1, 0, 0]
            rows.append([-m[4], -m[5]])
    return np.asarray(rows, float)


def _ours(values, track: str) -> np.ndarray:
    v = np.asarray(values, float).reshape(len(values), -1)
    if track == "scale":
        return np.repeat(v, 2, axis=1) if v.shape[1] == 1 else v
    if track == "fill":
        return v[:, :3]
    if track == "opacity":  # CSS clamps it to [0, 1], as our renderer does when it draws
        return np.clip(v, 0, 1)
    return v


def test_the_page_plays_in_chromium_as_we_bake_it(chromium_page, tmp_path):
    scene = load_scene(SCENE)
    text, report = page(scene)
    how = {(o, t): h for o, t, h, *_ in report}
    assert (
        how[("ball", "rotation")]
        == how[("ball", "scale")]
        == how[("ball", "position")]
        == how[("ball", "fill")]
        == "exact"
    )
    assert how[("star", "opacity")] == "exact" and how[("star", "anchor")] == how[("star", "position")] == "resampled"
    assert how[("ball", "opacity")] == "linear()"  # a Penner ease: CSS linear() stops within the tolerance
    times = np.linspace(0, 3, 181)
    chromium_page.set_content(text)
    styles = chromium_page.evaluate(SAMPLE, times.tolist())
    baked = bake(scene, times)["objects"]
    checked = 0
    for oid, track, kind, _, worst in report:
        want = _ours(baked[oid][track], track)
        got = _theirs(styles[oid], track)
        scale = np.maximum(1.0, np.abs(want))
        quantum = 0.5 / 255 if track == "fill" else 0.0  # Chromium serializes colors as whole 0..255 levels
        if kind == "exact":
            bad = np.abs(got - want) > 2e-5 * scale + quantum + 1e-9
        elif kind == "linear()":
            bad = np.abs(got - want) > 1.5e-4 * max(float(np.ptp(want)), 1e-12) + 2e-5 * scale
        else:
            span = max(float(np.ptp(want, axis=0).max()), 1e-12)
            bad = np.abs(got - want) > 1.5e-4 * span + 2e-5 * scale + quantum
        assert not bad.any(), (
            f"{oid}.{track}: worst {np.abs(got - want).max():.3g} at t = {times[bad.any(axis=1)][0]:.4g}"
        )
        checked += 1
    assert checked == 8


def test_the_stylesheet_runs_the_same_keyframes(chromium_page, tmp_path, capsys):
    (tmp_path / "s.json").write_text(json.dumps(SCENE))
    assert main(["export", str(tmp_path / "s.json"), "-o", str(tmp_path / "a.css")]) == 0
    assert main(["export", str(tmp_path / "s.json"), "-o", str(tmp_path / "a.html")]) == 0
    capsys.readouterr()
    css, _ = stylesheet(load_scene(SCENE))
    assert css == (tmp_path / "a.css").read_text()
    svg = css.split("the SVG they animate:\n", 1)[1].split("\n*/", 1)[0]
    chromium_page.set_content(
        f"<!doctype html><html><head><style>body{{margin:0}}\n{css}</style></head><body>{svg}</body></html>"
    )
    times = np.linspace(0, 3, 61)
    from_css = chromium_page.evaluate(SAMPLE, times.tolist())
    chromium_page.set_content((tmp_path / "a.html").read_text())
    from_page = chromium_page.evaluate(SAMPLE, times.tolist())
    for oid in ("ball", "star"):
        for track in ("position", "rotation", "opacity", "anchor"):
            np.testing.assert_allclose(
                _theirs(from_css[oid], track),
                _theirs(from_page[oid], track),
                rtol=2e-5,
                atol=2e-5,
                err_msg=f"{oid}.{track}",
            )


def test_a_3d_scene_is_refused_for_the_web(tmp_path, capsys):
    cards = {
        "inbetweener": 1,
        "fps": 30,
        "duration": 1,
        "camera": {"position": [0, 0, 10], "look_at": [0, 0, 0]},
        "objects": [{"id": "leaf", "shape": {"kind": "rect", "width": 1, "height": 1, "position": [0, 0, 0]}}],
    }
    (tmp_path / "c.json").write_text(json.dumps(cards))
    assert main(["export", str(tmp_path / "c.json"), "-o", str(tmp_path / "c.html")]) == 2
    err = capsys.readouterr().err
    assert (
        "the scene is 3-D" in err
        and "export it as glTF" in err
        and "c.json: objects:" in err
        and not (tmp_path / "c.html").exists()
    )


PATHED = {
    "inbetweener": 1,
    "fps": 30,
    "duration": 2,
    "canvas": {"width": 300, "height": 200},
    "objects": [
        {
            "id": "leaf",
            "shape": {"kind": "rect", "width": 12, "height": 6, "scale": 1.5, "anchor": [2, 1]},
            "path": {
                "points": [[20, 20], [200, 60], [120, 180], [280, 150]],
                "curve": "catmull-rom",
                "orient": "tangent",
                "offset_angle": 10,
                "speed": {"keys": [{"t": 0, "v": 0}, {"t": 2, "v": 1}], "interpolation": "natural"},
                "progress": "normalized",
            },
        }
    ],
}

CTM = """(times) => {
  const out = [];
  for (const t of times) {
    for (const a of document.getAnimations()) { a.pause(); a.currentTime = t * 1000; }
    const m = document.querySelector('g[data-object="leaf"]').getCTM();
    out.push([m.a, m.b, m.c, m.d, m.e, m.f]);
  }
  return out;
}"""


def test_a_motion_path_plays_as_offset_path(chromium_page):
    import math

    scene = load_scene(PATHED)
    text, report = page(scene)
    how = {t: h for o, t, h, *_ in report}
    assert how == {"position": "offset-path", "rotation": "offset-rotate"}
    assert all(r[4] is not None and r[4] < 1e-4 * 600 for r in report)
    assert "offset-path: path('M20 20 C" in text
    chromium_page.set_content(text)
    times = np.linspace(0, 2, 41)
    got = np.asarray(chromium_page.evaluate(CTM, times.tolist()))
    baked = bake(scene, times)["objects"]["leaf"]
    worst = 0.0
    for k, t in enumerate(times):
        p, deg = np.asarray(baked["position"][k]), float(baked["rotation"][k])
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        want = np.array(
            [c * 1.5, s * 1.5, -s * 1.5, c * 1.5, *(p - np.array([[c, -s], [s, c]]) @ (1.5 * np.array([2.0, 1.0])))]
        )
        # Chromium measures the path itself, with skia's contour measure (a polyline within half a pixel
        # of the curve): positions to 1 px; the distances themselves agree to Chromium's 6 digits
        worst = max(worst, float(np.abs(got[k, 4:] - want[4:]).max()))
        assert np.abs(got[k, 4:] - want[4:]).max() < 1.0, (t, got[k], want)
        # our heading, as offset-rotate keyframes: within the tolerance of its range
        turn = math.radians(1.5e-4 * np.ptp(baked["rotation"]))
        assert np.abs(got[k, :4] - want[:4]).max() < 1.5 * turn + 1e-5, (t, got[k], want)
    assert worst > 0  # a real comparison (Chromium does not return our own numbers)

"""Morphing: the chapter's star -> sword formula, rigid motions kept rigid, image warps."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from inbetweener import InputError
from inbetweener.cli import main
from inbetweener.morph import image
from inbetweener.morph import shape as sh


def test_star_to_sword_is_the_chapters_per_vertex_formula():
    A, E = sh.star(), sh.sword()
    assert A.shape == E.shape == (16, 2)
    t = np.array([0.2, 0.4, 0.6, 0.8])
    out = sh.blend(A, E, t, "linear")
    for k, x in enumerate(t):
        np.testing.assert_allclose(out[k], (1 - x) * A + x * E, atol=1e-15)  # B_i = (1-t) A_i + t E_i


def _rotation(deg):
    a = np.radians(deg)
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


@pytest.mark.parametrize("method", ["intrinsic", "arap"])
def test_a_rigid_turn_stays_rigid(method):
    square = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)
    c = square.mean(axis=0)
    turned = (square - c) @ _rotation(170).T + c
    mid = sh.blend(square, turned, 0.5, method)
    np.testing.assert_allclose(mid, (square - c) @ _rotation(85).T + c, atol=1e-9)
    assert abs(sh.area(sh.blend(square, turned, 0.5, "linear"))) < 0.1 * sh.area(square)  # linear collapses


def test_auto_matching_finds_the_start_and_direction():
    A = sh.star()
    rolled = np.roll(A, 5, axis=0)
    mid = sh.blend(A, rolled, 0.5, "linear", match="auto")
    np.testing.assert_allclose(sh.area(mid), sh.area(A), rtol=1e-6)
    different = sh.blend(A, sh.resample(sh.sword(), 40), 0.5, "linear")  # counts differ: matched automatically
    assert different.shape == (40, 2)


def test_measures_and_bad_outlines():
    assert sh.self_intersects(np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float))
    assert not sh.self_intersects(sh.star())
    assert sh.area(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)) == pytest.approx(1.0)
    with pytest.raises(InputError, match="at least 3 points"):
        sh.blend([[0, 0], [1, 1]], [[0, 0], [1, 1]], 0.5)
    with pytest.raises(InputError, match="unknown shape blending method"):
        sh.blend(sh.star(), sh.star(), 0.5, "morphy")
    with pytest.raises(InputError, match="turning the same way"):
        sh.blend(sh.star(), sh.star()[::-1], 0.5, "intrinsic")


def _boxes(h=60, w=80):
    y, x = np.mgrid[0:h, 0:w]
    src = np.zeros((h, w, 3))
    src[(x >= 10) & (x <= 30) & (y >= 20) & (y <= 40)] = 1
    dst = np.zeros((h, w, 3))
    dst[(x >= 40) & (x <= 60) & (y >= 20) & (y <= 40)] = 1
    return src, dst


def test_image_dissolve_and_warps_move_the_box_halfway():
    src, dst = _boxes()
    np.testing.assert_allclose(image.dissolve(src, dst, 0.2)[30, 20], [0.8] * 3)
    lines = [[[[10, 20], [10, 40]], [[40, 20], [40, 40]]], [[[30, 20], [30, 40]], [[60, 20], [60, 40]]]]
    points = [[[10, 20], [40, 20]], [[30, 20], [60, 20]], [[10, 40], [40, 40]], [[30, 40], [60, 40]]]
    for method, kw in (("field", {"lines": lines}), ("mesh", {"points": points})):
        mid = image.morph(src, dst, 0.5, method, **kw)
        ys, xs = np.nonzero(mid[..., 0] > 0.5)
        assert abs(xs.min() - 25) <= 1 and abs(xs.max() - 45) <= 1, method
    # in linear light a half-way grey is brighter than in sRGB
    assert image.dissolve(src, dst, 0.5, linear_light=True)[30, 20, 0] > 0.7


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"method": "field", "lines": [[[[1, 1], [1, 1]], [[2, 2], [3, 3]]]]}, "line pair 0: the source line has zero length"),
        ({"method": "field", "lines": [[[[1, 1], [500, 1]], [[2, 2], [3, 3]]]]}, "outside the 80x60 image"),
        ({"method": "mesh", "points": [[[10, 10], [70, 50]], [[70, 50], [10, 10]], [[40, 10], [40, 10]], [[10, 50], [70, 10]]]}, "fold over"),
        ({"method": "mesh"}, "needs point pairs"),
        ({"method": "swirl"}, "unknown image morph method"),
    ],
)
def test_bad_morph_input(kw, message):
    src, dst = _boxes()
    with pytest.raises(InputError, match=message):
        image.morph(src, dst, 0.5, **kw)
    with pytest.raises(InputError, match="differ in size"):
        image.morph(src, dst[:50], 0.5)


def test_morph_commands(tmp_path, capsys):
    code = main(["morph-shapes", "star", "sword", "-n", "3", "-o", str(tmp_path / "strip.png")])
    out = capsys.readouterr().out
    assert code == 0 and (tmp_path / "strip.png").exists()
    assert [line.split()[0] for line in out.splitlines()] == ["linear", "intrinsic", "arap"]
    src, dst = _boxes()
    for name, arr in (("a.png", src), ("b.png", dst)):
        Image.fromarray((arr * 255).astype(np.uint8)).save(tmp_path / name)
    (tmp_path / "lines.json").write_text(json.dumps({"lines": [[[[10, 20], [10, 40]], [[40, 20], [40, 40]]]]}))
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "--method", "field", "--lines",
                 str(tmp_path / "lines.json"), "-n", "2", "-o", str(tmp_path / "frames")]) == 0
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == ["frame_0001.png", "frame_0002.png"]
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "-n", "3", "-o", str(tmp_path / "m.gif")]) == 0
    Image.fromarray((dst[:50] * 255).astype(np.uint8)).save(tmp_path / "small.png")
    capsys.readouterr()
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "small.png"), "-o", str(tmp_path / "x.gif")]) == 2
    assert "--fit resizes the target" in capsys.readouterr().err and not (tmp_path / "x.gif").exists()
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "small.png"), "--fit", "-o", str(tmp_path / "y.gif")]) == 0


def test_the_chapters_curve_inbetweens():
    P = np.array([[2.5, 8], [3.5, 6], [3.5, 3.5], [2, 1]])
    Q = np.array([[8.8, 8], [8.5, 6], [8.8, 3.5], [10, 1]])
    for t, weights in ((0.25, (0.75, 0.25)), (0.5, (0.5, 0.5)), (0.75, (0.25, 0.75))):
        curve = sh.blend_curves(P, Q, t, fit="bezier")
        R = weights[0] * P + weights[1] * Q  # R_i = 3/4 P_i + 1/4 Q_i, ...
        u = np.linspace(0, 1, 9)
        bern = np.stack([(1 - u) ** 3, 3 * u * (1 - u) ** 2, 3 * u**2 * (1 - u), u**3], axis=1)
        np.testing.assert_allclose(curve.point(u * (1 - 1e-15)), bern @ R, atol=1e-12)
        through = sh.blend_curves(P, Q, t, fit="catmull-rom")
        np.testing.assert_allclose(through.point(np.arange(3.0)), R[:3], atol=1e-12)  # passes through R
    with pytest.raises(InputError, match="same number of points"):
        sh.blend_curves(P, Q[:3], 0.5)


def test_dissolve_frog_to_prince_at_the_chapters_steps():
    frog = np.random.default_rng(0).uniform(size=(8, 8, 3))
    prince = np.random.default_rng(1).uniform(size=(8, 8, 3))
    for t in (0.2, 0.4, 0.6, 0.8):
        np.testing.assert_allclose(image.dissolve(frog, prince, t), (1 - t) * frog + t * prince, atol=1e-15)


def test_show_features(tmp_path):
    src, dst = _boxes()
    for name, arr in (("a.png", src), ("b.png", dst)):
        Image.fromarray((arr * 255).astype(np.uint8)).save(tmp_path / name)
    (tmp_path / "pts.json").write_text(json.dumps({"points": [[[10, 20], [40, 20]], [[30, 40], [60, 40]]]}))
    out = tmp_path / "features.png"
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "--method", "mesh", "--points",
                 str(tmp_path / "pts.json"), "--show-features", str(out), "-n", "1", "-o", str(tmp_path / "f")]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"


def test_shape_tracks_in_scenes():
    from pathlib import Path as FilePath

    import jsonschema

    from inbetweener import load_scene
    from inbetweener.scene import schema

    src = FilePath(__file__).parents[1] / "examples" / "morph.json"
    jsonschema.Draft202012Validator(schema()).validate(json.loads(src.read_text()))
    tr = load_scene(src).objects[0].tracks["outline"]
    np.testing.assert_allclose(tr(np.array([0.0, 2.0])), tr.keys, atol=1e-12)
    assert tr(np.array([0.3, 1.0, 1.7])).shape == (3, 16, 2)
    doc = {"inbetweener": 1, "objects": [{"id": "s", "tracks": {"o": {"type": "shape", "method": "intrinsic", "keys": [
        {"t": 0, "points": [[0, 0], [1, 0], [1, 1], [0, 1]]}, {"t": 1, "svg": "M 0 0 L 2 0 L 1 2 Z", "samples": 12}]}}}]}
    mixed = load_scene(doc).objects[0].tracks["o"]
    assert mixed(0.5).shape == (12, 2)  # resampled to a common count
    doc["objects"][0]["tracks"]["o"]["keys"][1] = {"t": 1}
    with pytest.raises(InputError, match=r"objects\[0\].tracks.o.keys\[1\]: a shape key needs 'points' or 'svg'"):
        load_scene(doc)


def test_morph_to_video(tmp_path):
    import av

    src, dst = _boxes()
    for name, arr in (("a.png", src), ("b.png", dst)):
        Image.fromarray((arr * 255).astype(np.uint8)).save(tmp_path / name)
    out = tmp_path / "m.mp4"
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "-n", "6", "--fps", "12", "-o", str(out)]) == 0
    with av.open(str(out)) as c:
        assert sum(1 for _ in c.decode(c.streams.video[0])) == 6


def test_endpoints_are_exact_for_every_method():
    src, dst = _boxes()
    src = src * np.random.default_rng(2).uniform(0.2, 1, src.shape)
    lines = [[[[10, 20], [10, 40]], [[40, 20], [40, 40]]], [[[30, 20], [30, 40]], [[60, 20], [60, 40]]]]
    points = [[[10, 20], [40, 20]], [[30, 20], [60, 20]], [[10, 40], [40, 40]], [[30, 40], [60, 40]]]
    for method, kw in (("dissolve", {}), ("field", {"lines": lines}), ("mesh", {"points": points})):
        np.testing.assert_allclose(image.morph(src, dst, 0.0, method, **kw), src, atol=1e-12, err_msg=method)
        np.testing.assert_allclose(image.morph(src, dst, 1.0, method, **kw), dst, atol=1e-12, err_msg=method)


def test_one_line_pair_is_a_pure_translation():
    img = np.random.default_rng(3).uniform(size=(40, 50, 3))
    moved = image.field_warp(img, np.array([[[15.0, 10], [15, 30]]]), np.array([[[10.0, 10], [10, 30]]]))
    np.testing.assert_allclose(moved[:, 5:], img[:, :-5], atol=1e-12)  # shifted right by 5 px

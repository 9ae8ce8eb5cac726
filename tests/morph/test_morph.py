"""Morphing: the chapter's star -> sword formula, rigid motions kept rigid, image warps."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image
from scipy.ndimage import map_coordinates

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
        (
            {"method": "field", "lines": [[[[1, 1], [1, 1]], [[2, 2], [3, 3]]]]},
            "line pair 0: the source line has zero length",
        ),
        ({"method": "field", "lines": [[[[1, 1], [500, 1]], [[2, 2], [3, 3]]]]}, "outside the 80x60 image"),
        (
            {
                "method": "mesh",
                "points": [[[10, 10], [70, 50]], [[70, 50], [10, 10]], [[40, 10], [40, 10]], [[10, 50], [70, 10]]],
            },
            "fold over",
        ),
        ({"method": "mesh"}, "needs point pairs"),
        ({"method": "field", "lines": [[[[1, 1], [5, 1]]]]}, "must be \\(source line, target line\\) pairs"),
        ({"method": "mesh", "points": [[[1, 1], [5, 1], [6, 6]]]}, "must be \\(source point, target point\\) pairs"),
        ({"method": "mesh", "points": [[[1, 1], [500, 1]]]}, "point pair 0 has a point outside"),
        ({"method": "swirl"}, "unknown image morph method"),
    ],
)
def test_bad_morph_input(kw, message):
    src, dst = _boxes()
    with pytest.raises(InputError, match=message):
        image.morph(src, dst, 0.5, **kw)
    with pytest.raises(InputError, match="differ in size"):
        image.morph(src, dst[:50], 0.5)


@pytest.mark.slow
def test_morph_commands(tmp_path, capsys):
    code = main(["morph-shapes", "star", "sword", "-n", "3", "-o", str(tmp_path / "strip.png")])
    out = capsys.readouterr().out
    assert code == 0 and (tmp_path / "strip.png").exists()
    assert [line.split()[0] for line in out.splitlines()] == ["linear", "intrinsic", "arap"]
    src, dst = _boxes()
    for name, arr in (("a.png", src), ("b.png", dst)):
        Image.fromarray((arr * 255).astype(np.uint8)).save(tmp_path / name)
    (tmp_path / "lines.json").write_text(json.dumps({"lines": [[[[10, 20], [10, 40]], [[40, 20], [40, 40]]]]}))
    assert (
        main(
            [
                "morph",
                str(tmp_path / "a.png"),
                str(tmp_path / "b.png"),
                "--method",
                "field",
                "--lines",
                str(tmp_path / "lines.json"),
                "-n",
                "2",
                "-o",
                str(tmp_path / "frames"),
            ]
        )
        == 0
    )
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == ["frame_0001.png", "frame_0002.png"]
    assert (
        main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "-n", "3", "-o", str(tmp_path / "m.gif")]) == 0
    )
    Image.fromarray((dst[:50] * 255).astype(np.uint8)).save(tmp_path / "small.png")
    capsys.readouterr()
    assert main(["morph", str(tmp_path / "a.png"), str(tmp_path / "small.png"), "-o", str(tmp_path / "x.gif")]) == 2
    err = capsys.readouterr().err
    assert (
        "--fit: the images differ in size" in err
        and "resized to the source" in err
        and not (tmp_path / "x.gif").exists()
    )
    assert (
        main(["morph", str(tmp_path / "a.png"), str(tmp_path / "small.png"), "--fit", "-o", str(tmp_path / "y.gif")])
        == 0
    )
    (tmp_path / "broken.png").write_bytes(b"not a png")
    capsys.readouterr()
    assert main(["morph", str(tmp_path / "broken.png"), str(tmp_path / "a.png"), "-o", str(tmp_path / "z.gif")]) == 2
    assert "broken.png" in capsys.readouterr().err and not (tmp_path / "z.gif").exists()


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
    assert (
        main(
            [
                "morph",
                str(tmp_path / "a.png"),
                str(tmp_path / "b.png"),
                "--method",
                "mesh",
                "--points",
                str(tmp_path / "pts.json"),
                "--show-features",
                str(out),
                "-n",
                "1",
                "-o",
                str(tmp_path / "f"),
            ]
        )
        == 0
    )
    assert out.read_bytes()[:4] == b"\x89PNG"


def test_shape_tracks_in_scenes():
    from pathlib import Path as FilePath

    import jsonschema

    from inbetweener import load_scene
    from inbetweener.scene import schema

    src = FilePath(__file__).parents[2] / "examples" / "morph.json"
    jsonschema.Draft202012Validator(schema()).validate(json.loads(src.read_text()))
    tr = load_scene(src).objects[0].tracks["outline"]
    np.testing.assert_allclose(tr(np.array([0.0, 2.0])), tr.keys, atol=1e-12)
    assert tr(np.array([0.3, 1.0, 1.7])).shape == (3, 16, 2)
    doc = {
        "inbetweener": 1,
        "objects": [
            {
                "id": "s",
                "tracks": {
                    "o": {
                        "type": "shape",
                        "method": "intrinsic",
                        "keys": [
                            {"t": 0, "points": [[0, 0], [1, 0], [1, 1], [0, 1]]},
                            {"t": 1, "svg": "M 0 0 L 2 0 L 1 2 Z", "samples": 12},
                        ],
                    }
                },
            }
        ],
    }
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
    assert (
        main(["morph", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "-n", "6", "--fps", "12", "-o", str(out)]) == 0
    )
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


def _pixels(h, w):
    y, x = np.mgrid[0:h, 0:w].astype(float)
    return np.stack([x, y], axis=-1)


def _smooth_image(h=80, w=100):
    X = _pixels(h, w)
    return np.stack([0.5 + 0.4 * np.sin(X[..., 0] / 9 + c) * np.cos(X[..., 1] / 7 - c) for c in range(3)], axis=-1)


def test_one_line_pair_turns_the_image_about_the_line():
    """A single pair whose target line is the source line turned about c: Beier–Neely is that rotation."""
    h, w, c = 80, 100, np.array([47.0, 38.0])
    src_line = np.array([[30.0, 30], [60, 45]])
    R = _rotation(25)
    to_line = (src_line - c) @ R.T + c
    coords = image.field_map((h, w), to_line[None], src_line[None])
    np.testing.assert_allclose(coords, (_pixels(h, w) - c) @ R + c, atol=2e-3)  # source = R^-1 (X - c) + c
    img = _smooth_image(h, w)
    analytic = np.stack(
        [map_coordinates(img[..., k], [coords[..., 1], coords[..., 0]], order=1, mode="nearest") for k in range(3)],
        axis=-1,
    )
    np.testing.assert_allclose(image.field_warp(img, to_line[None], src_line[None]), analytic, atol=5e-3)


def test_one_line_pair_scales_along_the_line_only():
    """Beier and Neely's single pair: u scales with the line, v stays a distance in pixels."""
    h, w, s = 80, 100, 1.6
    src_line = np.array([[20.0, 40], [50, 40]])
    to_line = np.array([[20.0, 40], [20 + 30 * s, 40]])
    coords = image.field_map((h, w), to_line[None], src_line[None])
    X = _pixels(h, w)
    expected = np.stack([20 + (X[..., 0] - 20) / s, X[..., 1]], axis=-1)
    np.testing.assert_allclose(coords, expected, atol=2e-3)


def test_identical_lines_are_the_identity_warp():
    rng = np.random.default_rng(4)
    lines = rng.uniform(5, 70, (6, 2, 2))
    np.testing.assert_allclose(image.field_map((80, 100), lines, lines), _pixels(80, 100), atol=1e-3)
    img = rng.uniform(size=(80, 100, 3))
    np.testing.assert_array_equal(image.field_warp(img, lines, lines), img)


def test_coarse_field_matches_the_full_resolution_field():
    rng = np.random.default_rng(5)
    starts = rng.uniform(20, 180, (8, 2))
    lines = np.stack([np.stack([starts, starts + rng.normal(0, 25, (8, 2))], 1)] * 2, 1)
    lines[:, 1] = np.clip(lines[:, 1] + rng.normal(0, 6, lines[:, 1].shape), 0, 199)
    lines[:, 0] = np.clip(lines[:, 0], 0, 199)
    coarse = image.field_map((200, 200), lines[:, 1], lines[:, 0])
    exact = image.field_map((200, 200), lines[:, 1], lines[:, 0], step=1)
    assert np.abs(coarse - exact).mean() < 0.03 and np.percentile(np.abs(coarse - exact), 99) < 0.25


def test_mesh_warp_puts_every_feature_point_at_its_in_between_position():
    h, w = 120, 160
    rng = np.random.default_rng(6)
    src_pts = np.array([[40, 30], [110, 28], [75, 60], [36, 90], [120, 95], [80, 100]], float)
    dst_pts = src_pts + rng.integers(-4, 5, src_pts.shape) * 2  # even moves: the half-way points are pixel centres
    points = np.stack([src_pts, dst_pts], axis=1)
    mid = (src_pts + dst_pts) / 2
    X = _pixels(h, w)

    def blobs(pts):
        return np.exp(-((X[..., None, :] - pts) ** 2).sum(-1) / (2 * 1.2**2)).sum(-1)[..., None].repeat(3, -1)

    a, b, map_a, map_b = image.warps(blobs(src_pts), blobs(dst_pts), 0.5, "mesh", points=points)
    for k, (mx, my) in enumerate(mid.astype(int)):
        np.testing.assert_allclose(map_a[my, mx], src_pts[k], atol=1e-3)  # the map takes the point home exactly
        np.testing.assert_allclose(map_b[my, mx], dst_pts[k], atol=1e-3)
        for warped in (a, b):  # and the warped image's blob is centred there, within half a pixel
            win = warped[my - 6 : my + 7, mx - 6 : mx + 7, 0]
            yy, xx = np.mgrid[my - 6 : my + 7, mx - 6 : mx + 7]
            centroid = np.array([(win * xx).sum(), (win * yy).sum()]) / win.sum()
            assert np.linalg.norm(centroid - mid[k]) < 0.5


def test_mesh_morph_agrees_with_scikit_image():
    from skimage.transform import PiecewiseAffineTransform, warp

    h, w = 90, 120
    src, dst = _smooth_image(h, w), _smooth_image(h, w)[::-1].copy()
    rng = np.random.default_rng(7)
    pts = rng.uniform(15, 75, (12, 2)) * [1.4, 1]
    points = np.stack([pts, pts + rng.normal(0, 2.5, pts.shape)], axis=1)
    corners = np.array([[0, 0], [w - 1, 0], [0, h - 1], [w - 1, h - 1]], float)
    P = np.concatenate([points, np.stack([corners, corners], 1)])
    mid = P.mean(axis=1)
    expect = [
        warp(img, PiecewiseAffineTransform.from_estimate(mid, P[:, side]), order=1, mode="edge")
        for side, img in ((0, src), (1, dst))
    ]
    ours = image.morph(src, dst, 0.5, "mesh", points=points)
    np.testing.assert_allclose(ours, 0.5 * (expect[0] + expect[1]), atol=4e-3)


def test_vertex_pairs_meet_their_partners():
    square = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    diamond = np.array([[2, -1], [5, 2], [2, 5], [-1, 2], [2, 2.5]], float)[:4]
    A, B = sh.correspond(square, diamond, pairs=[[0, 1], [2, 3]])
    assert len(A) == len(B)
    k = np.flatnonzero((A == square[2]).all(axis=1))
    assert k.size == 1 and (B[k[0]] == diamond[3]).all()  # corresponding vertices share an index
    np.testing.assert_array_equal(A[0], square[0])
    np.testing.assert_array_equal(B[0], diamond[1])
    mid = sh.blend(square, diamond, 0.5, "linear", pairs=[[0, 1], [2, 3]])
    np.testing.assert_allclose(mid[0], (square[0] + diamond[1]) / 2)
    with pytest.raises(InputError, match="does not exist"):
        sh.correspond(square, diamond, pairs=[[0, 9]])


def test_quality_report_knows_a_good_morph_from_a_dissolve():
    from inbetweener.morph import quality

    src, dst = _boxes()  # the box moves 30 px right
    lines = [[[[10, 20], [10, 40]], [[40, 20], [40, 40]]], [[[30, 20], [30, 40]], [[60, 20], [60, 40]]]]
    good = quality.image_report(src, dst, "field", lines=lines)
    ghost = quality.image_report(src, dst, "dissolve")
    assert good["edge_agreement"] > 0.95 and good["fold_fraction"] == 0
    assert ghost["edge_agreement"] < 0.1 and ghost["fold_fraction"] == 0
    crossed = [[[[10, 20], [10, 40]], [[50, 20], [50, 40]]], [[[30, 20], [30, 40]], [[40, 20], [40, 40]]]]
    assert quality.image_report(src, dst, "field", lines=crossed)["fold_fraction"] > 0.01  # the lines swap sides


@pytest.mark.parametrize("method, lo, hi", [("linear", 0.0, 0.7), ("intrinsic", 0.99, 1.01), ("arap", 0.99, 1.01)])
def test_shape_report_on_a_rigid_turn(method, lo, hi):
    from inbetweener.morph import quality

    rect = np.array([[0, 0], [3, 0], [3, 1], [0, 1]], float)
    turned = (rect - rect.mean(0)) @ _rotation(150).T + rect.mean(0)
    r = quality.shape_report(sh.resample(rect, 40), sh.resample(turned, 40), method)
    assert lo <= r["area_ratio"] <= hi and r["self_intersections"] == 0


def test_report_flags(tmp_path, capsys):
    src, dst = _boxes()
    for name, arr in (("a.png", src), ("b.png", dst)):
        Image.fromarray((arr * 255).astype(np.uint8)).save(tmp_path / name)
    assert (
        main(
            [
                "morph",
                str(tmp_path / "a.png"),
                str(tmp_path / "b.png"),
                "--report",
                "-n",
                "1",
                "-o",
                str(tmp_path / "f"),
            ]
        )
        == 0
    )
    assert "ghosting" in capsys.readouterr().out
    assert main(["morph-shapes", "star", "sword", "--report", "-o", str(tmp_path / "s.png")]) == 0
    out = capsys.readouterr().out
    assert "area ratio" in out and "self-intersections 0" in out


@pytest.mark.parametrize(
    "name, pairs, message",
    [
        (
            "lines",
            [[[[10, 10], [10, 10]], [[20, 20], [30, 30]]]],
            "lines: line pair 0: the source line has zero length",
        ),
        (
            "lines",
            [[[[10, 10], [20, 10]], [[20, 20], [3000, 30]]]],
            "lines: line pair 0 has a point outside the 80x60 image",
        ),
        ("lines", [[[[10, 10], [20, 10]]]], "lines: lines must be \\(source line, target line\\) pairs"),
        ("points", [[[10, 10], [20, 10], [30, 30]]], "points: points must be \\(source point, target point\\) pairs"),
        ("points", [[[10, 10], [20, 10]], [[5000, 20], [30, 30]]], "points: point pair 1 has a point outside"),
        ("lines", "oops", "lines: expected nested lists of numbers"),
    ],
)
def test_bad_correspondence_files_say_what_is_wrong(tmp_path, capsys, name, pairs, message):
    import re

    src, dst = _boxes()
    for fname, arr in (("a.png", src), ("b.png", dst)):
        Image.fromarray((arr * 255).astype(np.uint8)).save(tmp_path / fname)
    (tmp_path / "c.json").write_text(json.dumps({name: pairs}))
    method = "field" if name == "lines" else "mesh"
    out = tmp_path / "m.gif"
    assert (
        main(
            [
                "morph",
                str(tmp_path / "a.png"),
                str(tmp_path / "b.png"),
                "--method",
                method,
                f"--{name}",
                str(tmp_path / "c.json"),
                "-o",
                str(out),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert re.search(message, err) and "c.json" in err and not out.exists()


def test_point_in_polygon_agrees_with_matplotlib():
    from matplotlib.path import Path as MplPath

    from inbetweener.morph.shape import EXAMPLES, inside

    rng = np.random.default_rng(3)
    for name in ("star", "sword"):
        poly = np.asarray(EXAMPLES[name](), dtype=float)
        lo, hi = poly.min(axis=0), poly.max(axis=0)
        pts = rng.uniform(lo - 5, hi + 5, (4000, 2))
        np.testing.assert_array_equal(inside(poly, pts), MplPath(poly).contains_points(pts))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32, np.float64])
def test_images_as_users_hold_them(dtype):
    """uint8 and uint16 images are scaled by their type's maximum and come back in their type."""
    from inbetweener.morph import image as im

    rng = np.random.default_rng(5)
    a, b = rng.uniform(0, 1, (2, 24, 32, 3))
    top = np.iinfo(dtype).max if np.issubdtype(dtype, np.integer) else 1.0
    A, B = (np.round(x * top).astype(dtype) if top != 1.0 else x.astype(dtype) for x in (a, b))
    out = im.morph(A, B, 0.25)
    assert out.dtype == dtype
    np.testing.assert_allclose(
        out.astype(float) / top,
        0.75 * A.astype(float) / top + 0.25 * B.astype(float) / top,
        atol=1 / top if top != 1.0 else 1e-6,
    )


def test_shapes_of_different_counts_end_exactly_on_the_target():
    """A square to a triangle: the resampled outlines keep every vertex, so t = 1 is the triangle itself."""
    square = np.array([[10, 10], [90, 10], [90, 90], [10, 90]], float)
    tri = np.array([[50, 5], [95, 95], [5, 95]], float)
    for method in ("linear", "intrinsic", "arap"):
        end = sh.blend(square, tri, 1.0, method)
        assert len(end) == 4
        np.testing.assert_allclose(sh.area(end), sh.area(tri), rtol=1e-9)
        for v in tri:  # every corner of the target is a vertex of the last in-between
            assert np.min(np.linalg.norm(end - v, axis=1)) < 1e-9
    with pytest.raises(InputError, match="matching by index needs the same vertex count"):
        sh.correspond(square, tri, "index")


def test_morph_shapes_reads_svg_files(tmp_path, capsys):
    from inbetweener.cli import main

    svg = tmp_path / "shapes.svg"
    svg.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg"><g><path id="sq" d="M 10 10 L 90 10 L 90 90 L 10 90 Z"/></g>'
        '<path id="tri" d="M 50 5 L 95 95 L 5 95 Z"/></svg>'
    )
    from inbetweener.morph.sequence import read_outline

    sq, tri = read_outline(str(svg)), read_outline(str(svg), "tri")
    assert sq[:, 0].min() == pytest.approx(10) and sq[:, 1].max() == pytest.approx(90)
    assert tri[:, 1].min() == pytest.approx(5)
    assert main(["morph-shapes", str(svg), "star", "-n", "2", "-o", str(tmp_path / "s.png"), "--method", "linear"]) == 0
    for n in ("0", "-2"):
        assert main(["morph-shapes", "star", "sword", "-n", n, "-o", str(tmp_path / "x.png")]) == 2
        assert f"argument -n: expected a whole number of at least 1, got '{n}'" in capsys.readouterr().err
    assert main(["morph-shapes", "star", str(svg), "--path", "nope", "-o", str(tmp_path / "x.png")]) == 2
    assert "no <path> with id 'nope'" in capsys.readouterr().err
    tri_json = tmp_path / "tri.json"
    tri_json.write_text("[[50, 5], [95, 95], [5, 95]]")
    assert main(["morph-shapes", "star", str(tri_json), "--match", "index", "-o", str(tmp_path / "x.png")]) == 2
    assert "--match: matching by index needs the same vertex count" in capsys.readouterr().err

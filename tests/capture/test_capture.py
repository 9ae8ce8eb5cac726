"""Keyframes from video: a leaf that inbetweener itself renders (known path, textured background,
H.264) is followed and reduced to keys; the errors of tracking and of reconstruction are measured."""

from __future__ import annotations

import json

import numpy as np
import pytest

from inbetweener import InputError, Key, Track, load_scene
from inbetweener.capture import follow_color, follow_roi, read_video, reduce_keys
from inbetweener.cli import main

LEAF = "#d2571b"


def _scene_doc(seed=3):
    rng = np.random.default_rng(seed)
    texture = [
        {
            "id": f"bg{i}",
            "shape": {
                "kind": "ellipse" if i % 2 else "rect",
                "width": float(rng.uniform(8, 40)),
                "height": float(rng.uniform(6, 30)),
                "fill": ["#5b7f4a", "#3f5e3a", "#8a9a7b", "#6d6a5c", "#a7b39a"][i % 5],
                "rotation": float(rng.uniform(0, 180)),
                "position": [float(rng.uniform(0, 320)), float(rng.uniform(0, 240))],
                "z": -1,
            },
        }
        for i in range(160)
    ]
    keys = [{"t": 0.5 * k, "v": [160 + (-1) ** k * 70 * (0.7 + 0.3 * np.cos(k)), 20 + 40 * k]} for k in range(6)]
    leaf = {
        "id": "leaf",
        "shape": {"kind": "ellipse", "width": 26, "height": 12, "fill": LEAF},
        "tracks": {
            "position": {"interpolation": "catmull-rom", "keys": keys},
            "rotation": {"keys": [{"t": 0, "v": 0}, {"t": 2.5, "v": 540}]},
        },
    }
    return {
        "inbetweener": 1,
        "fps": 30,
        "duration": 2.5,
        "canvas": {"width": 320, "height": 240, "background": "#4a6b45"},
        "objects": [*texture, leaf],
    }


@pytest.fixture(scope="module")
def leaf_video(tmp_path_factory):
    d = tmp_path_factory.mktemp("video")
    scene_path = d / "leaf.json"
    scene_path.write_text(json.dumps(_scene_doc()))
    assert main(["render", str(scene_path), "-o", str(d / "leaf.mp4"), "--workers", "1"]) == 0
    scene = load_scene(scene_path)
    truth = scene.objects[-1].tracks["position"](scene.frame_times())
    return d / "leaf.mp4", truth


def test_color_tracking_follows_the_leaf_within_a_pixel(leaf_video):
    video, truth = leaf_video
    frames, fps = read_video(video)
    assert fps == 30 and len(frames) == len(truth) == 75  # 2.5 s at 30 fps: frames i/30, i < 75
    dense = follow_color(frames, np.array([0xD2, 0x57, 0x1B]) / 255)
    err = np.linalg.norm(dense - truth, axis=1)
    assert not np.isnan(err).any() and err.max() < 1.0 and err.mean() < 0.35


def test_the_camshift_tracker_follows_the_leaf_from_its_box(leaf_video):
    video, truth = leaf_video
    frames, _ = read_video(video)
    x, y = truth[0]
    dense = follow_roi(frames, (x - 16, y - 16, 32, 32))
    err = np.linalg.norm(dense - truth, axis=1)
    assert np.isnan(err).sum() == 0 and np.median(err) < 1.0 and err.max() < 3.0  # measured: 0.51 and 1.81 px


@pytest.mark.slow
def test_key_reduction_meets_the_tolerance_with_few_keys():
    t = np.linspace(0, 3, 91)
    truth = Track([Key(0, [0, 0]), Key(1, [50, 30]), Key(2, [0, 60]), Key(3, [40, 100])], interpolation="catmull-rom")
    dense = truth(t)
    for mode, tol, most in (("catmull-rom", 2.0, 8), ("natural", 0.05, 20), ("bspline", 0.5, 25)):
        track, chosen, _ = reduce_keys(t, dense, mode, tolerance=tol)
        assert set(t[chosen]) >= {0.0, 3.0} and len(chosen) <= most, mode
        assert np.linalg.norm(track(t) - dense, axis=1).max() <= tol, mode
    exact, _, _ = reduce_keys(t, dense, "linear", tolerance=1e-9)  # a polyline's corners: keys land on them
    np.testing.assert_allclose(exact(t), dense, atol=1e-9)
    noisy = dense + np.random.default_rng(0).normal(0, 0.5, dense.shape)
    fitted, few, _ = reduce_keys(t, noisy, "catmull-rom", tolerance=None, max_keys=7)
    assert np.abs(fitted(t) - dense).mean() < 0.5  # least-squares key values average the noise away
    _, four, _ = reduce_keys(t, dense, "catmull-rom", tolerance=None, max_keys=4)
    assert len(four) == 4
    with pytest.raises(InputError, match="fewer than two frames"):
        reduce_keys(t, np.full_like(dense, np.nan))


def test_track_command_writes_keys_that_reconstruct_the_path(leaf_video, tmp_path, capsys):
    video, truth = leaf_video
    out = tmp_path / "keys.json"
    assert (
        main(
            [
                "track",
                str(video),
                "-o",
                str(out),
                "--color",
                LEAF,
                "--interp",
                "natural",
                "--tolerance",
                "1.5",
                "--plot",
                str(tmp_path / "t.png"),
            ]
        )
        == 0
    )
    printed = capsys.readouterr().out
    assert "followed the object in 75 of 75 frames" in printed and "reconstruction error max" in printed
    doc = json.loads(out.read_text())["objects"][0]["tracks"]["position"]
    assert doc["interpolation"] == "natural"
    scene = load_scene(out)  # a scene that bakes and renders as it is
    assert scene.fps == 30 and scene.frame_count() == 75 and scene.canvas.width == 320
    assert main(["render", str(out), "-o", str(tmp_path / "marker.png"), "--frame", "10"]) == 0
    times = np.arange(75) / 30
    rebuilt = scene.objects[0].tracks["position"](times)
    err = np.linalg.norm(rebuilt - truth, axis=1)
    assert len(doc["keys"]) <= 14 and err.max() < 2.0 and err.mean() < 0.6  # tracking and reduction together
    assert (tmp_path / "t.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "args, message",
    [
        (["--color", "#zz"], "--color: malformed color"),
        ([], "give what to follow: one of --roi x,y,w,h or --color HEX"),
        (["--roi", "1,1,5,5", "--color", "#fff"], "one of --roi x,y,w,h or --color HEX, not both"),
        (["--roi", "300,200,80,80"], "is not a box inside the 320x240 video"),
    ],
)
def test_bad_track_input(leaf_video, tmp_path, capsys, args, message):
    video, _ = leaf_video
    assert main(["track", str(video), "-o", str(tmp_path / "k.json"), *args]) == 2
    assert message in capsys.readouterr().err and not (tmp_path / "k.json").exists()


def test_unreadable_video(tmp_path, capsys):
    (tmp_path / "bad.mp4").write_bytes(b"not a video")
    assert main(["track", str(tmp_path / "bad.mp4"), "-o", str(tmp_path / "k.json"), "--color", "#fff"]) == 2
    err = capsys.readouterr().err
    assert "bad.mp4: cannot read the video: Invalid data found when processing input" in err and "Errno" not in err


def test_track_picks_the_interpolator_that_needs_fewest_keys_and_writes_into_a_scene(leaf_video, tmp_path, capsys):
    from inbetweener.capture.reduce import AUTO_CANDIDATES

    video, truth = leaf_video
    out = tmp_path / "scene.json"
    out.write_text(
        json.dumps({"inbetweener": 1, "objects": [{"id": "leaf", "tracks": {"x": {"keys": [{"t": 0, "v": 1}]}}}]})
    )
    assert main(["track", str(video), "-o", str(out), "--color", LEAF, "--tolerance", "1.5", "--object", "leaf"]) == 0
    printed = capsys.readouterr().out
    chosen = printed.split(" keys (")[1].split(",")[0]
    assert chosen in AUTO_CANDIDATES and "the fewest of" in printed
    doc = json.loads(out.read_text())
    leaf = doc["objects"][0]
    assert set(leaf["tracks"]) == {"x", "position"} and leaf["tracks"]["position"]["interpolation"] == chosen
    n_auto = len(leaf["tracks"]["position"]["keys"])
    for mode in AUTO_CANDIDATES:  # no candidate does it with fewer keys
        assert (
            main(
                [
                    "track",
                    str(video),
                    "-o",
                    str(tmp_path / f"{mode}.json"),
                    "--color",
                    LEAF,
                    "--tolerance",
                    "1.5",
                    "--interp",
                    mode,
                ]
            )
            == 0
        )
        assert (
            len(json.loads((tmp_path / f"{mode}.json").read_text())["objects"][0]["tracks"]["position"]["keys"])
            >= n_auto
        )
    capsys.readouterr()

"""The renderer's objects: cards in 3-D, groups, text, opacity, motion blur, the falling-leaves film."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest
from PIL import Image

from inbetweener import InputError, load_scene
from inbetweener import camera as cam
from inbetweener.cli import main
from inbetweener.render.raster import draw_frame
from inbetweener.rotation import from_euler, to_matrix

ROOT = Path(__file__).resolve().parents[2]
CARDS = ROOT / "examples" / "cards.json"
GOLDEN = Path(__file__).resolve().parents[1] / "golden"


def _scene(objects, **extra):
    return load_scene(
        {
            "inbetweener": 1,
            "duration": 1,
            "fps": 10,
            "canvas": {"width": 200, "height": 100, "background": "#000000"},
            "objects": objects,
            **extra,
        }
    )


def _where(img, rgb, tol=40):
    """Pixel coordinates (x, y) whose color is within tol of rgb."""
    ys, xs = np.nonzero(np.abs(img[..., :3].astype(int) - rgb).max(axis=-1) <= tol)
    return xs, ys


def test_card_homography_is_the_perspective_projection():
    rng = np.random.default_rng(1)
    eye, target = np.array([30.0, -20, 500]), np.array([5.0, 10, -40])
    V, K = cam.view_matrix(eye, target), cam.intrinsics(50, 640, 360)
    for _ in range(20):
        R = to_matrix(from_euler(rng.uniform(-180, 180, 3), "XYZ", degrees=True))
        p, s = rng.uniform(-80, 80, 3), rng.uniform(0.5, 2, 2)
        local = rng.uniform(-40, 40, (10, 2))
        H = cam.card_homography(K, V, eye, p, R, s)
        h = np.c_[local, np.ones(10)] @ H.T
        world = p + np.c_[s[0] * local[:, 0], -s[1] * local[:, 1], np.zeros(10)] @ R.T
        # the pinhole by hand: camera axes right = f x up, down = f x right; pixel = c + f (x, y) / depth
        f = target - eye
        f /= np.linalg.norm(f)
        right = np.cross(f, [0, 1, 0])
        right /= np.linalg.norm(right)
        down = np.cross(f, right)
        d = world - eye
        focal = 180 / np.tan(np.radians(25))
        expected = np.c_[320 + focal * (d @ right) / (d @ f), 180 + focal * (d @ down) / (d @ f)]
        np.testing.assert_allclose(h[:, :2] / h[:, 2:], expected, atol=1e-9)


def test_a_card_facing_the_camera_projects_to_its_size():
    scene = _scene(
        [{"id": "c", "shape": {"kind": "rect", "width": 40, "height": 20, "fill": "#ff0000", "position": [0, 0, 0]}}],
        camera={"position": [0, 0, 100], "fov": 90},
    )
    xs, ys = _where(draw_frame(scene, 0), [255, 0, 0])
    # f = 50 px at 100 units: a 40 x 20 card is 20 x 10 px about the centre (100, 50)
    assert (xs.min(), xs.max(), ys.min(), ys.max()) == (90, 109, 45, 54)


def test_cards_are_drawn_back_to_front_and_show_their_backs():
    near = {
        "id": "near",
        "shape": {"kind": "rect", "width": 60, "height": 60, "fill": "#00ff00", "position": [10, 0, 50]},
    }
    far = {
        "id": "far",
        "shape": {"kind": "rect", "width": 60, "height": 60, "fill": "#ff0000", "position": [-10, 0, 0]},
    }
    for order in ([near, far], [far, near]):
        img = draw_frame(_scene(order, camera={"position": [0, 0, 200], "fov": 60}), 0)
        assert (np.abs(img[50, 100, :3].astype(int) - [0, 255, 0]) < 10).all()  # the overlap shows the near card
    flipped = {
        "id": "f",
        "shape": {
            "kind": "rect",
            "width": 60,
            "height": 60,
            "fill": "#ff0000",
            "back": "#0000ff",
            "position": [0, 0, 0],
            "orientation": [0, 0, 1, 0],
        },
    }  # turned 180° about y
    img = draw_frame(_scene([flipped], camera={"position": [0, 0, 200], "fov": 60}), 0)
    assert (np.abs(img[50, 100, :3].astype(int) - [0, 0, 255]) < 10).all()


def test_cards_behind_the_camera_are_not_drawn_and_cards_need_a_camera():
    behind = {
        "id": "b",
        "shape": {"kind": "rect", "width": 60, "height": 60, "fill": "#ff0000", "position": [0, 0, 300]},
    }
    img = draw_frame(_scene([behind], camera={"position": [0, 0, 200]}), 0)
    assert img[..., :3].max() == 0
    with pytest.raises(InputError, match="needs a 'camera'"):
        draw_frame(_scene([behind]), 0)


def test_cards_placed_for_many_frames_at_once_land_as_one_frame_alone_and_a_flat_position_is_refused():
    """Cards are placed for all the frames evaluated together (a render's window of frames): each
    frame equals the frame drawn alone, with a moving camera, a scale track and a card turning
    away from it; a card's position of two numbers is a one-line error."""
    from inbetweener.render.raster import draw_frames

    card = {
        "id": "c",
        "shape": {"kind": "rect", "width": 60, "height": 40, "fill": "#ff0000", "back": "#0000ff"},
        "tracks": {
            "position": {"keys": [{"t": 0, "v": [-40, 0, 0]}, {"t": 1, "v": [40, 10, -50]}]},
            "scale": {"keys": [{"t": 0, "v": [1, 1]}, {"t": 1, "v": [2, 0.5]}]},
            "orientation": {"keys": [{"t": 0, "euler": [0, 0, 0]}, {"t": 1, "euler": [170, 30, 0]}]},
        },
    }
    still = {"id": "s", "shape": {"kind": "ellipse", "width": 30, "fill": "#00ff00", "position": [0, 20, 20]}}
    camera = {"position": {"keys": [{"t": 0, "v": [0, 0, 200]}, {"t": 1, "v": [30, 20, 180]}]}, "fov": 60}
    shrinking = {
        "id": "d",
        "shape": {"kind": "star", "sides": 5, "radius": 20, "fill": "#ffff00", "position": [50, -20, 10]},
        "tracks": {"scale": {"keys": [{"t": 0, "v": 1.5}, {"t": 1, "v": 0.5}]}},
    }
    scene = _scene([card, still, shrinking], camera=camera)
    times = [k / 10 for k in range(10)]
    together = draw_frames(scene, times)
    alone = [draw_frame(scene, t) for t in times]
    assert all(np.abs(a.astype(int) - b).max() <= 1 for a, b in zip(together, alone))
    assert len({a.tobytes() for a in together}) == 10  # the card moves from frame to frame
    flat = {**card, "tracks": {**card["tracks"], "position": {"keys": [{"t": 0, "v": [0, 0]}, {"t": 1, "v": [10, 0]}]}}}
    with pytest.raises(InputError, match=r"object 'c': a card's position must be \[x, y, z\]"):
        draw_frames(_scene([flat], camera=camera), times)


def test_a_child_moves_with_its_parent():
    arm = {
        "id": "arm",
        "shape": {"kind": "group", "position": [100, 50]},
        "tracks": {"rotation": {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 90}]}},
        "children": [{"id": "hand", "shape": {"kind": "ellipse", "width": 8, "fill": "#ffffff", "position": [40, 0]}}],
    }
    scene = _scene([arm])
    for t, (x, y) in (
        (0.0, (140, 50)),
        (1.0, (100, 90)),
        (0.5, (100 + 40 * np.cos(np.pi / 4), 50 + 40 * np.sin(np.pi / 4))),
    ):
        weight = draw_frame(scene, t)[..., 0].astype(float)
        yy, xx = np.mgrid[0:100, 0:200] + 0.5  # pixel centres
        cx, cy = (weight * xx).sum() / weight.sum(), (weight * yy).sum() / weight.sum()
        assert abs(cx - x) < 0.15 and abs(cy - y) < 0.15  # anti-aliasing coverage is not exactly symmetric


def test_group_opacity_fades_the_group_as_one_layer():
    group = {
        "id": "g",
        "shape": {"kind": "group", "position": [100, 50], "opacity": 0.5},
        "children": [
            {"id": "a", "shape": {"kind": "rect", "width": 40, "height": 40, "fill": "#ffffff", "position": [-10, 0]}},
            {"id": "b", "shape": {"kind": "rect", "width": 40, "height": 40, "fill": "#ffffff", "position": [10, 0]}},
        ],
    }
    img = draw_frame(_scene([group]), 0).astype(int)
    assert abs(img[50, 100, 0] - 128) <= 1 and abs(img[50, 75, 0] - 128) <= 1  # overlap as light as the rest
    single = {
        "id": "s",
        "shape": {"kind": "rect", "width": 40, "height": 40, "fill": "#ffffff", "opacity": 0.25, "position": [100, 50]},
    }
    assert abs(draw_frame(_scene([single]), 0)[50, 100, 0] - 64) <= 1


def test_text_uses_the_bundled_font():
    text = {"id": "t", "shape": {"kind": "text", "text": "Hi", "size": 40, "fill": "#ffffff", "position": [100, 50]}}
    img = draw_frame(_scene([text]), 0)
    xs, ys = _where(img, [255, 255, 255], tol=128)
    # DejaVu Sans: "Hi" at 40 px is about 38 px wide and 29 px tall (cap height), centred on x = 100; the
    # font's ascent-to-descent band is centred on y = 50, so the baseline (the ink's bottom) is where
    # FreeType's metrics of the same font put it (Pillow's, rounded to pixels)
    from PIL import ImageFont

    from inbetweener.path.glyphs import FONT

    ascent, descent = ImageFont.truetype(str(FONT), 40).getmetrics()
    assert 33 <= xs.max() - xs.min() <= 42 and 26 <= ys.max() - ys.min() <= 31
    assert abs((xs.max() + xs.min()) / 2 - 100) <= 1.5 and abs(ys.max() + 1 - (50 + (ascent - descent) / 2)) <= 1.5


@pytest.mark.slow
def test_text_prints_nothing_of_the_systems_font_configuration(tmp_path):
    """A text frame in a fresh process writes only its own line: the bundled font is read without the
    system's fontconfig (skia's bundled one warned of "unknown element reset-dirs" on Debian's files)."""
    scene = tmp_path / "text.json"
    scene.write_text(
        json.dumps(
            {
                "inbetweener": 1,
                "duration": 1,
                "fps": 10,
                "canvas": {"width": 200, "height": 100},
                "objects": [{"id": "t", "shape": {"kind": "text", "text": "Hi", "size": 40, "position": [100, 50]}}],
            }
        )
    )
    r = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from inbetweener.cli import main; sys.exit(main())",
            "render",
            str(scene),
            "-o",
            str(tmp_path / "t.png"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0 and r.stdout.splitlines() == [f"wrote frame 0 (t = 0 s) to {tmp_path / 't.png'}"], r
    assert r.stderr == ""


def test_motion_blur_smears_over_the_shutter():
    box = {
        "id": "b",
        "shape": {"kind": "rect", "width": 10, "height": 10, "fill": "#ffffff"},
        "tracks": {"position": {"keys": [{"t": 0, "v": [0, 50]}, {"t": 1, "v": [200, 50]}]}},
    }
    scene = _scene([box])  # 200 px/s at 10 fps: half a frame of shutter is 10 px of travel
    sharp, blurred = draw_frame(scene, 0.5).astype(float), draw_frame(scene, 0.5, motion_blur=16).astype(float)
    row_s, row_b = sharp[50, :, 0], blurred[50, :, 0]
    assert np.count_nonzero(row_s > 250) == 10
    assert np.count_nonzero(row_b > 5) in range(19, 23) and row_b.sum() == pytest.approx(row_s.sum(), rel=0.02)
    assert row_b.max() < 255 and 90 <= np.argmax(row_b) <= 110


@pytest.mark.parametrize("t, blur", [(0.5, 1), (1.5, 8)])
def test_cards_scene_matches_its_golden_frame(t, blur):
    ours = draw_frame(load_scene(CARDS), t, 0.5, motion_blur=blur).astype(float)
    golden = np.asarray(Image.open(GOLDEN / f"cards-{t:g}-blur{blur}.png"), dtype=float)
    assert ours.shape == golden.shape == (135, 240, 4)
    err = np.abs(ours - golden)
    assert err.mean() < 0.5 and np.percentile(err, 99.9) < 64


@pytest.mark.slow
def test_the_leaves_film_and_its_saved_scene_give_the_same_frames(tmp_path, workers_at_once):
    args = ["--count", "12", "--duration", "0.3", "--scale", "0.25", "--workers", "1"]
    assert (
        main(["demo", "leaves", "-o", str(tmp_path / "a"), "--save-scene", str(tmp_path / "leaves.json"), *args[:-2]])
        == 0
    )
    assert (
        main(["render", str(tmp_path / "leaves.json"), "-o", str(tmp_path / "b"), "--scale", "0.25", "--workers", "2"])
        == 0
    )
    a, b = sorted((tmp_path / "a").glob("frame_*")), sorted((tmp_path / "b").glob("frame_*"))
    assert len(a) == 9 and [p.name for p in a] == [p.name for p in b]
    assert all(x.read_bytes() == y.read_bytes() for x, y in zip(a, b))
    doc = json.loads((tmp_path / "leaves.json").read_text())
    assert len(doc["objects"]) == 12 and doc["camera"]["fov"] == 40
    frame = np.asarray(Image.open(a[5]), dtype=int)
    assert frame.shape == (180, 320, 4) and np.abs(np.diff(frame[:, :, :3], axis=0)).max() > 40  # leaves, not just sky


@pytest.mark.slow
def test_demo_video_decodes_to_the_frames_of_the_scene(tmp_path):
    out = tmp_path / "petals.mp4"
    assert (
        main(
            [
                "demo",
                "petals",
                "-o",
                str(out),
                "--count",
                "30",
                "--duration",
                "1",
                "--scale",
                "0.5",
                "--contact-sheet",
                str(tmp_path / "sheet.png"),
            ]
        )
        == 0
    )
    with av.open(str(out)) as c:
        s = c.streams.video[0]
        frames = [f.to_ndarray(format="rgb24") for f in c.decode(s)]
        assert s.average_rate == 30 and s.codec_context.pix_fmt == "yuv420p"
    assert len(frames) == 30 and frames[0].shape == (360, 640, 3)
    from inbetweener.demos.falling import falling_scene

    png = draw_frame(load_scene(falling_scene("petals", count=30, duration=1)), 10 / 30, 0.5)[..., :3].astype(float)
    assert np.abs(frames[10].astype(float) - png).mean() < 2.0  # H.264 at its default quality
    with Image.open(tmp_path / "sheet.png") as sheet:
        assert sheet.size[0] > 4 * 320


@pytest.mark.parametrize(
    "doc, message",
    [
        ({"canvas": {"width": 0}}, "canvas.width: expected a positive number"),
        ({"fps": -3}, "fps: expected a positive number"),
        ({"canvas": {"fps": 24}, "fps": 30}, "canvas.fps: the canvas says fps 24"),
        ({"camera": {"fov": "wide"}}, "camera.fov: expected a number"),
        ({"camera": {"position": [0, 1]}}, "camera.position: expected at least 3 items, got 2"),
        (
            {"objects": [{"id": "g", "children": [{"id": "g"}]}]},
            "objects\\[0\\].children\\[0\\].id: duplicate object id",
        ),
        ({"objects": [{"id": "t", "shape": {"kind": "text"}}]}, "objects\\[0\\].shape.text: a text shape needs 'text'"),
        ({"canvas": {"background": ["#fff", "#zz"]}}, "canvas.background\\[1\\]: malformed color"),
    ],
)
def test_bad_scenes_name_the_path(doc, message):
    with pytest.raises(InputError, match=message):
        load_scene({"inbetweener": 1, "duration": 1, **doc})


@pytest.mark.parametrize("t", [0.5, 1.5])
def test_every_object_kind_matches_its_golden_frame(t):
    ours = draw_frame(load_scene(ROOT / "examples" / "objects.json"), t).astype(float)
    golden = np.asarray(Image.open(GOLDEN / f"objects-{t:g}.png"), dtype=float)
    assert ours.shape == golden.shape == (270, 480, 4)
    err = np.abs(ours - golden)
    assert err.mean() < 0.5 and np.percentile(err, 99.9) < 64


def test_an_animated_camera_moves_the_view():
    card = {"id": "c", "shape": {"kind": "rect", "width": 20, "height": 20, "fill": "#ffffff", "position": [0, 0, 0]}}
    pan = {"keys": [{"t": 0, "v": [0, 0, 100]}, {"t": 1, "v": [20, 0, 100]}]}
    look = {"keys": [{"t": 0, "v": [0, 0, 0]}, {"t": 1, "v": [20, 0, 0]}]}
    scene = _scene([card], camera={"position": pan, "look_at": look, "fov": 90})
    for t, centre in ((0.0, 100), (0.5, 95), (1.0, 90)):  # f = 50 px at 100 units: 20 units of pan move it 10 px left
        xs, _ = _where(draw_frame(scene, t), [255, 255, 255], tol=100)
        assert abs((xs.min() + xs.max() + 1) / 2 - centre) <= 0.5


def test_resume_after_an_interruption_gives_the_full_sequence(tmp_path, workers_at_once):
    full, cut = tmp_path / "full", tmp_path / "cut"
    assert main(["render", str(CARDS), "-o", str(full), "--frames", "0:6", "--scale", "0.25", "--workers", "1"]) == 0
    assert main(["render", str(CARDS), "-o", str(cut), "--frames", "0:2", "--scale", "0.25", "--workers", "1"]) == 0
    (cut / "frame_0001.png").unlink()  # as if killed while writing it (a partial file never has the final name)
    assert (
        main(["render", str(CARDS), "-o", str(cut), "--frames", "0:6", "--scale", "0.25", "--resume", "--workers", "2"])
        == 0
    )
    assert [p.read_bytes() for p in sorted(full.glob("frame_*"))] == [
        p.read_bytes() for p in sorted(cut.glob("frame_*"))
    ]


def test_broken_assets_and_morphs_are_reported_when_the_scene_loads(tmp_path):
    (tmp_path / "bad.png").write_bytes(b"not a png")
    doc = {"inbetweener": 1, "duration": 1, "objects": [{"id": "s", "shape": {"kind": "image", "src": "bad.png"}}]}
    (tmp_path / "s.json").write_text(json.dumps(doc))
    with pytest.raises(InputError, match="objects\\[0\\].shape.src: cannot read the image"):
        load_scene(tmp_path / "s.json")
    wrong = {"id": "r", "shape": {"kind": "rect"}, "tracks": {"morph": {"keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}}}
    with pytest.raises(InputError, match="objects\\[0\\].tracks.morph: the 'morph' of a rect must be a 'shape' track"):
        load_scene({"inbetweener": 1, "objects": [wrong]})


@pytest.mark.slow
def test_video_is_the_same_for_any_number_of_workers(tmp_path, workers_at_once):
    """Byte for byte, repeatedly.  At 240x134 this once failed about two runs in three, for two reasons:
    PyAV's from_ndarray leaves the frames' row padding uninitialised and libx264 reads it
    (outputs.encode.yuv_frame), and x264's macroblock-tree is not reproducible when the picture ends
    in a partial macroblock (off at such sizes)."""
    files = []
    for run, w in enumerate((1, 2, 1, 2)):
        out = tmp_path / f"run{run}.mp4"
        assert main(["render", str(CARDS), "-o", str(out), "--scale", "0.5", "--workers", str(w)]) == 0
        files.append(out.read_bytes())
    assert all(f == files[0] for f in files)
    with av.open(str(tmp_path / "run0.mp4")) as c:
        assert sum(1 for _ in c.decode(c.streams.video[0])) == 60  # 2 s at 30 fps: frames at i/30, i < 60


def test_encoding_the_same_frames_twice_gives_the_same_bytes(tmp_path):
    from inbetweener.outputs.encode import write_video

    base = np.random.default_rng(0).integers(0, 256, (134, 240, 3), dtype=np.uint8)
    frames = [np.roll(base, 3 * k, axis=1) for k in range(15)]
    outs = []
    for k in range(6):
        write_video(tmp_path / f"{k}.mp4", frames, 30)
        outs.append((tmp_path / f"{k}.mp4").read_bytes())
    assert all(o == outs[0] for o in outs)


def test_the_leaves_tumble_without_flips_or_jumps():
    """Keyed as Euler angles, interpolated by squad: from frame to frame every leaf turns a little,
    the quaternions never change hemisphere, and nothing jumps where naive Euler interpolation would."""
    from inbetweener.demos.falling import falling_scene
    from inbetweener.rotation import angle_between

    scene = load_scene(falling_scene("leaves", count=30))
    times = scene.frame_times()
    worst = 0.0
    for obj in scene.objects:
        if "orientation" not in obj.tracks:
            continue
        q = obj.tracks["orientation"](times)
        assert (np.sum(q[1:] * q[:-1], axis=1) > 0).all()  # one hemisphere: no flips
        step = np.degrees(angle_between(q[1:], q[:-1]))
        # the keys turn at most ~130° in 0.56 s or more: about 8° a frame at the keys' mean rate
        worst = max(worst, step.max())
        ratio = step.max() / max(np.median(step), 1e-9)
        assert ratio < 8, obj.id  # smooth: no frame turns many times more than a typical one
    assert worst < 20


def test_a_leaf_reaches_each_path_key_on_time_and_slows_there():
    from inbetweener.demos.falling import falling_scene

    model = falling_scene("leaves", count=5)
    scene = load_scene(model)
    for leaf, obj in zip(model.objects, scene.objects[::2]):  # every leaf is followed by its vein
        points = np.array(leaf.path.points)
        key_times = np.array([k.t for k in leaf.path.speed.keys])
        np.testing.assert_allclose(obj.tracks["position"](key_times), points, atol=0.01)  # keys are rounded in the file
        dt = 1e-3

        def speed(t, obj=obj):
            return np.linalg.norm(obj.tracks["position"](t + dt) - obj.tracks["position"](t - dt), axis=-1) / (2 * dt)

        mids = (key_times[1:-1] + key_times[2:]) / 2
        assert (speed(key_times[1:-1]) < speed(mids)).mean() > 0.8  # slow at the swing's ends, fast between


def test_a_transparent_canvas_keeps_straight_alpha():
    scene = load_scene(
        {
            "inbetweener": 1,
            "duration": 1,
            "canvas": {"width": 40, "height": 20, "background": [0, 0, 0, 0]},
            "objects": [
                {
                    "id": "r",
                    "shape": {
                        "kind": "rect",
                        "width": 20,
                        "height": 20,
                        "fill": "#ff8000",
                        "opacity": 0.5,
                        "position": [10, 10],
                    },
                }
            ],
        }
    )
    img = draw_frame(scene, 0).astype(int)
    assert (img[:, 25:, 3] == 0).all()
    assert abs(img[10, 10, 3] - 128) <= 1 and abs(img[10, 10, 0] - 255) <= 1 and abs(img[10, 10, 1] - 128) <= 2


def test_gif_timing_averages_the_frame_rate_and_transparency_is_kept(tmp_path):
    from inbetweener.outputs.encode import gif_delays

    d = gif_delays(30, 30)
    assert sum(d) == 1000 and set(d) == {30, 40}  # 1 s exactly, not 30 x 30 ms
    assert sum(gif_delays(48, 24)) == 2000 and sum(gif_delays(7, 10)) == 700
    doc = {
        "inbetweener": 1,
        "fps": 30,
        "duration": 0.2,
        "canvas": {"width": 40, "height": 20, "background": [0, 0, 0, 0]},
        "objects": [
            {
                "id": "r",
                "shape": {"kind": "rect", "width": 10, "height": 10, "fill": "#ff0000"},
                "tracks": {"position": {"keys": [{"t": 0, "v": [10, 10]}, {"t": 0.2, "v": [10, 16]}]}},
            }
        ],
    }
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(doc))
    assert main(["render", str(scene), "-o", str(tmp_path / "a.gif")]) == 0
    with Image.open(tmp_path / "a.gif") as gif:
        assert gif.n_frames == 6
        durations = []
        for k in range(gif.n_frames):
            gif.seek(k)
            durations.append(gif.info["duration"])
            rgba = np.asarray(gif.convert("RGBA"))
            assert rgba[2, 35, 3] == 0 and tuple(rgba[12, 10]) == (255, 0, 0, 255)
        assert sum(durations) == 200
    assert main(["render", str(scene), "-o", str(tmp_path / "a.webm")]) == 0
    with av.open(str(tmp_path / "a.webm")) as c:
        s = c.streams.video[0]
        assert s.metadata.get("alpha_mode") == "1"
        vpx = av.CodecContext.create("libvpx-vp9", "r")  # FFmpeg's own VP9 decoder ignores the alpha plane
        frames = [f.to_ndarray(format="rgba") for p in c.demux(s) for f in vpx.decode(p)]
        assert len(frames) == 6 and frames[0][2, 35, 3] == 0 and frames[0][12, 10, 3] == 255


def test_a_gif_maps_every_frame_to_one_palette_of_all_their_colors(tmp_path):
    from inbetweener.demos.falling import falling_scene
    from inbetweener.outputs.encode import gif_bytes
    from inbetweener.render.raster import draw_frames

    scene = load_scene(falling_scene("leaves", count=10, seed=2, duration=1.0))
    frames = [f[..., :3] for f in draw_frames(scene, scene.frame_times()[::6], 0.25)]
    data = gif_bytes(frames, 5)
    (tmp_path / "a.gif").write_bytes(data)
    assert _gif_color_tables(data) == (True, [False] * len(frames))  # one global palette, no frame has its own
    with Image.open(tmp_path / "a.gif") as gif:
        errors = []
        for k in range(gif.n_frames):
            gif.seek(k)
            errors.append(np.abs(np.asarray(gif.convert("RGB")).astype(float) - frames[k]).mean())
    assert max(errors) < 3.0, errors  # mean error in 0..255 levels: the palette covers every frame's colors


def _gif_color_tables(data: bytes):
    """From the GIF89a block structure: whether there is a global color table, and for each image
    whether it has a local one."""

    def table(packed):
        return 3 * 2 ** ((packed & 7) + 1) if packed & 0x80 else 0

    def skip_sub_blocks(at):
        while data[at]:
            at += data[at] + 1
        return at + 1

    at, local = 13 + table(data[10]), []
    while data[at] != 0x3B:  # the trailer
        if data[at] == 0x21:  # an extension: label, then sub-blocks
            at = skip_sub_blocks(at + 2)
        else:  # an image descriptor (0x2C): 9 bytes, a local table, the LZW code size, sub-blocks
            packed = data[at + 9]
            local.append(bool(packed & 0x80))
            at = skip_sub_blocks(at + 10 + table(packed) + 1)
    return bool(data[10] & 0x80), local

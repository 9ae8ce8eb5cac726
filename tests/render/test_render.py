"""Rendering: a golden frame, identical output for any number of workers, every output kind."""

from __future__ import annotations

import json
from pathlib import Path

import av
import numpy as np
import pytest
from PIL import Image

from inbetweener import InputError, load_scene
from inbetweener.cli import main
from inbetweener.render.raster import draw_frame

ROOT = Path(__file__).resolve().parents[2]
SHAPES = ROOT / "examples" / "shapes.json"


def test_frame_matches_the_golden_image():
    ours = draw_frame(load_scene(SHAPES), 1.0).astype(float)
    golden = np.asarray(Image.open(ROOT / "docs" / "render-frame30.png"), dtype=float)
    assert ours.shape == golden.shape == (270, 480, 4)
    assert np.abs(ours - golden).mean() < 0.5


def test_shapes_land_where_their_tracks_say():
    scene = load_scene(SHAPES)
    img = draw_frame(scene, 1.0)
    x, y = (np.round(scene.objects[0].tracks["position"](1.0))).astype(int)  # the ball's centre at t = 1
    ball = np.asarray(scene.objects[0].tracks["fill"](1.0)[:3] * 255)
    assert np.abs(img[y, x, :3].astype(float) - ball).max() < 3
    assert np.abs(img[5, 5, :3].astype(float) - [0xF4, 0xEF, 0xE6]).max() <= 1  # background


@pytest.mark.slow
def test_workers_do_not_change_the_output(tmp_path, workers_at_once):
    for w in (1, 2):
        assert (
            main(["render", str(SHAPES), "-o", str(tmp_path / f"seq{w}"), "--workers", str(w), "--frames", "0:8"]) == 0
        )
    a = sorted((tmp_path / "seq1").glob("frame_*"))
    b = sorted((tmp_path / "seq2").glob("frame_*"))
    assert [p.name for p in a] == [f"frame_{i:04d}.png" for i in range(8)]
    assert all(x.read_bytes() == y.read_bytes() for x, y in zip(a, b))


def test_a_range_of_frames_is_drawn_as_the_whole_film_draws_them(tmp_path):
    """--frames A:B evaluates each frame's tracks over the times the whole film's render does (its
    window of frames, whole): the same PNG bytes, frame for frame."""
    assert main(["render", str(SHAPES), "-o", str(tmp_path / "all"), "--scale", "0.25"]) == 0
    assert main(["render", str(SHAPES), "-o", str(tmp_path / "part"), "--scale", "0.25", "--frames", "7:41"]) == 0
    part = sorted((tmp_path / "part").glob("frame_*.png"))
    assert [p.name for p in part] == [f"frame_{i:04d}.png" for i in range(7, 41)]
    assert all(p.read_bytes() == (tmp_path / "all" / p.name).read_bytes() for p in part)


def test_video_gif_and_resume(tmp_path, capsys):
    out = tmp_path / "clip.mp4"
    assert main(["render", str(SHAPES), "-o", str(out), "--frames", "0:10"]) == 0
    with av.open(str(out)) as container:
        stream = container.streams.video[0]
        frames = [f.to_ndarray(format="rgb24") for f in container.decode(stream)]
        assert stream.codec_context.name == "h264" and stream.codec_context.pix_fmt == "yuv420p"
    assert len(frames) == 10 and frames[0].shape == (270, 480, 3)
    assert main(["render", str(SHAPES), "-o", str(tmp_path / "clip.gif"), "--frames", "0:4", "--scale", "0.5"]) == 0
    with Image.open(tmp_path / "clip.gif") as gif:
        assert gif.size == (240, 135) and gif.n_frames == 4
    seq = tmp_path / "seq"
    assert main(["render", str(SHAPES), "-o", str(seq), "--frames", "0:3"]) == 0
    capsys.readouterr()
    assert main(["render", str(SHAPES), "-o", str(seq), "--frames", "0:5", "--resume"]) == 0
    assert "wrote 2 frame(s)" in capsys.readouterr().out


def test_video_frames_convert_to_yuv420p_as_ffmpeg_does_with_each_blocks_chroma_from_its_mean_color():
    from inbetweener.outputs.encode import to_yuv420p

    rng = np.random.default_rng(3)
    tiles = np.repeat(np.repeat(rng.integers(0, 256, (9, 11, 3), dtype=np.uint8), 16, 0), 16, 1)  # flat 16 x 16 tiles
    for img in (tiles, np.concatenate([tiles, np.full(tiles.shape[:2] + (1,), 255, np.uint8)], axis=-1)):
        fmt = "rgb24" if img.shape[2] == 3 else "rgba"
        ffmpeg = av.VideoFrame.from_ndarray(img, format=fmt).reformat(format="yuv420p").to_ndarray().astype(int)
        ours = to_yuv420p(img)
        h, w = img.shape[:2]
        for k, (a, b, step) in enumerate(zip(_planes(ffmpeg, h, w), _planes(ours, h, w), (16, 8, 8))):
            centre = slice(step // 2, None, step)  # FFmpeg filters chroma across a tile's edge: compare inside
            assert np.abs(a - b)[centre, centre].max() <= 1, "YUV"[k]
    # a 2 x 2 block of red and blue pixels has the chroma of their mean, purple; each pixel keeps its luma
    block = np.array([[[255, 0, 0], [0, 0, 255]]] * 2, np.uint8)
    purple = np.full((2, 2, 3), [128, 0, 128], np.uint8)
    mixed, flat = to_yuv420p(np.tile(block, (2, 2, 1))), to_yuv420p(np.tile(purple, (2, 2, 1)))
    assert np.abs(mixed[4:].astype(int) - flat[4:]).max() <= 1
    assert mixed[0, 0] > mixed[0, 1] + 40  # red is brighter than blue
    assert to_yuv420p(np.zeros((7, 9, 4), np.uint8)).shape == (9, 8)  # cropped to even sizes: 6 x 8


def _planes(p, h, w):
    return p[:h], p[h : h + h // 4].reshape(h // 2, w // 2), p[h + h // 4 :].reshape(h // 2, w // 2)


@pytest.mark.parametrize(
    "change, args, message",
    [
        ({"objects": [{"id": "a", "shape": {"kind": "blob"}}]}, [], "shape.kind: unknown value 'blob'"),
        ({"objects": [{"id": "a", "shape": {"kind": "rect", "fill": "#12"}}]}, [], "shape.fill: malformed color"),
        ({"objects": [{"id": "a", "shape": {"kind": "polygon"}}]}, [], "a polygon shape needs 'points'"),
        ({"canvas": {"width": -4}}, [], "canvas.width: expected a positive number"),
        ({"objects": [{"id": "a"}]}, [], "no object with a 'shape'"),
        ({}, ["--frame", "999"], "outside the scene's"),
    ],
)
def test_bad_render_input(tmp_path, capsys, change, args, message):
    doc = {"inbetweener": 1, "duration": 1.0, "objects": [{"id": "a", "shape": {"kind": "rect"}}]}
    doc.update(change)
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(doc))
    out = tmp_path / "o.png"
    code = main(["render", str(scene), "-o", str(out), *(args or ["--frame", "0"])])
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1 and not out.exists()
    with pytest.raises(InputError):
        from inbetweener.outputs.render import render

        render(load_scene(SHAPES), str(tmp_path / "x.avi"))


def test_image_sprite_with_a_morph_track_dissolves_as_the_chapter():
    scene = load_scene(ROOT / "examples" / "frog-prince.json")
    frog = np.asarray(Image.open(ROOT / "examples" / "assets" / "frog.png").convert("RGB"), dtype=float)
    prince = np.asarray(Image.open(ROOT / "examples" / "assets" / "prince.png").convert("RGB"), dtype=float)
    for t in (0.2, 0.4, 0.6, 0.8):
        img = draw_frame(scene, t).astype(float)
        expected = (1 - t) * frog[5, 5] + t * prince[5, 5]  # a flat corner of both, scaled 2x
        np.testing.assert_allclose(img[10, 10, :3], expected, atol=1.5)


def test_missing_assets_are_errors_naming_the_path(tmp_path):
    doc = {"inbetweener": 1, "objects": [{"id": "a", "shape": {"kind": "image", "src": "nope.png"}}]}
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"objects\[0\].shape.src: missing asset '.*nope.png'"):
        load_scene(scene)
    doc = {
        "inbetweener": 1,
        "objects": [
            {
                "id": "a",
                "shape": {"kind": "image"},
                "tracks": {"morph": {"type": "image-morph", "images": ["x.png", "y.png"], "keys": [{"t": 0, "v": 0}]}},
            }
        ],
    }
    scene.write_text(json.dumps(doc))
    with pytest.raises(InputError, match=r"objects\[0\].tracks.morph.images\[0\]: missing asset"):
        load_scene(scene)


def test_the_prefetching_thread_stops_with_its_consumer():
    import threading

    from inbetweener.outputs.pool import prefetch

    closed = []

    def frames():
        try:
            yield from range(1000)
        finally:
            closed.append(True)

    before = threading.active_count()
    feed = prefetch(frames())
    assert [next(feed), next(feed)] == [0, 1]
    feed.close()  # as when encoding fails: the producer stops and closes the stream
    assert closed == [True] and threading.active_count() == before

    def broken():
        yield 1
        raise InputError("bad frame")

    with pytest.raises(InputError, match="bad frame"):
        list(prefetch(broken()))


@pytest.mark.slow
def test_a_render_loads_the_scene_once_and_workers_get_it_by_pickle(tmp_path, monkeypatch, workers_at_once):
    """The file is read once, by the command; the workers are handed the loaded scene (a worker that
    read the file again would fail here: it is gone before they start)."""
    import inbetweener.scene.io as loader

    src = tmp_path / "s.json"
    src.write_text(SHAPES.read_text())
    reads = []
    real = loader.read_document
    monkeypatch.setattr(loader, "read_document", lambda p: (reads.append(p), real(p))[1])
    scene = load_scene(src)
    src.unlink()
    from inbetweener.outputs.render import render

    assert render(scene, str(tmp_path / "seq"), workers=2, frames=(0, 8), progress=False) == 8
    assert len(reads) == 1
    ref = draw_frame(load_scene(SHAPES), 7 / scene.fps)
    assert np.array_equal(np.asarray(Image.open(tmp_path / "seq" / "frame_0007.png")), ref)


def test_every_example_scene_pickles_and_bakes_the_same():
    import pickle

    from inbetweener.scene import bake

    for f in sorted((ROOT / "examples").glob("*.json")):
        scene = load_scene(f)
        again = pickle.loads(pickle.dumps(scene))
        t = np.linspace(-0.5, scene.duration + 0.5, 37)
        assert bake(again, t) == bake(scene, t), f.name

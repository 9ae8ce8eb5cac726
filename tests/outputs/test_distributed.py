"""Rendering in chunks, here and on Dask clusters bound to 127.0.0.1: the plan, segments and their
join, byte-identity across runners, faults (killed workers, a poison chunk, a killed scheduler),
and encoder determinism under load."""

from __future__ import annotations

import dataclasses
import hashlib
import io
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import av
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from inbetweener.cli import main
from inbetweener.demos.falling import falling_scene
from inbetweener.errors import InputError
from inbetweener.outputs.chunked import draw, parts_folder, render_chunked
from inbetweener.outputs.encode import encode_video
from inbetweener.outputs.plan import chunks, make_plan
from inbetweener.outputs.video_segments import read_segment
from inbetweener.scene import load_scene, save_scene
from oracle import module

distributed = module("distributed")
import dask  # noqa: E402

pytestmark = pytest.mark.slow  # real peers and processes: out of the quick loop

DASK = [str(Path(sys.executable).parent / "dask")]
SCALE = 0.25  # 320 x 180
CHUNK = 16  # 60 frames: 16 + 16 + 16 + 12


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """The workers' scratch space: the tests' temporary folder, never the home folder."""
    path = tmp_path_factory.mktemp("dask-scratch")
    with dask.config.set({"temporary-directory": str(path), "distributed.worker.daemon": True}):
        yield path


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "leaves.json"
    save_scene(falling_scene("leaves", count=12, seed=5, duration=2.0), path)
    return path


@pytest.fixture(scope="module")
def scene(scene_file):
    return load_scene(scene_file)


@pytest.fixture(scope="module")
def cluster2(scratch):
    from inbetweener.outputs.cluster import Cluster

    with Cluster("local:2") as c:
        yield c


def sha(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def decoded(path):
    """Every frame of a video: (pts in frame units, keyframe flag, yuv planes)."""
    with av.open(str(path)) as c:
        vs = c.streams.video[0]
        rate = vs.average_rate or vs.guessed_rate
        return [(float(f.time * rate), f.key_frame, f.to_ndarray(format="yuv420p")) for f in c.decode(vs)]


def leftovers(folder: Path) -> list[str]:
    """Temporary files and parts folders left in ``folder``."""
    return sorted(p.name for p in folder.rglob(".*") if re.search(r"\.inb(\.|$)", p.name) or p.name.endswith(".parts"))


# --------------------------------------------------------------------------- the plan


@given(st.integers(0, 5000), st.integers(1, 5000), st.integers(1, 1000))
def test_chunks_tile_the_frames_and_depend_on_nothing_else(start, length, size):
    cut = chunks(start, start + length, size)
    assert cut[0][0] == start and cut[-1][1] == start + length
    assert all(b == c for (_, b), (c, _) in zip(cut, cut[1:]))
    assert all(b - a == size for a, b in cut[:-1]) and 0 < cut[-1][1] - cut[-1][0] <= size


def test_the_plan_of_odd_frame_counts():
    assert chunks(0, 600) == [(0, 240), (240, 480), (480, 600)]  # not divisible by the default 240
    assert chunks(0, 100, 240) == [(0, 100)]  # smaller than one chunk
    assert chunks(0, 1, 240) == [(0, 1)]  # one frame
    with pytest.raises(InputError, match="at least one frame"):
        chunks(0, 10, 0)


def test_the_plan_id_follows_the_scene_and_settings_not_the_frames(scene):
    a = make_plan(scene, "mp4", 0, 60, CHUNK, scale=1.0)
    assert a.id == make_plan(scene, "mp4", 16, 32, CHUNK, scale=1.0).id  # the segments of one film share it
    assert a.key(16) != a.key(32) and a.key(16) == make_plan(scene, "mp4", 0, 60, CHUNK, scale=1.0).key(16)
    assert a.id != make_plan(scene, "mp4", 0, 60, CHUNK, scale=0.5).id
    assert a.id != make_plan(scene, "mp4", 0, 60, 24, scale=1.0).id
    other = load_scene(falling_scene("leaves", count=12, seed=6, duration=2.0))
    assert a.id != make_plan(other, "mp4", 0, 60, CHUNK, scale=1.0).id


# --------------------------------------------------------------------------- segments and the join


@pytest.mark.parametrize("ext", ["mp4", "webm"])
def test_a_chunked_video_has_every_frame_once_and_a_keyframe_at_each_chunk(scene, tmp_path, ext):
    out = tmp_path / f"film.{ext}"
    assert render_chunked(scene, str(out), chunk_frames=CHUNK, scale=SCALE, progress=False) == 60
    frames = decoded(out)
    assert len(frames) == 60
    np.testing.assert_allclose([pts for pts, _, _ in frames], np.arange(60), atol=0.05)  # WebM counts in ms
    assert {k for k, (_, key, _) in enumerate(frames) if key} >= {0, 16, 32, 48}
    assert leftovers(tmp_path) == []


def test_a_chunked_webm_keeps_its_alpha(tmp_path):
    doc = {
        "inbetweener": 1,
        "fps": 30,
        "duration": 1,
        "canvas": {"width": 40, "height": 20, "background": [0, 0, 0, 0]},
        "objects": [
            {
                "id": "r",
                "shape": {"kind": "rect", "width": 10, "height": 10, "fill": "#ff0000"},
                "tracks": {"position": {"keys": [{"t": 0, "v": [10, 10]}, {"t": 1, "v": [10, 16]}]}},
            }
        ],
    }
    render_chunked(load_scene(doc), str(tmp_path / "a.webm"), chunk_frames=8, progress=False)
    with av.open(str(tmp_path / "a.webm")) as c:
        s = c.streams.video[0]
        assert s.metadata.get("alpha_mode") == "1"
        vpx = av.CodecContext.create("libvpx-vp9", "r")  # FFmpeg's own VP9 decoder ignores the alpha plane
        frames = [f.to_ndarray(format="rgba") for p in c.demux(s) for f in vpx.decode(p)]
    assert len(frames) == 30
    assert all(f[2, 35, 3] == 0 for f in frames) and frames[0][12, 10, 3] == 255 and frames[29][16, 10, 3] >= 250


def test_under_constant_qp_the_joined_film_decodes_to_the_single_pass_frames(scene, tmp_path):
    out = tmp_path / "film.mp4"
    render_chunked(scene, str(out), chunk_frames=CHUNK, scale=SCALE, profile="constant-qp", progress=False)
    plan = make_plan(scene, "mp4", 0, 60, CHUNK, scale=SCALE, motion_blur=1, profile="constant-qp")
    single = io.BytesIO()
    encode_video(
        single,
        draw(scene, plan, list(range(60))),
        scene.fps,
        "libx264",
        keyint=CHUNK,
        profile="constant-qp",
        container_format="mp4",
    )
    single.seek(0)
    with av.open(single) as c:
        expected = [f.to_ndarray(format="yuv420p") for f in c.decode(video=0)]
    got = [planes for _, _, planes in decoded(out)]
    assert len(got) == len(expected) == 60
    for a, b in zip(got, expected):
        np.testing.assert_array_equal(a, b)


def test_the_chunk_command_and_join_make_the_same_film_as_the_cluster(scene_file, cluster2, tmp_path, capsys):
    parts = tmp_path / "parts"
    for a, b in chunks(0, 60, CHUNK):
        assert (
            main(
                [
                    "render",
                    str(scene_file),
                    "--frames",
                    f"{a}:{b}",
                    "--segment-out",
                    str(parts / f"p{a}.mp4"),
                    "--chunk-frames",
                    str(CHUNK),
                    "--scale",
                    str(SCALE),
                ]
            )
            == 0
        )
    assert main(["join", str(parts), "-o", str(tmp_path / "joined.mp4")]) == 0
    render_chunked(
        load_scene(scene_file),
        str(tmp_path / "dask.mp4"),
        chunk_frames=CHUNK,
        scale=SCALE,
        runner=cluster2.run,
        progress=False,
    )
    assert sha(tmp_path / "joined.mp4") == sha(tmp_path / "dask.mp4")
    capsys.readouterr()


def test_join_refuses_segments_that_do_not_make_a_film(scene_file, tmp_path, capsys):
    parts = tmp_path / "parts"
    for a, b in [(0, 16), (32, 48), (48, 60)]:
        main(
            [
                "render",
                str(scene_file),
                "--frames",
                f"{a}:{b}",
                "--segment-out",
                str(parts / f"p{a}.mp4"),
                "--chunk-frames",
                str(CHUNK),
                "--scale",
                str(SCALE),
            ]
        )
    capsys.readouterr()
    assert main(["join", str(parts), "-o", str(tmp_path / "film.mp4")]) == 2
    assert "frames 16:32 are missing" in capsys.readouterr().err
    main(
        [
            "render",
            str(scene_file),
            "--frames",
            "16:32",
            "--segment-out",
            str(parts / "p16.mp4"),
            "--chunk-frames",
            str(CHUNK),
            "--scale",
            "0.3",
        ]
    )  # another plan: another scale
    capsys.readouterr()
    assert main(["join", str(parts), "-o", str(tmp_path / "film.mp4")]) == 2
    assert "belongs to another render" in capsys.readouterr().err
    whole = (parts / "p0.mp4").read_bytes()
    (parts / "p16.mp4").write_bytes(whole[: len(whole) // 2])  # cut short
    assert main(["join", str(parts), "-o", str(tmp_path / "film.mp4")]) == 2
    err = capsys.readouterr().err
    assert "p16.mp4" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "film.mp4").exists() and leftovers(tmp_path) == []


def test_a_segment_from_elsewhere_is_refused_by_name(tmp_path):
    path = tmp_path / "x.mp4"
    encode_video(str(path), iter([np.zeros((16, 16, 3), np.uint8)] * 2), 30, "libx264")
    with pytest.raises(InputError, match="not a segment of an inbetweener render") as e:
        read_segment(path)
    assert str(path) in str(e.value)


# --------------------------------------------------------------------------- the same bytes from every runner


def test_local_one_worker_and_two_worker_clusters_give_the_same_bytes(scene, cluster2, scratch, tmp_path):
    from inbetweener.outputs.cluster import Cluster

    local = tmp_path / "local.mp4"
    render_chunked(scene, str(local), chunk_frames=CHUNK, scale=SCALE, progress=False)
    render_chunked(
        scene, str(tmp_path / "two.mp4"), chunk_frames=CHUNK, scale=SCALE, runner=cluster2.run, progress=False
    )
    with Cluster("local:1") as one:
        render_chunked(
            scene, str(tmp_path / "one.mp4"), chunk_frames=CHUNK, scale=SCALE, runner=one.run, progress=False
        )
    assert sha(local) == sha(tmp_path / "one.mp4") == sha(tmp_path / "two.mp4")
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("output", ["film.webm", "frames/f_%03d.png", "film.gif"])
def test_bytes_mode_equals_the_shared_folder_and_the_local_render(scene, cluster2, tmp_path, output):
    outs = {}
    for mode in ("local", "auto", "bytes"):
        out = tmp_path / mode / output
        runner = None if mode == "local" else cluster2.run
        render_chunked(
            scene,
            str(out),
            chunk_frames=CHUNK,
            scale=SCALE,
            runner=runner,
            transfer="bytes" if mode == "bytes" else "auto",
            progress=False,
        )
        files = sorted(out.parent.glob("f_*.png")) if "%" in output else [out]
        outs[mode] = [sha(f) for f in files]
    assert len(outs["local"]) == (60 if "%" in output else 1)
    assert outs["local"] == outs["auto"] == outs["bytes"]
    assert leftovers(tmp_path) == []


def test_render_many_outputs_equal_their_local_renders(scene_file, cluster2, tmp_path, capsys):
    scenes = []
    for seed in (1, 2, 3):
        path = tmp_path / f"leaves-{seed}.json"
        save_scene(falling_scene("leaves", count=6, seed=seed, duration=1.0), path)
        scenes.append(str(path))
    many = tmp_path / "many"
    render_many_args = ["render-many", *scenes, "-o", str(many), "--scale", str(SCALE)]
    from inbetweener.outputs.many import render_many

    render_many(scenes, many, runner=cluster2.run_many, scale=SCALE, progress=False)
    for path in scenes:
        local = tmp_path / f"{Path(path).stem}-local.mp4"
        assert main(["render", path, "-o", str(local), "--scale", str(SCALE)]) == 0
        assert sha(local) == sha(many / f"{Path(path).stem}.mp4")
    assert main(render_many_args + ["--format", "gif"]) == 0  # here, without a cluster
    assert sorted(p.name for p in many.glob("*.gif")) == ["leaves-1.gif", "leaves-2.gif", "leaves-3.gif"]
    capsys.readouterr()


# --------------------------------------------------------------------------- faults


def _worker_pids(client) -> dict:
    return client.run(os.getpid)


def _kill_when_busy(client, pids: dict | None = None, timeout: float = 30.0) -> str:
    """SIGKILL a worker while it runs a chunk; returns its address."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        busy = [w for w, keys in client.processing().items() if any("-scene" not in str(k) for k in keys)]
        if busy:
            time.sleep(0.15)  # into the chunk, not at its first frame
            pid = (pids or _worker_pids(client))[busy[0]]
            os.kill(pid, signal.SIGKILL)
            return busy[0]
        time.sleep(0.02)
    raise AssertionError("no worker became busy")


def _render_in_thread(**kwargs):
    box = {}

    def go():
        try:
            box["n"] = render_chunked(**kwargs)
        except BaseException as e:  # handed to the test
            box["error"] = e

    thread = threading.Thread(target=go)
    thread.start()
    return thread, box


def test_a_worker_killed_mid_chunk_changes_nothing(scene, cluster2, tmp_path):
    expected = tmp_path / "expected.mp4"
    render_chunked(scene, str(expected), chunk_frames=30, scale=0.5, progress=False)
    out = tmp_path / "out" / "film.mp4"
    thread, box = _render_in_thread(
        scene=scene, output=str(out), chunk_frames=30, scale=0.5, runner=cluster2.run, progress=False
    )
    _kill_when_busy(cluster2.client)
    thread.join(60)
    assert "error" not in box, box.get("error")
    assert sha(out) == sha(expected) and leftovers(tmp_path) == []
    cluster2.client.wait_for_workers(2, timeout=30)  # the nanny restarts it, for the next tests


def test_a_chunk_that_keeps_killing_workers_stops_the_render_by_name(scene, scratch, tmp_path):
    from inbetweener.outputs.cluster import Cluster
    from poison import PoisonChannel

    obj = scene.objects[0]
    track = next(iter(obj.tracks))
    poisoned = dataclasses.replace(
        obj, tracks={**obj.tracks, track: PoisonChannel(obj.tracks[track], 20 / 30, 21 / 30)}
    )
    # a scene built in code (no document): it travels by pickle, the poison with it
    bad = dataclasses.replace(scene, objects=(poisoned, *scene.objects[1:]), model=None)
    out = tmp_path / "film.mp4"
    with dask.config.set({"distributed.scheduler.allowed-failures": 2}), Cluster("local:2") as c:
        # chunks of 30 frames, one evaluation window each: frame 20 is evaluated by the first chunk alone
        with pytest.raises(InputError, match=r"frames 0:30 killed every worker that ran it") as e:
            render_chunked(bad, str(out), chunk_frames=30, scale=SCALE, runner=c.run, progress=False)
    assert "wrote no file" in str(e.value)
    assert not out.exists() and not any(tmp_path.glob("*.inb*"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class _DaskProcesses:
    """`dask scheduler` and `dask worker` subprocesses on 127.0.0.1, no dashboard."""

    def __init__(self, scratch: Path, port: int, workers: int = 1, nanny: bool = True, env=None):
        self.address = f"tcp://127.0.0.1:{port}"
        quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True, env=env)
        env = dict(env or os.environ, DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION="1.0")
        quiet["env"] = env
        self.scheduler = subprocess.Popen(
            DASK + ["scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], **quiet
        )
        flags = ["--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard", "--local-directory", str(scratch)]
        if nanny:
            self.workers = [
                subprocess.Popen(DASK + ["worker", self.address, "--nworkers", str(workers)] + flags, **quiet)
            ]
        else:
            self.workers = [
                subprocess.Popen(DASK + ["worker", self.address, "--no-nanny"] + flags, **quiet) for _ in range(workers)
            ]
        self.client = distributed.Client(self.address, timeout=30)
        self.client.wait_for_workers(workers, timeout=60)

    def kill(self):
        self.client.close()
        for p in [self.scheduler, *self.workers]:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_a_worker_without_a_nanny_killed_mid_chunk_changes_nothing(scene_file, scratch, tmp_path):
    expected = tmp_path / "expected.mp4"
    scene = load_scene(scene_file)
    render_chunked(scene, str(expected), chunk_frames=30, scale=0.5, progress=False)
    procs = _DaskProcesses(scratch, _free_port(), workers=2, nanny=False)
    try:
        out = tmp_path / "out" / "film.mp4"
        cli = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "inbetweener.cli",
                "render",
                str(scene_file),
                "-o",
                str(out),
                "--scheduler",
                procs.address,
                "--chunk-frames",
                "30",
                "--scale",
                "0.5",
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        _kill_when_busy(procs.client)
        stdout, stderr = cli.communicate(timeout=90)
        assert cli.returncode == 0, stderr
        assert sha(out) == sha(expected) and leftovers(tmp_path) == []
    finally:
        procs.kill()


def test_after_the_scheduler_dies_resume_renders_only_the_missing_chunks(scene_file, scratch, tmp_path):
    scene = load_scene(scene_file)
    expected = tmp_path / "expected.mp4"
    render_chunked(scene, str(expected), chunk_frames=CHUNK, scale=0.5, progress=False)
    port = _free_port()
    out = tmp_path / "out" / "film.mp4"
    cmd = [
        sys.executable,
        "-m",
        "inbetweener.cli",
        "render",
        str(scene_file),
        "-o",
        str(out),
        "--scheduler",
        f"tcp://127.0.0.1:{port}",
        "--chunk-frames",
        str(CHUNK),
        "--scale",
        "0.5",
    ]
    procs = _DaskProcesses(scratch, port, workers=1)
    procs.client.close()  # a client of a killed scheduler would try to reconnect
    try:
        cli = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        parts = parts_folder(out)
        end = time.monotonic() + 60
        while not list(parts.glob("chunk_*.mp4")) and time.monotonic() < end:
            time.sleep(0.02)
        os.killpg(procs.scheduler.pid, signal.SIGKILL)
        _, stderr = cli.communicate(timeout=60)
    finally:
        procs.kill()
    assert cli.returncode == 2 and "--resume" in stderr, stderr
    assert not out.exists()
    kept = {p.name: p.stat().st_mtime_ns for p in parts.glob("chunk_*.mp4")}
    assert 1 <= len(kept) < 4
    procs = _DaskProcesses(scratch, port, workers=1)
    try:
        done = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=90)
    finally:
        procs.kill()
    assert done.returncode == 0, done.stderr
    starts = [int(name[len("chunk_") : -len(".mp4")]) for name in kept]
    missing = 60 - sum(min(a + CHUNK, 60) - a for a in starts)
    assert f"] {missing}/{missing} frames" in done.stderr  # only the missing chunks were drawn
    assert sha(out) == sha(expected) and leftovers(tmp_path) == []


def test_a_worker_of_another_version_is_refused(scratch, tmp_path):
    preload = tmp_path / "other_version.py"
    preload.write_text("import inbetweener\ninbetweener.__version__ = '0.0.0-other'\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(tmp_path), os.environ.get("PYTHONPATH")])))
    # a preload runs in the worker before it takes work: this worker has another inbetweener
    env["DASK_DISTRIBUTED__WORKER__PRELOAD"] = '["other_version"]'
    procs = _DaskProcesses(scratch, _free_port(), workers=1, env=env)
    try:
        from inbetweener.outputs.cluster import Cluster

        with pytest.raises(InputError, match=r"has inbetweener 0\.0\.0-other \(here 0\.1\.0\)"):
            Cluster(procs.address)
    finally:
        procs.kill()


def test_a_sprite_missing_on_a_worker_is_a_located_error(cluster2, tmp_path):
    from PIL import Image

    Image.new("RGBA", (8, 8), (200, 30, 30, 255)).save(tmp_path / "sprite.png")
    doc = {
        "inbetweener": 1,
        "canvas": {"width": 64, "height": 64, "fps": 30, "duration": 1},
        "objects": [
            {
                "id": "leaf",
                "shape": {"kind": "image", "src": "sprite.png", "width": 8},
                "tracks": {"opacity": {"keys": [{"t": 0, "v": 1}, {"t": 1, "v": 0.5}]}},
            }
        ],
    }
    import json

    (tmp_path / "s.json").write_text(json.dumps(doc))
    scene = load_scene(tmp_path / "s.json")

    def runner(scene, tasks, bar):  # the sprite is gone from where the workers look for it
        (tmp_path / "sprite.png").rename(tmp_path / "elsewhere.png")
        yield from cluster2.run(scene, tasks, bar)

    with pytest.raises(
        InputError, match=r"objects\[0\]\.shape\.src: frames \d+:\d+ on .*: missing asset .*sprite\.png"
    ):
        render_chunked(scene, str(tmp_path / "film.mp4"), chunk_frames=CHUNK, runner=runner, progress=False)
    assert not (tmp_path / "film.mp4").exists()
    # a scene built in code travels compiled: the worker finds the sprite missing when it draws
    (tmp_path / "elsewhere.png").rename(tmp_path / "sprite.png")
    with pytest.raises(InputError, match=r"frames \d+:\d+: missing asset .*sprite\.png.*object 'leaf': shape\.src"):
        render_chunked(
            dataclasses.replace(scene, model=None),
            str(tmp_path / "film.mp4"),
            chunk_frames=CHUNK,
            runner=runner,
            progress=False,
        )


def test_bad_scheduler_addresses_are_one_line_errors(scene_file, tmp_path, capsys):
    for address, expected in [("local:0", "expected local:N with N ≥ 1"), ("local:x", "expected local:N")]:
        assert main(["render", str(scene_file), "-o", str(tmp_path / "f.mp4"), "--scheduler", address]) == 2
        err = capsys.readouterr().err
        assert expected in err and "--scheduler" in err and len(err.strip().splitlines()) == 1


# --------------------------------------------------------------------------- determinism under load


def test_one_segment_encoded_twenty_times_under_a_cpu_burner_gives_one_hash(scene):
    plan = make_plan(scene, "mp4", 0, 60, CHUNK, scale=SCALE, motion_blur=1, profile="crf")
    frames = list(draw(scene, plan, list(range(CHUNK))))
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(os.cpu_count() or 2)]
    try:
        hashes, single = set(), set()
        for k in range(20):
            buf = io.BytesIO()
            encode_video(buf, iter(frames), scene.fps, "libx264", keyint=CHUNK, container_format="mp4")
            hashes.add(hashlib.sha256(buf.getvalue()).hexdigest())
            if k < 5:  # the single-pass encoder of `render` (threads chosen by x264), under the same load
                buf = io.BytesIO()
                encode_video(buf, iter(frames), scene.fps, "libx264", container_format="mp4")
                single.add(hashlib.sha256(buf.getvalue()).hexdigest())
    finally:
        for b in burners:
            b.kill()
            b.wait()
    assert len(hashes) == 1 and len(single) == 1


# --------------------------------------------------------------------------- the commands


def test_the_render_command_on_a_local_cluster_equals_the_local_chunked_render(scene_file, scratch, tmp_path, capsys):
    common = [str(scene_file), "--chunk-frames", str(CHUNK), "--scale", str(SCALE)]
    assert main(["render", *common, "-o", str(tmp_path / "here.mp4")]) == 0
    assert main(["render", *common, "-o", str(tmp_path / "cluster.mp4"), "--scheduler", "local:2"]) == 0
    err = capsys.readouterr().err
    assert "60/60 frames" in err
    assert sha(tmp_path / "here.mp4") == sha(tmp_path / "cluster.mp4")
    # without --chunk-frames a cluster cuts 240-frame chunks: this film is one
    assert (
        main(
            [
                "render",
                str(scene_file),
                "--scale",
                str(SCALE),
                "-o",
                str(tmp_path / "one.mp4"),
                "--scheduler",
                "local:1",
            ]
        )
        == 0
    )
    assert [k for k, (_, key, _) in enumerate(decoded(tmp_path / "one.mp4")) if key][:1] == [0]


def test_a_dataset_of_seeds_renders_with_render_many_on_a_cluster(scratch, tmp_path, capsys):
    assert (
        main(
            [
                "demo",
                "leaves",
                "--seed",
                "1..3",
                "--count",
                "5",
                "--duration",
                "0.5",
                "--save-scene",
                str(tmp_path / "s"),
            ]
        )
        == 0
    )
    scenes = sorted(str(p) for p in (tmp_path / "s").glob("*.json"))
    assert [Path(p).name for p in scenes] == ["leaves-1.json", "leaves-2.json", "leaves-3.json"]
    assert (
        main(
            [
                "render-many",
                *scenes,
                "-o",
                str(tmp_path / "out"),
                "--scale",
                str(SCALE),
                "--scheduler",
                "local:2",
                "--transfer",
                "bytes",
            ]
        )
        == 0
    )
    assert main(["render-many", *scenes, "-o", str(tmp_path / "here"), "--scale", str(SCALE)]) == 0
    for p in scenes:
        assert sha(tmp_path / "out" / f"{Path(p).stem}.mp4") == sha(tmp_path / "here" / f"{Path(p).stem}.mp4")
    assert "3/3 scenes" in capsys.readouterr().err
    assert main(["demo", "leaves", "--seed", "1..3", "-o", str(tmp_path / "x.mp4")]) == 2
    assert "--seed: a range of seeds writes scene files" in capsys.readouterr().err


def test_an_unreachable_scheduler_is_a_one_line_error(scene_file, tmp_path, capsys):
    address = f"tcp://127.0.0.1:{_free_port()}"
    assert main(["render", str(scene_file), "-o", str(tmp_path / "f.mp4"), "--scheduler", address]) == 2
    err = capsys.readouterr().err
    assert f"cannot reach the scheduler at {address!r}" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "f.mp4").exists()


def test_a_worker_with_other_versions_is_refused_by_name(cluster2, monkeypatch):
    import inbetweener

    installed = inbetweener.__version__
    cluster2._check_versions()  # the same installation everywhere: nothing to say
    monkeypatch.setattr(inbetweener, "__version__", "0.0.0-here")  # the client's only: the workers keep theirs
    with pytest.raises(
        InputError,
        match=rf"the worker tcp://127\.0\.0\.1:\d+ has inbetweener {re.escape(installed)} "
        r"\(here 0\.0\.0-here\): install the same versions on every worker",
    ):
        cluster2._check_versions()

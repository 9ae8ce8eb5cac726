"""Outputs where users put them: odd paths, full disks, size limits, killed renders, resumes."""

from __future__ import annotations

import errno
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from conftest import WORKERS_AT_ONCE
from inbetweener.cli import main

ROOT = Path(__file__).resolve().parents[2]
BALL = str(ROOT / "examples" / "ball.json")
SHAPES = str(ROOT / "examples" / "shapes.json")


def _one_line(capsys, code, expected):
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and expected in err, err


def test_outputs_that_are_not_regular_files_are_refused(tmp_path, capsys):
    (tmp_path / "dir").mkdir()
    _one_line(
        capsys, main(["bake", BALL, "-o", str(tmp_path / "dir")]), "is a folder; outputs are written as regular files"
    )
    os.mkfifo(tmp_path / "fifo.json")
    _one_line(capsys, main(["bake", BALL, "-o", str(tmp_path / "fifo.json")]), "is not a regular file")
    target = tmp_path / "real.json"
    target.write_text("keep")
    (tmp_path / "link.json").symlink_to(target)
    _one_line(capsys, main(["bake", BALL, "-o", str(tmp_path / "link.json")]), "is a symlink")
    assert target.read_text() == "keep" and (tmp_path / "link.json").is_symlink()
    for name in ("link", "plain"):  # no extension: a folder of frames, which a file or symlink there is not
        (tmp_path / "link").symlink_to(tmp_path / "nowhere") if name == "link" else (tmp_path / name).write_text("keep")
        _one_line(capsys, main(["render", SHAPES, "-o", str(tmp_path / name)]), "is there and is not a folder")
    assert (tmp_path / "plain").read_text() == "keep" and (tmp_path / "link").is_symlink()
    (tmp_path / "file.txt").write_text("x")
    _one_line(
        capsys,
        main(["bake", BALL, "-o", str(tmp_path / "file.txt" / "sub" / "out.json")]),
        f"cannot write {str(tmp_path / 'file.txt' / 'sub' / 'out.json')!r}: {str(tmp_path / 'file.txt')!r} "
        "is there and is not a folder",
    )
    frog, prince = (str(ROOT / "examples" / "assets" / f"{n}.png") for n in ("frog", "prince"))
    _one_line(
        capsys,
        main(["morph", frog, prince, "--fit", "-o", str(tmp_path / "plain")]),
        f"{str(tmp_path / 'plain')!r} is there and is not a folder",
    )


def test_a_full_disk_and_an_unencodable_id_are_one_line_errors(tmp_path, capsys, monkeypatch):
    import inbetweener.fileio as fileio

    real_replace = os.replace

    def full(src, dst):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(fileio.os, "replace", full)
    _one_line(capsys, main(["bake", BALL, "-o", str(tmp_path / "b.json")]), "cannot write")
    monkeypatch.setattr(fileio.os, "replace", real_replace)
    assert not any(tmp_path.iterdir())  # no temp file left
    scene = tmp_path / "s.json"
    scene.write_text(
        '{"inbetweener": 1, "objects": [{"id": "a\\ud800", "tracks": {"x": {"keys": [{"t": 0, "v": 1}]}}}]}'
    )
    _one_line(capsys, main(["bake", str(scene), "-o", str(tmp_path / "b.csv")]), "cannot encode")
    assert not (tmp_path / "b.csv").exists()


@pytest.mark.slow
def test_a_file_size_limit_stops_a_video_with_one_line(tmp_path):
    code = (
        "import resource, signal, sys; signal.signal(signal.SIGXFSZ, signal.SIG_IGN); "
        "resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000)); "
        "from inbetweener.cli import main; sys.exit(main(sys.argv[1:]))"
    )
    out = tmp_path / "film.mp4"
    r = subprocess.run(
        [sys.executable, "-c", code, "render", SHAPES, "-o", str(out), "--workers", "1"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    errors = [line for line in r.stderr.splitlines() if line.startswith("inbetweener: error:")]
    assert r.returncode == 2 and len(errors) == 1 and "cannot write" in errors[0] and "File too large" in errors[0], (
        r.stderr
    )
    assert not out.exists() and not list(tmp_path.glob(".film.mp4.*"))


@pytest.mark.slow
def test_a_killed_render_leaves_nothing_the_next_run_keeps(tmp_path):
    """SIGTERM unwinds (temp file and shared memory removed); what a SIGKILL leaves, the next run removes;
    and the workers are fed over pipes, so no named semaphore is left in /dev/shm (multiprocessing.Pool's were)."""
    semaphores = lambda: {p.name for p in Path("/dev/shm").glob("sem.*")}  # noqa: E731
    before = semaphores()
    out = tmp_path / "film.mp4"
    cmd = [
        sys.executable,
        "-c",
        WORKERS_AT_ONCE + "import sys; from inbetweener.cli import main; sys.exit(main())",
        "demo",
        "leaves",
        "-o",
        str(out),
        "--count",
        "30",
        "--workers",
        "2",
        "--duration",
        "20",
        "--scale",
        "0.5",
    ]
    for sig in (signal.SIGTERM, signal.SIGKILL):
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 60
        while not list(tmp_path.glob(".film.mp4.*")) and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)
        os.killpg(p.pid, sig)
        p.wait(timeout=60)
        time.sleep(0.3)
        left = list(tmp_path.glob(".film.mp4.*"))
        shm = list(Path("/dev/shm").glob(f"inbetweener-{p.pid}-*"))
        if sig == signal.SIGTERM:
            assert not left and not shm and not out.exists()
    assert left  # SIGKILL cannot be caught: the next run cleans up
    assert semaphores() - before == set()
    import tempfile

    from inbetweener.outputs.pool import reclaim_leftovers

    assert list(Path(tempfile.gettempdir()).glob(f"inbetweener-mp-{p.pid}-*"))  # the fork server's folder, left too
    reclaim_leftovers()
    assert not list(Path("/dev/shm").glob(f"inbetweener-{p.pid}-*"))
    assert not list(Path(tempfile.gettempdir()).glob(f"inbetweener-mp-{p.pid}-*"))
    assert main(["render", SHAPES, "-o", str(out), "--frames", "0:4", "--scale", "0.25"]) == 0
    assert out.exists() and not list(tmp_path.glob(".film.mp4.*"))


def test_resume_redraws_broken_frames_and_refuses_other_settings(tmp_path, capsys):
    seq = tmp_path / "seq"
    assert main(["render", SHAPES, "-o", str(seq), "--frames", "0:4", "--scale", "0.25"]) == 0
    good = (seq / "frame_0002.png").read_bytes()
    (seq / "frame_0002.png").write_bytes(
        good[: len(good) // 2]
    )  # truncated, as a kill mid-write could not leave it, but a copy might
    Image.new("RGB", (7, 7)).save(seq / "frame_0003.png")  # another size
    assert main(["render", SHAPES, "-o", str(seq), "--frames", "0:4", "--scale", "0.25", "--resume"]) == 0
    assert "wrote 2 frame(s)" in capsys.readouterr().out
    assert (seq / "frame_0002.png").read_bytes() == good
    assert Image.open(seq / "frame_0003.png").size == Image.open(seq / "frame_0000.png").size
    _one_line(
        capsys,
        main(["render", SHAPES, "-o", str(seq), "--frames", "0:6", "--scale", "0.5", "--resume"]),
        "--resume: the frames in",
    )


def test_bake_writes_to_standard_output_with_a_dash(capsys):
    assert main(["bake", BALL, "-o", "-", "--format", "csv", "--times", "0,1"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0].startswith("time,ball.x") and len(out.splitlines()) == 3


@pytest.mark.slow
def test_a_dash_is_one_png_frame_from_render_and_refused_where_there_is_no_standard_output_form(tmp_path, capsys):
    """``render -o -`` pipes one PNG frame (the file's bytes; its line on stderr), refused on a terminal;
    other commands refuse '-' rather than write a file or a folder named '-'."""
    cmd = [
        sys.executable,
        "-c",
        "import sys; from inbetweener.cli import main; sys.exit(main())",
        "render",
        SHAPES,
        "--frame",
        "5",
    ]
    piped = subprocess.run([*cmd, "-o", "-"], capture_output=True, timeout=120, cwd=tmp_path)
    assert main(["render", SHAPES, "--frame", "5", "-o", str(tmp_path / "f.png")]) == 0
    assert piped.returncode == 0 and piped.stdout == (tmp_path / "f.png").read_bytes()
    assert piped.stderr.decode().splitlines() == ["wrote frame 5 (t = 0.166667 s) to standard output"]
    capsys.readouterr()
    for argv in (["simplify", BALL], ["render-many", BALL], ["plot", BALL], ["export", BALL], ["demo", "leaves"]):
        _one_line(capsys, main([*argv, "-o", "-"]), f"'-' (standard output) is not an output of {argv[0]}: name a file")
    _one_line(capsys, main(["render", SHAPES, "-o", "-", "--frames", "0:5"]), "holds one frame, not 5")
    assert not Path("-").exists() and not (tmp_path / "-").exists()
    leader, follower = os.openpty()
    try:
        tty = subprocess.run([*cmd, "-o", "-"], stdout=follower, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(follower)
        os.close(leader)
    assert tty.returncode == 2 and "standard output is a terminal" in tty.stderr, tty


def test_a_workers_error_reaches_the_caller_and_a_dead_worker_is_reported_not_waited_for():
    import pytest

    from inbetweener.errors import InputError
    from inbetweener.outputs.pool import _Workers
    from inbetweener.scene import load_scene

    scene = load_scene(SHAPES)
    with _Workers(2, pickle.dumps((scene, 0.25, 1, False))) as pool:
        w = pool.send((((0.0,), 0, 1), "inbetweener-no-such-block"))  # a task: (window, a, b)
        with pytest.raises(FileNotFoundError):  # raised in the worker, raised again here
            pool.result(w)
        # a long task (500 frames, a second or so), so that the kill lands while it draws: six frames
        # were sometimes drawn, and their error answered, before the kill on a loaded machine
        w = pool.send((((0.0,) * 500, 0, 500), "inbetweener-no-such-block"))
        os.kill(pool.procs[w].pid, signal.SIGKILL)
        start = time.monotonic()
        with pytest.raises(InputError, match=r"a render worker stopped \(exit code -9\)"):
            pool.result(w)
        assert time.monotonic() - start < 5


def test_a_worker_whose_parent_stops_listening_ends_quietly():
    """The parent stops listening (a worker died, the render stops): a worker with an answer to send
    ends with exit code 0, not with a traceback on the user's terminal."""
    from inbetweener.outputs.pool import _Workers
    from inbetweener.scene import load_scene

    pool = _Workers(1, pickle.dumps((load_scene(SHAPES), 0.25, 1, False)))
    pool.conns[0].send((((0.0,) * 60, 0, 60), "inbetweener-no-such-block"))  # answered with an error, to nobody
    pool.conns[0].close()
    pool.procs[0].join(60)
    assert pool.procs[0].exitcode == 0


@pytest.mark.slow
def test_a_render_whose_worker_is_killed_stops_with_one_line_and_no_file(tmp_path):
    def children(pid: int) -> list[int]:
        out = []
        for stat in Path("/proc").glob("[0-9]*/stat"):
            try:
                fields = stat.read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(stat.parent.name))
        return out

    out = tmp_path / "film.mp4"
    p = subprocess.Popen(
        [
            sys.executable,
            "-c",
            WORKERS_AT_ONCE + "import sys; from inbetweener.cli import main; sys.exit(main())",
            "demo",
            "leaves",
            "-o",
            str(out),
            "--workers",
            "2",
            "--duration",
            "30",
            "--scale",
            "0.5",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    workers, deadline = [], time.time() + 60
    while len(workers) < 2 and time.time() < deadline:  # the fork server's children, once both are drawing
        workers = [w for server in children(p.pid) for w in children(server)]
        time.sleep(0.1)
    time.sleep(0.5)
    os.kill(workers[0], signal.SIGKILL)
    _, err = p.communicate(timeout=60)
    lines = [line for line in err.replace("\r", "\n").splitlines() if line.strip() and not line.startswith("[")]
    assert p.returncode == 2 and lines == [lines[0]] and "a render worker stopped (exit code -9)" in lines[0], err
    assert not out.exists() and not list(tmp_path.glob(".film.mp4.*"))


@pytest.mark.slow
def test_workers_start_only_when_the_drawing_is_what_the_output_waits_for(monkeypatch):
    """An output slower than one drawing thread (an encoder, here a sleep) gets its frames from this
    process alone; a fast one gets worker processes, and the same frames."""
    from inbetweener.outputs import pool
    from inbetweener.scene import load_scene

    scene = load_scene(SHAPES)
    times = [i / scene.fps for i in range(60)]
    started = []
    real = pool._Starting.__init__
    monkeypatch.setattr(pool._Starting, "__init__", lambda self, *a: (started.append(1), real(self, *a))[1])
    alone = []
    for f in pool._frames(scene, times, 1, 0.25):
        alone.append(f)
    assert not started
    slow = []
    for f in pool._frames(scene, times, 2, 0.25):
        time.sleep(0.03)  # a consumer much slower than drawing a frame of 135 x 240
        slow.append(f)
    assert not started
    handed = []
    real_shm = pool._through_shared_memory
    monkeypatch.setattr(
        pool,
        "_through_shared_memory",
        lambda p, batches, *a: (handed.append(len(batches)), real_shm(p, batches, *a))[1],
    )
    monkeypatch.setattr(pool._Starting, "ready", lambda self: (self._thread.join(), True)[1])  # at once, not when up
    tiny = list(pool._frames(scene, times, 2, 0.25))  # 60 small frames: less drawing left than workers are worth
    assert not started
    monkeypatch.setattr(pool._Balance, "WORTH", 0.0)  # as if the film were long
    fast = list(pool._frames(scene, times, 2, 0.25))
    assert started == [1] and handed == [
        5
    ]  # decided after batches 1-4 (batch 0 not counted): the workers draw the other 5
    assert all(
        np.array_equal(a, b) and np.array_equal(a, c) and np.array_equal(a, d)
        for a, b, c, d in zip(alone, slow, fast, tiny)
    )


def test_the_balance_counts_the_last_batches_after_the_first():
    from inbetweener.outputs.pool import _Balance

    b = _Balance()
    assert not b.drawing_is_slower(1.0, 0.0)  # the first batch fills caches: not counted
    assert [b.drawing_is_slower(0.1, w) for w in (0.0, 0.01, 0.05, 0.0)] == [
        False,
        False,
        False,
        False,
    ]  # 0.06 of 0.4 waited
    assert b.drawing_is_slower(0.1, 0.0) is False  # the last four: (0.01 + 0.05) / 0.4 waited, more than 0.1
    assert b.drawing_is_slower(0.1, 0.0) is False  # 0.05 of 0.4
    assert b.drawing_is_slower(0.1, 0.03) is True  # 0.03 of 0.4, less than a tenth: the drawing holds the consumer up
    assert b.worth_it(10) and not b.worth_it(
        9
    )  # 0.1 s a batch: ten batches left are the second of drawing workers need
    assert not _Balance().worth_it(100)  # nothing drawn yet: no pace to judge by
    video = _Balance(settle=10)  # an encoder's look-ahead: its first batches are taken fast, not counted
    assert not any(video.drawing_is_slower(0.1, 0.0) for _ in range(13))
    assert video.drawing_is_slower(0.1, 0.0)


@settings(max_examples=200, deadline=None)
@given(first=st.integers(0, 150), n=st.integers(1, 100))
def test_a_part_of_a_film_is_cut_into_batches_and_windows_as_the_whole_film_is(first, n):
    """A part of a film (frames first .. first + n: a chunk, --frames A:B) draws each frame in the
    batch of the whole film's render (clipped to the part), its tracks evaluated over the very times
    the whole film's render evaluates them at (its window, whole); without the film's times, over
    the window clipped to the part.  The tasks cover the part's frames once, in order."""
    import pytest

    from inbetweener.outputs.pool import _tasks

    film = [i / 30 for i in range(first + n + 40)]

    def cut(tasks, first, n):  # frame -> (window's first and last film frame + 1, batch's), and the window
        out = {}
        for window, a, b in tasks:
            w0 = film.index(window[0])
            assert window == tuple(film[w0 : w0 + len(window)]) and 0 <= a < b <= len(window)
            out.update({w0 + k: ((w0, w0 + len(window), w0 + a, w0 + b), window) for k in range(a, b)})
        assert list(out) == list(range(first, first + n))
        return out

    whole = cut(_tasks(film), 0, len(film))
    part = film[first : first + n]
    for frame, ((w0, w1, b0, b1), window) in cut(_tasks(part, first, film), first, n).items():
        (W0, W1, B0, B1), full = whole[frame]
        assert window == full and (b0, b1) == (max(B0, first), min(B1, first + n))
    for frame, ((w0, w1, b0, b1), window) in cut(_tasks(part, first), first, n).items():
        (W0, W1, B0, B1), _ = whole[frame]
        assert (w0, w1, b0, b1) == (max(W0, first), min(W1, first + n), max(B0, first), min(B1, first + n))
    with pytest.raises(ValueError):
        _tasks(part, first + 1, film)  # times that are not the film's frames first, first + 1, ...


def test_a_sequence_written_by_threads_holds_the_frames_in_order_and_a_full_disk_stops_it_with_one_line(
    tmp_path, capsys, monkeypatch
):
    """PNG sequences are compressed by a few threads: each file is still its frame, and an error in
    one of them (here a full disk at the sixth rename) is one line, with only whole files left."""
    import inbetweener.fileio as fileio
    from inbetweener.outputs.encode import png_bytes
    from inbetweener.render.raster import draw_frames
    from inbetweener.scene import load_scene

    out = tmp_path / "seq"
    assert main(["render", SHAPES, "-o", str(out), "--frames", "0:12", "--scale", "0.25", "--workers", "1"]) == 0
    scene = load_scene(SHAPES)
    for i, frame in enumerate(draw_frames(scene, scene.frame_times()[:12], 0.25)):
        assert (out / f"frame_{i:04d}.png").read_bytes() == png_bytes(frame), i
    real_replace, renames = os.replace, []

    def fills_up(src, dst):
        renames.append(dst)
        if len(renames) > 6:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_replace(src, dst)

    monkeypatch.setattr(fileio.os, "replace", fills_up)
    capsys.readouterr()
    _one_line(
        capsys,
        main(["render", SHAPES, "-o", str(tmp_path / "full"), "--frames", "0:30", "--scale", "0.25", "--workers", "1"]),
        "No space left on device",
    )
    left = sorted(p.name for p in (tmp_path / "full").iterdir())
    assert len(left) == 6 and left[0] == ".inbetweener-render.json" and all(n.startswith("frame_") for n in left[1:]), (
        left
    )

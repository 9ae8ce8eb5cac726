"""Rendering the falling-leaves film at 720p: frames per second for rendering alone and for rendering
plus H.264 encoding, with 1 and 2 worker processes, against the ceiling: PyAV/libx264 encoding the
same frames, already in memory, encoded the plain way (from_ndarray, encode, mux): from the RGB
frames, and (strict) from frames already converted to yuv420p, as our workers hand them over.  Target: rendering
plus encoding at least 60% of the ceiling.
"2 workers" is at most two: they start when the drawing is what the output waits for (outputs.pool),
which for libx264 on two cores it is not, so there the two video cases run the same way.
Run: `.venv/bin/python bench/render.py` (about two minutes on 2 cores).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
from inbetweener.demos.falling import falling_scene  # noqa: E402
from inbetweener.outputs.encode import to_yuv420p  # noqa: E402
from inbetweener.outputs.pool import _frames  # noqa: E402
from inbetweener.outputs.render import render  # noqa: E402
from inbetweener.scene import load_scene  # noqa: E402

SECONDS = 6.0


def plain_pyav(path, frames, fps, fmt):
    """The peer: PyAV encoding ndarrays with libx264 the plain way (from_ndarray, encode, mux)."""
    import av

    with av.open(path, "w") as container:
        stream = container.add_stream("libx264", rate=int(fps))
        stream.width = frames[0].shape[1]
        stream.height = frames[0].shape[0] if fmt == "rgb24" else frames[0].shape[0] * 2 // 3
        stream.pix_fmt = "yuv420p"
        for f in frames:
            for packet in stream.encode(av.VideoFrame.from_ndarray(f, format=fmt)):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)


def main(rounds: int = 4) -> None:
    doc = falling_scene("leaves", duration=SECONDS)
    scene = load_scene(doc)
    times = [float(t) for t in scene.frame_times()]
    n = len(times)
    print(
        f"falling leaves, {len(doc.objects)} cards, 1280x720, {n} frames ({os.cpu_count()} cores), "
        f"best of {rounds} rounds (a render alone: 3 takes a round), the cases taken in turn, every other "
        "round backwards"
    )
    frames = list(_frames(scene, times, 1, 1.0))
    rgb = [f[..., :3].copy() for f in frames]
    planes = [to_yuv420p(f) for f in frames]
    with tempfile.TemporaryDirectory() as tmp:
        cases = {
            "PyAV/libx264 alone, from RGB frames": lambda: plain_pyav(
                os.path.join(tmp, "a.mp4"), rgb, scene.fps, "rgb24"
            ),
            "PyAV/libx264 alone, from yuv420p (strict)": lambda: plain_pyav(
                os.path.join(tmp, "b.mp4"), planes, scene.fps, "yuv420p"
            ),
            # both render cases let each frame go, as an encoder does (a list of 180 RGBA frames would
            # time the page faults of 660 MB, in one case and not the other)
            "render, 1 worker": lambda: [None for _ in _frames(scene, times, 1, 1.0)],
            "render, 2 workers": lambda: [None for _ in _frames(scene, times, 2, 1.0)],
            "render + encode, 1 worker": lambda: render(scene, os.path.join(tmp, "w1.mp4"), workers=1, progress=False),
            "render + encode, 2 workers": lambda: render(scene, os.path.join(tmp, "w2.mp4"), workers=2, progress=False),
            # as a user runs it: a fresh process, the scene generated, the default worker count
            "demo leaves + encode, the CLI": lambda: subprocess.run(
                [
                    str(Path(sys.executable).parent / "inbetweener"),
                    "demo",
                    "leaves",
                    "-o",
                    os.path.join(tmp, "cli.mp4"),
                    "--duration",
                    str(SECONDS),
                ],
                check=True,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            ),
        }
        took: dict = {name: [] for name in cases}
        names = list(cases)
        for r in range(rounds):
            for name in (
                names if r % 2 == 0 else names[::-1]
            ):  # every other round backwards: no case always follows another
                # a render alone takes ~0.7 s, where a burst of the machine's other load weighs most: three takes
                # a round
                for _ in range(3 if name.startswith("render, ") else 1):
                    t0 = time.perf_counter()
                    cases[name]()
                    took[name].append(time.perf_counter() - t0)
    fps = {name: n / min(t) for name, t in took.items()}
    ceiling_rgb, ceiling = fps["PyAV/libx264 alone, from RGB frames"], fps["PyAV/libx264 alone, from yuv420p (strict)"]
    peer = "PyAV/libx264 alone, from RGB frames"
    for name, f in fps.items():
        extra = (
            f"   {f / ceiling_rgb:5.0%} of encoding from RGB, {f / ceiling:5.0%} of the strict ceiling"
            if "+" in name
            else ""
        )
        if "the CLI" in name:  # the same round's peer, run seconds apart: less of the machine's drift
            shares = sorted(p / c for p, c in zip(took[peer], took[name]))
            extra += f"   (round by round: median {shares[len(shares) // 2]:.0%}, {shares[0]:.0%}-{shares[-1]:.0%})"
        if "2 workers" in name:
            one_name = name.replace("2 workers", "1 worker")
            one = fps[one_name]
            spread = max(took[one_name]) / min(took[one_name]) - 1  # how far one case's rounds differ: the noise
            verdict = (
                ""
                if f >= one
                else " (SLOWER)"
                if f < one / (1 + spread)
                else f" (within the rounds' spread, {spread:.0%})"
            )
            extra += f"   2 workers / 1 worker {f / one:.2f}{verdict}"
        print(f"  {name:42s} {f:6.1f} frames/s{extra}")


if __name__ == "__main__":
    main()

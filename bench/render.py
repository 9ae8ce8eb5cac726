"""Rendering the falling-leaves film at 720p: frames per second for rendering alone and for rendering
plus H.264 encoding, with 1 and 2 worker processes, against the ceiling: PyAV/libx264 encoding the
same frames, already in memory and already converted to yuv420p (the workers convert their frames,
so the encoder does nothing else), alone; encoding from RGB, conversion included, is printed too.  Target: rendering plus encoding at least 60% of the ceiling.
Run: `.venv/bin/python bench/render.py` (about a minute on 2 cores).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
from inbetweener.render.video import _frames, render, to_yuv420p, write_video  # noqa: E402
from inbetweener.scene import load_scene  # noqa: E402
from inbetweener.scene.falling import falling_scene  # noqa: E402

SECONDS = 6.0


def main() -> None:
    doc = falling_scene("leaves", duration=SECONDS)
    scene = load_scene(doc)
    times = [float(t) for t in scene.frame_times()]
    n = len(times)
    print(f"falling leaves, {len(doc['objects'])} cards, 1280x720, {n} frames ({os.cpu_count()} cores)")
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        frames = list(_frames(doc, times, 1, 1.0))
        results["render, 1 worker"] = n / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        for _ in _frames(doc, times, 2, 1.0):
            pass
        results["render, 2 workers"] = n / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        write_video(os.path.join(tmp, "ceiling.mp4"), frames, scene.fps)
        ceiling_rgb = n / (time.perf_counter() - t0)
        planes = [to_yuv420p(f) for f in frames]
        t0 = time.perf_counter()
        write_video(os.path.join(tmp, "ceiling-yuv.mp4"), planes, scene.fps)
        ceiling = n / (time.perf_counter() - t0)
        for w in (1, 2):
            t0 = time.perf_counter()
            render(scene, doc, os.path.join(tmp, f"w{w}.mp4"), workers=w, progress=False)
            results[f"render + encode, {w} worker{'s' if w > 1 else ''}"] = n / (time.perf_counter() - t0)
    print(f"  {'encode only, from RGB frames':42s} {ceiling_rgb:6.1f} frames/s")
    print(f"  {'encode only, from yuv420p (strict ceiling)':42s} {ceiling:6.1f} frames/s")
    for name, fps in results.items():
        extra = f"   {fps / ceiling_rgb:5.0%} of encoding from RGB, {fps / ceiling:5.0%} of the strict ceiling" if "encode" in name else ""
        print(f"  {name:42s} {fps:6.1f} frames/s{extra}")


if __name__ == "__main__":
    main()

"""Rendering on a Dask cluster against the single-machine renderer: the falling leaves at 1080p, 20 s
(600 frames), H.264.  The peer: `render` with 2 worker processes on this machine.  The cluster: a
local Dask cluster of 2 worker processes (started once, outside the timing, as a standing cluster
would be), chunks of 100 frames (600 = 6 x 100: both workers busy to the end) and of the default
240.  Targets: the cluster at >= 0.8x the peer's frames/s, the join <= 2% of the total.  Also
measured for docs/distributed.md: the scheduler's overhead per task (no-op tasks) and the cost of
one chunk.  Run: `.venv/bin/python bench/distributed.py` (about four minutes on 2 cores).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

# this file's folder comes off the path: here `import distributed` must find Dask's, not this file
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != HERE]
sys.path.insert(0, os.path.join(HERE, "..", "src"))
from inbetweener.demos.falling import falling_scene  # noqa: E402
from inbetweener.outputs import segments  # noqa: E402
from inbetweener.outputs.chunked import render_chunked  # noqa: E402
from inbetweener.outputs.cluster import Cluster  # noqa: E402
from inbetweener.outputs.render import render  # noqa: E402
from inbetweener.scene import load_scene  # noqa: E402

SECONDS, SCALE = 20.0, 1.5  # 1280x720 x 1.5 = 1920x1080


class _Timed:
    """Times each call of ``segments.join_segments`` (the join is part of the cluster render)."""

    def __init__(self):
        self.seconds, self.inner = 0.0, segments.join_segments

    def __call__(self, *args, **kwargs):
        t = time.perf_counter()
        try:
            return self.inner(*args, **kwargs)
        finally:
            self.seconds = time.perf_counter() - t


def main(rounds: int = 3) -> None:
    scene = load_scene(falling_scene("leaves", duration=SECONDS))
    n = scene.frame_count()
    print(
        f"falling leaves, 1920x1080, {n} frames, H.264 ({os.cpu_count()} cores), best of {rounds} rounds, cases in turn"
    )
    t = time.perf_counter()
    cluster = Cluster("local:2")
    print(f"  local cluster of 2 workers started in {time.perf_counter() - t:.1f} s (not in the timings)")
    timed = _Timed()
    segments.join_segments = timed  # render_chunked looks it up when it joins
    best: dict = {}
    joins: dict = {}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            cases = {
                "render, 2 workers (the peer)": lambda: render(
                    scene, os.path.join(tmp, "a.mp4"), workers=2, scale=SCALE, progress=False
                ),
                "cluster, 2 workers, chunks of 100": lambda: render_chunked(
                    scene, os.path.join(tmp, "b.mp4"), 100, scale=SCALE, runner=cluster.run, progress=False
                ),
                "cluster, 2 workers, chunks of 240": lambda: render_chunked(
                    scene, os.path.join(tmp, "c.mp4"), 240, scale=SCALE, runner=cluster.run, progress=False
                ),
            }
            for _ in range(rounds):
                for name, case in cases.items():
                    t = time.perf_counter()
                    case()
                    dt = time.perf_counter() - t
                    if dt < best.get(name, float("inf")):
                        best[name], joins[name] = dt, timed.seconds
            overhead = _task_overhead(cluster)
    finally:
        segments.join_segments = timed.inner
        cluster.close()
    peer = n / best["render, 2 workers (the peer)"]
    for name, dt in best.items():
        line = f"  {name:<36s} {n / dt:6.1f} frames/s  {dt:6.2f} s"
        if name.startswith("cluster"):
            line += (
                f"  ratio {n / dt / peer:.2f}x the peer (target >= 0.8)  join {joins[name] * 1e3:.0f} ms = "
                f"{joins[name] / dt:.2%} of the total (target <= 2%)"
            )
        print(line)
    chunk = best["cluster, 2 workers, chunks of 100"] * 2 / 6
    print(f"  one chunk of 100 frames: {chunk:.2f} s of a worker; scheduler overhead {overhead * 1e3:.2f} ms per task")


def _task_overhead(cluster, tasks: int = 400) -> float:
    """Seconds per no-op task, submitted and gathered as a render's chunks are."""
    import distributed

    client = cluster.client
    best = float("inf")
    for _ in range(3):
        t = time.perf_counter()
        futures = [client.submit(int, k, key=f"noop-{k}-{time.time_ns()}", pure=False) for k in range(tasks)]
        for f in distributed.as_completed(futures):
            f.result()
        best = min(best, (time.perf_counter() - t) / tasks)
    return best


if __name__ == "__main__":
    main()

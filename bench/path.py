"""Unit-speed path evaluation against plain parametric evaluation and the `splines` package.

The same curve for all: a 200-segment 3-D centripetal Catmull-Rom.  Ours: build the arc-length
table, then 1,000,000 samples at equal distances (t -> s -> u -> p).  The floor: 1,000,000
plain parametric evaluations p(u).  The peer: `splines.UnitSpeedAdapter`, measured on 2,000
samples (it is slow) and scaled.  Prints times, ratios and the arc-length error, measured
against adaptive quadrature.  Run: `.venv/bin/python bench/path.py`.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
import splines

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
sys.path.insert(0, os.path.dirname(__file__))
from inbetweener.path import Curve  # noqa: E402
from timing import best_times  # noqa: E402

N, N_PEER = 1_000_000, 2_000


def main() -> None:
    rng = np.random.default_rng(0)
    points = np.cumsum(rng.normal(size=(201, 3)), axis=0)

    def table(
        tol: float,
    ) -> float:  # a fresh path: quadrature, then the inverse table u(s), best of 9 (tens of ms each)
        best = float("inf")
        for _ in range(9):
            t0 = time.perf_counter()
            Curve.catmull_rom(points, alpha=0.5).with_tolerance(tol).arclength.prepare()
            best = min(best, time.perf_counter() - t0)
        return best

    build, build_scene = table(1e-11), table(1e-9)
    path = Curve.catmull_rom(points, alpha=0.5)
    path.arclength.prepare()
    length = path.length
    s = np.linspace(0, length, N)
    u = np.linspace(*path.domain, N)
    ours, plain = best_times(lambda: path.point(path.parameter_at(s)), lambda: path.point(u), 3)
    check = np.linspace(0, length, 20_000)
    err = np.abs(path.arc_length(path.parameter_at(check)) - check).max() / length

    peer_curve = splines.CatmullRom(points, alpha=0.5)
    t0 = time.perf_counter()
    adapter = splines.UnitSpeedAdapter(peer_curve)
    peer_s = np.linspace(0, adapter.grid[-1] * (1 - 1e-9), N_PEER)  # its bisection fails exactly at the end
    adapter.evaluate(peer_s)
    peer = (time.perf_counter() - t0) / N_PEER * N
    peer_len_rel = abs(adapter.grid[-1] - length) / length

    print(f"curve: 200-segment 3-D centripetal Catmull-Rom, length {length:.10g}")
    print(
        f"arc-length table: built in {build * 1e3:.1f} ms to 1e-11 of the length ({len(path.arclength.s0)} nodes), "
        f"{build_scene * 1e3:.1f} ms to 1e-9 as scenes build it (target <= 20 ms)"
    )
    print(
        f"table to 1e-9 + {N:,} unit-speed samples: {(build_scene + ours) * 1e3:.1f} ms = "
        f"{(build_scene + ours) / plain:.2f}x "
        "plain evaluation (target <= 3)"
    )
    print(f"unit-speed, {N:,} samples:      {ours * 1e3:8.1f} ms   ({N / ours / 1e6:.1f} M samples/s)")
    print(
        f"plain parametric, {N:,} samples: {plain * 1e3:8.1f} ms   -> unit speed costs {ours / plain:.2f}x "
        "plain (target <= 3)"
    )
    print(f"arc-length error: {err:.2e} of the length (target < 1e-8), against adaptive quadrature")
    print(
        f"splines.UnitSpeedAdapter: {N_PEER:,} samples in {peer / N * N_PEER:.2f} s -> {peer:.0f} s per "
        f"{N:,} (scaled); "
        f"ratio {peer / ours:,.0f}x (target >= 1,000); its length differs by {peer_len_rel:.1e}"
    )


if __name__ == "__main__":
    main()

"""Track evaluation speed against the closest peer, in the same run.

A 1,000-key track is evaluated at 1,000,000 times (sorted, then shuffled) in every mode.
Peers: numpy.interp (linear), scipy CubicSpline (natural, and the other piecewise cubics,
which evaluate the same way), scipy PchipInterpolator (monotone), and a plain vectorized
Newton solve of the Bezier segments (bezier).  Prints samples/s and ours/peer speed ratios
(> 1 means inbetweener is faster).  Run: `make bench` or `.venv/bin/python bench/tracks.py`.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.interpolate import CubicSpline, PchipInterpolator  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
sys.path.insert(0, os.path.dirname(__file__))
from inbetweener import Handle, Key, Track  # noqa: E402
from timing import best_times  # noqa: E402

N_KEYS, N_SAMPLES, REPEAT = 1_000, 1_000_000, 5


def newton_bezier_peer(track: Track):
    """The floor: segment lookup by searchsorted, then Newton on x(u) = t from u = local time fraction."""
    lx, ly, rx, ry = (h[:, 0] for h in track.handles)
    t, p = track.times, track.values[:, 0]
    x0, x1, x2, x3 = t[:-1], rx[:-1], lx[1:], t[1:]
    y0, y1, y2, y3 = p[:-1], ry[:-1], ly[1:], p[1:]

    def evaluate(ts):
        i = np.clip(np.searchsorted(t, ts, side="right") - 1, 0, len(t) - 2)
        a0, a1, a2, a3 = x0[i], x1[i], x2[i], x3[i]
        u = (ts - a0) / (a3 - a0)
        for _ in range(6):
            mu = 1 - u
            x = mu**3 * a0 + 3 * mu * mu * u * a1 + 3 * mu * u * u * a2 + u**3 * a3
            dx = 3 * mu * mu * (a1 - a0) + 6 * mu * u * (a2 - a1) + 3 * u * u * (a3 - a2)
            u = np.clip(u - (x - ts) / np.where(dx == 0, 1, dx), 0, 1)
        mu = 1 - u
        return mu**3 * y0[i] + 3 * mu * mu * u * y1[i] + 3 * mu * u * u * y2[i] + u**3 * y3[i]

    return evaluate


def main() -> None:
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.5, 1.5, N_KEYS))
    v = np.cumsum(rng.normal(size=N_KEYS))
    sorted_times = np.linspace(t[0], t[-1], N_SAMPLES)
    shuffled = rng.permutation(sorted_times)
    keys = [Key(float(a), float(b)) for a, b in zip(t, v)]
    free_keys = [
        Key(
            float(a),
            float(b),
            left=Handle("free", -0.3, float(rng.normal())),
            right=Handle("free", 0.3, float(rng.normal())),
        )
        for a, b in zip(t, v)
    ]
    spline = CubicSpline(t, v, bc_type="natural")
    pchip = PchipInterpolator(t, v)
    cases = [
        ("linear", Track(keys, "linear"), "numpy.interp", lambda x: np.interp(x, t, v)),
        ("natural", Track(keys, "natural"), "scipy CubicSpline", spline),
        ("monotone", Track(keys, "monotone"), "scipy PchipInterpolator", pchip),
        ("catmull-rom", Track(keys, "catmull-rom", alpha=0.5), "scipy CubicSpline", spline),
        ("bspline", Track(keys, "bspline"), "scipy CubicSpline", spline),
        ("kochanek-bartels", Track(keys, "kochanek-bartels"), "scipy CubicSpline", spline),
        ("step", Track(keys, "step"), "numpy.interp", lambda x: np.interp(x, t, v)),
    ]
    auto = Track(keys, "bezier")
    free = Track(free_keys, "bezier")
    cases += [
        ("bezier (auto-clamped)", auto, "vectorized Newton", newton_bezier_peer(auto)),
        ("bezier (free handles)", free, "vectorized Newton", newton_bezier_peer(free)),
    ]
    print(f"{N_KEYS} keys, {N_SAMPLES:,} samples, best of {REPEAT}; ratio = peer time / our time (> 1: we are faster)")
    print(f"{'mode':24s} {'order':9s} {'ours Msamples/s':>16s} {'peer Msamples/s':>16s} {'ratio':>7s}  peer")
    for name, track, peer_name, peer in cases:
        for order, ts in (("sorted", sorted_times), ("shuffled", shuffled)):
            if name.startswith("bezier"):
                err = np.abs(track(ts[:1000]) - peer(ts[:1000])).max()
                assert err < 1e-6, f"peer disagrees with the track by {err}"
            ours, theirs = best_times(lambda: track(ts), lambda: peer(ts), REPEAT)
            print(
                f"{name:24s} {order:9s} {N_SAMPLES / ours / 1e6:16.1f} {N_SAMPLES / theirs / 1e6:16.1f} "
                f"{theirs / ours:7.2f}  {peer_name}"
            )
    natural = cases[1][1]
    print("Blender-style Bezier against the natural spline on the same keys, and against the exact solve of x(u) = t:")
    for name, track, _, _ in cases[-2:]:
        seg = track._bezier[0]
        exact = seg.value(*seg.solve(sorted_times))  # the segment solve itself, Newton to machine precision
        err = np.abs(track(sorted_times) - exact).max() / np.ptp(v)
        ours, theirs = best_times(lambda: track(sorted_times), lambda: natural(sorted_times), REPEAT)
        print(
            f"  {name:24s} {theirs / ours:5.2f}x the natural spline's speed (target >= 0.5), "
            f"error {err:.1e} of the range (target <= 1e-9)"
        )


if __name__ == "__main__":
    main()

"""Orientation speed against scipy.spatial.transform, in the same run, on the same data.

1,000 keys at 1,000,000 times: slerp against scipy's ``Slerp``; squad and the C2 cumulative
B-spline against ``RotationSpline``; and Euler -> quaternion -> matrix for 1,000,000
rotations against ``Rotation.from_euler(...).as_matrix()``.  Prints samples/s and the ratio
peer time / our time (> 1: inbetweener is faster).  Run: `.venv/bin/python bench/rotation.py`.
"""

from __future__ import annotations

import os
import sys

import numpy as np
from scipy.spatial.transform import Rotation as R
from scipy.spatial.transform import RotationSpline, Slerp

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
sys.path.insert(0, os.path.dirname(__file__))
from inbetweener import rotation as rot  # noqa: E402
from inbetweener.channels.orientation import OrientationChannel  # noqa: E402
from timing import best_times  # noqa: E402

N_KEYS, N_SAMPLES, REPEAT = 1_000, 1_000_000, 3


def main() -> None:
    rng = np.random.default_rng(0)
    times = np.cumsum(rng.uniform(0.5, 1.5, N_KEYS))
    keys = rot.from_rotvec(np.cumsum(rng.normal(0, 0.4, (N_KEYS, 3)), axis=0))
    scipy_keys = R.from_quat(rot.to_xyzw(keys))
    ts = np.sort(rng.uniform(times[0], times[-1], N_SAMPLES))
    slerp = OrientationChannel(times, keys, "slerp")
    squad = OrientationChannel(times, keys, "squad")
    bspline = OrientationChannel(times, keys, "bspline")
    scipy_slerp = Slerp(times, scipy_keys)
    spline = RotationSpline(times, scipy_keys)
    angles = rng.uniform(-np.pi, np.pi, (N_SAMPLES, 3))
    cases = [
        ("slerp", lambda: slerp(ts), "scipy Slerp", lambda: scipy_slerp(ts)),
        ("squad (C1)", lambda: squad(ts), "scipy RotationSpline", lambda: spline(ts)),
        ("bspline (C2)", lambda: bspline(ts), "scipy RotationSpline", lambda: spline(ts)),
        (
            "euler->quat->matrix",
            lambda: rot.to_matrix(rot.from_euler(angles, "YXZ")),
            "scipy from_euler.as_matrix",
            lambda: R.from_euler("YXZ", angles).as_matrix(),
        ),
    ]
    print(f"{N_KEYS} keys, {N_SAMPLES:,} samples, best of {REPEAT}; ratio = peer time / our time (> 1: we are faster)")
    print(f"{'case':22s} {'ours Msamples/s':>16s} {'peer Msamples/s':>16s} {'ratio':>7s}  peer")
    for name, ours, peer_name, peer in cases:
        a, b = best_times(ours, peer, REPEAT)
        print(f"{name:22s} {N_SAMPLES / a / 1e6:16.2f} {N_SAMPLES / b / 1e6:16.2f} {b / a:7.2f}  {peer_name}")


if __name__ == "__main__":
    main()

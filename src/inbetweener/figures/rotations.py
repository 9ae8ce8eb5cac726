"""The orientation comparison figure: angular speed over time and a body axis on the unit sphere,
for the same keys under euler, matrix, slerp, squad and bspline interpolation."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..channels.orientation import OrientationChannel
from ..errors import InputError
from ..rotation import quaternion as qt
from .figure import pyplot, save_figure

METHODS = ("euler", "matrix", "slerp", "squad", "bspline")


def tracks(times, keys, euler_order: str = "YXZ", spins=None) -> dict[str, OrientationChannel | str]:
    """The same keys under each method, turning as keyed (``spins``, as bake and render do); a method
    that cannot follow the keyed turns gives the reason instead of a track."""
    out = {}
    for m in METHODS:
        try:
            out[m] = OrientationChannel(times, keys, m, euler_order=euler_order, spins=spins)
        except InputError as e:
            out[m] = e.message
    return out


def speed_ratios(
    times: np.ndarray, keys: np.ndarray, euler_order: str = "YXZ", samples: int = 400, spins=None
) -> dict[str, float | str]:
    """Worst max/min angular-speed ratio inside one segment, per method (1 = constant speed), or why the
    method is not comparable (it refuses the keyed turns)."""
    out = {}
    for m, tr in tracks(times, keys, euler_order, spins).items():
        if isinstance(tr, str):
            out[m] = tr
            continue
        worst = 1.0
        for a, b in zip(times[:-1], times[1:]):
            ts = np.linspace(a, b, samples)[1:-1]
            s = np.linalg.norm(tr.angular_velocity(ts), axis=-1)
            if s.max() > 1e-12:
                worst = max(worst, s.max() / max(s.min(), 1e-300))
        out[m] = worst
    return out


def plot_rotations(
    times, keys, path: str | Path, euler_order: str = "YXZ", axis=(0.0, 0.0, 1.0), title: str = "", spins=None
) -> dict[str, float | str]:
    """Draw the comparison to ``path`` (written atomically); returns :func:`speed_ratios`."""
    plt = pyplot()

    times = np.asarray(times, dtype=float)
    t = np.linspace(times[0], times[-1], 800)
    fig = plt.figure(figsize=(12, 5.2), layout="constrained")
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 37), np.linspace(0, np.pi, 19))
    ax2.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v), color="0.85", lw=0.4)
    ratios = speed_ratios(times, keys, euler_order, spins=spins)
    for m, tr in tracks(times, keys, euler_order, spins).items():
        if isinstance(tr, str):
            continue
        speed = np.degrees(np.linalg.norm(tr.angular_velocity(t), axis=-1))
        (line,) = ax1.plot(t, speed, lw=1.5, label=f"{m}  (max/min {ratios[m]:.3g})")
        p = qt.rotate(tr(t), np.asarray(axis, dtype=float))
        ax2.plot(p[:, 0], p[:, 1], p[:, 2], color=line.get_color(), lw=1.5)
    k = qt.rotate(keys, np.asarray(axis, dtype=float))
    ax2.scatter(k[:, 0], k[:, 1], k[:, 2], color="black", s=18, depthshade=False)
    for tk in times:
        ax1.axvline(tk, color="0.8", lw=0.8, zorder=0)
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("angular speed (°/s)")
    ax1.set_title("angular speed: constant within a segment only for slerp", fontsize=10)
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.set_title(f"path of the body axis {tuple(axis)} on the unit sphere", fontsize=10)
    ax2.set_box_aspect((1, 1, 1))
    for ticks in (ax2.set_xticks, ax2.set_yticks, ax2.set_zticks):  # the default eight per axis run into each other
        ticks([-1, 0, 1])
    save_figure(fig, path, title)
    return ratios

"""The tracking figure: the dense track from video, the keys chosen, and the interpolated curve."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .figure import canvas_axes, pyplot, save_figure


def plot_tracking(times, dense, track, key_times, key_values, path: str | Path, title: str = "") -> None:
    """Left: the path in the image (y down). Right: x(t) and y(t). Dots: tracked; rings: keys; line: curve."""
    plt = pyplot()
    fine = np.linspace(times[0], times[-1], 1000)
    curve = track(fine)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained", gridspec_kw={"width_ratios": [1, 1.4]})
    ax.plot(dense[:, 0], dense[:, 1], ".", color="0.6", ms=3, label="tracked")
    ax.plot(curve[:, 0], curve[:, 1], color="C0", lw=1.5, label="interpolated")
    ax.plot(key_values[:, 0], key_values[:, 1], "o", mfc="none", mec="C3", ms=7, label=f"{len(key_times)} keys")
    canvas_axes(ax)
    ax.set_xlabel("x (px)")
    ax.set_ylabel("y (px)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    for k, name in enumerate("xy"):
        bx.plot(times, dense[:, k], ".", color="0.6", ms=3)
        bx.plot(fine, curve[:, k], color=f"C{k}", lw=1.5, label=name)
        bx.plot(key_times, key_values[:, k], "o", mfc="none", mec="C3", ms=6)
    bx.set_xlabel("time (s)")
    bx.set_ylabel("pixels")
    bx.legend(fontsize=8)
    bx.grid(alpha=0.3)
    save_figure(fig, path, title)

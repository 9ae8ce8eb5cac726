"""The shape-morph strip: each method's in-betweens of A and B side by side, with measures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..morph import shape as sh
from ..morph.quality import strip_measures
from .figure import canvas_axes, pyplot, save_figure


def plot_strip(a, b, n: int, methods, path: str | Path, match=None) -> dict[str, dict]:
    plt = pyplot()
    report = strip_measures(a, b, n, methods, match)
    A, B = sh.correspond(a, b, match)
    fig, axes = plt.subplots(
        len(methods), n + 2, figsize=(1.6 * (n + 2), 1.8 * len(methods)), squeeze=False, layout="constrained"
    )
    lim = np.abs(np.vstack([A, B])).max() * 1.15
    for r, m in enumerate(methods):
        row = [A, *report[m]["shapes"], B]
        for c, poly in enumerate(row):
            ax = axes[r, c]
            closed = np.vstack([poly, poly[:1]])
            ax.fill(closed[:, 0], closed[:, 1], color="C0" if 0 < c < n + 1 else "0.55", alpha=0.5)
            ax.plot(closed[:, 0], closed[:, 1], color="black", lw=0.8)
            ax.set_xlim(-lim, lim)
            ax.set_ylim(-lim, lim)
            canvas_axes(ax)
            ax.set_xticks([])
            ax.set_yticks([])
            if c == 0:  # the method, and what the command prints of it
                crossing = "\ncrosses itself" if report[m]["self_intersects"] else ""
                ax.set_ylabel(f"{m}\nworst area change {report[m]['area_change']:.1%}{crossing}", fontsize=9)
    save_figure(fig, path)
    return report


def show_features(src, dst, path, lines=None, points=None) -> None:
    """Both images side by side with their features drawn: line pairs as numbered arrows, point
    pairs as numbered dots — for checking correspondences before morphing."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    for side, (ax, img) in enumerate(zip(axes, (src, dst))):
        ax.imshow(np.clip(img, 0, 1).squeeze(), cmap="gray" if img.shape[-1] == 1 else None)
        ax.set_title("source" if side == 0 else "target", fontsize=10)
        ax.set_xticks([])
        ax.set_yticks([])
        if lines is not None:
            for k, pair in enumerate(np.asarray(lines)):
                (x1, y1), (x2, y2) = pair[side]
                ax.annotate("", (x2, y2), (x1, y1), arrowprops={"arrowstyle": "->", "color": f"C{k % 10}", "lw": 1.8})
                ax.text(x1, y1, str(k), color=f"C{k % 10}", fontsize=8, weight="bold")
        if points is not None:
            for k, pair in enumerate(np.asarray(points)):
                x, y = pair[side]
                ax.plot(x, y, "o", color=f"C{k % 10}", ms=5, mec="white")
                ax.text(x + 2, y - 2, str(k), color=f"C{k % 10}", fontsize=8, weight="bold")
    save_figure(fig, path)

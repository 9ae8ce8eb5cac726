"""The path figure: the same path sampled at equal parameter steps and at equal distances."""

from __future__ import annotations

from pathlib import Path as FilePath

import numpy as np

from .figure import pyplot, save_figure


def speed_ratios(path, n: int = 2000) -> dict[str, float]:
    """max/min speed of the motion |dp/du| at equal parameter steps, and |dp/ds| at equal distances."""
    u = np.linspace(*path.domain, n)
    sp_u = path.speed(u)
    s = np.linspace(0.0, path.length, n)
    sp_s = path.speed(path.parameter_at(s)) * path.arclength.du_ds(s)
    ratio = lambda v: float(v.max() / v.min()) if v.min() > 0 else float("inf")  # noqa: E731
    return {"equal parameter steps": ratio(sp_u), "equal distances": ratio(sp_s)}


def plot_path(path, out: str | FilePath, n: int = 24, title: str = "") -> dict[str, float]:
    """Draw equal-u and equal-s samples side by side; returns their spacing ratios."""
    plt = pyplot()

    dense = path.point(np.linspace(*path.domain, 2000))
    equal_u = path.point(np.linspace(*path.domain, n))
    equal_s = path.unit_speed(n)
    ratios = speed_ratios(path)
    three_d = path.dim == 3
    fig = plt.figure(figsize=(11, 4.2 if path.dim == 3 else 3.6), layout="constrained")
    for k, (name, pts) in enumerate((("equal parameter steps", equal_u), ("equal distances", equal_s))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d" if three_d else None)
        ax.plot(*dense.T, color="0.6", lw=1.2)
        ax.scatter(*pts.T, color="C0" if k == 0 else "C1", s=22, zorder=3)
        ax.set_title(f"{name}: speed max/min {ratios[name]:.4g}", fontsize=10)
        if not three_d:
            ax.set_aspect("equal")
            ax.invert_yaxis()  # scene coordinates, y down as in SVG
            ax.grid(alpha=0.3)
    save_figure(fig, out, title)
    return ratios

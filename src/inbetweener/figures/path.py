"""The path figure: the same path sampled at equal parameter steps, at equal distances, and as the
object moves along it under its own speed curve (what bakes and renders)."""

from __future__ import annotations

from pathlib import Path as FilePath

import numpy as np

from .figure import canvas_axes, pyplot, save_figure


def speed_ratios(path, n: int = 2000) -> dict[str, float]:
    """max/min speed of the motion |dp/du| at equal parameter steps, and |dp/ds| at equal distances."""
    u = np.linspace(*path.domain, n)
    sp_u = path.speed(u)
    s = np.linspace(0.0, path.length, n)
    sp_s = path.speed(path.parameter_at(s)) * path.arclength.du_ds(s)
    ratio = lambda v: float(v.max() / v.min()) if v.min() > 0 else float("inf")  # noqa: E731
    return {"equal parameter steps": ratio(sp_u), "equal distances": ratio(sp_s)}


def motion_ratio(position, t0: float, t1: float, n: int = 2000) -> float:
    """max/min speed of an object's motion over [t0, t1] (its position channel, by central differences)."""
    t = np.linspace(t0, t1, n)
    v = np.linalg.norm(np.gradient(np.asarray(position(t), dtype=float), t, axis=0), axis=-1)
    return float(v.max() / v.min()) if v.min() > 0 else float("inf")


def plot_path(
    path, out: str | FilePath, n: int = 24, title: str = "", position=None, duration: float | None = None
) -> dict[str, float]:
    """Draw equal-u and equal-s samples side by side, and with the object's ``position`` channel over
    [0, duration] its n samples at equal times; returns the speed ratios of each."""
    plt = pyplot()

    dense = path.point(np.linspace(*path.domain, 2000))
    equal_u = path.point(np.linspace(*path.domain, n))
    equal_s = path.unit_speed(n)
    ratios = speed_ratios(path)
    panels = [("equal parameter steps", equal_u), ("equal distances", equal_s)]
    if position is not None:
        ratios["its speed curve"] = motion_ratio(position, 0.0, duration)
        panels.append(("its speed curve", np.asarray(position(np.linspace(0.0, duration, n)), dtype=float)))
    three_d = path.dim == 3
    fig = plt.figure(figsize=(5.5 * len(panels), 4.2 if path.dim == 3 else 3.6), layout="constrained")
    for k, (name, pts) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), k + 1, projection="3d" if three_d else None)
        ax.plot(*dense.T, color="0.6", lw=1.2)
        ax.scatter(*pts.T, color=f"C{k}", s=22, zorder=3)
        ax.set_title(f"{name}: speed max/min {ratios[name]:.4g}", fontsize=10)
        if not three_d:
            canvas_axes(ax)
            ax.grid(alpha=0.3)
    save_figure(fig, out, title)
    return ratios

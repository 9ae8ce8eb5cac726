"""Curve plots: one panel per track, keys marked, Bézier handles drawn, colors shown as a strip."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..scene.bake import component_names
from ..scene.compile import CompiledScene
from .figure import canvas_axes, pyplot, save_figure


def plot_scene(scene: CompiledScene, path: str | Path, samples: int = 600, dpi: int = 100) -> None:
    """Draw every track of ``scene`` to the figure at ``path`` (.png, .svg, .pdf or .jpg; written atomically)."""
    plt = pyplot()

    panels = [(obj.id, name, tr) for obj in scene.objects for name, tr in obj.tracks.items()]
    if not panels:
        raise InputError("the scene has no tracks to plot", file=scene.source)
    t = np.linspace(0.0, scene.duration, samples)
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.3 * len(panels)), squeeze=False, layout="constrained")
    for ax, (oid, name, tr) in zip(axes[:, 0], panels):
        ax.set_title(f"{oid}.{name}", loc="left", fontsize=10)
        ax.grid(alpha=0.3)
        if tr.kind == "shape":
            _shape_panel(ax, tr, t)
            continue
        _panel(tr)(ax, tr, t)
        ax.set_xlim(t[0], t[-1])
    if panels[-1][2].kind != "shape":
        axes[-1, 0].set_xlabel("time")
    save_figure(fig, path, dpi=dpi)


def _panel(tr):
    """How a channel is drawn, by its kind (see inbetweener.channels.protocol)."""
    if tr.kind == "value":
        d = tr.describe()
        return _sampled_panel if d.values is None else _discrete_panel if d.discrete else _value_panel
    return {"color": _color_panel, "orientation": _orientation_panel, "image": _image_panel}[tr.kind]


def _image_panel(ax, tr, t):
    """An image morph: its progress v(t), image k at v = k."""
    _value_panel(ax, tr.progress, t)
    ax.set_ylabel("image", fontsize=8)


def _value_panel(ax, tr, t):
    d = tr.describe()
    v = np.asarray(tr(t), dtype=float).reshape(len(t), -1)
    keys_v = d.values
    names = component_names(tr) or [f"[{c}]" for c in range(v.shape[1])]  # as bake's CSV columns name them
    bezier_keys = [
        k for k in range(len(d.times)) if "bezier" in [d.modes[j] for j in (k - 1, k) if 0 <= j < len(d.modes)]
    ]
    for c in range(v.shape[1]):
        (line,) = ax.plot(t, v[:, c], lw=1.6, label=names[c] if v.shape[1] > 1 else None)
        ax.plot(d.times, keys_v[:, c], "o", ms=5, color=line.get_color(), mec="black", mew=0.6)
        if d.handles is not None:
            lx, ly, rx, ry = (h[:, c] for h in d.handles)
            for k in bezier_keys:
                ax.plot([lx[k], d.times[k], rx[k]], [ly[k], keys_v[k, c], ry[k]], "-", color="0.45", lw=0.8)
                ax.plot([lx[k], rx[k]], [ly[k], ry[k]], "s", ms=3, color="0.35")
    if v.shape[1] > 1 and v.shape[1] <= 8:
        ax.legend(fontsize=7, loc="best")
    modes = sorted(set(d.modes or (d.params["last_mode"],)))
    eases = sorted(set(d.eases) - {None})
    label = ", ".join(modes) + (f"  ·  ease {', '.join(eases)}" if eases else "")
    ax.text(0.99, 0.04, label, transform=ax.transAxes, ha="right", fontsize=8, color="0.3")


def _color_panel(ax, tr, t):
    rgba = tr(t)
    ax.imshow(rgba[None, :, :], aspect="auto", extent=(t[0], t[-1], 0, 1))
    for j, c in enumerate("rgb"):
        ax.plot(t, rgba[:, j], color=c, lw=1.0, alpha=0.9)
    ax.plot(t, rgba[:, 3], color="black", lw=0.8, ls="--")
    ax.plot(tr.times, np.full(len(tr.times), 0.5), "o", ms=6, mfc="white", mec="black")
    ax.set_ylim(0, 1)
    ax.text(
        0.99,
        0.04,
        "{space}, hue {hue}".format(**tr.describe().params),
        transform=ax.transAxes,
        ha="right",
        fontsize=8,
        color="0.2",
        bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="none", alpha=0.8),
    )  # legible on any color


def _orientation_panel(ax, tr, t):
    q = tr(t)
    for j, name in enumerate("wxyz"):
        (line,) = ax.plot(t, q[:, j], lw=1.4, label=name)
        ax.plot(tr.times, tr(tr.times)[:, j], "o", ms=4, color=line.get_color(), mec="black", mew=0.5)
    ax.set_ylim(-1.05, 1.05)
    ax.legend(fontsize=7, loc="upper left", ncol=4)
    ax.text(
        0.99,
        0.04,
        f"quaternion, {tr.describe().params['interpolation']}",
        transform=ax.transAxes,
        ha="right",
        fontsize=8,
        color="0.3",
    )


def _shape_panel(ax, tr, t):
    """A shape track: its outline at seven times, early ones light, late ones dark, side by side."""
    times = np.linspace(t[0], t[-1], 7)
    outlines = tr(times)
    width = np.ptp(outlines[..., 0]) * 1.25 + 1e-9
    top, bottom = outlines[..., 1].min(), outlines[..., 1].max()  # y down: the top is the least y
    span = bottom - top + 1e-9
    for k, (tk, poly) in enumerate(zip(times, outlines)):
        closed = np.vstack([poly, poly[:1]]) + [k * width, 0]
        ax.fill(closed[:, 0], closed[:, 1], color=plt_color(k / 6), alpha=0.6)
        ax.plot(closed[:, 0], closed[:, 1], color="black", lw=0.6)
        ax.text(k * width + poly[:, 0].mean(), top - 0.06 * span, f"t={tk:.3g}", ha="center", va="bottom", fontsize=7)
    canvas_axes(ax)
    ax.set_ylim(bottom + 0.08 * span, top - 0.3 * span)  # room above the outlines for their times, inside the panel
    ax.set_xticks([])
    ax.text(
        0.99,
        0.04,
        f"shape, {tr.describe().params['method']}",
        transform=ax.transAxes,
        ha="right",
        fontsize=8,
        color="0.3",
    )


def plt_color(x: float):
    return (0.2 + 0.6 * (1 - x), 0.4, 0.9 - 0.6 * (1 - x))


def _sampled_panel(ax, tr, t):
    """A channel computed from time (an object on a path): its components, no keys."""
    v = np.asarray(tr(t), dtype=float).reshape(len(t), -1)
    labels = component_names(tr) or [f"[{d}]" for d in range(v.shape[1])]
    for d in range(v.shape[1]):
        ax.plot(t, v[:, d], lw=1.4, label=labels[d] if v.shape[1] > 1 else None)
    if v.shape[1] > 1:
        ax.legend(fontsize=7, loc="upper left", ncol=4)
    ax.text(0.99, 0.04, f"along the path ({tr.kind})", transform=ax.transAxes, ha="right", fontsize=8, color="0.3")


def _discrete_panel(ax, tr, t):
    v = np.asarray(tr(t))
    keys = tr.describe().values
    labels = list(dict.fromkeys(str(x) for x in keys))  # in order of first appearance
    index = {s: i for i, s in enumerate(labels)}
    ax.step(t, [index[str(x)] for x in v], where="post")
    ax.set_yticks(range(len(labels)), labels)
    ax.plot(tr.times, [index[str(x)] for x in keys], "o", ms=5, mec="black")

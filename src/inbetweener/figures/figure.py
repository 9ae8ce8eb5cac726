"""Matplotlib figures written as PNG, SVG, PDF or JPEG files by the suffix, atomically (shared by every
figure command)."""

from __future__ import annotations

import io
from pathlib import Path

from ..errors import InputError


def pyplot():
    """matplotlib.pyplot on the file-only Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def canvas_axes(ax) -> None:
    """Axes in the scene's own convention, as the renderer and SVG path data: x right, y down, equal scale."""
    ax.set_aspect("equal")
    if not ax.yaxis_inverted():
        ax.invert_yaxis()


FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf", ".jpg": "jpeg", ".jpeg": "jpeg"}


def figure_format(path: str | Path) -> str:
    """The format a figure's file name asks for; any other suffix is refused, not ignored."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(f"unsupported figure format {suffix or '(none)'!r}: use .png, .svg, .pdf or .jpg", "output")
    return FORMATS[suffix]


def save_figure(fig, path: str | Path, title: str = "", dpi: int = 100) -> None:
    """Add the title, render in the format of the path's suffix (PNG, SVG, PDF, JPEG) in memory, close
    the figure, then write it atomically."""
    from ..fileio import write_atomic

    fmt = figure_format(path)
    if title:
        fig.suptitle(title, fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi)
    pyplot().close(fig)
    write_atomic(path, buf.getvalue())

"""Matplotlib figures written as PNG files, atomically (shared by every figure command)."""

from __future__ import annotations

import io
from pathlib import Path


def pyplot():
    """matplotlib.pyplot on the file-only Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_png(fig, path: str | Path, title: str = "", dpi: int = 100) -> None:
    """Add the title, render to PNG in memory, close the figure, then write it atomically."""
    from ..fileio import write_atomic

    if title:
        fig.suptitle(title, fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    pyplot().close(fig)
    write_atomic(path, buf.getvalue())

"""What the commands share: argument types (each refuses a bad value in one line), the limits on
how much one command may be asked to do, the flags of every command that draws, and the report of
what became of each track."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np


def times_list(text: str) -> np.ndarray:
    shown = text if len(text) <= 60 else text[:57] + "..."
    vals = []
    for i, item in enumerate(text.split(",")):
        try:
            vals.append(float(item))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated numbers, got {shown!r} (item {i + 1}: {item[:20]!r})"
            ) from None
    if not np.all(np.isfinite(vals)):
        raise argparse.ArgumentTypeError(f"expected finite comma-separated numbers, got {shown!r}")
    return np.array(vals)


def positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not v > 0 or not np.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return v


def count(text: str, most: int | None = None, least: int = 1) -> int:
    try:
        n = int(text)
    except ValueError:
        n = least - 1
    if n < least:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least {least}, got {text[:40]!r}")
    if most is not None and n > most:
        raise argparse.ArgumentTypeError(f"expected at most {most:,}, got {n}")
    return n


def counts(least: int, most: int):
    """An argument type: a whole number from ``least`` to ``most``."""
    return lambda text: count(text, most, least)


# how much one command may be asked to draw or print, so that no typo makes it hang
MAX_MOTION_BLUR = 64  # sub-frames per frame
MAX_INBETWEENS = 1_000_000  # printed by `inbetween` (a scene's most frames)
MAX_IMAGE_INBETWEENS = 10_000  # images made by `morph`, each held until written
MAX_STRIP = 100  # in-betweens drawn side by side by `morph-shapes`
MAX_PATH_SAMPLES = 10_000  # dots per side in `path`'s figure
MAX_CARDS = 5_000  # leaves or petals in a demo film (each a path measured to 1e-9, drawn every frame)


def demo_scene_path() -> Path:
    """The scene embedded in the package, rendered by ``inbetweener demo``."""
    return Path(__file__).parents[1] / "examples" / "demo.json"


def seeds(text: str) -> range:
    """N, or A..B (both included)."""
    try:
        a, _, b = text.partition("..")
        seeds = range(int(a), int(b or a) + 1)
    except ValueError:
        seeds = range(0)
    if not seeds:
        raise argparse.ArgumentTypeError(f"expected a seed N or a range A..B with A ≤ B, got {text!r}")
    return seeds


def frame_range(text: str):
    """A:B (B excluded), A: (to the end) or :B (from the first)."""
    try:
        a, b = text.split(":")
        return int(a) if a.strip() else 0, int(b) if b.strip() else None
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected A:B, A: or :B (frame numbers), got {text!r}") from None


def workers_for(args, warm: bool = True) -> int:
    """Render worker processes: --workers, else one per core; with more than one (and ``warm``), their
    fork server starts now, in the background, while the command reads or makes the scene."""
    workers = args.workers or os.cpu_count() or 1
    if workers > 1 and warm:
        from ..outputs.pool import warm_up

        warm_up()
    return workers


def port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port is a whole number from 1 to 65535, got {text!r}")
    return port


def roi(text: str):
    try:
        x, y, w, h = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected x,y,w,h (pixels), got {text!r}") from None
    return x, y, w, h


def drawing_flags(
    p,
    workers: str = "up to N worker processes, started when drawing is what the output waits for (default: the cores)",
    scale: str = "resolution scale (default 1)",
) -> None:
    """--workers, --scale and --motion-blur, one definition for every command that draws frames."""
    p.add_argument("--workers", type=count, default=None, help=workers)
    p.add_argument("--scale", type=positive, default=1.0, help=scale)
    p.add_argument(
        "--motion-blur",
        type=counts(1, MAX_MOTION_BLUR),
        default=1,
        metavar="N",
        help="average N sub-frame renders per frame (default 1: none)",
    )


def cluster_flags(p) -> None:
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="render on a Dask cluster: tcp://HOST:8786, or local:N for N local "
        "worker processes (needs inbetweener[distributed])",
    )
    p.add_argument(
        "--transfer",
        choices=("auto", "bytes"),
        default="auto",
        help="how results reach the output: auto (workers write into its folder when they see it) or bytes",
    )


def print_report(report, how_width: int = 12) -> None:
    """What became of each track, a line each: (object, track, how, keys — a count or (before, after) —,
    worst error or None)."""
    width = max([len(f"{o}.{t}") for o, t, *_ in report] + [5])
    for oid, name, how, keys, worst in report:
        error = "" if worst is None else f"  worst error {worst:.3g}"
        count = f"{keys[0]} -> {keys[1]} keys" if isinstance(keys, tuple) else f"{keys} keys"
        print(f"  {f'{oid}.{name}':<{width}}  {how:<{how_width}s} {count}{error}")

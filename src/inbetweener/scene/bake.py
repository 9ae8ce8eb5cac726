"""Baking: evaluate every track of a scene at given times, and write the result as JSON or CSV."""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from ..color import ColorTrack
from ..rotation.track import OrientationTrack
from .load import Scene

_COLOR_CHANNELS = ("r", "g", "b", "a")


def bake(scene: Scene, times: np.ndarray) -> dict:
    """``{"times": [...], "objects": {id: {track: values}}}`` with values as nested lists."""
    times = np.asarray(times, dtype=float)
    objects = {}
    for obj in scene.objects:
        objects[obj.id] = {name: np.asarray(tr(times)).tolist() for name, tr in obj.tracks.items()}
    return {"times": times.tolist(), "objects": objects}


def to_json(baked: dict) -> str:
    return json.dumps(baked, separators=(",", ":")) + "\n"


def to_csv(baked: dict, scene: Scene) -> str:
    """One row per time; a column per scalar, per vector component (``.0``, ``.1``) or color channel."""
    columns: list[tuple[str, list]] = [("time", baked["times"])]
    for obj in scene.objects:
        for name, track in obj.tracks.items():
            data = baked["objects"][obj.id][name]
            label = f"{obj.id}.{name}"
            shape = getattr(track, "value_shape", ())
            if not shape:
                columns.append((label, data))
                continue
            flat = np.asarray(data, dtype=float).reshape(len(data), -1)
            orientation = isinstance(track, OrientationTrack) or getattr(track, "kind", None) == "orientation"
            names = _COLOR_CHANNELS if isinstance(track, ColorTrack) else "wxyz" if orientation else None
            for j in range(flat.shape[1]):
                suffix = names[j] if names else str(j)
                columns.append((f"{label}.{suffix}", flat[:, j].tolist()))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c[0] for c in columns])
    for row in zip(*(c[1] for c in columns)):
        w.writerow([repr(v) if isinstance(v, float) else v for v in row])
    return buf.getvalue()

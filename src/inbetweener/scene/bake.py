"""Baking: evaluate every track of a scene at given times, and write the result as JSON or CSV."""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from ..errors import InputError
from .compile import Scene

def _component_names(channel) -> str | None:
    """r,g,b,a for colors, w,x,y,z for quaternions, x,y(,z) for points; None: numbered."""
    if channel.kind == "color":
        return "rgba"
    if channel.kind == "orientation":
        return "wxyz"
    if channel.kind == "value" and tuple(channel.value_shape) in ((2,), (3,)):
        return "xyz"
    return None


def bake_batch(scene: Scene, times) -> dict[str, dict[str, np.ndarray]]:
    """Every channel of every object at ``times``: ``{id: {property: array (len(times), *value_shape)}}``,
    each channel evaluated once for all the times."""
    times = np.asarray(times, dtype=float).reshape(-1)
    return {obj.id: {name: np.asarray(tr(times)) for name, tr in obj.tracks.items()} for obj in scene.objects}


def bake_camera(scene: Scene, times) -> dict[str, np.ndarray] | None:
    """The camera's position, look_at, up and fov at ``times`` as arrays (len(times), ...), or None."""
    if scene.camera is None:
        return None
    times = np.asarray(times, dtype=float).reshape(-1)
    return {k: np.asarray(v(times)) if callable(v) else np.broadcast_to(v, times.shape + np.shape(v))
            for k, v in scene.camera.items()}


def bake(scene: Scene, times: np.ndarray) -> dict:
    """``{"times": [...], "objects": {id: {track: values}}}`` with values as nested lists."""
    times = np.asarray(times, dtype=float)
    batch = bake_batch(scene, times)
    for oid, channels in batch.items():  # JSON has no NaN: a value that is not finite is an error, not a token
        for name, v in channels.items():
            if v.dtype.kind == "f" and not np.isfinite(v).all():
                bad = int(np.flatnonzero(~np.isfinite(v.reshape(len(times), -1)).all(axis=1))[0])
                raise InputError(f"the value at t = {times.reshape(-1)[bad]:.6g} is not finite "
                                 "(keys too close together, or values too large to interpolate)",
                                 f"objects.{oid}.tracks.{name}")
    return {"times": times.tolist(), "objects": {oid: {k: v.tolist() for k, v in d.items()} for oid, d in batch.items()}}


def to_json(baked: dict) -> str:
    return json.dumps(baked, separators=(",", ":"), allow_nan=False) + "\n"


def to_csv(baked: dict, scene: Scene) -> str:
    """One row per time; a column per scalar, per vector component (``.0``, ``.1``) or color channel."""
    columns: list[tuple[str, list]] = [("time", baked["times"])]
    for obj in scene.objects:
        for name, track in obj.tracks.items():
            data = baked["objects"][obj.id][name]
            label = f"{obj.id}.{name}"
            if not track.value_shape:
                columns.append((label, data))
                continue
            flat = np.asarray(data, dtype=float).reshape(len(data), -1)
            names = _component_names(track)
            for j in range(flat.shape[1]):
                columns.append((f"{label}.{names[j] if names else j}", flat[:, j].tolist()))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c[0] for c in columns])
    for row in zip(*(c[1] for c in columns)):
        w.writerow([repr(v) if isinstance(v, float) else v for v in row])
    return buf.getvalue()

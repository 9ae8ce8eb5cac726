"""Baking: evaluate every track of a scene at given times, and write the result as JSON or CSV."""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from ..channels.protocol import Channel
from ..errors import InputError
from .compile import CompiledScene


def _rotation_form(rotation: str) -> tuple[str, str | None]:
    """("quat" | "euler" | "matrix", Euler order) from ``quat``, ``euler:YXZ`` or ``matrix``."""
    form, _, order = rotation.partition(":")
    if form == "euler":
        from ..rotation.convert import parse_sequence

        try:
            parse_sequence(order or "YXZ")
        except InputError as e:
            raise InputError(e.message, "rotation") from None
        return form, order or "YXZ"
    if form in ("quat", "matrix") and not order:
        return form, None
    raise InputError(
        f"unknown rotation form {rotation!r}; expected quat, euler:ORDER (e.g. euler:YXZ) or matrix", "rotation"
    )


def _as_rotation(q: np.ndarray, form: str, order: str | None) -> np.ndarray:
    from ..rotation import convert

    if form == "euler":
        return convert.to_euler(q, order, degrees=True)
    return convert.to_matrix(q) if form == "matrix" else q


def component_names(channel: Channel, rotation: str = "quat") -> list[str] | None:
    """r,g,b,a for colors; w,x,y,z for quaternions (the Euler order's axes, or m00..m22 for matrices);
    x,y(,z) for points; None: numbered."""
    if channel.kind == "color":
        return list("rgba")
    if channel.kind == "orientation":
        form, order = _rotation_form(rotation)
        if form == "euler":
            return [c.lower() for c in order]
        return [f"m{i}{j}" for i in range(3) for j in range(3)] if form == "matrix" else list("wxyz")
    if channel.kind == "value" and tuple(channel.value_shape) in ((2,), (3,)):
        return list("xyz")
    return None


def bake_batch(scene: CompiledScene, times) -> dict[str, dict[str, np.ndarray]]:
    """Every channel of every object at ``times``: ``{id: {property: array (len(times), *value_shape)}}``,
    each channel evaluated once for all the times."""
    times = np.asarray(times, dtype=float).reshape(-1)
    return {obj.id: {name: np.asarray(tr(times)) for name, tr in obj.tracks.items()} for obj in scene.objects}


def bake_camera(scene: CompiledScene, times) -> dict[str, np.ndarray] | None:
    """The camera's position, look_at, up and fov at ``times`` as arrays (len(times), ...), or None."""
    if scene.camera is None:
        return None
    times = np.asarray(times, dtype=float).reshape(-1)
    return {
        k: np.asarray(v(times)) if callable(v) else np.broadcast_to(v, times.shape + np.shape(v))
        for k, v in scene.camera.items()
    }


def bake(scene: CompiledScene, times: np.ndarray, rotation: str = "quat") -> dict:
    """``{"times": [...], "objects": {id: {track: values}}, "camera": {...}}`` with values as nested lists;
    orientations as ``quat`` (w, x, y, z), ``euler:ORDER`` (degrees) or ``matrix`` (3 x 3)."""
    times = np.asarray(times, dtype=float)
    form, order = _rotation_form(rotation)
    batch = bake_batch(scene, times)
    for obj in scene.objects:
        for name, channel in obj.tracks.items():
            if channel.kind == "orientation" and form != "quat":
                batch[obj.id][name] = _as_rotation(batch[obj.id][name], form, order)
    for oid, channels in batch.items():  # JSON has no NaN: a value that is not finite is an error, not a token
        for name, v in channels.items():
            if v.dtype.kind == "f" and not np.isfinite(v).all():
                bad = int(np.flatnonzero(~np.isfinite(v.reshape(len(times), -1)).all(axis=1))[0])
                raise InputError(
                    f"the value at t = {times.reshape(-1)[bad]:.6g} is not finite "
                    "(keys too close together, or values too large to interpolate)",
                    f"objects.{oid}.tracks.{name}",
                )
    out = {"times": times.tolist(), "objects": {oid: {k: v.tolist() for k, v in d.items()} for oid, d in batch.items()}}
    camera = bake_camera(scene, times)
    if camera is not None:
        out["camera"] = {k: np.asarray(v).tolist() for k, v in camera.items()}
    return out


def to_json(baked: dict) -> str:
    return json.dumps(baked, separators=(",", ":"), allow_nan=False) + "\n"


def to_csv(baked: dict, scene: CompiledScene, rotation: str = "quat") -> str:
    """One row per time; a column per scalar, per component (``.x``, ``.r``, ``.w``, numbered beyond)."""
    columns: list[tuple[str, list]] = [("time", baked["times"])]
    series = [
        (f"{obj.id}.{name}", track, baked["objects"][obj.id][name])
        for obj in scene.objects
        for name, track in obj.tracks.items()
    ]
    series += [(f"camera.{key}", None, data) for key, data in baked.get("camera", {}).items()]
    for label, track, data in series:
        if track is not None and not track.value_shape:
            columns.append((label, data))
            continue
        flat = np.asarray(data, dtype=float)
        if flat.ndim == 1:
            columns.append((label, flat.tolist()))
            continue
        flat = flat.reshape(len(data), -1)
        names = component_names(track, rotation) if track is not None else list("xyz")
        for j in range(flat.shape[1]):
            columns.append((f"{label}.{names[j] if names else j}", flat[:, j].tolist()))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c[0] for c in columns])
    for row in zip(*(c[1] for c in columns)):
        w.writerow([repr(v) if isinstance(v, float) else v for v in row])
    return buf.getvalue()

"""A scene's tracks as Blender F-curves: ``export SCENE -o scene.blend.json``, which the script
:mod:`inbetweener.interop.blender_load` (run by Blender) turns into actions of a .blend file.

Each object becomes an empty with one F-curve per component of each number or vector track:
``position`` -> ``location``, ``rotation``° -> ``rotation_euler[2]`` (radians), ``scale`` -> ``scale``,
a dumped ``data_path[index]`` track back to its own path, any other track to a custom property
``["name"]``; orientation tracks to ``rotation_quaternion`` (w, x, y, z).  Keys go over one to one
wherever Blender has the segment: holds (CONSTANT), straight and Penner-eased segments (LINEAR,
SINE, ..., with easing, back, amplitude, period), Bézier segments with their handle types and
handles, and every segment that is a cubic in time (Hermite-form modes) as a Bézier segment with
free handles at a third of the interval; ``constant`` / ``linear`` extrapolation and cycles (a
Cycles modifier) as Blender has them.  Other tracks (CSS easing, eases on curves, orientation
splines) are resampled like :mod:`.resample` does, within the tolerance.  Frames are seconds
times the scene's fps.
"""

from __future__ import annotations

import math
import re

import numpy as np

from ..channels.protocol import Description
from ..easing import PENNER_FAMILIES
from ..errors import InputError
from .resample import resample, resample_track

FORMAT = "inbetweener-blender"
DIRECTIONS = {"-in": "EASE_IN", "-out": "EASE_OUT", "-in-out": "EASE_IN_OUT", "": "AUTO"}
CYCLES = {"cycle": "REPEAT", "cycle-offset": "REPEAT_OFFSET", "ping-pong": "MIRROR"}
SMOOTHING = {"none": "NONE", "continuous-acceleration": "CONT_ACCEL"}
_DUMPED = re.compile(r"^(.+)\[(\d+)\]$")


def _penner(ease):
    """(Blender interpolation, easing) of a Penner ease name, or None."""
    if not isinstance(ease, str):
        return None
    for fam in PENNER_FAMILIES:
        for suffix, direction in DIRECTIONS.items():
            if ease == fam + suffix:
                return fam.upper(), direction
    return None


def _targets(name: str, dim: int) -> tuple[str, list[int], float]:
    """(data_path, array indices, scale of the values) for a track of ``dim`` components."""
    if name == "position":
        return "location", list(range(dim)), 1.0
    if name == "rotation" and dim == 1:
        return "rotation_euler", [2], math.pi / 180
    if name == "scale":
        return "scale", list(range(dim)), 1.0
    m = _DUMPED.match(name)
    if m and dim == 1:
        return m.group(1), [int(m.group(2))], 1.0
    return f'["{name}"]', list(range(dim)), 1.0


def _keys_exact(d: Description, fps: float, k: int, scale: float) -> list[dict] | None:
    """Component ``k`` of a value channel (its description ``d``) as Blender keys, or None where
    Blender cannot hold it."""
    if d.kind != "value" or d.values is None or d.discrete:  # a color interpolates in its own space: sampled
        return None
    t, v = d.times, d.values[:, k] * scale
    n = len(t)
    keys = [
        {
            "co": [float(t[i] * fps), float(v[i])],
            "interpolation": "LINEAR",
            "easing": "AUTO",
            "handle_left_type": "AUTO_CLAMPED",
            "handle_right_type": "AUTO_CLAMPED",
        }
        for i in range(n)
    ]
    if n == 1:
        return keys
    converted: set = set()
    c = d.coeffs[:, :, k] * scale
    left_types, right_types = d.handle_types
    for i in range(n - 1):
        mode, ease, h = d.modes[i], d.eases[i], t[i + 1] - t[i]
        if mode == "step" and ease is None:
            keys[i]["interpolation"] = "CONSTANT"
        elif mode == "linear":
            if ease is None:
                continue
            penner = _penner(ease)
            if penner is None:
                return None
            keys[i]["interpolation"], keys[i]["easing"] = penner
            for name in ("back", "amplitude", "period"):
                value = float(getattr(d.ease_params[i], name))
                keys[i][name] = value * fps if name == "period" else value  # a time: s -> frames
        elif ease is not None:
            return None  # an ease warping a curve's parameter: Blender has no such segment
        elif mode == "bezier":
            lx, ly, rx, ry = d.handles
            keys[i]["interpolation"] = "BEZIER"
            for j, side, hx, hy, kind in (
                (i, "right", rx, ry, right_types[i]),
                (i + 1, "left", lx, ly, left_types[i + 1]),
            ):
                keys[j][f"handle_{side}_type"] = kind.upper().replace("-", "_")
                keys[j][f"handle_{side}"] = [float(hx[j, k] * fps), float(hy[j, k] * scale)]
        else:  # a cubic in time: Bézier with free handles at thirds
            converted.update({(i, "right"), (i + 1, "left")})
            out_slope, in_slope = c[1, i] / h, (c[1, i] + 2 * c[2, i] + 3 * c[3, i]) / h
            keys[i]["interpolation"] = "BEZIER"
            keys[i]["handle_right_type"] = "FREE"
            keys[i]["handle_right"] = [float((t[i] + h / 3) * fps), float(v[i] + out_slope * h / 3)]
            keys[i + 1]["handle_left_type"] = "FREE"
            keys[i + 1]["handle_left"] = [float((t[i + 1] - h / 3) * fps), float(v[i + 1] - in_slope * h / 3)]
    last, ease = d.params["last_mode"], d.params["last_ease"]  # they steer a linear extrapolation, in Blender as here
    keys[-1]["interpolation"] = (
        "CONSTANT" if last == "step" else (_penner(ease) or ("LINEAR",))[0] if last == "linear" else "BEZIER"
    )
    for j in range(n):  # a key with a converted (free) handle: Blender would recompute an auto one beside it
        if (j, "left") in converted or (j, "right") in converted:
            for side, other in (("left", "right"), ("right", "left")):
                if f"handle_{side}" not in keys[j]:  # unused by any segment: along the other one
                    hx, hy = keys[j][f"handle_{other}"]
                    keys[j][f"handle_{side}"] = [2 * keys[j]["co"][0] - hx, 2 * keys[j]["co"][1] - hy]
                keys[j][f"handle_{side}_type"] = "FREE"
    return keys


def _extrapolation(d: Description) -> tuple[str, list | None] | None:
    before, after = d.extrapolation
    cyc = [CYCLES.get(before, "NONE"), CYCLES.get(after, "NONE")]
    plain = {e for e in (before, after) if e not in CYCLES}
    if len(plain) > 1:
        return None  # constant on one side, linear on the other: one extrapolation per F-curve in Blender
    return (plain.pop() if plain else "constant").upper(), cyc if cyc != ["NONE", "NONE"] else None


def export_blender(scene, tolerance: float = 1e-4) -> tuple[dict, list]:
    """The ``.blend.json`` document of ``scene`` and a report: (object, track, how, keys)."""
    if not tolerance > 0:
        raise InputError(f"the tolerance must be positive, got {tolerance!r}", "tolerance")
    fps, duration = scene.fps, scene.duration
    objects, report = [], []
    for obj in scene.objects:
        curves = []
        for name, tr in obj.tracks.items():
            d = tr.describe()
            if tr.kind == "orientation":
                times, values, worst = resample(tr, 0.0, duration, fps, tolerance, np.asarray(tr.times))
                for k in range(4):
                    curves.append(_sampled("rotation_quaternion", k, times, values[:, k], fps))
                report.append((obj.id, name, "resampled", len(times), worst))
                continue
            if tr.kind not in ("value", "color") or d.discrete:
                report.append((obj.id, name, "not exported", 0, None))
                continue
            dim = int(np.prod(tr.value_shape)) if tr.value_shape else 1
            path, indices, scale = _targets(name, dim)
            ends = _extrapolation(d) if d.values is not None else None
            exact = [_keys_exact(d, fps, k, scale) for k in range(dim)] if ends is not None else [None]
            if all(e is not None for e in exact):
                for k, keys in zip(indices, exact):
                    curves.append(
                        {
                            "data_path": path,
                            "array_index": k,
                            "extrapolation": ends[0],
                            "cycles": ends[1],
                            "auto_smoothing": SMOOTHING.get(d.smoothing, "NONE"),
                            "keys": keys,
                        }
                    )
                report.append((obj.id, name, "exact", len(tr.times), None))
                continue

            times, values, worst = resample_track(tr, duration, fps, tolerance, scale * np.eye(dim))
            for j, k in enumerate(indices):
                curves.append(_sampled(path, k, times, values[:, j], fps))
            report.append((obj.id, name, "resampled", len(times), worst))
        if curves:
            objects.append({"name": obj.id, "fcurves": curves})
    doc = {FORMAT: 1, "fps": fps, "frame_end": int(math.ceil(duration * fps)), "objects": objects}
    return doc, report


def _sampled(path: str, index: int, times, values, fps: float) -> dict:
    keys = [
        {
            "co": [float(t * fps), float(v)],
            "interpolation": "LINEAR",
            "easing": "AUTO",
            "handle_left_type": "VECTOR",
            "handle_right_type": "VECTOR",
        }
        for t, v in zip(times, values)
    ]
    return {
        "data_path": path,
        "array_index": index,
        "extrapolation": "CONSTANT",
        "cycles": None,
        "auto_smoothing": "NONE",
        "keys": keys,
    }

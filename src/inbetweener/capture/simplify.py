"""Dense keys back to few: every track of a scene reduced to the fewest keys that follow it within a
tolerance — a key on every frame, as Blender's glTF exporter, motion capture and our own resampling
write them, becomes a handful.

Number and vector tracks go through :mod:`inbetweener.capture.reduce` (greedy key insertion with
least-squares key values) under each candidate interpolator, Blender-style Bézier keys included,
and keep the one that needs the fewest keys; orientation tracks are reduced by angle, as slerp or
squad through some of their samples.  The error is measured against the original track on its
frames, its keys and the midpoints between them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass
class Reduced:
    """One track's fate: object, track, keys before and after, the interpolation chosen, worst error."""

    object: str
    track: str
    keys_before: int
    keys_after: int
    interpolation: str | None
    error: float | None


def _samples(tr, fps: float) -> np.ndarray:
    """The frames over the track's keys, its keys, and the midpoints between them all."""
    t0, t1 = float(tr.times[0]), float(tr.times[-1])
    frames = t0 + np.arange(int(np.floor((t1 - t0) * fps + 1e-9)) + 1) / fps
    t = np.unique(np.concatenate([tr.times, frames, [t1]]))
    # a key stored as float32 (glTF) lands a hair from its frame: one sample for both
    return t[np.concatenate([[True], np.diff(t) > 1e-6 * np.maximum(1.0, np.abs(t[1:]))])]


def _check(t):
    return np.unique(np.concatenate([t, (t[:-1] + t[1:]) / 2]))


def _value_track(spec: dict, tr, fps: float, tolerance: float):
    from ..capture.reduce import WITH_BEZIER, reduce_keys_auto

    t = _samples(tr, fps)
    v = np.asarray(tr(t), dtype=float).reshape(len(t), -1)
    mode, new, chosen, key_values = reduce_keys_auto(t, v, tolerance, candidates=WITH_BEZIER)
    check = _check(t)
    err = float(
        np.linalg.norm(
            np.asarray(new(check)).reshape(len(check), -1) - np.asarray(tr(check)).reshape(len(check), -1), axis=1
        ).max()
    )
    from ..channels.value import handle

    scalar = tr.value_shape == ()
    keys = []
    for k in new.keys:
        v = k.get("v")
        key = {"t": k.get("t"), "v": v if not scalar else float(np.asarray(v).reshape(-1)[0])}
        handles = {
            side: {"type": "free", "dt": h[1], "dv": h[2]}
            for side in ("left", "right")
            if (h := handle(k, side)) is not None
        }
        if handles:
            key["handles"] = handles
        keys.append(key)
    out = {"keys": keys, "interpolation": mode}
    if "extrapolation" in spec:
        out["extrapolation"] = spec["extrapolation"]
    return out, mode, err


def _orientation_track(spec: dict, tr, fps: float, tolerance: float):
    from ..channels.orientation import OrientationChannel
    from ..rotation import quaternion as qt

    t = _samples(tr, fps)
    q = tr(t)
    check = _check(t)
    truth = tr(check)

    angle = qt.angle_between

    best = None
    # slerp through some of the samples, or glTF's cubic on the components: values and slopes fitted
    # as a Bézier curve in R^4 (within half the tolerance: a rotation turns twice its quaternion's
    # error), then normalized; tightened until the angle is within the tolerance
    chosen = np.array([0, len(t) - 1])
    while True:
        fit = OrientationChannel(t[chosen], q[chosen], "slerp")
        e = angle(fit(t), q)
        worst = int(np.argmax(e))
        if e[worst] <= tolerance or worst in chosen:
            break
        chosen = np.sort(np.append(chosen, worst))
    keys = [{"t": float(t[i]), "quat": [float(x) for x in q[i]]} for i in chosen]
    best = ((len(chosen), float(angle(fit(check), truth).max())), "slerp", keys)
    from ..capture.reduce import reduce_keys

    component = tolerance / 2
    for _ in range(4):
        _, idx, kv = reduce_keys(t, q, "bezier", component, best[0][0])
        fit = OrientationChannel(
            t[idx], kv[:, :4], "cubic", key_fields={"in_tangent": kv[:, 4:], "out_tangent": kv[:, 4:]}
        )
        err = float(angle(fit(check), truth).max())
        if err <= tolerance:
            if (len(idx), err) < best[0]:
                keys = [
                    {
                        "t": float(t[i]),
                        "quat": [float(x) for x in kv[k, :4]],
                        "in_tangent": [float(x) for x in kv[k, 4:]],
                        "out_tangent": [float(x) for x in kv[k, 4:]],
                    }
                    for k, i in enumerate(idx)
                ]
                best = ((len(idx), err), "cubic", keys)
            break
        component /= 2
    (_, err), mode, keys = best
    out = {"type": "orientation", "keys": keys, "interpolation": mode}
    if "extrapolation" in spec:
        out["extrapolation"] = spec["extrapolation"]
    return out, mode, err


def simplify(scene, tolerance: float):
    """(the simplified scene model, a :class:`Reduced` per track) of a compiled ``scene``; ``tolerance``
    is absolute, in each track's units (radians for orientations)."""
    from ..scene.io import document_objects, dump, parse_scene

    if not tolerance > 0:
        raise InputError(f"the tolerance must be positive, got {tolerance!r}", "tolerance")
    doc = dump(scene)
    report = []
    for spec_obj, obj in zip(document_objects(doc), scene.objects):
        for name, spec in list(spec_obj.get("tracks", {}).items()):
            tr = obj.tracks.get(name)
            before = len(spec.get("keys", []))
            keyed = tr is not None and tr.describe().values is not None
            if keyed and tr.kind == "value" and not tr.describe().discrete and before > 2:
                new, mode, err = _value_track(spec, tr, scene.fps, tolerance)
            elif keyed and tr.kind == "orientation" and before > 2:
                new, mode, err = _orientation_track(spec, tr, scene.fps, tolerance)
            else:
                report.append(Reduced(obj.id, name, before, before, None, None))
                continue
            if len(new["keys"]) >= before:
                report.append(Reduced(obj.id, name, before, before, None, None))
                continue
            spec_obj["tracks"][name] = new
            report.append(Reduced(obj.id, name, before, len(new["keys"]), mode, err))
    return parse_scene(doc), report

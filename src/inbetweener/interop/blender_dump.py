"""Blender's F-curves out as an inbetweener scene file — run by Blender, not imported by inbetweener.

    blender -b file.blend --python blender_dump.py -- -o scene.json
    python blender_dump.py file.blend -o scene.json        # with the bpy module

Every action assigned to an object (Blender >= 4.4's slotted actions: layers, strips, channel
bags) becomes an object named after the Blender object, with one track per F-curve named
``data_path[array_index]`` (``location[0]``).  Each key keeps ``co`` (frame -> seconds at the
scene's fps), both handles with their types (coordinates for free and aligned ones; Blender
computes the others, and so does inbetweener, the same way), ``interpolation``, ``easing`` and
``back`` / ``amplitude`` / ``period``; each curve its ``extrapolation``, ``auto_smoothing`` and a
Cycles modifier's modes.  Only the standard library and bpy are used: Blender's Python has no
inbetweener.
"""

import json
import sys

PENNER = ("SINE", "QUAD", "CUBIC", "QUART", "QUINT", "EXPO", "CIRC", "BACK", "ELASTIC", "BOUNCE")
EASING = {"EASE_IN": "-in", "EASE_OUT": "-out", "EASE_IN_OUT": "-in-out", "AUTO": ""}
CYCLES = {"REPEAT": "cycle", "REPEAT_OFFSET": "cycle-offset", "MIRROR": "ping-pong"}
SMOOTHING = {"NONE": "none", "CONT_ACCEL": "continuous-acceleration"}


def _handle(kind: str, side_xy, key_xy, fps: float) -> dict:
    out = {"type": kind.lower().replace("_", "-")}
    if kind in ("FREE", "ALIGNED"):
        out["dt"] = (side_xy[0] - key_xy[0]) / fps
        out["dv"] = side_xy[1] - key_xy[1]
    return out


def _track(fc, fps: float) -> dict:
    keys = []
    for kp in fc.keyframe_points:
        key = {"t": kp.co[0] / fps, "v": kp.co[1]}
        interp = kp.interpolation
        if interp == "CONSTANT":
            key["interpolation"] = "step"
        elif interp == "LINEAR":
            key["interpolation"] = "linear"
        elif interp in PENNER:
            key["interpolation"] = "linear"
            key["ease"] = interp.lower() + EASING[kp.easing]
            key.update(
                back=kp.back, amplitude=kp.amplitude, period=kp.period / fps
            )  # the period is a time: frames -> s
        else:
            key["interpolation"] = "bezier"
        key["handles"] = {
            "left": _handle(kp.handle_left_type, kp.handle_left, kp.co, fps),
            "right": _handle(kp.handle_right_type, kp.handle_right, kp.co, fps),
        }
        keys.append(key)
    if keys:  # no segment leaves the last key: its easing shapes nothing (a linear key, for extrapolation)
        for name in ("ease", "back", "amplitude", "period"):
            keys[-1].pop(name, None)
    track = {"keys": keys, "smoothing": SMOOTHING.get(fc.auto_smoothing, "none")}
    ends = [fc.extrapolation.lower()] * 2
    for mod in fc.modifiers:
        if mod.type == "CYCLES" and not mod.mute:
            for side, mode in enumerate((mod.mode_before, mod.mode_after)):
                if mode in CYCLES:
                    ends[side] = CYCLES[mode]
            repeats = {mod.mode_before, mod.mode_after} <= {"REPEAT", "REPEAT_OFFSET"}
            if fc.extrapolation == "LINEAR" and not repeats and keys:
                # Blender computes the end keys' automatic handles for the curve's own (linear)
                # extrapolation, which the cycles hide: those handles go over as they are, free
                for kp, key in ((fc.keyframe_points[0], keys[0]), (fc.keyframe_points[-1], keys[-1])):
                    for side, xy in (("left", kp.handle_left), ("right", kp.handle_right)):
                        key["handles"][side] = _handle("FREE", xy, kp.co, fps)
    track["extrapolation"] = ends[0] if ends[0] == ends[1] else {"before": ends[0], "after": ends[1]}
    if keys and ends[1] != "linear":  # the last key's interpolation acts only on a linear extrapolation
        keys[-1].pop("interpolation", None)
    return track


def _fcurves(obj):
    """The F-curves of an object's action: the slot's channel bag (Blender >= 4.4), else the action's own."""
    ad = obj.animation_data
    if ad is None or ad.action is None:
        return []
    action = ad.action
    slot = getattr(ad, "action_slot", None)
    if slot is not None and hasattr(action, "layers"):
        curves = []
        for layer in action.layers:
            for strip in layer.strips:
                bag = strip.channelbag(slot)
                if bag is not None:
                    curves.extend(bag.fcurves)
        return curves
    return list(getattr(action, "fcurves", []))


def dump(bpy) -> dict:
    """The scene document of the open .blend file."""
    scene = bpy.context.scene
    fps = scene.render.fps / scene.render.fps_base
    objects = []
    for obj in bpy.data.objects:
        curves = _fcurves(obj)
        if not curves:
            continue
        tracks = {}
        for fc in curves:
            if len(fc.keyframe_points):
                tracks[f"{fc.data_path}[{fc.array_index}]"] = _track(fc, fps)
        objects.append({"id": obj.name, "tracks": tracks})
    return {
        "inbetweener": 1,
        "name": bpy.data.filepath or "blender",
        "fps": fps,
        "duration": max(scene.frame_end / fps, 1e-3),
        "objects": objects,
    }


def main(argv) -> int:
    args = argv[argv.index("--") + 1 :] if "--" in argv else argv[1:]
    out, blend = None, None
    while args:
        a = args.pop(0)
        if a in ("-o", "--output"):
            out = args.pop(0)
        else:
            blend = a
    import bpy

    if blend is not None:
        bpy.ops.wm.open_mainfile(filepath=blend)
    text = json.dumps(dump(bpy), indent=2) + "\n"
    if out is None:
        sys.stdout.write(text)
    else:
        with open(out, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

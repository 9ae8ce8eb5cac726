"""Run by Blender's Python (bpy): make a .blend whose object carries F-curves of every kind — Bézier
keys with every handle type, constant and linear keys, Penner easings, linear extrapolation, a
Cycles modifier, continuous-acceleration smoothing (not with cycles and auto-clamped ends, a known gap: see the README)
— save it, and print each F-curve's values at
the frames given (JSON on stdin: {"blend": PATH, "frames": [...]}).  The dump of that file is
then compared with these values."""

import json
import sys

import bpy

spec = json.load(sys.stdin)
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps, scene.frame_start, scene.frame_end = 24, 1, 120
ob = bpy.data.objects.new("Rig", None)
scene.collection.objects.link(ob)
action = bpy.data.actions.new("RigAction")
slot = action.slots.new(id_type="OBJECT", name="Rig")
ob.animation_data_create()
ob.animation_data.action = action
ob.animation_data.action_slot = slot
layer = action.layers.new("Layer")
strip = layer.strips.new(type="KEYFRAME")
bag = strip.channelbag(slot, ensure=True)

CURVES = [
    # data_path, index, keys (frame, value, interpolation, easing, left (type, dx, dy), right), extrapolation,
    # cycles, smoothing
    (
        "location",
        0,
        [
            (1, 0.0, "BEZIER", "AUTO", ("AUTO_CLAMPED",), ("AUTO_CLAMPED",)),
            (30, 2.5, "BEZIER", "AUTO", ("FREE", -8, 1.0), ("FREE", 5, -2.0)),
            (60, -1.0, "BEZIER", "AUTO", ("VECTOR",), ("ALIGNED", 10, 0.5)),
            (100, 1.5, "BEZIER", "AUTO", ("AUTO",), ("AUTO",)),
        ],
        "LINEAR",
        None,
        "CONT_ACCEL",
    ),
    (
        "location",
        1,
        [
            (1, 1.0, "CONSTANT", "AUTO", None, None),
            (20, 3.0, "LINEAR", "AUTO", None, None),
            (50, -2.0, "BACK", "EASE_OUT", None, None),
            (80, 0.5, "ELASTIC", "EASE_IN_OUT", None, None),
            (110, 2.0, "SINE", "AUTO", None, None),
        ],
        "CONSTANT",
        None,
        "NONE",
    ),
    (
        "location",
        2,
        [
            (5, 0.0, "BEZIER", "AUTO", ("AUTO_CLAMPED",), ("AUTO_CLAMPED",)),
            (25, 1.0, "BEZIER", "AUTO", ("AUTO_CLAMPED",), ("AUTO_CLAMPED",)),
            (45, 0.2, "BEZIER", "AUTO", ("AUTO_CLAMPED",), ("AUTO_CLAMPED",)),
        ],
        "CONSTANT",
        ("REPEAT_OFFSET", "REPEAT"),
        "NONE",
    ),
    (
        "rotation_euler",
        2,
        [
            (1, 0.0, "BOUNCE", "EASE_OUT", None, None),
            (40, 3.0, "QUAD", "EASE_IN", None, None),
            (70, 1.0, "BEZIER", "AUTO", ("AUTO_CLAMPED",), ("AUTO_CLAMPED",)),
            (90, 2.0, "LINEAR", "AUTO", None, None),
        ],
        "LINEAR",
        ("MIRROR", "MIRROR"),
        "NONE",
    ),
]
for path, index, keys, extrapolation, cycles, smoothing in CURVES:
    fc = bag.fcurves.new(path, index=index)
    fc.auto_smoothing = smoothing
    fc.extrapolation = extrapolation
    if cycles:
        mod = fc.modifiers.new("CYCLES")
        mod.mode_before, mod.mode_after = cycles
    fc.keyframe_points.add(len(keys))
    for kp, (frame, value, interp, easing, left, right) in zip(fc.keyframe_points, keys):
        kp.co = (frame, value)
        kp.interpolation, kp.easing = interp, easing
        for name, default in (("back", 1.70158), ("amplitude", 0.8), ("period", 4.1)):
            setattr(kp, name, default)
    for kp, (frame, value, interp, easing, left, right) in zip(fc.keyframe_points, keys):
        for side, h in (("left", left), ("right", right)):
            h = h or ("AUTO_CLAMPED",)
            setattr(kp, f"handle_{side}_type", h[0])
            if h[0] in ("FREE", "ALIGNED"):
                setattr(kp, f"handle_{side}", (frame + h[1], value + h[2]))
    fc.update()
bpy.ops.wm.save_as_mainfile(filepath=spec["blend"])
out = {f"{fc.data_path}[{fc.array_index}]": [fc.evaluate(f) for f in spec["frames"]] for fc in bag.fcurves}
json.dump(out, sys.stdout)

"""Evaluate F-curves in Blender (bpy) as a test oracle.

Run as a script: reads a JSON list of curve specs on stdin, prints a JSON list of value
lists.  A spec: {"keys": [{"t", "v", "interpolation", "easing", "back", "amplitude",
"period", "left": [type, dt, dv], "right": [type, dt, dv]}], "extrapolation":
"CONSTANT"|"LINEAR", "cycles": null | [before_mode, after_mode], "times": [...]}.
"""

import json
import sys


def _fcurve(action, slot, index):
    layer = action.layers[0] if action.layers else action.layers.new("layer")
    strip = layer.strips[0] if layer.strips else layer.strips.new(type="KEYFRAME")
    bag = strip.channelbag(slot, ensure=True)
    return bag.fcurves.new("location", index=index)


def evaluate(specs):
    import bpy

    action = bpy.data.actions.new("oracle")
    slot = action.slots.new(id_type="OBJECT", name="oracle")
    out = []
    for n, spec in enumerate(specs):
        fc = _fcurve(action, slot, n)
        fc.auto_smoothing = spec.get("auto_smoothing", "CONT_ACCEL")  # Blender's default for new curves
        fc.extrapolation = spec.get("extrapolation", "CONSTANT")
        if spec.get("cycles"):  # before the keys, so that no handle is ever computed without the cycle
            mod = fc.modifiers.new("CYCLES")
            mod.mode_before, mod.mode_after = spec["cycles"]
        keys = spec["keys"]
        fc.keyframe_points.add(len(keys))
        for kp, k in zip(fc.keyframe_points, keys):
            kp.co = (k["t"], k["v"])
            kp.interpolation = k.get("interpolation", "BEZIER")
            kp.easing = k.get("easing", "AUTO")
            # keyframe_points.add() leaves these at 0; use what inserting a key in Blender gives
            for name, default in (("back", 1.70158), ("amplitude", 0.8), ("period", 4.1)):
                setattr(kp, name, k.get(name, default))
            kp.select_control_point = kp.select_left_handle = kp.select_right_handle = True
        for kp, k in zip(fc.keyframe_points, keys):
            lt, ldt, ldv = k.get("left", ["AUTO_CLAMPED", 0, 0])
            rt, rdt, rdv = k.get("right", ["AUTO_CLAMPED", 0, 0])
            kp.handle_left_type = lt
            kp.handle_right_type = rt
            if lt in ("FREE", "ALIGNED"):
                kp.handle_left = (k["t"] + ldt, k["v"] + ldv)
            if rt in ("FREE", "ALIGNED"):
                kp.handle_right = (k["t"] + rdt, k["v"] + rdv)
        fc.update()
        out.append(
            {
                "values": [fc.evaluate(x) for x in spec["times"]],
                "handles": [[list(kp.handle_left), list(kp.handle_right)] for kp in fc.keyframe_points],
            }
        )
    return out


if __name__ == "__main__":
    json.dump(evaluate(json.load(sys.stdin)), sys.stdout)

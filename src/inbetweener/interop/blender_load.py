"""Rebuild the F-curves of an ``inbetweener export SCENE -o scene.blend.json`` in Blender — run by
Blender, not imported by inbetweener:

    blender -b --python blender_load.py -- scene.blend.json -o scene.blend
    python blender_load.py scene.blend.json -o scene.blend        # with the bpy module

Each object of the document becomes an empty with a slotted action (Blender >= 4.4: a layer, a
keyframe strip, the slot's channel bag) holding its F-curves, keys, handles, easing, extrapolation
and Cycles modifiers; the scene gets the document's fps and frame range.  Only the standard library
and bpy are used.
"""

import json
import sys


def build(bpy, doc: dict) -> dict:
    """Make the document's objects and F-curves in the current Blender file; returns {name: object}."""
    if doc.get("inbetweener-blender") != 1:
        raise ValueError("not an inbetweener Blender export (inbetweener-blender: 1)")
    scene = bpy.context.scene
    fps = float(doc["fps"])
    scene.render.fps, scene.render.fps_base = round(fps), round(fps) / fps
    scene.frame_start, scene.frame_end = 0, max(1, int(doc["frame_end"]))
    made = {}
    for spec in doc["objects"]:
        ob = bpy.data.objects.new(spec["name"], None)
        scene.collection.objects.link(ob)
        action = bpy.data.actions.new(f"{spec['name']}Action")
        slot = action.slots.new(id_type="OBJECT", name=spec["name"])
        ob.animation_data_create()
        ob.animation_data.action = action
        ob.animation_data.action_slot = slot
        bag = action.layers.new("Layer").strips.new(type="KEYFRAME").channelbag(slot, ensure=True)
        for c in spec["fcurves"]:
            if c["data_path"].startswith('["'):  # a custom property: it must exist to be animated
                prop = c["data_path"][2:-2]
                if prop not in ob:
                    width = 1 + max(cc["array_index"] for cc in spec["fcurves"] if cc["data_path"] == c["data_path"])
                    ob[prop] = 0.0 if width == 1 else [0.0] * width
            fc = bag.fcurves.new(c["data_path"], index=c["array_index"])
            fc.auto_smoothing = c.get("auto_smoothing", "NONE")
            fc.extrapolation = c.get("extrapolation", "CONSTANT")
            if c.get("cycles"):  # before the keys, so that no handle is computed without the cycle
                mod = fc.modifiers.new("CYCLES")
                mod.mode_before, mod.mode_after = c["cycles"]
            keys = c["keys"]
            fc.keyframe_points.add(len(keys))
            for kp, k in zip(fc.keyframe_points, keys):
                kp.co = k["co"]
                kp.interpolation = k.get("interpolation", "BEZIER")
                kp.easing = k.get("easing", "AUTO")
                for name, default in (("back", 1.70158), ("amplitude", 0.8), ("period", 4.1)):
                    setattr(kp, name, k.get(name, default))
            for kp, k in zip(fc.keyframe_points, keys):
                for side in ("left", "right"):
                    kind = k.get(f"handle_{side}_type", "AUTO_CLAMPED")
                    setattr(kp, f"handle_{side}_type", kind)
                    if kind in ("FREE", "ALIGNED") and f"handle_{side}" in k:
                        setattr(kp, f"handle_{side}", k[f"handle_{side}"])
            fc.update()
        made[spec["name"]] = ob
    return made


def main(argv) -> int:
    args = argv[argv.index("--") + 1 :] if "--" in argv else argv[1:]
    source, out = None, None
    while args:
        a = args.pop(0)
        if a in ("-o", "--output"):
            out = args.pop(0)
        else:
            source = a
    import bpy

    with open(source) as f:
        doc = json.load(f)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    build(bpy, doc)
    if out:
        bpy.ops.wm.save_as_mainfile(filepath=out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""Run by Blender's Python (bpy): rebuild an inbetweener .blend.json export with the shipped loader
(src/inbetweener/interop/blender_load.py) and print every F-curve's values at the frames given.
stdin: {"doc": {...}, "frames": [...]}; stdout: {object: {"data_path[index]": [values]}}."""

import json
import sys
from pathlib import Path

import bpy

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "src" / "inbetweener" / "interop"))
import blender_load  # noqa: E402

spec = json.load(sys.stdin)
bpy.ops.wm.read_factory_settings(use_empty=True)
made = blender_load.build(bpy, spec["doc"])
out = {}
for name, ob in made.items():
    bag = ob.animation_data.action.layers[0].strips[0].channelbag(ob.animation_data.action_slot)
    out[name] = {f"{fc.data_path}[{fc.array_index}]": [fc.evaluate(f) for f in spec["frames"]] for fc in bag.fcurves}
json.dump(out, sys.stdout)

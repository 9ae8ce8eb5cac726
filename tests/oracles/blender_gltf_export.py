"""Run by Blender's Python (the bpy wheel): key an empty's location and rotation at four frames
(Bézier F-curves, Blender's defaults), and export glTF with Blender's own exporter, which samples
every frame (240 keys per channel).  Usage: python blender_gltf_export.py OUT.glb"""

import sys

import bpy

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.frame_start, scene.frame_end, scene.render.fps = 1, 240, 24
ob = bpy.data.objects.new("Cube", None)
scene.collection.objects.link(ob)
for frame, location, rotation in [
    (1, (0, 0, 0), (0, 0, 0)),
    (80, (2, 1, 0), (0.5, 0, 1.0)),
    (160, (3, -1, 1), (1.0, 0.3, 2.5)),
    (240, (0, 0, 2), (0.2, 0.1, 4.0)),
]:
    ob.location, ob.rotation_euler = location, rotation
    ob.keyframe_insert("location", frame=frame)
    ob.keyframe_insert("rotation_euler", frame=frame)
bpy.ops.export_scene.gltf(filepath=sys.argv[1], export_format="GLB", export_animations=True)

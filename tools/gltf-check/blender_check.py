# Imports a crowd .glb/.gltf written by `troupe crowd export --gltf` into
# Blender (its own glTF importer) and checks it against the scene: one
# armature and one action per exported character, every root joint at the
# middle of its life on its path point (Blender x, y = ground x, −y: glTF
# is Y up, Blender Z up), and each armature hidden (scale 0) outside its life.
#   blender -b --python blender_check.py -- CROWD.glb SCENE.json
import json
import sys

import bpy

glb, scene_file = sys.argv[sys.argv.index("--") + 1:]
scene = json.load(open(scene_file))
bpy.ops.wm.read_factory_settings(use_empty=True)
fps = 30
bpy.context.scene.render.fps = fps  # the importer turns seconds into frames at the scene's rate
bpy.ops.import_scene.gltf(filepath=glb)
first = min(c["start_frame"] for c in scene["characters"] if ("character_%d" % c["id"]) in bpy.data.objects)
sc = bpy.context.scene
characters, worst, visibility_errors = 0, 0.0, 0
for ch in scene["characters"]:
    arm = bpy.data.objects.get("character_%d" % ch["id"])
    if arm is None:
        continue
    characters += 1
    root = arm.pose.bones[0]
    k = len(ch["path"]) // 2
    sc.frame_set(ch["start_frame"] + k - first)  # Blender frame f is f / fps seconds into the animation
    w = arm.matrix_world @ root.head
    worst = max(worst, ((w.x - ch["path"][k][0]) ** 2 + (w.y + ch["path"][k][1]) ** 2) ** 0.5)
    if abs(arm.matrix_world.to_scale().x - 1) > 1e-6:
        visibility_errors += 1
    for f in (ch["start_frame"] - first - 1, ch["start_frame"] + len(ch["path"]) - first):
        if f < 0 or f > sc.frame_end:
            continue
        sc.frame_set(f)
        if arm.matrix_world.to_scale().x > 1e-6:
            visibility_errors += 1
arms = sum(1 for o in bpy.data.objects if o.type == "ARMATURE")
print("Blender %s: %s: %d armatures, %d actions; root joint vs path at mid-life: largest distance %.3f cm; "
      "visibility errors: %d" % (bpy.app.version_string, glb, arms, len(bpy.data.actions), 100 * worst, visibility_errors))
ok = characters > 0 and arms == characters and worst < 1e-3 and visibility_errors == 0
sys.exit(0 if ok else 1)

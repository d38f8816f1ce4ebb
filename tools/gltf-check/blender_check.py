# Imports a crowd .glb/.gltf written by `troupe crowd export --gltf` into
# Blender (its own glTF importer) and checks it against the scene: one
# armature, one skinned body mesh and one action per exported character,
# every root joint at the middle of its life on its path point (glTF is
# Y up with the scene's (x, y) on (X, −Z), Blender Z up with glTF (X, −Z)
# on its (x, y): Blender x, y = scene x, y), each armature hidden (scale 0)
# outside its life, and the framing a viewer does ("View All": the box
# around the evaluated, skinned meshes) at the middle of the animation
# equal to the scene's extent at that frame (the path points of the
# characters alive then and, for the others, the first path point they
# shrink to while hidden) within a body's size.
#   blender -b --python blender_check.py -- CROWD.glb SCENE.json
import json
import struct
import sys

import bpy
from mathutils import Vector

glb, scene_file = sys.argv[sys.argv.index("--") + 1:]
scene = json.load(open(scene_file))


def gltf_json(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        length = struct.unpack_from("<I", data, 12)[0]
        return json.loads(data[20:20 + length])
    return json.loads(data)


extras = gltf_json(glb)["extras"]
first, fps = extras["first_frame"], extras["fps"]  # the scene frame at the animation's start
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = round(fps)  # the importer turns seconds into frames at the scene's rate
# Shading "Smooth": the default "Normals" mode of Debian 12's Blender 3.4.1
# importer uses numpy's np.bool, which the packaged numpy 1.24 no longer
# has, and fails on any mesh.
bpy.ops.import_scene.gltf(filepath=glb, import_shading="SMOOTH")
sc = bpy.context.scene
characters, worst, visibility_errors, bodies = 0, 0.0, 0, 0
exported = []
for ch in scene["characters"]:
    arm = bpy.data.objects.get("character_%d" % ch["id"])
    if arm is None:
        continue
    exported.append(ch)
    characters += 1
    body = bpy.data.objects.get("character_%d_body" % ch["id"])
    if body is not None and body.type == "MESH" and any(m.type == "ARMATURE" and m.object == arm
                                                        for m in body.modifiers):
        bodies += 1
    root = arm.pose.bones[0]
    k = len(ch["path"]) // 2
    sc.frame_set(ch["start_frame"] + k - first)  # Blender frame f is f / fps seconds into the animation
    w = arm.matrix_world @ root.head
    worst = max(worst, ((w.x - ch["path"][k][0]) ** 2 + (w.y - ch["path"][k][1]) ** 2) ** 0.5)
    if abs(arm.matrix_world.to_scale().x - 1) > 1e-6:
        visibility_errors += 1
    for f in (ch["start_frame"] - first - 1, ch["start_frame"] + len(ch["path"]) - first):
        if f < 0 or f > sc.frame_end:
            continue
        sc.frame_set(f)
        if arm.matrix_world.to_scale().x > 1e-6:
            visibility_errors += 1

# Framing at the middle of the animation.
mid = (min(c["start_frame"] for c in exported) + max(c["start_frame"] + len(c["path"]) for c in exported)) // 2
sc.frame_set(mid - first)
depsgraph = bpy.context.evaluated_depsgraph_get()
lo, hi = Vector((1e30,) * 3), Vector((-1e30,) * 3)
for o in bpy.data.objects:
    if o.type != "MESH":
        continue
    e = o.evaluated_get(depsgraph)
    for corner in e.bound_box:
        p = e.matrix_world @ Vector(corner)
        lo, hi = Vector(map(min, lo, p)), Vector(map(max, hi, p))
points = [c["path"][mid - c["start_frame"]] if 0 <= mid - c["start_frame"] < len(c["path"]) else c["path"][0]
          for c in exported]
ext_lo = [min(p[i] for p in points) for i in (0, 1)]
ext_hi = [max(p[i] for p in points) for i in (0, 1)]
body_size = 1.0  # m: how far a body reaches beyond its root joint on the ground
eps = 1e-3  # m: float32 positions
framing_ok = hi.x >= lo.x and hi.z - lo.z > 1.0
for i in (0, 1):  # Blender x, y = scene x, y
    framing_ok = (framing_ok and ext_lo[i] - body_size <= lo[i] <= ext_lo[i] + eps
                  and ext_hi[i] - eps <= hi[i] <= ext_hi[i] + body_size)
framing_ok = framing_ok and -0.2 <= lo.z <= 0.2 and 1.3 <= hi.z <= 2.2
arms = sum(1 for o in bpy.data.objects if o.type == "ARMATURE")
print("Blender %s: %s: %d armatures, %d skinned bodies, %d actions; root joint vs path at mid-life: largest "
      "distance %.3f cm; visibility errors: %d; framing at frame %d: x %.2f…%.2f, y %.2f…%.2f, height %.2f…%.2f m "
      "(scene x %.2f…%.2f, y %.2f…%.2f m): %s"
      % (bpy.app.version_string, glb, arms, bodies, len(bpy.data.actions), 100 * worst, visibility_errors, mid,
         lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, ext_lo[0], ext_hi[0], ext_lo[1], ext_hi[1],
         "ok" if framing_ok else "Error: does not match the scene"))
ok = (characters > 0 and arms == characters and bodies == characters and worst < 1e-3 and visibility_errors == 0
      and framing_ok)
sys.exit(0 if ok else 1)

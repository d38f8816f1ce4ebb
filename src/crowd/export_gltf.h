// glTF 2.0 export of a crowd: every character as a skinned, animated body
// in one file (docs/crowd.md, "Outputs") that the Khronos glTF Validator
// passes with no error and no warning.
//
// Axes. glTF is right-handed, Y up, metres. The scene's ground point
// (x, y) is glTF (X, −Z): seen from above (+Y, with +X to the right) the
// layout is the scene's, as `crowd render` draws it, not mirrored. The
// clips (full_body.h) put the scene's (x, y) on the BVH's (X, Z), so each
// frame the root joint's ground position (X, Z) is written as (X, −Z) and
// the body is turned about the vertical through the root joint by twice
// the angle θ of its direction of travel (the root's ground tangent from
// the frame before to the frame after; where it stands still, the last
// direction before, else the first after; 0 if it never moves): a body
// that travels at θ from +X toward +Z in the clip travels at −θ, i.e. at
// the scene's own angle, and stays a body, not its mirror image (its left
// foot is still on its left). The BVH and CSV exports keep their own
// conventions (export_bvh.h, export_csv.h).
//
// Layout:
//   - one scene whose root nodes are, per character, "character_<id>" and
//     "character_<id>_body". "character_<id>" stands on the ground under
//     the character's first position (its translation; no rotation) and is
//     the parent of its skeleton's node hierarchy: one node per joint,
//     "c<id>_<joint name>", posed as in the character's first frame (a
//     joint without a translation channel at its rest offset);
//   - one skin per character over its joint nodes, inverse bind matrices
//     from the rest pose (the skeleton's offsets, no rotations);
//   - one mesh per skeleton (the same joint names, parents and offsets),
//     shared by every character of that skeleton through its own skin,
//     on the node "character_<id>_body": a stand-in body of capsules
//     around the bones (body_mesh in export_gltf.cpp), every vertex bound
//     to one joint (JOINTS_0, WEIGHTS_0 = 1), with normals, one material;
//   - one animation "crowd" with, per character, one time accessor (its
//     frames' scene times, 1 / fps apart, in seconds from the animation's
//     start: one frame before the earliest exported character's first
//     frame, recorded as extras.first_frame) and per joint a rotation
//     channel and, for the root joint and where a joint's translation is
//     not its rest offset (to 1e-3 cm) in every frame, a translation
//     channel; LINEAR interpolation, rotations kept in one hemisphere from
//     frame to frame;
//   - every character is hidden outside its time span: its
//     "character_<id>" node has a scale channel (STEP) that is 0 from the
//     animation's start, 1 from its first frame and 0 again from the frame
//     after its last (the animation ends one frame after the latest
//     character's last frame, so every character has both hide keys); a
//     hidden body shrinks to a point on the ground under its first
//     position;
//   - metres (the clips' cm ÷ 100); floats, unsigned bytes or shorts for
//     JOINTS_0 and unsigned shorts or ints for indices, in one buffer
//     (base64 inside the .gltf, or the binary chunk of a .glb) cut into
//     bufferViews of one kind each: inverse bind matrices, animation
//     times, animation values, and per mesh one per vertex attribute
//     (target ARRAY_BUFFER) and one for its indices (ELEMENT_ARRAY_BUFFER),
//     each starting on a multiple of 4 bytes; min and max on every
//     animation time accessor and on POSITION.
#pragma once

#include <string>
#include <vector>

#include "motion/clip.h"

namespace troupe::crowd {

struct GltfCharacter {
  long id = 0;
  int start_frame = 0;                 // scene frame of the clip's frame 0
  const motion::Clip* clip = nullptr;  // full-body motion (cm, Y up), frames at the scene fps
};

enum class GltfContainer { gltf, glb };

// The file's bytes. Throws base::Error for no characters, a character
// without a clip or without frames, a non-finite value, or fps not
// positive.
std::string make_gltf(const std::vector<GltfCharacter>& characters, double fps, GltfContainer container);

// The container a file name asks for: .gltf or .glb (any case). Throws
// base::Error naming the file for another extension.
GltfContainer gltf_container_for(const std::string& path);

// Writes make_gltf atomically to `path`, in gltf_container_for(path).
void save_gltf(const std::vector<GltfCharacter>& characters, double fps, const std::string& path);

}  // namespace troupe::crowd

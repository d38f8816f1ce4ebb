// glTF 2.0 export of a crowd: every character as an animated skeleton in
// one file (docs/crowd.md, "Outputs").
//
// Layout:
//   - one scene whose root nodes are the characters, "character_<id>"
//     (no transform), each the parent of its skeleton's node hierarchy:
//     one node per joint, "c<id>_<joint name>", its default translation
//     the joint's rest offset and no rotation;
//   - one skin per character over its joint nodes, inverse bind matrices
//     from that rest pose (no mesh: viewers show the skeleton — Blender
//     makes an armature of it);
//   - one animation "crowd" with, per character, one time accessor (the
//     frames' scene times, seconds from the first frame of the earliest
//     exported character, 1 / fps apart) and per joint a rotation channel
//     and, where the joint's translation is not its rest offset (to
//     1e-3 cm) in every frame, a translation channel; LINEAR interpolation, rotations kept in
//     one hemisphere from frame to frame;
//   - a character is hidden outside its time span: where the export spans
//     frames before its first or after its last, its root node has a
//     scale channel (STEP) that is 0 there and 1 while it is in the scene;
//   - metres (the clips' cm ÷ 100), Y up, as glTF wants; all data float32
//     in one buffer: base64 inside the .gltf, or the binary chunk of a .glb.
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

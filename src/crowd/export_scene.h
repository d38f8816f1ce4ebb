// Exporting a scene (shared by `troupe crowd export` and the
// editor's Export): the selected characters' full-body motion re-synthesised
// along their paths and time tracks (full_body.h) as one BVH each and/or
// one glTF of all, and their positions per scene frame as CSV; every output
// is sampled by the time tracks (time_track.h).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "crowd/clip_variety.h"
#include "crowd/full_body.h"
#include "crowd/locomotion.h"
#include "crowd/scene.h"

namespace troupe::crowd {

// The analysed locomotion clips of a data folder, each read once; the
// whole library only when a character has no clip (a clip the library
// holds is then taken from it).
class ClipSource {
 public:
  explicit ClipSource(std::string data_dir, LocomotionOptions options = {})
      : data_dir_(std::move(data_dir)), options_(options) {}
  const LocomotionClip& get(const std::string& path);
  const LocomotionLibrary& library();
  bool library_loaded() const { return library_ != nullptr; }

 private:
  std::string data_dir_;
  LocomotionOptions options_;
  std::map<std::string, LocomotionClip> clips_;
  std::unique_ptr<LocomotionLibrary> library_;
};

struct ExportRequest {
  std::string bvh_dir;          // one BVH per character, <id>.bvh ("" : none)
  std::string gltf;             // .gltf or .glb of all ("" : none)
  std::string csv;              // paths ("" : none)
  std::vector<int> characters;  // character indices to export (empty: all)
  std::string data_dir;         // with mocap/ (needed for BVH and glTF)
  FullBodyOptions full_body;
  // Characters without a clip (all of them with `reassign`) get one for the
  // export (the scene is not changed): chosen with `choice` (its `replace`
  // is set from `reassign`; clip_variety.h) from the library of `library`.
  bool reassign = false;
  ClipChoiceOptions choice;
  LocomotionOptions library;
  // Called before each character's synthesis: (done so far, total, its id).
  std::function<void(int, int, long)> progress;
};

struct ExportedCharacter {
  long id = 0;
  std::string clip;
  double clip_phase_s = 0;
  bool matched_here = false;  // its clip chosen at export (it had none, or `reassign`)
  std::string gait_clip;      // the clip it blends to in a region with a gait ("" : none)
  FullBodyReport report;
};

struct ExportResult {
  std::vector<std::string> files;  // written, in order
  std::vector<ExportedCharacter> characters;
  long frames = 0;  // full-body frames synthesised
  long csv_rows = 0;
  long without_frames = 0;  // characters whose time track spans no scene frame: in no BVH or glTF
  ClipSummary clips;        // the exported characters' clips (BVH or glTF asked for)
  bool chosen = false;      // clips were chosen here
  ClipChoiceReport choice;  // then: how
  // The library, when it was loaded: its clips, those skipped, seconds to load.
  int library_clips = 0, library_skipped = 0;
  double library_load_s = 0;
};

// Writes what the request asks for. Throws base::Error before writing
// anything for nothing to export, a glTF name that is neither .gltf nor
// .glb, a character index out of range, or a clip choice that cannot be
// made (clip_variety.h); each file is written atomically.
ExportResult export_scene(const Scene& scene, const ExportRequest& request);

}  // namespace troupe::crowd

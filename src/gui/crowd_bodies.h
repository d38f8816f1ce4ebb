// Full-body previews of the crowd for the editor's 3D view: each
// character's locomotion clip re-synthesised along its current path
// (crowd::synthesize_full_body, foot cleanup off), computed lazily — the
// characters alive at the current time first, a few per frame — and redone
// for a character when its path, time track or clip changed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "crowd/export_scene.h"
#include "crowd/scene.h"
#include "motion/clip.h"
#include "motion/vec.h"

namespace troupe::gui {

class CrowdBodies {
 public:
  // `data_dir`: the data folder with mocap/ (its locomotion clips).
  explicit CrowdBodies(std::string data_dir);

  // Brings the characters alive at `time_s` (scene seconds) up to date with
  // the scene, synthesising at most `budget` of them. Returns how many of
  // those are still out of date. A character whose clip cannot be read is
  // skipped (error() says why).
  // `revision` changes whenever the scene does (CrowdEditor::revision()).
  int update(const crowd::Scene& scene, std::uint64_t revision, double time_s, int budget);

  // Joint positions (cm, Y up; scene x, y → X, Z) of character c at
  // `time_s` into `out` (#J), and its skeleton's parent indices in
  // `parents`. False when c is not alive then or not synthesised yet.
  bool joints_at(const crowd::Scene& scene, int c, double time_s, std::vector<motion::Vec3>& out,
                 std::vector<int>& parents) const;

  int ready() const;  // characters with an up-to-date body
  const std::string& error() const { return error_; }

 private:
  struct Body {
    bool valid = false;
    std::uint64_t key = 0;  // hash of what it was made from
    motion::Clip clip;
  };
  static std::uint64_t key_of(const crowd::Character& c);
  crowd::ClipSource clips_;
  std::vector<Body> bodies_;
  std::vector<std::uint64_t> keys_;  // #C: of the scene at `revision_`
  std::uint64_t revision_ = 0;
  std::string error_;
};

}  // namespace troupe::gui

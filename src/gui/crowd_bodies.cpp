#include "gui/crowd_bodies.h"

#include <cmath>
#include <cstring>

#include "base/checksum.h"
#include "base/error.h"
#include "crowd/full_body.h"
#include "crowd/time_track.h"
#include "motion/fk.h"

namespace troupe::gui {

CrowdBodies::CrowdBodies(std::string data_dir) : clips_(std::move(data_dir)) {}

std::uint64_t CrowdBodies::key_of(const crowd::Character& c) {
  // checksum64 over what the synthesis reads, each field seeded with the hash so far.
  std::uint64_t h = 0;
  const auto mix = [&](const void* p, std::size_t n) { h = base::checksum64(p, n, h); };
  mix(c.path.data(), c.path.size() * sizeof(c.path[0]));
  mix(c.time.data(), c.time.size() * sizeof(double));
  mix(c.clip.data(), c.clip.size());
  mix(&c.heading_offset_deg, sizeof c.heading_offset_deg);
  mix(&c.clip_phase_s, sizeof c.clip_phase_s);
  mix(&c.start_frame, sizeof c.start_frame);
  return h;
}

namespace {

// The character's body frame at scene frame `frame` (its span's, by its
// time track), −1 when it is not in the scene then.
int body_frame_at(const crowd::Character& c, double fps, double frame) {
  const crowd::FrameSpan span = crowd::scene_frames(c, fps);
  const auto f = static_cast<long long>(std::llround(frame));
  if (f < span.first || f > span.last) return -1;
  return static_cast<int>(f - span.first);
}

}  // namespace

int CrowdBodies::update(const crowd::Scene& scene, std::uint64_t revision, double time_s, int budget) {
  bodies_.resize(scene.characters.size());
  if (revision != revision_ || keys_.size() != scene.characters.size()) {
    keys_.resize(scene.characters.size());
    for (std::size_t c = 0; c < keys_.size(); ++c) keys_[c] = key_of(scene.characters[c]);
    revision_ = revision;
  }
  const double frame = time_s * scene.fps;
  int missing = 0;
  for (std::size_t c = 0; c < scene.characters.size(); ++c) {
    const crowd::Character& ch = scene.characters[c];
    if (body_frame_at(ch, scene.fps, frame) < 0) continue;
    Body& b = bodies_[c];
    const std::uint64_t key = keys_[c];
    if (b.valid && b.key == key) continue;
    if (budget <= 0) {
      ++missing;
      continue;
    }
    --budget;
    b.key = key;
    b.valid = false;
    try {
      crowd::Character use = ch;
      if (use.clip.empty()) {
        const crowd::LocomotionClip& m = clips_.library().closest(crowd::character_speed(use, scene.fps));
        use.clip = m.path;
        use.heading_offset_deg = m.facing_offset_deg;
      }
      crowd::FullBodyOptions o;
      o.clean_feet = false;  // a preview: the export cleans the feet
      const crowd::LocomotionClip& main = clips_.get(use.clip);
      const crowd::GaitBlend blend =
          crowd::any_gait(scene.regions)
              ? crowd::region_gait_blend(use, scene.fps, scene.regions, clips_.library(), main)
              : crowd::GaitBlend{};
      b.clip = crowd::synthesize_full_body(use, scene.fps, main, o, nullptr, blend.clip != nullptr ? &blend : nullptr);
      b.valid = true;
    } catch (const base::Error& e) {
      error_ = "character id " + std::to_string(ch.id) + ": " + e.what();
    }
  }
  return missing;
}

bool CrowdBodies::joints_at(const crowd::Scene& scene, int c, double time_s, std::vector<motion::Vec3>& out,
                            std::vector<int>& parents) const {
  if (c < 0 || c >= static_cast<int>(bodies_.size()) || !bodies_[static_cast<std::size_t>(c)].valid) return false;
  const crowd::Character& ch = scene.characters[static_cast<std::size_t>(c)];
  const Body& b = bodies_[static_cast<std::size_t>(c)];
  if (static_cast<std::size_t>(c) >= keys_.size() || b.key != keys_[static_cast<std::size_t>(c)]) return false;
  const double frame = time_s * scene.fps;
  const int at = body_frame_at(ch, scene.fps, frame);
  if (at < 0 || b.clip.frame_count() == 0) return false;
  const int k = std::min(b.clip.frame_count() - 1, at);
  const std::vector<motion::Transform> g = motion::forward_kinematics(b.clip.skeleton, b.clip.pose(k));
  out.resize(g.size());
  parents.resize(g.size());
  for (std::size_t j = 0; j < g.size(); ++j) {
    out[j] = g[j].translation;
    parents[j] = b.clip.skeleton.joint(static_cast<int>(j)).parent;
  }
  return true;
}

int CrowdBodies::ready() const {
  int n = 0;
  for (const Body& b : bodies_) n += b.valid ? 1 : 0;
  return n;
}

}  // namespace troupe::gui

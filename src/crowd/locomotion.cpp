#include "crowd/locomotion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "base/error.h"
#include "crowd/foot_contacts.h"
#include "motion/bvh.h"
#include "motion/fk.h"

namespace troupe::crowd {

namespace fs = std::filesystem;
using motion::Vec3;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kSpeedHalfWindowS = 0.5;  // seconds on each side for the pelvis speed (about a gait cycle in all)
constexpr double kSteadyBand = 0.2;        // steady: within ±20 % of the reference speed
constexpr double kSteadyPercentile = 0.8;  // the reference speed
constexpr double kVelocityWeight = 3.0;    // weight of per-frame displacement in the pose distance
constexpr double kMinTravelCmS = 5.0;      // a clip slower than this does not travel

double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

double ground_distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

// The longest run of frames whose pelvis speed is within the steady band, [first, last].
std::pair<int, int> steady_part(const std::vector<Vec3>& pelvis, double frame_time, double* reference_cm_s) {
  const int F = static_cast<int>(pelvis.size());
  std::vector<double> speed(F);
  const int half = std::max(1, static_cast<int>(std::lround(kSpeedHalfWindowS / frame_time)));
  for (int f = 0; f < F; ++f) {
    const int a = std::max(0, f - half), b = std::min(F - 1, f + half);
    speed[f] = ground_distance(pelvis[b], pelvis[a]) / ((b - a) * frame_time);
  }
  std::vector<double> sorted = speed;
  const auto nth = sorted.begin() + static_cast<long>(kSteadyPercentile * (F - 1));
  std::nth_element(sorted.begin(), nth, sorted.end());
  const double ref = *nth;
  *reference_cm_s = ref;
  std::pair<int, int> best{0, -1};
  for (int f = 0; f < F;) {
    if (std::fabs(speed[f] - ref) > kSteadyBand * ref) {
      ++f;
      continue;
    }
    int last = f;
    while (last + 1 < F && std::fabs(speed[last + 1] - ref) <= kSteadyBand * ref) ++last;
    if (last - f > best.second - best.first) best = {f, last};
    f = last + 1;
  }
  return best;
}

// The pelvis and the joints below it: the body whose pose the loop matches
// (a BVH root above the pelvis stands still or travels, it has no pose).
std::vector<int> body_joints(const motion::Skeleton& s, int pelvis) {
  std::vector<int> body;
  std::vector<bool> in(static_cast<std::size_t>(s.joint_count()), false);
  for (int j = 0; j < s.joint_count(); ++j) {
    const int p = s.joint(j).parent;
    in[j] = j == pelvis || (p >= 0 && in[p]);
    if (in[j]) body.push_back(j);
  }
  return body;
}

// Pose feature of frame f: per body joint its position relative to the
// pelvis's ground point and its displacement to the next frame (weighted), cm.
void pose_feature(const std::vector<Vec3>& positions, int F, int J, int pelvis, const std::vector<int>& body, int f,
                  std::vector<Vec3>& out) {
  const Vec3 p = positions[static_cast<std::size_t>(f) * J + pelvis];
  const Vec3 ground{p.x, 0, p.z};
  const int g = f + 1 < F ? f + 1 : f, h = f + 1 < F ? f : f - 1;
  out.clear();
  for (const int j : body) {
    out.push_back(positions[static_cast<std::size_t>(f) * J + j] - ground);
    out.push_back((positions[static_cast<std::size_t>(g) * J + j] - positions[static_cast<std::size_t>(h) * J + j]) *
                  kVelocityWeight);
  }
}

// RMS over the body joints of the feature difference, cm.
double feature_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec3 d = a[i] - b[i];
    s += motion::dot(d, d);
  }
  return a.empty() ? 0.0 : std::sqrt(2.0 * s / static_cast<double>(a.size()));
}

// dataset-N_{content}_{style}_{id}.bvh → {content, style, id}; empty content when the name does not follow it.
struct DatasetName {
  std::string content, style, id;
};
DatasetName parse_dataset_name(const std::string& file_name) {
  const fs::path p(file_name);
  if (p.extension() != ".bvh") return {};
  std::string stem = p.stem().string();
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t u = stem.find('_', start);
    parts.push_back(stem.substr(start, u == std::string::npos ? std::string::npos : u - start));
    if (u == std::string::npos) break;
    start = u + 1;
  }
  if (parts.size() != 4 || parts[0].rfind("dataset-", 0) != 0) return {};
  return {parts[1], parts[2], parts[3]};
}

struct GaitSpec {
  const char* gait;
  const char* content;
  const char* style;
};
constexpr std::array<GaitSpec, 4> kGaits{
    {{"slow-walk", "walk", "old"}, {"walk", "walk", "normal"}, {"run", "run", "normal"}, {"dash", "dash", "normal"}}};

}  // namespace

int find_pelvis(const motion::Skeleton& skeleton) {
  for (const char* n : {"Hips", "hips", "Pelvis", "pelvis"})
    if (const int j = skeleton.find(n); j >= 0) return j;
  return 0;
}

LocomotionClip analyze_locomotion(motion::Clip clip, std::string path, std::string gait,
                                  const LocomotionOptions& options) {
  LocomotionClip lc;
  lc.path = std::move(path);
  lc.gait = std::move(gait);
  const int F = clip.frame_count(), J = clip.joint_count();
  if (F < 3) throw base::Error(lc.path + ": a locomotion clip needs at least 3 frames, it has " + std::to_string(F));
  if (!(clip.frame_time > 0) || !std::isfinite(clip.frame_time))
    throw base::Error(lc.path + ": frame time must be positive");
  lc.pelvis = find_pelvis(clip.skeleton);
  const std::vector<Vec3> positions = motion::joint_positions(clip);  // #F·#J, cm
  std::vector<Vec3> pelvis(F);
  for (int f = 0; f < F; ++f) pelvis[f] = positions[static_cast<std::size_t>(f) * J + lc.pelvis];

  double reference = 0;
  const auto [s0, s1] = steady_part(pelvis, clip.frame_time, &reference);
  if (!(reference >= kMinTravelCmS))
    throw base::Error(lc.path + ": the pelvis does not travel (" + std::to_string(reference) +
                      " cm/s); a locomotion clip must move over the ground");
  const int min_frames = std::max(2, static_cast<int>(std::ceil(options.min_loop_s / clip.frame_time - 1e-9)));
  if (s1 - s0 < min_frames)
    throw base::Error(lc.path + ": its steady part is " + std::to_string(s1 - s0 + 1) + " frames, too short for a " +
                      std::to_string(min_frames) + "-frame loop");

  const std::vector<int> body = body_joints(clip.skeleton, lc.pelvis);
  std::vector<std::vector<Vec3>> features(static_cast<std::size_t>(s1 - s0 + 1));
  for (int f = s0; f <= s1; ++f) pose_feature(positions, F, J, lc.pelvis, body, f, features[f - s0]);
  double best = std::numeric_limits<double>::infinity();
  for (int a = s0; a + min_frames <= s1; ++a)
    for (int b = a + min_frames; b <= s1; ++b)
      if (const double d = feature_distance(features[a - s0], features[b - s0]); d < best) {
        best = d;
        lc.loop_first = a;
        lc.loop_last = b;
      }
  lc.loop_error_cm = best;

  const Vec3 travel = pelvis[lc.loop_last] - pelvis[lc.loop_first];
  lc.speed = std::hypot(travel.x, travel.z) / 100.0 / ((lc.loop_last - lc.loop_first) * clip.frame_time);
  lc.travel_deg = std::atan2(travel.z, travel.x) * kDeg;

  const Legs legs = find_legs(clip.skeleton);
  if (legs.found()) {
    Vec3 sum;
    for (int f = lc.loop_first; f < lc.loop_last; ++f) {
      const Vec3 left = positions[static_cast<std::size_t>(f) * J + legs.left.upper] -
                        positions[static_cast<std::size_t>(f) * J + legs.right.upper];
      const Vec3 forward{-left.z, 0, left.x};  // left × up
      const double n = motion::norm(forward);
      if (n > 0) sum += forward * (1.0 / n);
    }
    if (motion::norm(sum) > 0) lc.facing_offset_deg = wrap_deg(std::atan2(sum.z, sum.x) * kDeg - lc.travel_deg);
  }
  lc.clip = std::move(clip);
  return lc;
}

LocomotionClip load_locomotion_clip(const std::string& data_dir, const std::string& relative_path,
                                    const LocomotionOptions& options) {
  const std::string full = (fs::path(data_dir) / relative_path).string();
  const DatasetName name = parse_dataset_name(fs::path(relative_path).filename().string());
  return analyze_locomotion(motion::read_bvh_file(full), relative_path, name.content.empty() ? "clip" : name.content,
                            options);
}

const LocomotionClip* LocomotionLibrary::find(std::string_view path) const {
  for (const auto& c : clips)
    if (c.path == path) return &c;
  return nullptr;
}

const LocomotionClip& LocomotionLibrary::closest(double speed_m_s) const {
  if (clips.empty()) throw base::Error("the locomotion library is empty");
  const LocomotionClip* best = &clips.front();
  for (const auto& c : clips)
    if (std::fabs(c.speed - speed_m_s) < std::fabs(best->speed - speed_m_s)) best = &c;
  return *best;
}

LocomotionLibrary load_locomotion_library(const std::string& data_dir, const LocomotionOptions& options) {
  LocomotionLibrary lib;
  lib.data_dir = data_dir;
  const fs::path mocap = fs::path(data_dir) / "mocap";
  std::error_code ec;
  std::vector<std::string> folders;
  if (fs::is_directory(mocap, ec))
    for (const auto& e : fs::directory_iterator(mocap, ec))
      if (e.is_directory()) folders.push_back(e.path().filename().string());
  std::sort(folders.begin(), folders.end());
  for (const auto& folder : folders) {
    // gait → (id, file name) candidates of this folder
    std::map<std::string, std::vector<std::pair<std::string, std::string>>> candidates;
    for (const auto& e : fs::directory_iterator(mocap / folder, ec)) {
      const std::string file = e.path().filename().string();
      const DatasetName n = parse_dataset_name(file);
      for (const auto& g : kGaits)
        if (n.content == g.content && n.style == g.style) candidates[g.gait].emplace_back(n.id, file);
    }
    for (const auto& g : kGaits) {
      auto& list = candidates[g.gait];
      std::sort(list.begin(), list.end());
      for (const auto& [id, file] : list) {
        const std::string rel = "mocap/" + folder + "/" + file;
        try {
          lib.clips.push_back(
              analyze_locomotion(motion::read_bvh_file((mocap / folder / file).string()), rel, g.gait, options));
          break;
        } catch (const base::Error& e) {
          lib.skipped.push_back(e.what());
        }
      }
    }
  }
  if (lib.clips.empty()) {
    std::string msg = "no locomotion clips found in " + mocap.string() +
                      ": expected BVH files named dataset-N_CONTENT_STYLE_ID.bvh in its subfolders, with";
    for (const auto& g : kGaits) msg += std::string(" ") + g.content + "_" + g.style;
    if (!lib.skipped.empty()) msg += "; unusable: " + lib.skipped.front();
    throw base::Error(msg);
  }
  std::stable_sort(lib.clips.begin(), lib.clips.end(),
                   [](const LocomotionClip& a, const LocomotionClip& b) { return a.speed < b.speed; });
  return lib;
}

double character_speed(const Character& character, double fps) {
  const auto& p = character.path;
  if (p.size() < 2) return 0;
  std::vector<double> v(p.size() - 1);
  for (std::size_t k = 0; k + 1 < p.size(); ++k) v[k] = std::hypot(p[k + 1].x - p[k].x, p[k + 1].y - p[k].y) * fps;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
  if (v.size() % 2 == 1) return v[m];
  const double upper = v[m];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<long>(m)));
}

int assign_clips(Scene& scene, const LocomotionLibrary& library, bool replace) {
  int assigned = 0;
  for (auto& c : scene.characters) {
    if (!c.clip.empty() && !replace) continue;
    const LocomotionClip& clip = library.closest(character_speed(c, scene.fps));
    c.clip = clip.path;
    c.heading_offset_deg = clip.facing_offset_deg;
    ++assigned;
  }
  return assigned;
}

}  // namespace troupe::crowd

#include "crowd/locomotion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <utility>

#include "base/clock.h"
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
constexpr double kWalkingSpeed = 0.2;      // m/s: a character slower than this has no direction of travel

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

// v turned about the vertical by −deg (scene angle): into the heading frame of a frame facing `deg`.
Vec3 turned(const Vec3& v, double deg) {
  const double c = std::cos(deg / kDeg), s = std::sin(deg / kDeg);
  return {v.x * c + v.z * s, v.y, -v.x * s + v.z * c};
}

// The hips' horizontal facing of every frame (left hip − right hip turned to the front), scene degrees,
// unwrapped (no jump over ±180 between frames); empty without legs.
std::vector<double> facing_per_frame(const std::vector<Vec3>& positions, int F, int J, const Legs& legs) {
  if (!legs.found()) return {};
  std::vector<double> out(static_cast<std::size_t>(F));
  for (int f = 0; f < F; ++f) {
    const Vec3 left = positions[static_cast<std::size_t>(f) * J + legs.left.upper] -
                      positions[static_cast<std::size_t>(f) * J + legs.right.upper];
    const double a = std::atan2(left.x, -left.z) * kDeg;  // forward = left × up = (−left.z, 0, left.x)
    out[f] = f == 0 ? a : out[f - 1] + wrap_deg(a - out[f - 1]);
  }
  return out;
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
  const Legs legs = find_legs(clip.skeleton);
  // A turning clip is matched in each frame's heading, over a loop that holds its sharpest turn.
  const std::vector<double> facing = options.turning ? facing_per_frame(positions, F, J, legs) : std::vector<double>{};
  const bool turning = !facing.empty();
  int turn_frame = s0;  // the frame of the steady part where the facing turns fastest
  if (turning) {
    const int half = std::max(1, static_cast<int>(std::lround(kSpeedHalfWindowS / clip.frame_time)));
    double fastest = -1;
    for (int f = s0; f <= s1; ++f) {
      const int x = std::max(0, f - half), y = std::min(F - 1, f + half);
      if (const double rate = std::fabs(facing[y] - facing[x]) / (y - x); rate > fastest) {
        fastest = rate;
        turn_frame = f;
      }
    }
    turn_frame = std::min(turn_frame, s1 - 1);
  }
  std::vector<std::vector<Vec3>> features(static_cast<std::size_t>(s1 - s0 + 1));
  for (int f = s0; f <= s1; ++f) {
    pose_feature(positions, F, J, lc.pelvis, body, f, features[f - s0]);
    if (turning)
      for (Vec3& v : features[f - s0]) v = turned(v, facing[f]);
  }
  double best = std::numeric_limits<double>::infinity();
  for (int a = s0; a + min_frames <= s1 && (!turning || a <= turn_frame); ++a)
    for (int b = turning ? std::max(a + min_frames, turn_frame + 1) : a + min_frames; b <= s1; ++b)
      if (const double d = feature_distance(features[a - s0], features[b - s0]); d < best) {
        best = d;
        lc.loop_first = a;
        lc.loop_last = b;
      }
  if (!std::isfinite(best))
    throw base::Error(lc.path + ": no loop of at least " + std::to_string(min_frames) +
                      " frames holds its turn (frame " + std::to_string(turn_frame) + ") in its steady part, frames " +
                      std::to_string(s0) + "-" + std::to_string(s1));
  lc.loop_error_cm = best;
  if (turning) lc.turn_deg = facing[lc.loop_last] - facing[lc.loop_first];

  const Vec3 travel = pelvis[lc.loop_last] - pelvis[lc.loop_first];
  const double arc = turning && std::fabs(lc.turn_deg) > 1e-9
                         ? (0.5 * lc.turn_deg / kDeg) / std::sin(0.5 * lc.turn_deg / kDeg)  // arc ÷ chord of a circle
                         : 1.0;
  lc.speed = std::hypot(travel.x, travel.z) / 100.0 / ((lc.loop_last - lc.loop_first) * clip.frame_time) * arc;
  lc.travel_deg = std::atan2(travel.z, travel.x) * kDeg;

  if (legs.found()) {
    Vec3 sum;
    const double rate = lc.turn_rate_deg_s(), half_loop = 0.5 * lc.loop_seconds();
    for (int f = lc.loop_first; f < lc.loop_last; ++f) {
      const Vec3 left = positions[static_cast<std::size_t>(f) * J + legs.left.upper] -
                        positions[static_cast<std::size_t>(f) * J + legs.right.upper];
      Vec3 forward{-left.z, 0, left.x};  // left × up
      const double n = motion::norm(forward);
      // A turning clip's own turn taken out: its facing at the middle of the loop.
      if (turning) forward = turned(forward, rate * ((f - lc.loop_first) * clip.frame_time - half_loop));
      if (n > 0) sum += forward * (1.0 / n);
    }
    if (motion::norm(sum) > 0) lc.facing_offset_deg = wrap_deg(std::atan2(sum.z, sum.x) * kDeg - lc.travel_deg);
  }
  lc.clip = std::move(clip);
  return lc;
}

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

std::string locomotion_gait(const std::string& content) {
  for (const char* g : {"walk", "run", "dash"}) {
    const std::string gait(g);
    if (content == gait || content.rfind(gait + "-", 0) == 0) return gait;
  }
  return {};
}

bool content_turns(const std::string& content) { return content.find("turn") != std::string::npos; }

double LocomotionClip::turn_at(double t) const {
  if (turn_deg == 0) return 0;
  const int n = loop_last - loop_first;
  double m = n > 0 && std::isfinite(t) ? std::fmod(t / clip.frame_time, static_cast<double>(n)) : 0.0;
  if (m < 0) m += n;
  if (!(m < n)) m = 0;
  return turn_rate_deg_s() * (m * clip.frame_time - 0.5 * loop_seconds());
}

namespace {

// One file analysed as the loaders do: content, style and turning from its name.
LocomotionClip analyze_file(const std::string& full, const std::string& relative_path, std::string gait,
                            LocomotionOptions options) {
  const DatasetName name = parse_dataset_name(fs::path(relative_path).filename().string());
  options.turning = content_turns(name.content);
  LocomotionClip c = analyze_locomotion(motion::read_bvh_file(full), relative_path, std::move(gait), options);
  c.content = name.content;
  c.style = name.style;
  return c;
}

}  // namespace

LocomotionClip load_locomotion_clip(const std::string& data_dir, const std::string& relative_path,
                                    const LocomotionOptions& options) {
  const std::string full = (fs::path(data_dir) / relative_path).string();
  const DatasetName name = parse_dataset_name(fs::path(relative_path).filename().string());
  std::string gait = locomotion_gait(name.content);
  if (gait.empty()) gait = name.content.empty() ? "clip" : name.content;
  return analyze_file(full, relative_path, std::move(gait), options);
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

std::vector<std::string> LocomotionLibrary::styles() const {
  std::vector<std::string> out;
  for (const auto& c : clips)
    if (!c.style.empty()) out.push_back(c.style);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

std::vector<std::string> subfolders(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::string> folders;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory()) folders.push_back(e.path().filename().string());
  std::sort(folders.begin(), folders.end());
  return folders;
}

std::vector<std::string> file_names(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string fixed1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string loop_too_far(const std::string& rel, double error_cm, double max_cm) {
  return rel + ": its loop ends are " + fixed1(error_cm) + " cm apart (at most " + fixed1(max_cm) + ")";
}

// The four-gait library: per folder and gait the lowest id that loops.
void load_classic(LocomotionLibrary& lib, const fs::path& mocap, const LocomotionOptions& options) {
  for (const auto& folder : subfolders(mocap)) {
    // gait → (id, file name) candidates of this folder
    std::map<std::string, std::vector<std::pair<std::string, std::string>>> candidates;
    for (const auto& file : file_names(mocap / folder)) {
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
          LocomotionClip c = analyze_file((mocap / folder / file).string(), rel, g.gait, options);
          if (!(c.loop_error_cm <= options.max_loop_error_cm))
            throw base::Error(loop_too_far(rel, c.loop_error_cm, options.max_loop_error_cm));
          lib.clips.push_back(std::move(c));
          break;
        } catch (const base::Error& e) {
          lib.skipped.push_back(e.what());
        }
      }
    }
  }
}

// Every walk, run and dash of every style, analysed in parallel.
void load_all(LocomotionLibrary& lib, const fs::path& mocap, const LocomotionOptions& options) {
  struct Candidate {
    std::string full, rel, gait;
  };
  std::vector<Candidate> candidates;
  for (const auto& folder : subfolders(mocap))
    for (const auto& file : file_names(mocap / folder)) {
      const std::string gait = locomotion_gait(parse_dataset_name(file).content);
      if (!gait.empty()) candidates.push_back({(mocap / folder / file).string(), "mocap/" + folder + "/" + file, gait});
    }
  const int n = static_cast<int>(candidates.size());
  std::vector<std::optional<LocomotionClip>> clips(static_cast<std::size_t>(n));
  std::vector<std::string> why(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    const Candidate& c = candidates[static_cast<std::size_t>(i)];
    try {
      LocomotionClip lc = analyze_file(c.full, c.rel, c.gait, options);
      if (!(lc.loop_error_cm <= options.max_loop_error_cm))
        why[i] = loop_too_far(c.rel, lc.loop_error_cm, options.max_loop_error_cm);
      else if (!(std::fabs(lc.facing_offset_deg) <= options.max_facing_offset_deg))
        why[i] = c.rel + ": it faces " + fixed1(lc.facing_offset_deg) +
                 " deg off its direction of travel (sideways or backwards; at most " +
                 fixed1(options.max_facing_offset_deg) + ")";
      else
        clips[i] = std::move(lc);
    } catch (const std::exception& e) {  // nothing may leave the parallel loop
      why[i] = e.what();
    }
  }
  for (int i = 0; i < n; ++i) {
    if (clips[i])
      lib.clips.push_back(std::move(*clips[i]));
    else
      lib.skipped.push_back(std::move(why[i]));
  }
}

}  // namespace

LocomotionLibrary load_locomotion_library(const std::string& data_dir, const LocomotionOptions& options) {
  const auto t0 = base::Clock::now();
  LocomotionLibrary lib;
  lib.data_dir = data_dir;
  const fs::path mocap = fs::path(data_dir) / "mocap";
  if (options.library == LocomotionLibraryKind::classic)
    load_classic(lib, mocap, options);
  else
    load_all(lib, mocap, options);
  if (lib.clips.empty()) {
    std::string msg = "no locomotion clips found in " + mocap.string() +
                      ": expected BVH files named dataset-N_CONTENT_STYLE_ID.bvh in its subfolders, with";
    if (options.library == LocomotionLibraryKind::classic)
      for (const auto& g : kGaits) msg += std::string(" ") + g.content + "_" + g.style;
    else
      msg += " CONTENT walk, walk-*, run, run-*, dash or dash-*";
    if (!lib.skipped.empty()) msg += "; unusable: " + lib.skipped.front();
    throw base::Error(msg);
  }
  std::stable_sort(lib.clips.begin(), lib.clips.end(), [](const LocomotionClip& a, const LocomotionClip& b) {
    return a.speed < b.speed || (a.speed == b.speed && a.path < b.path);
  });
  lib.load_seconds = base::seconds_since(t0);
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

double character_turn_rate(const Character& character, double fps) {
  const auto& p = character.path;
  const int F = static_cast<int>(p.size());
  if (F < 3 || !(fps > 0)) return 0;
  const int half = std::max(1, static_cast<int>(std::lround(kSpeedHalfWindowS * fps)));
  // The direction of travel at each point (from its neighbours), where it walks.
  std::vector<double> heading(static_cast<std::size_t>(F), std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < F; ++k) {
    const int a = std::max(0, k - 1), b = std::min(F - 1, k + 1);
    const double dx = p[b].x - p[a].x, dy = p[b].y - p[a].y;
    if (std::hypot(dx, dy) * fps / (b - a) >= kWalkingSpeed) heading[k] = std::atan2(dy, dx) * kDeg;
  }
  std::vector<double> rates;
  for (int k = 0; k < F; ++k) {
    const int a = k - half, b = k + half;
    if (a < 0 || b >= F || std::isnan(heading[a]) || std::isnan(heading[b]) || std::isnan(heading[k])) continue;
    // Unwrapped over the window through the middle point: the turn a → k → b.
    const double turn = wrap_deg(heading[k] - heading[a]) + wrap_deg(heading[b] - heading[k]);
    rates.push_back(turn * fps / (b - a));
  }
  if (rates.empty()) return 0;
  const std::size_t m = rates.size() / 2;
  std::nth_element(rates.begin(), rates.begin() + static_cast<long>(m), rates.end());
  return rates[m];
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

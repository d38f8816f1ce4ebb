#include "crowd/full_body.h"
#include "crowd/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "base/error.h"
#include "crowd/time_track.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"

namespace troupe::crowd {

using motion::Quat;
using motion::Vec3;

namespace {

constexpr double kRad = std::numbers::pi / 180.0;
constexpr double kCmPerM = 100.0;

std::string who(const Character& c) { return "character id " + std::to_string(c.id); }

void check_tracks(const Character& c, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw base::Error("scene fps must be positive and finite");
  if (c.path.empty()) throw base::Error(who(c) + ": empty motion path");
  if (c.time.size() != c.path.size())
    throw base::Error(who(c) + ": time track has " + std::to_string(c.time.size()) + " points, the path " +
                      std::to_string(c.path.size()));
}

}  // namespace

std::vector<double> clip_times(const Character& character, double fps, const LocomotionClip& clip,
                               const FullBodyOptions& options) {
  check_tracks(character, fps);
  const auto& p = character.path;
  const auto& t = character.time;
  const std::size_t F = p.size();
  auto rate = [&](std::size_t k) {
    if (options.play_rate == PlayRate::time_track || !(clip.speed > 0)) return 1.0;
    const double dt = t[k + 1] - t[k];
    if (!(dt > 0)) return 0.0;
    const double v = std::hypot(p[k + 1].x - p[k].x, p[k + 1].y - p[k].y) / dt;  // m per second of the track
    return std::clamp(v / clip.speed, 0.0, options.max_play_rate);
  };
  std::vector<double> tau(F);
  // The phase it starts in: from its start frame, which time edits leave
  // alone (an unedited track: t_0), so a time shift moves the motion as it is.
  // Plus its own phase in the loop (clip_phase_s), so characters that share a clip need not step in unison.
  tau[0] = (F > 1 ? rate(0) : 1.0) * (character.start_frame / fps) + character.clip_phase_s;
  for (std::size_t k = 0; k + 1 < F; ++k) tau[k + 1] = tau[k] + rate(k) * (t[k + 1] - t[k]);
  return tau;
}

void sample_loop(const LocomotionClip& clip, double t, motion::Pose& pose) {
  const motion::Clip& c = clip.clip;
  const int J = c.joint_count();
  const int n = clip.loop_last - clip.loop_first;
  pose.rotations.resize(static_cast<std::size_t>(J));
  pose.translations.resize(static_cast<std::size_t>(J));
  double m = n > 0 && std::isfinite(t) ? std::fmod(t / c.frame_time, static_cast<double>(n)) : 0.0;
  if (m < 0) m += n;
  if (!(m < n)) m = 0;  // rounding of a negative remainder
  const int i = static_cast<int>(std::floor(m));
  const double a = m - i;
  const int f0 = clip.loop_first + i, f1 = std::min(f0 + 1, clip.loop_last);
  for (int j = 0; j < J; ++j) {
    pose.rotations[j] = motion::slerp(c.rotation(f0, j), c.rotation(f1, j), a);
    pose.translations[j] = c.translation(f0, j) + (c.translation(f1, j) - c.translation(f0, j)) * a;
  }
}

std::vector<double> facing_track(const Character& character, const LocomotionClip& clip) {
  const int F = static_cast<int>(character.path.size());
  std::vector<double> facing(F, 0.0);
  std::vector<bool> defined(F, false);
  int first = -1;
  for (int k = 0; k < F; ++k) {
    const Vec2 tg = path_tangent(character, k);
    if (std::hypot(tg.x, tg.y) > 1e-9) {
      facing[k] = std::atan2(tg.y, tg.x) / kRad + character.heading_offset_deg;
      defined[k] = true;
      if (first < 0) first = k;
    }
  }
  const double fallback = first >= 0 ? facing[first] : clip.facing_deg();
  double last = fallback;
  for (int k = 0; k < F; ++k) {
    if (defined[k])
      last = facing[k];
    else
      facing[k] = last;
  }
  return facing;
}

bool same_joints(const motion::Skeleton& a, const motion::Skeleton& b) {
  if (a.joint_count() != b.joint_count()) return false;
  for (int j = 0; j < a.joint_count(); ++j)
    if (a.joint(j).name != b.joint(j).name || a.joint(j).parent != b.joint(j).parent) return false;
  return true;
}

std::vector<double> region_weights(const Character& character, const Region& region) {
  std::vector<double> w(character.path.size(), 0.0);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Vec2 p = character.path[k];
    if (point_in_polygon(region.polygon, p))
      w[k] = 1;
    else if (region.ramp > 0) {
      const double x = std::max(0.0, 1.0 - distance_to_boundary(region.polygon, p) / region.ramp);
      w[k] = x * x * (3 - 2 * x);
    }
  }
  return w;
}

bool any_gait(const std::vector<Region>& regions) {
  return std::any_of(regions.begin(), regions.end(), [](const Region& g) { return !g.gait.empty(); });
}

GaitBlend region_gait_blend(const Character& character, double fps, const std::vector<Region>& regions,
                            const LocomotionLibrary& library, const LocomotionClip& main) {
  GaitBlend b;
  b.weight.assign(character.path.size(), 0.0);
  std::string gait;
  for (const Region& g : regions) {
    if (g.gait.empty()) continue;
    const std::vector<double> w = region_weights(character, g);
    bool touched = false;
    for (std::size_t k = 0; k < w.size(); ++k) touched = touched || w[k] > 0, b.weight[k] = std::max(b.weight[k], w[k]);
    if (touched && gait.empty()) gait = g.gait;
  }
  if (gait.empty()) return b;
  // The character's speed and turn where it is inside (m/s and degrees per
  // second of its time track, the turn in the scene's convention).
  std::vector<double> speeds;
  double turned = 0, turning_time = 0;
  for (std::size_t k = 0; k + 1 < character.path.size(); ++k) {
    if (b.weight[k] < 0.5 || !(character.time[k + 1] > character.time[k])) continue;
    const double dt = character.time[k + 1] - character.time[k];
    const Vec2 d = character.path[k + 1] - character.path[k];
    speeds.push_back(norm(d) / dt);
    if (k + 2 < character.path.size() && b.weight[k + 1] >= 0.5) {
      const Vec2 e = character.path[k + 2] - character.path[k + 1];
      if (norm(d) > 1e-9 && norm(e) > 1e-9) turned += std::atan2(cross(d, e), dot(d, e)) / kRad, turning_time += dt;
    }
  }
  (void)fps;
  double speed = 0;
  if (!speeds.empty()) {
    std::nth_element(speeds.begin(), speeds.begin() + static_cast<long>(speeds.size() / 2), speeds.end());
    speed = speeds[speeds.size() / 2];
  }
  const double turn = turning_time > 0 ? turned / turning_time : 0.0;
  // As the clips are matched elsewhere (clip_variety.h): speed by ratio,
  // turn as played at the character's speed, a change of style costing a little.
  double best = std::numeric_limits<double>::infinity();
  for (const LocomotionClip& c : library.clips) {
    if (c.gait != gait || !(c.speed > 0) || !same_joints(c.clip.skeleton, main.clip.skeleton)) continue;
    const double speed_cost = speed > 0 ? std::abs(std::log(c.speed / speed)) / std::log(1.25) : c.speed;
    const double turn_cost = std::abs(c.turn_rate_deg_s() * speed / c.speed - turn) / 10.0;
    const double cost = speed_cost + turn_cost + (c.style == main.style ? 0.0 : 0.5);
    if (cost < best) best = cost, b.clip = &c;
  }
  return b;
}

namespace {

// Step 2 for one clip: its pose at clip time t placed at `place` facing `face` (scene degrees).
void place_pose(const LocomotionClip& clip, double t, double face, Vec2 place, motion::Pose& pose) {
  const motion::Skeleton& sk = clip.clip.skeleton;
  sample_loop(clip, t, pose);
  const motion::Transform pelvis = motion::global_transform(sk, pose.rotations, pose.translations, clip.pelvis);
  // The clip's own facing then: its facing at the middle of the loop plus the turn it has made since
  // (a turning clip; 0 for the others), so the path's tangent alone turns the body.
  const double clip_facing = clip.facing_deg() + clip.turn_at(t);
  const Quat yaw = motion::quat_from_axis_angle({0, 1, 0}, -(face - clip_facing) * kRad);
  const Vec3 ground{place.x * kCmPerM, 0, place.y * kCmPerM};
  if (clip.pelvis != 0) {
    pose.rotations[0] = yaw;
    pose.translations[0] = {ground.x, pose.translations[0].y, ground.z};
  }
  motion::place_root(sk, pose.rotations, pose.translations, clip.pelvis, {ground.x, pelvis.translation.y, ground.z},
                     yaw * pelvis.rotation);
}

}  // namespace

motion::Clip synthesize_full_body(const Character& character, double fps, const LocomotionClip& clip,
                                  const FullBodyOptions& options, FullBodyReport* report, const GaitBlend* blend) {
  check_tracks(character, fps);
  const std::vector<double> tau = clip_times(character, fps, clip, options);
  const std::vector<double> facing = facing_track(character, clip);
  const FrameSpan span = scene_frames(character, fps);
  const int F = span.count();
  const motion::Skeleton& sk = clip.clip.skeleton;
  const int J = sk.joint_count();
  std::vector<double> tau_b;
  if (blend != nullptr && blend->clip != nullptr) {
    if (blend->weight.size() != character.path.size())
      throw base::Error("character " + std::to_string(character.id) + ": the gait blend has " +
                        std::to_string(blend->weight.size()) + " weights for " + std::to_string(character.path.size()) +
                        " path points");
    if (!same_joints(sk, blend->clip->clip.skeleton))
      throw base::Error("character " + std::to_string(character.id) + ": " + blend->clip->path +
                        " has other joints than " + clip.path + ", the two cannot be blended");
    tau_b = clip_times(character, fps, *blend->clip, options);
  }

  motion::Clip out;
  out.skeleton = sk;
  out.frame_time = 1.0 / fps;
  out.resize(F);
  motion::Pose pose, pose_b;
  for (int n = 0; n < F; ++n) {
    PathPlace at;
    if (!place_at_time(character, (span.first + n) / fps, at)) at = {n == 0 ? 0 : static_cast<int>(tau.size()) - 1, 0};
    const auto k = static_cast<std::size_t>(at.k), k1 = std::min(k + 1, tau.size() - 1);
    const double a = at.alpha;
    const double clip_time = tau[k] + a * (tau[k1] - tau[k]);
    const double turn = std::remainder(facing[k1] - facing[k], 360.0);  // the shorter way round
    const double face = facing[k] + a * turn;
    const Vec2 place = position_at(character, at);
    place_pose(clip, clip_time, face, place, pose);
    if (!tau_b.empty()) {
      const double w = blend->weight[k] + a * (blend->weight[k1] - blend->weight[k]);
      if (w > 0) {
        // The other gait faces along the path by its own facing offset.
        const double face_b = face - character.heading_offset_deg + blend->clip->facing_offset_deg;
        place_pose(*blend->clip, tau_b[k] + a * (tau_b[k1] - tau_b[k]), face_b, place, pose_b);
        for (int j = 0; j < J; ++j) {
          pose.rotations[j] = motion::slerp(pose.rotations[j], pose_b.rotations[j], w);
          pose.translations[j] = pose.translations[j] + (pose_b.translations[j] - pose.translations[j]) * w;
        }
      }
    }
    std::copy(pose.rotations.begin(), pose.rotations.end(), out.rotations.begin() + static_cast<long>(n) * J);
    std::copy(pose.translations.begin(), pose.translations.end(), out.translations.begin() + static_cast<long>(n) * J);
  }

  FullBodyReport r;
  r.frames = F;
  r.first_frame = span.first;
  const double track_s = character.time.back() - character.time.front();
  r.mean_play_rate = tau.size() > 1 && track_s > 0 ? (tau.back() - tau.front()) / track_s : 1.0;
  if (F == 0) {
    if (report != nullptr) *report = r;
    return out;
  }
  if (options.clean_feet) {
    r.feet = clean_foot_sliding(out, options.feet);
  } else {
    const Legs legs = find_legs(sk);
    r.feet.legs_found = legs.found();
    const auto contacts = detect_foot_contacts(out, legs, options.feet);
    r.feet.contacts = static_cast<int>(contacts.size());
    for (const auto& c : contacts) r.feet.contact_frames += c.last - c.first + 1;
    r.feet.before = r.feet.after = foot_sliding(out, legs, contacts);
  }
  if (report != nullptr) *report = r;
  return out;
}

}  // namespace troupe::crowd

#include "crowd/foot_contacts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "base/error.h"
#include "base/text.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"

namespace troupe::crowd {

using motion::Vec3;

namespace {

Leg leg_at(const motion::Skeleton& s, int foot) {
  Leg leg;
  if (foot < 0) return leg;
  const int mid = s.joint(foot).parent;
  const int upper = mid >= 0 ? s.joint(mid).parent : -1;
  if (upper < 0) return leg;
  leg.upper = upper;
  leg.mid = mid;
  leg.foot = foot;
  const std::vector<int> kids = s.children(foot);
  leg.toe = kids.empty() ? -1 : kids.front();
  return leg;
}

int find_any(const motion::Skeleton& s, std::initializer_list<std::string_view> names) {
  for (const auto n : names)
    if (const int j = s.find(n); j >= 0) return j;
  return -1;
}

double horizontal_distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

// Horizontal speed of joint j at frame k (cm/s): central difference, one-sided at the ends.
double horizontal_speed(const std::vector<Vec3>& positions, int frames, int joints, int j, int k, double fps) {
  const int a = std::max(0, k - 1), b = std::min(frames - 1, k + 1);
  if (b == a) return 0;
  const auto at = [&](int f) { return positions[static_cast<std::size_t>(f) * joints + j]; };
  return horizontal_distance(at(b), at(a)) * fps / (b - a);
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

const Leg& side_leg(const Legs& legs, int side) { return side == 0 ? legs.left : legs.right; }

}  // namespace

Legs find_legs(const motion::Skeleton& skeleton) {
  Legs legs;
  legs.left = leg_at(skeleton, find_any(skeleton, {"Foot_L", "LeftFoot", "l_foot", "LeftAnkle"}));
  legs.right = leg_at(skeleton, find_any(skeleton, {"Foot_R", "RightFoot", "r_foot", "RightAnkle"}));
  return legs;
}

std::vector<FootContact> detect_foot_contacts(const motion::Clip& clip, const Legs& legs,
                                              const FootContactOptions& options) {
  std::vector<FootContact> contacts;
  const int F = clip.frame_count(), J = clip.joint_count();
  if (F < 2 || !legs.found()) return contacts;
  const std::vector<Vec3> positions = motion::joint_positions(clip);  // #F·#J, cm
  const double fps = clip.fps();
  const int pelvis = clip.skeleton.joint(legs.left.upper).parent;
  for (int side = 0; side < 2; ++side) {
    const int ankle = side_leg(legs, side).foot;
    double floor = std::numeric_limits<double>::infinity();
    for (int k = 0; k < F; ++k) floor = std::min(floor, positions[static_cast<std::size_t>(k) * J + ankle].y);
    auto planted = [&](int k) {
      const Vec3& p = positions[static_cast<std::size_t>(k) * J + ankle];
      const double body = pelvis >= 0 ? horizontal_speed(positions, F, J, pelvis, k, fps) : 0.0;
      return p.y <= floor + options.height_tolerance_cm &&
             horizontal_speed(positions, F, J, ankle, k, fps) <=
                 options.speed_tolerance_cm_s + options.body_speed_fraction * body;
    };
    for (int k = 0; k < F;) {
      if (!planted(k)) {
        ++k;
        continue;
      }
      int last = k;
      while (last + 1 < F && planted(last + 1)) ++last;
      if (last - k + 1 >= std::max(1, options.min_frames)) {
        FootContact c{side, k, last, {}};
        for (int f = k; f <= last; ++f) c.pin += positions[static_cast<std::size_t>(f) * J + ankle];
        c.pin *= 1.0 / (last - k + 1);
        contacts.push_back(c);
      }
      k = last + 1;
    }
  }
  return contacts;
}

FootSliding foot_sliding(const motion::Clip& clip, const Legs& legs, const std::vector<FootContact>& contacts) {
  FootSliding s;
  if (contacts.empty() || !legs.found()) return s;
  const std::vector<Vec3> positions = motion::joint_positions(clip);
  const int J = clip.joint_count(), F = clip.frame_count();
  double sum = 0;
  for (const auto& c : contacts) {
    const int ankle = side_leg(legs, c.side).foot;
    for (int k = std::max(0, c.first); k < std::min(c.last, F - 1); ++k) {
      sum += horizontal_distance(positions[static_cast<std::size_t>(k + 1) * J + ankle],
                                 positions[static_cast<std::size_t>(k) * J + ankle]) *
             clip.fps();
      ++s.steps;
    }
  }
  s.mean_speed_cm_s = s.steps > 0 ? sum / static_cast<double>(s.steps) : 0.0;
  return s;
}

FootCleanupReport clean_foot_sliding(motion::Clip& clip, const FootContactOptions& options) {
  FootCleanupReport r;
  const Legs legs = find_legs(clip.skeleton);
  r.legs_found = legs.found();
  if (!r.legs_found) return r;
  const std::vector<FootContact> contacts = detect_foot_contacts(clip, legs, options);
  r.contacts = static_cast<int>(contacts.size());
  for (const auto& c : contacts) r.contact_frames += c.last - c.first + 1;
  r.before = foot_sliding(clip, legs, contacts);
  if (contacts.empty()) {
    r.after = r.before;
    return r;
  }

  // Pin weight and pin per frame and foot: 1 on a contact, easing to 0 over
  // blend_frames on either side; the nearer contact wins where ramps meet.
  const int F = clip.frame_count(), J = clip.joint_count();
  const int B = std::max(0, options.blend_frames);
  std::array<std::vector<double>, 2> weight{std::vector<double>(F, 0.0), std::vector<double>(F, 0.0)};
  std::array<std::vector<Vec3>, 2> pin{std::vector<Vec3>(F), std::vector<Vec3>(F)};
  for (const auto& c : contacts) {
    for (int k = std::max(0, c.first - B); k <= std::min(F - 1, c.last + B); ++k) {
      const int d = k < c.first ? c.first - k : (k > c.last ? k - c.last : 0);
      const double w = d == 0 ? 1.0 : smoothstep(1.0 - static_cast<double>(d) / (B + 1));
      if (w > weight[c.side][k]) {
        weight[c.side][k] = w;
        pin[c.side][k] = c.pin;
      }
    }
  }

  std::vector<motion::Transform> globals(static_cast<std::size_t>(J));
  for (int k = 0; k < F; ++k) {
    if (weight[0][k] <= 0 && weight[1][k] <= 0) continue;
    const motion::ForwardKinematicsJob fk{.skeleton = &clip.skeleton, .pose = clip.pose(k), .output = globals};
    if (!fk.Run()) throw base::Error("foot contacts: frame " + std::to_string(k) + " is not finite");
    for (int side = 0; side < 2; ++side) {
      const double w = weight[side][k];
      if (w <= 0) continue;
      const Leg& leg = side_leg(legs, side);
      const Vec3 ankle = globals[leg.foot].translation;
      const Vec3 hip = globals[leg.upper].translation, knee = globals[leg.mid].translation;
      Vec3 pole = knee - (hip + ankle) * 0.5;
      if (!(motion::norm(pole) > 1e-6)) pole = Vec3{0, 0, 1};
      motion::LimbIkJob job;
      job.skeleton = &clip.skeleton;
      job.translations = std::span<const motion::Vec3>(clip.translations).subspan(static_cast<std::size_t>(k) * J, J);
      job.rotations = std::span<motion::Quat>(clip.rotations).subspan(static_cast<std::size_t>(k) * J, J);
      job.upper = leg.upper;
      job.mid = leg.mid;
      job.end = leg.foot;
      job.target_position = {ankle.x + (pin[side][k].x - ankle.x) * w, ankle.y,
                             ankle.z + (pin[side][k].z - ankle.z) * w};
      job.use_target_orientation = true;
      job.target_orientation = globals[leg.foot].rotation;
      job.pole = pole;
      if (!job.Run())
        throw base::Error("foot contacts: the leg ending at joint " +
                          base::quote_token(clip.skeleton.joint(leg.foot).name) + " cannot be solved at frame " +
                          std::to_string(k));
    }
  }

  r.after = foot_sliding(clip, legs, contacts);
  const std::vector<Vec3> positions = motion::joint_positions(clip);
  for (const auto& c : contacts) {
    const int ankle = side_leg(legs, c.side).foot;
    for (int k = c.first; k <= c.last; ++k)
      r.max_pin_error_cm =
          std::max(r.max_pin_error_cm, horizontal_distance(positions[static_cast<std::size_t>(k) * J + ankle], c.pin));
  }
  return r;
}

}  // namespace troupe::crowd

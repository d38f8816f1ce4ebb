#include "motion/mirror.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "base/error.h"
#include "motion/quat.h"

namespace troupe::motion {

namespace {

struct Pattern {
  std::string_view left, right;
  bool prefix;  // otherwise suffix
};

// Longest patterns first so "Left" wins over "L".
constexpr std::array<Pattern, 12> kPatterns = {{
    {"Left", "Right", true},
    {"left", "right", true},
    {"LEFT", "RIGHT", true},
    {"Left", "Right", false},
    {"left", "right", false},
    {"_L", "_R", false},
    {"_l", "_r", false},
    {".L", ".R", false},
    {".l", ".r", false},
    {"L_", "R_", true},
    {"l_", "r_", true},
    {"-L", "-R", false},
}};

// The four reflections in a joint's frame that are diagonal sign matrices.
constexpr std::array<Reflection, 4> kCandidates = {{{-1, 1, 1}, {1, -1, 1}, {1, 1, -1}, {-1, -1, -1}}};

bool starts_with(const std::string& s, std::string_view p) {
  return s.size() > p.size() && s.compare(0, p.size(), p) == 0;
}
bool ends_with(const std::string& s, std::string_view p) {
  return s.size() > p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

Vec3 reflect(const Reflection& s, const Vec3& v) { return {s[0] * v.x, s[1] * v.y, s[2] * v.z}; }

// a·R·b for diagonal sign matrices a and b (det(a)·det(b) = 1, so the result
// is a rotation).
Quat conjugate_by(const Reflection& a, const Quat& r, const Reflection& b) {
  Mat3 m = quat_to_matrix(r);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m.m[i][k] *= a[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(k)];
  return quat_from_matrix(m);
}

// Sum of ‖S·o_{m(c)} − o_c‖² over the bones (children and end sites) of
// joint j. `worst` (optional) takes the largest misfit over the bones whose
// translation is the offset (not animated by position channels): only those
// can end up displaced.
double offset_cost(const Skeleton& sk, const std::vector<int>& partner, int j, const Reflection& s, double* worst) {
  double cost = 0;
  const int mj = partner[static_cast<std::size_t>(j)];
  for (int c = j + 1; c < sk.joint_count(); ++c) {
    if (sk.joint(c).parent != j) continue;
    const Vec3 d = reflect(s, sk.joint(partner[static_cast<std::size_t>(c)]).offset) - sk.joint(c).offset;
    cost += dot(d, d);
    if (worst && !sk.joint(c).has_position_channels()) *worst = std::max(*worst, norm(d));
  }
  // End sites pair up by their order under each joint.
  std::vector<Vec3> mine, theirs;
  for (const auto& e : sk.end_sites()) {
    if (e.parent == j) mine.push_back(e.offset);
    if (e.parent == mj) theirs.push_back(e.offset);
  }
  for (std::size_t i = 0; i < mine.size() && i < theirs.size(); ++i) {
    const Vec3 d = reflect(s, theirs[i]) - mine[i];
    cost += dot(d, d);
    if (worst) *worst = std::max(*worst, norm(d));
  }
  return cost;
}

}  // namespace

std::string mirror_name(const std::string& name) {
  for (const auto& pat : kPatterns) {
    for (int side = 0; side < 2; ++side) {
      const std::string_view from = side == 0 ? pat.left : pat.right;
      const std::string_view to = side == 0 ? pat.right : pat.left;
      if (pat.prefix && starts_with(name, from)) return std::string(to) + name.substr(from.size());
      if (!pat.prefix && ends_with(name, from)) return name.substr(0, name.size() - from.size()) + std::string(to);
    }
  }
  return "";
}

MirrorMap mirror_map(const Skeleton& sk, const Clip* motion) {
  MirrorMap map;
  const int J = sk.joint_count();
  map.partner.resize(static_cast<std::size_t>(J));
  for (int j = 0; j < J; ++j) {
    const std::string other = mirror_name(sk.joint(j).name);
    const int k = other.empty() ? -1 : sk.find(other);
    map.partner[static_cast<std::size_t>(j)] = k < 0 ? j : k;
    if (k >= 0 && k != j) ++map.pair_count;
  }
  map.pair_count /= 2;
  if (map.pair_count == 0)
    throw base::Error(
        "mirror: no left/right joint pairs found by name (expected names like Hand_L/Hand_R or LeftHand/RightHand)");
  for (int j = 0; j < J; ++j) {
    const int k = map.partner[static_cast<std::size_t>(j)];
    if (map.partner[static_cast<std::size_t>(k)] != j)
      throw base::Error("mirror: joint '" + sk.joint(j).name + "' and '" + sk.joint(k).name +
                        "' do not pair both ways");
    const int pj = sk.joint(j).parent, pk = sk.joint(k).parent;
    const int mpj = pj < 0 ? -1 : map.partner[static_cast<std::size_t>(pj)];
    if (mpj != pk)
      throw base::Error("mirror: joint '" + sk.joint(j).name + "' pairs with '" + sk.joint(k).name +
                        "' but their parents are not mirror images");
  }
  if (motion && motion->joint_count() != J) motion = nullptr;

  std::vector<Quat> reference;  // the reference pose: the clip's first frame
  if (motion && motion->frame_count() > 0) reference.assign(motion->rotations.begin(), motion->rotations.begin() + J);
  map.reflection.assign(static_cast<std::size_t>(J), Reflection{-1, 1, 1});
  std::vector<bool> done(static_cast<std::size_t>(J), false);
  for (int j = 0; j < J; ++j) {
    if (done[static_cast<std::size_t>(j)]) continue;
    const int mj = map.partner[static_cast<std::size_t>(j)];
    // Misfit of the offsets (RMS over the bones of j and its partner, data
    // units) and motion cost for each candidate.
    std::array<double, kCandidates.size()> misfit{}, motion_cost{};
    double bone_scale = 0;
    for (int c = 0; c < J; ++c)
      if (sk.joint(c).parent == j || sk.joint(c).parent == mj)
        bone_scale = std::max(bone_scale, norm(sk.joint(c).offset));
    for (std::size_t i = 0; i < kCandidates.size(); ++i) {
      const Reflection& s = kCandidates[i];
      misfit[i] = std::sqrt(offset_cost(sk, map.partner, j, s, nullptr) +
                            (mj != j ? offset_cost(sk, map.partner, mj, s, nullptr) : 0.0));
      // Motion cost: the angle between the mirrored local rotation of the
      // partner and the joint's own, in the clip's first frame (and the same
      // for the partner). Captured clips start from a near-symmetric stance;
      // later frames are not used because one-sided motion (waving one hand)
      // and anti-phase limbs (walking) would blur the comparison.
      if (motion && motion->frame_count() > 0) {
        const int p = sk.joint(j).parent;
        const Reflection& sp = p < 0 ? map.world : map.reflection[static_cast<std::size_t>(p)];
        motion_cost[i] = geodesic_angle(conjugate_by(sp, reference[static_cast<std::size_t>(mj)], s),
                                        reference[static_cast<std::size_t>(j)]);
        if (mj != j)
          motion_cost[i] += geodesic_angle(conjugate_by(sp, reference[static_cast<std::size_t>(j)], s),
                                           reference[static_cast<std::size_t>(mj)]);
      }
    }
    // Offsets decide first: candidates within 1% of the longest bone of the
    // best fit count as fitting (rigs are only nearly symmetric, and files
    // round their offsets). Among those, a joint keeps its parent's
    // reflection when it can (a limb continues the convention of the chain
    // it hangs from, so roll-free bones such as forearms and hands never
    // depend on the motion); only where a chain starts does the motion decide.
    const double min_misfit = *std::min_element(misfit.begin(), misfit.end());
    const double tolerance = 0.01 * bone_scale + 1e-9;
    const int parent = sk.joint(j).parent;
    const Reflection& inherited = parent < 0 ? map.world : map.reflection[static_cast<std::size_t>(parent)];
    std::size_t pick = kCandidates.size();
    for (std::size_t i = 0; i < kCandidates.size(); ++i) {
      if (misfit[i] > min_misfit + tolerance) continue;
      if (kCandidates[i] == inherited) {
        pick = i;
        break;
      }
      if (pick == kCandidates.size() || motion_cost[i] < motion_cost[pick] - 1e-9) pick = i;
    }
    const Reflection best = kCandidates[pick];
    map.reflection[static_cast<std::size_t>(j)] = best;
    map.reflection[static_cast<std::size_t>(mj)] = best;
    done[static_cast<std::size_t>(j)] = done[static_cast<std::size_t>(mj)] = true;
  }
  for (int j = 0; j < J; ++j)
    offset_cost(sk, map.partner, j, map.reflection[static_cast<std::size_t>(j)], &map.offset_error);
  return map;
}

Clip mirror(const Clip& clip) { return mirror(clip, mirror_map(clip.skeleton, &clip)); }

Clip mirror(const Clip& clip, const MirrorMap& map) {
  const Skeleton& sk = clip.skeleton;
  const int J = clip.joint_count();
  if (static_cast<int>(map.partner.size()) != J || static_cast<int>(map.reflection.size()) != J)
    throw base::Error("mirror: the mirror map is for another skeleton");
  Clip out = clip;
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (int j = 0; j < J; ++j) {
      const int k = map.partner[static_cast<std::size_t>(j)];
      const int p = sk.joint(j).parent;
      const Reflection& sp = p < 0 ? map.world : map.reflection[static_cast<std::size_t>(p)];
      out.rotation(f, j) = conjugate_by(sp, clip.rotation(f, k), map.reflection[static_cast<std::size_t>(j)]);
      out.translation(f, j) = reflect(sp, clip.translation(f, k));
    }
  }
  return out;
}

}  // namespace troupe::motion

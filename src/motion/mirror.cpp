#include "motion/mirror.h"

#include <array>
#include <cmath>
#include <string_view>

#include "motion/error.h"

namespace troupe::motion {

namespace {

struct Pattern {
  std::string_view left, right;
  bool prefix;  // otherwise suffix
};

// Longest patterns first so "Left" wins over "L".
constexpr std::array<Pattern, 12> kPatterns = {{
    {"Left", "Right", true},  {"left", "right", true},  {"LEFT", "RIGHT", true},
    {"Left", "Right", false}, {"left", "right", false}, {"_L", "_R", false},
    {"_l", "_r", false},      {".L", ".R", false},      {".l", ".r", false},
    {"L_", "R_", true},       {"l_", "r_", true},       {"-L", "-R", false},
}};

bool starts_with(const std::string& s, std::string_view p) { return s.size() > p.size() && s.compare(0, p.size(), p) == 0; }
bool ends_with(const std::string& s, std::string_view p) {
  return s.size() > p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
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

MirrorMap mirror_map(const Skeleton& sk) {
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
    throw Error("mirror: no left/right joint pairs found by name (expected names like Hand_L/Hand_R or LeftHand/RightHand)");
  for (int j = 0; j < J; ++j) {
    const int k = map.partner[static_cast<std::size_t>(j)];
    const int pj = sk.joint(j).parent, pk = sk.joint(k).parent;
    const int mpj = pj < 0 ? -1 : map.partner[static_cast<std::size_t>(pj)];
    if (mpj != pk)
      throw Error("mirror: joint '" + sk.joint(j).name + "' pairs with '" + sk.joint(k).name +
                  "' but their parents are not mirror images");
  }
  // The flipped axis that best maps offsets of left joints onto their partners.
  double best = INFINITY;
  for (int a = 0; a < 3; ++a) {
    double err = 0;
    int n = 0;
    for (int j = 0; j < J; ++j) {
      const int k = map.partner[static_cast<std::size_t>(j)];
      if (k == j) continue;
      Vec3 o = sk.joint(j).offset;
      o[a] = -o[a];
      const Vec3 d = o - sk.joint(k).offset;
      err += dot(d, d);
      ++n;
    }
    err = std::sqrt(err / n);
    if (err < best) {
      best = err;
      map.flipped_axis = static_cast<Axis>(a);
    }
  }
  map.symmetry_error = best;
  return map;
}

Clip mirror(const Clip& clip) {
  const MirrorMap map = mirror_map(clip.skeleton);
  const int a = static_cast<int>(map.flipped_axis);
  Clip out = clip;
  const int J = clip.joint_count();
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (int j = 0; j < J; ++j) {
      const int k = map.partner[static_cast<std::size_t>(j)];
      // S·R·S for S = diag with −1 at axis a: the quaternion's vector part
      // keeps its a-component and negates the other two.
      Quat q = clip.rotation(f, k);
      Vec3 v = q.vec() * -1.0;
      v[a] = -v[a];
      out.rotation(f, j) = {q.w, v.x, v.y, v.z};
      Vec3 t = clip.translation(f, k);
      t[a] = -t[a];
      out.translation(f, j) = t;
    }
  }
  return out;
}

}  // namespace troupe::motion

// BVH writer. Joints are written depth first (children in index order), and
// the frame values in that same order, so any topologically ordered skeleton
// writes a valid file.
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "base/math.h"
#include "motion/bvh.h"
#include "motion/euler.h"

namespace troupe::motion {

namespace {

using base::kPi;
constexpr double kRadToDeg = 180.0 / kPi;

// Shortest text that reads back to exactly v.
void append_exact(std::string& out, double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// An angle in degrees to 10 significant digits (≤ 1e-7°, far below 1e-4 cm
// at any joint position of a human skeleton).
void append_angle(std::string& out, double deg) {
  if (std::fabs(deg) < 5e-11) deg = 0;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, deg, std::chars_format::general, 10);
  out.append(buf, r.ptr);
}

// How to write one joint's rotation channels: the Euler order used for the
// decomposition (the listed rotation axes first, unlisted ones after) and, for
// each listed channel, which of the three decomposed angles it takes.
struct RotationPlan {
  RotationOrder order{};
  int listed = 0;
};

RotationPlan rotation_plan(const Joint& joint) {
  RotationPlan plan;
  bool used[3] = {false, false, false};
  int n = 0;
  for (Channel c : joint.channels) {
    if (is_position(c)) continue;
    plan.order[static_cast<std::size_t>(n++)] = static_cast<Axis>(channel_axis(c));
    used[channel_axis(c)] = true;
  }
  plan.listed = n;
  for (int a = 0; a < 3; ++a)
    if (!used[a]) plan.order[static_cast<std::size_t>(n++)] = static_cast<Axis>(a);
  return plan;
}

// The equivalent of angle `a` nearest to `previous` (adds multiples of 360°).
double unwrap(double a, double previous) { return a - 360.0 * std::round((a - previous) / 360.0); }

void write_hierarchy(std::string& out, const Skeleton& sk, int j, int depth, std::vector<int>& order,
                     const std::vector<std::vector<int>>& children, const std::vector<std::vector<int>>& sites) {
  // Explicit stack: (joint, depth, next child index); avoids recursion depth
  // limits on deep chains.
  struct Frame {
    int joint;
    int depth;
    std::size_t next;
  };
  std::vector<Frame> stack;
  auto open = [&](int joint, int d) {
    const std::string ind(static_cast<std::size_t>(d), '\t');
    const Joint& jt = sk.joint(joint);
    out += ind + (jt.parent < 0 ? "ROOT " : "JOINT ") + jt.name + "\n" + ind + "{\n";
    out += ind + "\tOFFSET ";
    append_exact(out, jt.offset.x);
    out += ' ';
    append_exact(out, jt.offset.y);
    out += ' ';
    append_exact(out, jt.offset.z);
    out += "\n" + ind + "\tCHANNELS " + std::to_string(jt.channels.size());
    for (Channel c : jt.channels) {
      out += ' ';
      out += channel_name(c);
    }
    out += '\n';
    order.push_back(joint);
    stack.push_back({joint, d, 0});
  };
  open(j, depth);
  while (!stack.empty()) {
    Frame& f = stack.back();
    const auto& kids = children[static_cast<std::size_t>(f.joint)];
    if (f.next < kids.size()) {
      const int child = kids[f.next++];
      const int d = f.depth + 1;
      open(child, d);
      continue;
    }
    const std::string ind(static_cast<std::size_t>(f.depth), '\t');
    for (int s : sites[static_cast<std::size_t>(f.joint)]) {
      const Vec3& o = sk.end_sites()[static_cast<std::size_t>(s)].offset;
      out += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET ";
      append_exact(out, o.x);
      out += ' ';
      append_exact(out, o.y);
      out += ' ';
      append_exact(out, o.z);
      out += "\n" + ind + "\t}\n";
    }
    out += ind + "}\n";
    stack.pop_back();
  }
}

}  // namespace

std::string write_bvh(const Clip& clip) {
  const Skeleton& sk = clip.skeleton;
  const int J = sk.joint_count();
  if (J == 0) throw base::Error("write_bvh: the clip has no joints");
  std::vector<std::vector<int>> children(static_cast<std::size_t>(J)), sites(static_cast<std::size_t>(J));
  for (int j = 1; j < J; ++j) children[static_cast<std::size_t>(sk.joint(j).parent)].push_back(j);
  for (std::size_t s = 0; s < sk.end_sites().size(); ++s)
    sites[static_cast<std::size_t>(sk.end_sites()[s].parent)].push_back(static_cast<int>(s));

  std::string out;
  out.reserve(static_cast<std::size_t>(clip.frame_count()) * static_cast<std::size_t>(sk.channel_count()) * 11 +
              static_cast<std::size_t>(J) * 160 + 256);
  out += "HIERARCHY\n";
  std::vector<int> order;
  write_hierarchy(out, sk, 0, 0, order, children, sites);

  out += "MOTION\nFrames: " + std::to_string(clip.frame_count()) + "\nFrame Time: ";
  append_exact(out, clip.frame_time);
  out += '\n';

  std::vector<RotationPlan> plans(static_cast<std::size_t>(J));
  for (int j = 0; j < J; ++j) plans[static_cast<std::size_t>(j)] = rotation_plan(sk.joint(j));
  // Previous frame's angles (degrees) per joint, for continuity.
  std::vector<std::array<double, 3>> previous(static_cast<std::size_t>(J), {0, 0, 0});

  for (int f = 0; f < clip.frame_count(); ++f) {
    bool first_value = true;
    for (int j : order) {
      const Joint& jt = sk.joint(j);
      if (jt.channels.empty()) continue;
      const auto ju = static_cast<std::size_t>(j);
      std::array<double, 3> deg{0, 0, 0};
      if (plans[ju].listed > 0) {
        const Vec3 a = quat_to_euler(clip.rotation(f, j), plans[ju].order) * kRadToDeg;
        deg = {a.x, a.y, a.z};
        for (int k = 0; k < 3; ++k)
          deg[static_cast<std::size_t>(k)] =
              unwrap(deg[static_cast<std::size_t>(k)], previous[ju][static_cast<std::size_t>(k)]);
        previous[ju] = deg;
      }
      int rot_index = 0;
      for (Channel c : jt.channels) {
        if (!first_value) out += ' ';
        first_value = false;
        if (is_position(c))
          append_exact(out, clip.translation(f, j)[channel_axis(c)]);
        else
          append_angle(out, deg[static_cast<std::size_t>(rot_index++)]);
      }
    }
    out += '\n';
  }
  return out;
}

void write_bvh_file(const Clip& clip, const std::string& path) { base::write_file_atomic(path, write_bvh(clip)); }

}  // namespace troupe::motion

#include "crowd/stitch.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "base/error.h"
#include "crowd/cage.h"
#include "crowd/polygon.h"
#include "crowd/spatial_editor.h"

namespace troupe::crowd {
namespace {

CageShape ccw(const CageShape& c) {
  CageShape out = c;
  if (signed_area2(out.boundary) < 0) std::reverse(out.boundary.begin(), out.boundary.end());
  return out;
}

// Velocity at a path end, m/s: from the last (first) two points.
Vec2 end_velocity(const Character& c) {
  const std::size_t n = c.path.size();
  return (1.0 / (c.time[n - 1] - c.time[n - 2])) * (c.path[n - 1] - c.path[n - 2]);
}
Vec2 start_velocity(const Character& c) { return (1.0 / (c.time[1] - c.time[0])) * (c.path[1] - c.path[0]); }

constexpr double kStill = 1e-3;  // m/s: slower than this has no heading

}  // namespace

StitchReport stitch_groups(Scene& scene, int from, int to, const StitchOptions& options) {
  const int nc = static_cast<int>(scene.cages.size());
  for (int c : {from, to}) {
    if (c < 0 || c >= nc)
      throw base::Error("stitch: no cage " + std::to_string(c) + " (the scene has " + std::to_string(nc) + ")");
    if (scene.cages[static_cast<std::size_t>(c)].domain != CageDomain::space)
      throw base::Error("stitch: cage " + std::to_string(c) + " is a time cage, expected a space cage");
  }
  if (from == to) throw base::Error("stitch: the two cages must differ");
  if (!(options.gap > 0) || !std::isfinite(options.gap))
    throw base::Error("stitch: the gap must be a positive number of seconds");

  Scene out = scene;
  const CageBinding bf = bind_cage(out, ccw(out.cages[static_cast<std::size_t>(from)]), {0.0});
  const CageBinding bt = bind_cage(out, ccw(out.cages[static_cast<std::size_t>(to)]), {0.0});
  std::vector<int> ends, starts;
  for (int c = 0; c < static_cast<int>(out.characters.size()); ++c) {
    const int last = static_cast<int>(out.characters[static_cast<std::size_t>(c)].path.size()) - 1;
    if (bf.row({c, last}) >= 0)
      ends.push_back(c);
    else if (bt.row({c, 0}) >= 0)
      starts.push_back(c);
  }
  if (ends.empty()) throw base::Error("stitch: no path ends in cage " + std::to_string(from));
  if (starts.empty()) throw base::Error("stitch: no path starts in cage " + std::to_string(to));

  // 1. Move the starting group rigidly and in time.
  Vec2 ca, va, cb, vb;
  double latest_end = -1e300, earliest_start = 1e300;
  for (int c : ends) {
    const Character& ch = out.characters[static_cast<std::size_t>(c)];
    ca = ca + ch.path.back(), va = va + end_velocity(ch);
    latest_end = std::max(latest_end, ch.time.back());
  }
  for (int c : starts) {
    const Character& ch = out.characters[static_cast<std::size_t>(c)];
    cb = cb + ch.path.front(), vb = vb + start_velocity(ch);
    earliest_start = std::min(earliest_start, ch.time.front());
  }
  ca = (1.0 / static_cast<double>(ends.size())) * ca, va = (1.0 / static_cast<double>(ends.size())) * va;
  cb = (1.0 / static_cast<double>(starts.size())) * cb, vb = (1.0 / static_cast<double>(starts.size())) * vb;
  const double turn =
      norm(va) > kStill && norm(vb) > kStill ? std::atan2(cross(vb, va), dot(vb, va)) : 0.0;  // radians, vb → va
  const double cs = std::cos(turn), sn = std::sin(turn);
  const auto rotate = [&](Vec2 d) { return Vec2{cs * d.x - sn * d.y, sn * d.x + cs * d.y}; };
  const Vec2 anchor = ca + options.gap * va;
  const double shift = latest_end + options.gap - earliest_start;
  const auto place = [&](Vec2 p) { return anchor + rotate(p - cb); };
  for (int c : starts) {
    Character& ch = out.characters[static_cast<std::size_t>(c)];
    const double t0 = ch.time.front();
    for (Vec2& p : ch.path) p = place(p);
    for (double& t : ch.time) t += shift;
    ch.start_frame += static_cast<int>(std::lround((ch.time.front() - t0) * out.fps));
  }
  for (Vec2& v : out.cages[static_cast<std::size_t>(to)].boundary) v = place(v);

  // 2. Pair ends and starts, nearest first (where each end would be when
  // its candidate starts).
  const auto target = [&](int a, int b) {
    const Character& ea = out.characters[static_cast<std::size_t>(a)];
    const Character& sb = out.characters[static_cast<std::size_t>(b)];
    return ea.path.back() + (sb.time.front() - ea.time.back()) * end_velocity(ea);
  };
  std::vector<std::tuple<double, int, int>> cand;
  for (int a : ends)
    for (int b : starts)
      cand.emplace_back(norm(target(a, b) - out.characters[static_cast<std::size_t>(b)].path[0]), a, b);
  std::sort(cand.begin(), cand.end());
  std::vector<char> used(out.characters.size(), 0);
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [d, a, b] : cand) {
    (void)d;
    if (used[static_cast<std::size_t>(a)] || used[static_cast<std::size_t>(b)]) continue;
    used[static_cast<std::size_t>(a)] = used[static_cast<std::size_t>(b)] = 1;
    pairs.emplace_back(a, b);
  }
  StitchReport report;
  report.pairs = static_cast<int>(pairs.size());
  report.unpaired_ends = static_cast<int>(ends.size() - pairs.size());
  report.unpaired_starts = static_cast<int>(starts.size() - pairs.size());

  // 3. Drag the starting group's cage so every pair meets.
  {
    const CageShape shape = ccw(out.cages[static_cast<std::size_t>(to)]);
    const CageMesh mesh = triangulate_cage(shape.boundary);
    const CageBinding binding = bind_cage(out, shape, options.bind);
    std::vector<SpatialHandle> handles;
    std::vector<Vec2> begin, goal;
    for (const auto& [a, b] : pairs) {
      SpatialHandle h;
      h.kind = SpatialHandle::Kind::path_point;
      h.point = {b, 0};
      h.target = out.characters[static_cast<std::size_t>(b)].path[0];
      handles.push_back(h);
      begin.push_back(h.target);
      goal.push_back(target(a, b));
    }
    SpatialOptions so;
    so.measure_interactions = false;
    so.snapback_algorithm = options.snapback;
    SpatialEditor editor;
    editor.begin(out, mesh, binding, handles, so);
    constexpr int kSteps = 10;  // as a drag of the mouse would
    for (int k = 1; k <= kSteps; ++k) {
      std::vector<Vec2> t(begin.size());
      const double f = static_cast<double>(k) / kSteps;
      for (std::size_t h = 0; h < t.size(); ++h) t[h] = begin[h] + f * (goal[h] - begin[h]);
      editor.solve(t);
    }
    editor.release();
    const std::vector<Vec2> boundary = editor.deformed_boundary();
    std::vector<Vec2> disp(binding.points.size());
    const CageDeformJob job{&binding, boundary, disp, 0, {}};
    if (!job.Run()) throw base::Error("stitch: the drag of cage " + std::to_string(to) + " is not finite");
    apply_cage_displacements(binding, disp, out);
    out.cages[static_cast<std::size_t>(to)].boundary = boundary;
    if (signed_area2(scene.cages[static_cast<std::size_t>(to)].boundary) < 0)
      std::reverse(out.cages[static_cast<std::size_t>(to)].boundary.begin(),
                   out.cages[static_cast<std::size_t>(to)].boundary.end());
    for (std::size_t h = 0; h < pairs.size(); ++h)
      report.handle_residual_m = std::max(
          report.handle_residual_m, norm(out.characters[static_cast<std::size_t>(pairs[h].second)].path[0] - goal[h]));
  }

  // 4. Join each pair: end, Hermite transition, start.
  std::vector<int> joined_into(out.characters.size(), -1), offset(out.characters.size(), 0);
  std::vector<int> first_transition(out.characters.size(), 0);  // of an end: its first point after the old end
  for (const auto& [a, b] : pairs) {
    Character& ea = out.characters[static_cast<std::size_t>(a)];
    first_transition[static_cast<std::size_t>(a)] = static_cast<int>(ea.path.size());
    const Character& sb = out.characters[static_cast<std::size_t>(b)];
    const Vec2 p0 = ea.path.back(), p1 = sb.path.front();
    const double t0 = ea.time.back(), t1 = sb.time.front(), dt = t1 - t0;
    const Vec2 m0 = dt * end_velocity(ea), m1 = dt * start_velocity(sb);
    const int inner = std::max(0, static_cast<int>(std::lround(dt * out.fps)) - 1);
    Vec2 prev = p0;
    double prev_t = t0;
    for (int k = 1; k <= inner + 1; ++k) {
      const double s = static_cast<double>(k) / (inner + 1), s2 = s * s, s3 = s2 * s;
      const Vec2 p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
      const double t = t0 + s * dt;
      report.max_speed_m_s = std::max(report.max_speed_m_s, norm(p - prev) / (t - prev_t));
      prev = p, prev_t = t;
      if (k <= inner) {
        ea.path.push_back(p);
        ea.time.push_back(t);
        ++report.transition_points;
      }
    }
    joined_into[static_cast<std::size_t>(b)] = a;
    offset[static_cast<std::size_t>(b)] = static_cast<int>(ea.path.size());
    ea.path.insert(ea.path.end(), sb.path.begin(), sb.path.end());
    ea.time.insert(ea.time.end(), sb.time.begin(), sb.time.end());
    for (std::size_t k = 1; k < ea.path.size(); ++k)
      report.max_jump_m = std::max(report.max_jump_m, norm(ea.path[k] - ea.path[k - 1]));
  }

  // The joined starts leave; indices after them move down.
  std::vector<int> new_index(out.characters.size(), -1);
  std::vector<Character> kept;
  for (std::size_t c = 0; c < out.characters.size(); ++c)
    if (joined_into[c] < 0) {
      new_index[c] = static_cast<int>(kept.size());
      kept.push_back(std::move(out.characters[c]));
    }
  const auto remap = [&](int& c, int& k) {
    if (joined_into[static_cast<std::size_t>(c)] >= 0) {
      k += offset[static_cast<std::size_t>(c)];
      c = joined_into[static_cast<std::size_t>(c)];
    }
    c = new_index[static_cast<std::size_t>(c)];
  };
  for (SpatialInteraction& it : out.spatial) remap(it.a, it.i), remap(it.b, it.j);
  for (TemporalInteraction& it : out.temporal) remap(it.a, it.i), remap(it.b, it.j);
  // A tie between an end and the start it joined is now within one path.
  std::erase_if(out.spatial, [](const SpatialInteraction& it) { return it.a == it.b; });
  std::erase_if(out.temporal, [](const TemporalInteraction& it) { return it.a == it.b; });
  out.characters = std::move(kept);
  // The joined points are path ends no more: their tangent (eq. 4.1) is now
  // a central difference, so ties there are re-expressed from where the
  // points are.
  std::vector<std::pair<int, int>> seams;  // (character, point) whose tangent changed
  for (const auto& [a, b] : pairs) {
    const int c = new_index[static_cast<std::size_t>(a)], start = offset[static_cast<std::size_t>(b)];
    seams.emplace_back(c, start);
    seams.emplace_back(c, start - 1);
    seams.emplace_back(c, first_transition[static_cast<std::size_t>(a)] - 1);
    seams.emplace_back(c, first_transition[static_cast<std::size_t>(a)]);
  }
  const auto at_seam = [&](int c, int k) {
    return std::find(seams.begin(), seams.end(), std::pair{c, k}) != seams.end();
  };
  for (SpatialInteraction& it : out.spatial)
    if (at_seam(it.a, it.i) || at_seam(it.b, it.j)) exact_spatial_interaction(out, it.a, it.i, it.b, it.j, it);
  std::vector<int> order;
  for (int c : out.track_order)
    if (new_index[static_cast<std::size_t>(c)] >= 0) order.push_back(new_index[static_cast<std::size_t>(c)]);
  out.track_order = std::move(order);
  scene = std::move(out);
  return report;
}

}  // namespace troupe::crowd

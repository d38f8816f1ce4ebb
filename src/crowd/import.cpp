#include "crowd/import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string_view>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/homography.h"
#include "crowd/polygon.h"
#include "crowd/trajectory_text.h"

namespace troupe::crowd {

namespace {

constexpr double kAnnotationInterval = 0.4;  // seconds: ETH and UCY annotate every 0.4 s
// Resampled path points of a whole import at most: the largest real set
// (ETH/UCY, 30 fps) has under 10^5; a wrong rate or frame number must not
// take minutes and gigabytes.
constexpr long long kMaxImportPoints = 5'000'000;
constexpr double kMaxSourceFps = 10'000;  // frames per second of a file's frame numbers

// The shortest text of a number ("30", "0.4", "1e+05").
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

// One pedestrian's observations, ordered by time: times τ_k (s) and positions.
struct Track {
  long id = 0;
  std::vector<double> t;
  std::vector<Vec2> p;
};

// Cubic Hermite through (τ_k, p_k) with Catmull-Rom tangents (non-uniform
// spacing; one-sided at the ends), evaluated at time s in [τ_0, τ_last].
Vec2 spline_at(const Track& tr, std::size_t k, double s) {
  const std::size_t n = tr.t.size();
  auto tangent = [&](std::size_t i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 >= n ? n - 1 : i + 1;
    const double dt = tr.t[hi] - tr.t[lo];
    return dt > 0 ? (1.0 / dt) * (tr.p[hi] - tr.p[lo]) : Vec2{};
  };
  const double h = tr.t[k + 1] - tr.t[k];
  const double u = h > 0 ? std::clamp((s - tr.t[k]) / h, 0.0, 1.0) : 0.0;
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  return h00 * tr.p[k] + (h10 * h) * tangent(k) + h01 * tr.p[k + 1] + (h11 * h) * tangent(k + 1);
}

// The character of a track resampled at the scene rate, or false when it
// spans fewer than two scene frames.
bool resample(const Track& tr, double fps, Character& out) {
  const double first = tr.t.front(), last = tr.t.back();
  const auto f0 = static_cast<long>(std::ceil(first * fps - 1e-9)),
             f1 = static_cast<long>(std::floor(last * fps + 1e-9));
  if (f1 - f0 + 1 < 2 || f0 < std::numeric_limits<int>::min() || f1 > std::numeric_limits<int>::max()) return false;
  out.id = tr.id;
  out.start_frame = static_cast<int>(f0);
  out.path.clear();
  out.time.clear();
  std::size_t k = 0;
  for (long f = f0; f <= f1; ++f) {
    const double s = static_cast<double>(f) / fps;
    while (k + 2 < tr.t.size() && tr.t[k + 1] < s) ++k;
    out.path.push_back(tr.t.size() == 1 ? tr.p[0] : spline_at(tr, k, s));
    out.time.push_back(s);
  }
  return true;
}

// Speed (m/s) of character c at path point k, over the span of its tangent.
double speed_at(const Character& c, int k, double fps) {
  const int n = static_cast<int>(c.path.size());
  const int span = std::min(n - 1, k + 1) - std::max(0, k - 1);
  return span > 0 ? norm(path_tangent(c, k)) * fps / span : 0.0;
}

void add_group_interactions(Scene& scene, const std::vector<Group>& groups, const ImportOptions& o, ImportReport& rep) {
  const double interval_s = o.interaction_interval_s;
  std::map<long, int> index;
  for (std::size_t c = 0; c < scene.characters.size(); ++c) index[scene.characters[c].id] = static_cast<int>(c);
  const auto step = std::max(1L, std::lround(interval_s * scene.fps));
  std::set<std::pair<int, int>> done;
  for (const Group& g : groups) {
    std::vector<int> members;
    for (long id : g) {
      const auto it = index.find(id);
      if (it == index.end())
        ++rep.group_members_missing;
      else
        members.push_back(it->second);
    }
    for (std::size_t u = 0; u < members.size(); ++u)
      for (std::size_t v = u + 1; v < members.size(); ++v) {
        const int a = std::min(members[u], members[v]), b = std::max(members[u], members[v]);
        if (a == b || !done.insert({a, b}).second) continue;
        const Character &ca = scene.characters[static_cast<std::size_t>(a)],
                        &cb = scene.characters[static_cast<std::size_t>(b)];
        const long from = std::max(ca.start_frame, cb.start_frame);
        const long to = std::min<long>(ca.start_frame + static_cast<long>(ca.path.size()),
                                       cb.start_frame + static_cast<long>(cb.path.size())) -
                        1;
        for (long f = from; f <= to; f += step) {
          const int i = static_cast<int>(f - ca.start_frame), j = static_cast<int>(f - cb.start_frame);
          const Vec2 pa = ca.path[static_cast<std::size_t>(i)], pb = cb.path[static_cast<std::size_t>(j)];
          if (norm(pa - pb) > o.together_within_m) {
            ++rep.apart;
            continue;
          }
          if (speed_at(ca, i, scene.fps) < o.min_walking_speed || speed_at(cb, j, scene.fps) < o.min_walking_speed) {
            ++rep.standing;
            continue;
          }
          SpatialInteraction s;
          if (!exact_spatial_interaction(scene, a, i, b, j, s))
            continue;  // one of them stands still: no frame to express the offset in
          scene.spatial.push_back(s);
          scene.temporal.push_back(
              {a, i, b, j, ca.time[static_cast<std::size_t>(i)] - cb.time[static_cast<std::size_t>(j)]});
        }
      }
  }
}

// The most common positive frame step between a pedestrian's consecutive observations.
long modal_step(const std::vector<TrackPoint>& sorted) {
  std::map<long, long> count;
  for (std::size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].id == sorted[k - 1].id && sorted[k].frame > sorted[k - 1].frame)
      ++count[sorted[k].frame - sorted[k - 1].frame];
  long best = 0, best_count = 0;
  for (const auto& [step, n] : count)
    if (n > best_count) best = step, best_count = n;
  return best;
}

// How a file's time stamps read, for the report and the messages.
struct Timing {
  double source_fps = 0;  // frames per second of the frame numbers (0: seconds)
  std::string stamps;     // "the frame numbers at 25 per second" or "the times in seconds"
  std::string check;      // what to check when the times make no scene: "--source-fps and the frame numbers"
};

Timing frame_timing(double source_fps) {
  return {source_fps, "the frame numbers at " + num(source_fps) + " per second", "--source-fps and the frame numbers"};
}

void check_options(const ImportOptions& o) {
  if (!(o.fps > 0) || !std::isfinite(o.fps) || o.fps > kMaxSceneFps)
    throw base::Error("import: the scene fps must be a positive number at most " + num(kMaxSceneFps) +
                      " (--fps), got " + num(o.fps));
  if (!(o.interaction_interval_s > 0) || !std::isfinite(o.interaction_interval_s))
    throw base::Error("import: the interaction interval must be a positive number of seconds");
  if (!(o.together_within_m > 0) || !std::isfinite(o.together_within_m))
    throw base::Error("import: the walking-together distance must be a positive number of metres");
  if (!(o.min_walking_speed >= 0) || !std::isfinite(o.min_walking_speed))
    throw base::Error("import: the minimum walking speed must be a non-negative number of m/s");
}

// The scene of observations stamped with seconds, in any order (the core of
// scene_from_tracks and scene_from_timed).
Scene scene_from_points(std::vector<TimedPoint> points, const Timing& timing, const std::vector<Group>& groups,
                        const ImportOptions& o, ImportReport* report) {
  ImportReport rep;
  rep.observations = static_cast<long>(points.size());
  rep.source_fps = timing.source_fps;
  rep.times_in_seconds = timing.source_fps == 0;
  rep.groups = static_cast<long>(groups.size());
  std::stable_sort(points.begin(), points.end(),
                   [](const TimedPoint& a, const TimedPoint& b) { return a.id != b.id ? a.id < b.id : a.t < b.t; });
  Scene scene;
  scene.fps = o.fps;
  long long total = 0;
  double longest_s = 0;
  for (std::size_t k = 0; k < points.size();) {
    Track tr;
    tr.id = points[k].id;
    for (; k < points.size() && points[k].id == tr.id; ++k) {
      const double t = points[k].t;
      if (!tr.t.empty() && t <= tr.t.back()) continue;  // a repeated time stamp: keep the first
      tr.t.push_back(t);
      tr.p.push_back({points[k].x, points[k].y});
    }
    ++rep.pedestrians;
    if (!tr.t.empty()) {
      const double span_s = tr.t.back() - tr.t.front();
      longest_s = std::max(longest_s, span_s);
      total += static_cast<long long>(std::min(span_s * o.fps, 1e18)) + 1;
      if (total > kMaxImportPoints)
        throw base::Error("import: resampled at " + num(o.fps) + " fps the trajectories give more than " +
                          std::to_string(kMaxImportPoints) + " path points (pedestrian " + std::to_string(tr.id) +
                          " alone spans " + num(span_s) + " s with " + timing.stamps + "); check --fps, " +
                          timing.check);
      const double last_frame = std::max(std::abs(tr.t.front()), std::abs(tr.t.back())) * o.fps;
      if (last_frame > kMaxStartFrame)
        throw base::Error("import: pedestrian " + std::to_string(tr.id) + " is seen at scene frame " + num(last_frame) +
                          ", beyond ±" + std::to_string(kMaxStartFrame) + " (" + timing.stamps + "; check " +
                          timing.check + ")");
    }
    Character c;
    c.clip = o.clip;
    if (tr.t.size() >= 2 && resample(tr, o.fps, c))
      scene.characters.push_back(std::move(c));
    else
      ++rep.dropped;
  }
  if (scene.characters.empty())
    throw base::Error("import: no pedestrian spans two scene frames at " + num(o.fps) + " fps: with " + timing.stamps +
                      " the longest track lasts " + num(longest_s) + " s (check " + timing.check + " and --fps)");
  add_group_interactions(scene, groups, o, rep);
  validate(scene);
  if (report) *report = rep;
  return scene;
}

void check_source_fps(double source_fps) {
  if (!(source_fps > 0) || !std::isfinite(source_fps) || source_fps > kMaxSourceFps)
    throw base::Error(
        "import: the rate of the file's frame numbers (--source-fps, or the frame step of obsmat and "
        "frame id x y text) must be above 0 and at most " +
        num(kMaxSourceFps) + " per second, got " + num(source_fps));
}

std::vector<TimedPoint> in_seconds(const std::vector<TrackPoint>& points, double source_fps) {
  std::vector<TimedPoint> out;
  out.reserve(points.size());
  for (const TrackPoint& p : points) out.push_back({p.id, static_cast<double>(p.frame) / source_fps, p.x, p.y, p.line});
  return out;
}

}  // namespace

Scene scene_from_tracks(std::vector<TrackPoint> points, double source_fps, const std::vector<Group>& groups,
                        const ImportOptions& o, ImportReport* report) {
  check_options(o);
  check_source_fps(source_fps);
  return scene_from_points(in_seconds(points, source_fps), frame_timing(source_fps), groups, o, report);
}

Scene scene_from_timed(std::vector<TimedPoint> points, const std::vector<Group>& groups, const ImportOptions& o,
                       ImportReport* report) {
  check_options(o);
  return scene_from_points(std::move(points), {0, "the times in seconds", "the time column"}, groups, o, report);
}

Scene import_trajectories(const std::string& path, const ImportOptions& o, ImportReport* report) {
  const std::string text = base::read_file(path);
  const std::string format = detect_trajectory_format(text, path);
  TrackTable table;
  if (format == "obsmat") {
    for (const Observation& ob : parse_obsmat(text, path))
      table.frames.push_back({ob.id, ob.frame, ob.x, ob.y, ob.line});
  } else if (format == "frame-id-x-y") {
    table = parse_frame_id_xy(text, path);
  } else {
    table = parse_trajectory_csv(text, path);
  }
  if (!o.homography_path.empty()) apply_homography(read_homography_file(o.homography_path), table, path);
  const std::vector<Group> groups = o.groups_path.empty() ? std::vector<Group>{} : read_groups_file(o.groups_path);
  ImportReport rep;
  Scene scene;
  std::string rule;
  if (!table.timed.empty()) {
    if (o.source_fps > 0)
      throw base::Error("import: --source-fps does not apply to " + path + ": its header (" + table.columns +
                        ") has a time column in seconds");
    scene = scene_from_timed(std::move(table.timed), groups, o, &rep);
  } else {
    double source_fps = o.source_fps;
    rule = "--source-fps";
    if (source_fps <= 0 && format == "csv") {
      source_fps = o.fps;
      rule = "--fps";
    } else if (source_fps <= 0) {
      auto sorted = table.frames;
      std::stable_sort(sorted.begin(), sorted.end(), [](const TrackPoint& a, const TrackPoint& b) {
        return a.id != b.id ? a.id < b.id : a.frame < b.frame;
      });
      const long step = modal_step(sorted);
      if (step <= 0)
        throw base::ParseError(path, 0, "cannot tell the frame rate: no pedestrian is seen twice (give --source-fps)");
      source_fps = static_cast<double>(step) / kAnnotationInterval;
      rule = "frame step " + std::to_string(step) + " = " + num(kAnnotationInterval) + " s";
    }
    scene = scene_from_tracks(std::move(table.frames), source_fps, groups, o, &rep);
  }
  rep.format = format;
  rep.columns = table.columns;
  rep.source_rate = rule;
  rep.homography = o.homography_path;
  scene.source = path;
  if (report) *report = rep;
  return scene;
}

}  // namespace troupe::crowd

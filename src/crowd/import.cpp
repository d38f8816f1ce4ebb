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
#include "base/text.h"
#include "crowd/polygon.h"

namespace troupe::crowd {

namespace {

using base::for_each_line;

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

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = s.find(sep, pos);
    out.push_back(trim(s.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos)));
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return out;
}

bool whole_number(double v, long& out) {
  if (!(std::fabs(v) < 9e15) || v != std::floor(v)) return false;
  out = static_cast<long>(v);
  return true;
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

}  // namespace

std::string detect_trajectory_format(std::string_view text, const std::string& source_name) {
  std::string format;
  long bad_line = 0;
  std::string bad;
  base::for_each_line(text, [&](long number, std::string_view line) {
    if (!format.empty() || bad_line) return;
    line = trim(line);
    if (line.empty() || line.front() == '#') return;
    if (line.find(',') != std::string_view::npos) {
      format = "csv";
      return;
    }
    int tokens = 0;
    std::size_t pos = 0;
    while (pos < line.size()) {
      while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
      if (pos >= line.size()) break;
      ++tokens;
      while (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') ++pos;
    }
    if (tokens == 8)
      format = "obsmat";
    else {
      bad_line = number;
      bad = std::string(line.substr(0, 60));
    }
  });
  if (!format.empty()) return format;
  throw base::ParseError(
      source_name, bad_line,
      bad_line ? "expected an ETH/UCY obsmat line (8 numbers) or CSV id,frame,x,y, got " + base::quote_token(bad, 60)
               : "no trajectory data (the file is empty)");
}

std::vector<TrackPoint> parse_trajectory_csv(std::string_view text, const std::string& source_name) {
  std::vector<TrackPoint> out;
  bool first = true;
  base::for_each_line(text, [&](long number, std::string_view raw) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') return;
    const auto f = split(line, ',');
    double v[4];
    bool numeric = f.size() == 4;
    for (std::size_t k = 0; numeric && k < 4; ++k) numeric = base::parse_finite_double(f[k], v[k]);
    if (!numeric && first && f.size() == 4) {  // a header line
      first = false;
      return;
    }
    first = false;
    if (f.size() != 4)
      throw base::ParseError(source_name, number,
                             "expected 4 comma-separated fields id,frame,x,y, got " + std::to_string(f.size()));
    static const char* names[4] = {"id", "frame", "x", "y"};
    for (std::size_t k = 0; k < 4; ++k)
      if (!base::parse_finite_double(f[k], v[k]))
        throw base::ParseError(
            source_name, number,
            std::string("expected a finite number for ") + names[k] + ", got " + base::quote_token(f[k]));
    TrackPoint p;
    if (!whole_number(v[0], p.id)) throw base::ParseError(source_name, number, "expected a whole number for id");
    if (!whole_number(v[1], p.frame)) throw base::ParseError(source_name, number, "expected a whole number for frame");
    p.x = v[2];
    p.y = v[3];
    out.push_back(p);
  });
  if (out.empty()) throw base::ParseError(source_name, 0, "no trajectory rows (expected id,frame,x,y)");
  return out;
}

Scene scene_from_tracks(std::vector<TrackPoint> points, double source_fps, const std::vector<Group>& groups,
                        const ImportOptions& o, ImportReport* report) {
  if (!(o.fps > 0) || !std::isfinite(o.fps) || o.fps > kMaxSceneFps)
    throw base::Error("import: the scene fps must be a positive number at most " + num(kMaxSceneFps) +
                      " (--fps), got " + num(o.fps));
  if (!(source_fps > 0) || !std::isfinite(source_fps) || source_fps > kMaxSourceFps)
    throw base::Error(
        "import: the rate of the file's frame numbers (--source-fps, or the obsmat frame step) must be "
        "above 0 and at most " +
        num(kMaxSourceFps) + " per second, got " + num(source_fps));
  if (!(o.interaction_interval_s > 0) || !std::isfinite(o.interaction_interval_s))
    throw base::Error("import: the interaction interval must be a positive number of seconds");
  if (!(o.together_within_m > 0) || !std::isfinite(o.together_within_m))
    throw base::Error("import: the walking-together distance must be a positive number of metres");
  if (!(o.min_walking_speed >= 0) || !std::isfinite(o.min_walking_speed))
    throw base::Error("import: the minimum walking speed must be a non-negative number of m/s");
  ImportReport rep;
  rep.observations = static_cast<long>(points.size());
  rep.source_fps = source_fps;
  rep.groups = static_cast<long>(groups.size());
  std::stable_sort(points.begin(), points.end(), [](const TrackPoint& a, const TrackPoint& b) {
    return a.id != b.id ? a.id < b.id : a.frame < b.frame;
  });
  Scene scene;
  scene.fps = o.fps;
  long long total = 0;
  double longest_s = 0;
  for (std::size_t k = 0; k < points.size();) {
    Track tr;
    tr.id = points[k].id;
    for (; k < points.size() && points[k].id == tr.id; ++k) {
      const double t = static_cast<double>(points[k].frame) / source_fps;
      if (!tr.t.empty() && t <= tr.t.back()) continue;  // a repeated frame: keep the first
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
                          " alone spans " + num(span_s) + " s with the frame numbers at " + num(source_fps) +
                          " per second); check --fps, --source-fps and the frame numbers");
      const double last_frame = std::max(std::abs(tr.t.front()), std::abs(tr.t.back())) * o.fps;
      if (last_frame > kMaxStartFrame)
        throw base::Error("import: pedestrian " + std::to_string(tr.id) + " is seen at scene frame " + num(last_frame) +
                          ", beyond ±" + std::to_string(kMaxStartFrame) + " (frame numbers at " + num(source_fps) +
                          " per second; check --source-fps and the frame numbers)");
    }
    Character c;
    c.clip = o.clip;
    if (tr.t.size() >= 2 && resample(tr, o.fps, c))
      scene.characters.push_back(std::move(c));
    else
      ++rep.dropped;
  }
  if (scene.characters.empty())
    throw base::Error("import: no pedestrian spans two scene frames at " + num(o.fps) +
                      " fps: with the file's frame numbers at " + num(source_fps) +
                      " per second the longest track lasts " + num(longest_s) + " s (check --source-fps and --fps)");
  add_group_interactions(scene, groups, o, rep);
  validate(scene);
  if (report) *report = rep;
  return scene;
}

Scene import_trajectories(const std::string& path, const ImportOptions& o, ImportReport* report) {
  const std::string text = base::read_file(path);
  const std::string format = detect_trajectory_format(text, path);
  std::vector<TrackPoint> points;
  double source_fps = o.source_fps;
  if (format == "obsmat") {
    for (const Observation& ob : parse_obsmat(text, path)) points.push_back({ob.id, ob.frame, ob.x, ob.y});
    if (source_fps <= 0) {
      auto sorted = points;
      std::stable_sort(sorted.begin(), sorted.end(), [](const TrackPoint& a, const TrackPoint& b) {
        return a.id != b.id ? a.id < b.id : a.frame < b.frame;
      });
      const long step = modal_step(sorted);
      if (step <= 0)
        throw base::ParseError(path, 0, "cannot tell the frame rate: no pedestrian is seen twice (give --source-fps)");
      source_fps = static_cast<double>(step) / kAnnotationInterval;
    }
  } else {
    points = parse_trajectory_csv(text, path);
    if (source_fps <= 0) source_fps = o.fps;
  }
  const std::vector<Group> groups = o.groups_path.empty() ? std::vector<Group>{} : read_groups_file(o.groups_path);
  ImportReport rep;
  Scene scene = scene_from_tracks(std::move(points), source_fps, groups, o, &rep);
  rep.format = format;
  scene.source = path;
  if (report) *report = rep;
  return scene;
}

}  // namespace troupe::crowd

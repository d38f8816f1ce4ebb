#include "crowd/time_track.h"

#include <algorithm>
#include <cmath>

namespace troupe::crowd {

namespace {
constexpr double kFrameTolerance =
    1e-3;  // of a frame, at the ends of a span (cage edits keep times to float precision)
}  // namespace

FrameSpan scene_frames(const Character& c, double fps) {
  FrameSpan span;
  if (c.time.empty() || c.time.size() != c.path.size() || !(fps > 0) || !std::isfinite(fps)) return span;
  const double first = std::ceil(c.time.front() * fps - kFrameTolerance);
  const double last = std::floor(c.time.back() * fps + kFrameTolerance);
  // Scene bounds (scene.h) keep these far inside int.
  span.first = static_cast<int>(std::clamp(first, -2e9, 2e9));
  span.last = static_cast<int>(std::clamp(last, -2e9, 2e9));
  return span;
}

FrameSpan scene_frames(const Scene& scene) {
  FrameSpan all;
  bool any = false;
  for (const Character& c : scene.characters) {
    const FrameSpan s = scene_frames(c, scene.fps);
    if (s.count() == 0) continue;
    all.first = any ? std::min(all.first, s.first) : s.first;
    all.last = any ? std::max(all.last, s.last) : s.last;
    any = true;
  }
  return all;
}

bool place_at_time(const Character& c, double t, PathPlace& out) {
  const auto& T = c.time;
  if (T.empty() || T.size() != c.path.size() || !std::isfinite(t)) return false;
  // The tolerance of scene_frames, in seconds of this track.
  const double slack =
      T.size() > 1 ? kFrameTolerance * (T.back() - T.front()) / static_cast<double>(T.size() - 1) : kFrameTolerance;
  if (t < T.front() - slack || t > T.back() + slack) return false;
  if (T.size() == 1 || t <= T.front()) {
    out = {0, 0};
    return true;
  }
  if (t >= T.back()) {
    out = {static_cast<int>(T.size()) - 1, 0};
    return true;
  }
  // The last k with t_k ≤ t (then t < t_{k+1}).
  const auto it = std::upper_bound(T.begin(), T.end(), t);
  const auto k = static_cast<std::size_t>(it - T.begin()) - 1;
  const double span = T[k + 1] - T[k];
  out = {static_cast<int>(k), span > 0 ? std::clamp((t - T[k]) / span, 0.0, 1.0) : 0.0};
  return true;
}

Vec2 position_at(const Character& c, const PathPlace& p) {
  const auto k = static_cast<std::size_t>(p.k);
  if (k + 1 >= c.path.size() || p.alpha == 0) return c.path[k];
  return c.path[k] + p.alpha * (c.path[k + 1] - c.path[k]);
}

bool position_at_time(const Character& c, double t, Vec2& out) {
  PathPlace p;
  if (!place_at_time(c, t, p)) return false;
  out = position_at(c, p);
  return true;
}

bool position_at_frame(const Character& c, int f, double fps, Vec2& out) {
  return position_at_time(c, static_cast<double>(f) / fps, out);
}

FrameSampler::FrameSampler(const Character& c, double fps) : character_(&c), fps_(fps), span_(scene_frames(c, fps)) {
  on_frames_ = span_.count() == static_cast<int>(c.path.size());
  // t_k · fps = first + k, to 1e-9 s.
  const double tolerance = 1e-9 * fps;
  for (std::size_t k = 0; on_frames_ && k < c.time.size(); ++k)
    on_frames_ = std::fabs(c.time[k] * fps - (span_.first + static_cast<double>(k))) <= tolerance;
}

Vec2 FrameSampler::between_points(int f) const {
  Vec2 p;
  if (position_at_frame(*character_, f, fps_, p)) return p;
  // Within the span by the caller's contract: only rounding at its ends.
  return f <= span_.first ? character_->path.front() : character_->path.back();
}

std::vector<FrameSampler> frame_samplers(const Scene& scene) {
  std::vector<FrameSampler> out;
  out.reserve(scene.characters.size());
  for (const Character& c : scene.characters) out.emplace_back(c, scene.fps);
  return out;
}

}  // namespace troupe::crowd

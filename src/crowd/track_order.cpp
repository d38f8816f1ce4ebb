#include "crowd/track_order.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

// The mean of dot(p, a) over a path.
double mean_projection(const Character& c, Vec2 a) {
  double s = 0;
  for (const Vec2& p : c.path) s += dot(p, a);
  return s / static_cast<double>(c.path.size());
}

}  // namespace

std::vector<int> track_order_of(const Scene& scene) {
  const int n = static_cast<int>(scene.characters.size());
  if (scene.track_order.empty()) {
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    return order;
  }
  if (scene.track_order.size() != static_cast<std::size_t>(n))
    throw base::Error("track order lists " + std::to_string(scene.track_order.size()) + " tracks for " +
                      std::to_string(n) + " characters");
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (std::size_t r = 0; r < scene.track_order.size(); ++r) {
    const int c = scene.track_order[r];
    if (c < 0 || c >= n || seen[c])
      throw base::Error("track order: row " + std::to_string(r) + " names character " + std::to_string(c) +
                        (c >= 0 && c < n ? ", listed twice" : ", which does not exist"));
    seen[c] = 1;
  }
  return scene.track_order;
}

std::vector<int> sorted_track_order(const Scene& scene, TrackSort by, Vec2 axis) {
  const int n = static_cast<int>(scene.characters.size());
  if (by == TrackSort::axis && !(std::isfinite(axis.x) && std::isfinite(axis.y) && norm(axis) > 0))
    throw base::Error("track order: the sort axis must be finite and non-zero");
  // One key (two for timing) per character.
  std::vector<double> key(static_cast<std::size_t>(n)), key2(static_cast<std::size_t>(n), 0.0);
  for (int c = 0; c < n; ++c) {
    const Character& ch = scene.characters[c];
    if (ch.path.empty() || ch.time.empty())
      throw base::Error("track order: character " + std::to_string(c) + " (id " + std::to_string(ch.id) +
                        ") has no path points");
    switch (by) {
      case TrackSort::index:
        key[c] = c;
        break;
      case TrackSort::id:
        key[c] = static_cast<double>(ch.id);
        break;
      case TrackSort::x:
        key[c] = mean_projection(ch, {1, 0});
        break;
      case TrackSort::y:
        key[c] = mean_projection(ch, {0, 1});
        break;
      case TrackSort::axis:
        key[c] = mean_projection(ch, axis);
        break;
      case TrackSort::timing:
        key[c] = ch.time.front(), key2[c] = ch.start_frame;
        break;
      case TrackSort::end:
        key[c] = ch.time.back();
        break;
    }
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  if (by == TrackSort::id) {
    // Ids are integers: compare them exactly, not through doubles.
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return scene.characters[a].id < scene.characters[b].id; });
    return order;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (key[a] != key[b]) return key[a] < key[b];
    return key2[a] < key2[b];
  });
  return order;
}

void sort_tracks(Scene& scene, TrackSort by, Vec2 axis) { scene.track_order = sorted_track_order(scene, by, axis); }

void move_track(Scene& scene, int character, int new_row) {
  const int n = static_cast<int>(scene.characters.size());
  if (character < 0 || character >= n)
    throw base::Error("move track: character " + std::to_string(character) + " does not exist (the scene has " +
                      std::to_string(n) + ")");
  if (new_row < 0 || new_row >= n)
    throw base::Error("move track: row " + std::to_string(new_row) + " is out of range (0.." + std::to_string(n - 1) +
                      ")");
  std::vector<int> order = track_order_of(scene);
  order.erase(std::find(order.begin(), order.end(), character));
  order.insert(order.begin() + new_row, character);
  scene.track_order = std::move(order);
}

}  // namespace troupe::crowd

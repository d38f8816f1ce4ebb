#include "crowd/proximity.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "base/error.h"
#include "crowd/time_track.h"

namespace troupe::crowd {

namespace {

// Cell coordinates are clamped to ±2^30 so that a key fits 62 bits; clamping
// never separates two points closer than a cell (it is monotone and shrinks
// distances), so far-away points only share cells, never miss a neighbour.
constexpr double kCellLimit = 1073741824.0;

std::int64_t cell_of(double v, double cell) {
  return static_cast<std::int64_t>(std::clamp(std::floor(v / cell), -kCellLimit, kCellLimit));
}

std::uint64_t cell_key(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(cx + (std::int64_t{1} << 30)) << 31) |
         static_cast<std::uint64_t>(cy + (std::int64_t{1} << 30));
}

std::uint64_t pair_key(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

// One character's position in the frame being checked.
struct Entry {
  std::uint64_t key = 0;  // its grid cell
  int character = 0;
  Vec2 p;
};

// The per-frame work: active characters' positions sorted by cell; reused
// from frame to frame so that a frame allocates nothing once warm.
struct FrameGrid {
  std::vector<Entry> entries;

  // The positions at scene frame `frame` of the characters in `active`.
  void fill(const std::vector<FrameSampler>& s, const std::vector<int>& active, long long frame, double cell) {
    entries.clear();
    for (const int c : active) {
      const Vec2 p = s[static_cast<std::size_t>(c)].at(static_cast<int>(frame));
      entries.push_back({cell_key(cell_of(p.x, cell), cell_of(p.y, cell)), c, p});
    }
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      return a.key != b.key ? a.key < b.key : a.character < b.character;
    });
  }

  // Calls fn(entry) for every entry in the cells (cx, cy0..cy1): one run of
  // keys, since a key has cy in its low bits.
  template <typename Fn>
  void for_cells(std::int64_t cx, std::int64_t cy0, std::int64_t cy1, Fn&& fn) const {
    constexpr std::int64_t kMax = std::int64_t{1} << 30;
    if (cx < -kMax || cx > kMax) return;
    const std::uint64_t lo = cell_key(cx, std::max(cy0, -kMax)), hi = cell_key(cx, std::min(cy1, kMax));
    auto it =
        std::lower_bound(entries.begin(), entries.end(), lo, [](const Entry& e, std::uint64_t k) { return e.key < k; });
    for (; it != entries.end() && it->key <= hi; ++it) fn(*it);
  }
};

// The contacts found so far; a pair close in consecutive frames extends its open contact.
struct ContactLog {
  std::vector<Contact> contacts;
  std::unordered_map<std::uint64_t, std::size_t> open;  // pair → index in contacts of its latest contact

  void add(int a, int b, int frame, double d, Vec2 mid) {
    const std::uint64_t key = pair_key(a, b);
    const auto it = open.find(key);
    if (it != open.end() && contacts[it->second].last_frame == frame - 1) {
      Contact& c = contacts[it->second];
      c.last_frame = frame;
      if (d < c.distance) c.distance = d, c.closest_frame = frame, c.midpoint = mid;
      return;
    }
    open[key] = contacts.size();
    contacts.push_back({a, b, frame, frame, frame, d, mid});
  }
};

// Every pair of the grid's entries closer than `radius`, logged at `frame`.
void close_pairs(const FrameGrid& grid, double radius, int frame, ContactLog& log) {
  const double r2 = radius * radius;
  for (const Entry& e : grid.entries) {
    const std::int64_t cx = cell_of(e.p.x, radius), cy = cell_of(e.p.y, radius);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      grid.for_cells(cx + dx, cy - 1, cy + 1, [&](const Entry& o) {
        if (o.character <= e.character) return;  // each pair once, a < b
        const double ddx = o.p.x - e.p.x, ddy = o.p.y - e.p.y;
        const double d2 = ddx * ddx + ddy * ddy;
        if (d2 < r2)
          log.add(e.character, o.character, frame, std::sqrt(d2), {0.5 * (e.p.x + o.p.x), 0.5 * (e.p.y + o.p.y)});
      });
  }
}

}  // namespace

std::vector<Contact> find_contacts(const Scene& scene, double radius) {
  if (!(std::isfinite(radius) && radius > 0)) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", radius);
    throw base::Error(std::string("contacts: the radius must be a positive number of metres, got ") + got);
  }
  validate(scene);
  // Positions at scene frames by the time tracks (time_track.h).
  const std::vector<FrameSampler> at = frame_samplers(scene);
  const auto start = [&](int c) { return static_cast<long long>(at[static_cast<std::size_t>(c)].span().first); };
  const auto end = [&](int c) { return static_cast<long long>(at[static_cast<std::size_t>(c)].span().last); };
  // Characters (in some scene frame) by first frame; `active`: the ones in the frame being checked.
  std::vector<int> by_start;
  for (std::size_t c = 0; c < scene.characters.size(); ++c)
    if (at[c].span().count() > 0) by_start.push_back(static_cast<int>(c));
  if (by_start.empty()) return {};
  std::stable_sort(by_start.begin(), by_start.end(), [&](int x, int y) { return start(x) < start(y); });
  std::vector<int> active;
  std::size_t next = 0;
  ContactLog log;
  FrameGrid grid;
  for (long long f = start(by_start[0]); next < by_start.size() || !active.empty(); ++f) {
    if (active.empty()) f = std::max(f, start(by_start[next]));  // skip frames nobody is in
    while (next < by_start.size() && start(by_start[next]) <= f) active.push_back(by_start[next++]);
    grid.fill(at, active, f, radius);
    close_pairs(grid, radius, static_cast<int>(f), log);
    std::erase_if(active, [&](int c) { return end(c) <= f; });
  }
  std::vector<Contact> contacts = std::move(log.contacts);
  std::stable_sort(contacts.begin(), contacts.end(), [](const Contact& x, const Contact& y) {
    if (x.first_frame != y.first_frame) return x.first_frame < y.first_frame;
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  return contacts;
}

std::size_t colliding_pairs(const std::vector<Contact>& contacts) {
  std::unordered_set<std::uint64_t> pairs;
  for (const Contact& c : contacts) pairs.insert(pair_key(c.a, c.b));
  return pairs.size();
}

}  // namespace troupe::crowd

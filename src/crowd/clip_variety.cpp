#include "crowd/clip_variety.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <tuple>
#include <unordered_map>

#include "base/error.h"
#include "crowd/polygon.h"
#include "crowd/proximity.h"
#include "crowd/time_track.h"

namespace troupe::crowd {

namespace {

constexpr double kMinSpeed = 0.1;           // m/s: a slower character is matched as if walking this fast
constexpr double kWalking = 0.2;            // m/s: the speed report leaves out characters slower than this
constexpr double kSamePhaseFraction = 0.1;  // phases closer than this fraction of the loop count as the same

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A hash of (seed, id, text) that is the same on every platform.
std::uint64_t rank_hash(std::uint64_t seed, long id, const std::string& text) {
  std::uint64_t h = splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(id)));
  for (const unsigned char ch : text) h = splitmix64(h ^ ch);
  return h;
}

// The middle of the widest gap between the phases `taken` on a loop of
// length L (0 when none is taken): the phase farthest from all of them.
double farthest_phase(std::vector<double>& taken, double L) {
  if (taken.empty() || !(L > 0)) return 0;
  for (double& t : taken) {
    t = std::fmod(t, L);
    if (t < 0) t += L;
  }
  std::sort(taken.begin(), taken.end());
  double start = taken.back() - L, widest = taken.front() - start;  // the gap across the loop's end
  for (std::size_t k = 1; k < taken.size(); ++k)
    if (taken[k] - taken[k - 1] > widest) widest = taken[k] - taken[k - 1], start = taken[k - 1];
  double phase = std::fmod(start + 0.5 * widest, L);
  if (phase < 0) phase += L;
  return phase;
}

// Distance of two phases on a loop of length L.
double phase_distance(double a, double b, double L) {
  if (!(L > 0)) return 0;
  double d = std::fmod(std::fabs(a - b), L);
  return std::min(d, L - d);
}

std::string list_styles(const std::vector<std::string>& styles) {
  std::string out;
  for (const auto& s : styles) out += (out.empty() ? "" : ", ") + s;
  return out;
}

void check_styles(const std::vector<std::string>& wanted, const std::vector<std::string>& available,
                  const std::string& what) {
  for (const auto& s : wanted)
    if (!std::binary_search(available.begin(), available.end(), s))
      throw base::Error(what + "no clip of the locomotion library has the style \"" + s +
                        "\" (its styles: " + list_styles(available) + ")");
}

bool mostly_inside(const Character& c, const std::vector<Vec2>& region) {
  std::size_t inside = 0;
  for (const Vec2& p : c.path) inside += point_in_polygon(region, p) ? 1 : 0;
  return 2 * inside > c.path.size();
}

// |ln(s / v)| / ln(1 + tolerance): at most 1 within the speed tolerance.
double speed_cost(const LocomotionClip& clip, double v, const ClipChoiceOptions& o) {
  return std::fabs(std::log(std::max(clip.speed, 1e-6) / v)) / std::log1p(std::max(o.speed_tolerance, 1e-9));
}

// |r·v/s − ω| / tolerance: at most 1 within the turn tolerance.
double turn_cost(const LocomotionClip& clip, double v, double omega, const ClipChoiceOptions& o) {
  return std::fabs(clip.turn_rate_deg_s() * v / std::max(clip.speed, 1e-6) - omega) /
         std::max(o.turn_tolerance_deg_s, 1e-9);
}

// Of `candidates`, those whose cost is at most 1, else those within 1 of the least; whether it was the latter.
bool within_band(std::vector<int>& candidates, const std::vector<double>& cost) {
  double least = std::numeric_limits<double>::infinity();
  for (const int i : candidates) least = std::min(least, cost[i]);
  const double limit = std::max(1.0, least + 1.0);
  const bool outside = least > 1;
  std::erase_if(candidates, [&](int i) { return !(cost[i] <= (outside ? limit : 1.0)); });
  return outside;
}

}  // namespace

std::vector<NeighbourPair> neighbour_pairs(const Scene& scene, double distance_m) {
  std::map<std::pair<int, int>, NeighbourPair> pairs;
  const auto at = [&](int a, int b) -> NeighbourPair& {
    NeighbourPair& p = pairs[{std::min(a, b), std::max(a, b)}];
    p.a = std::min(a, b), p.b = std::max(a, b);
    return p;
  };
  for (const Contact& c : find_contacts(scene, distance_m))
    at(c.a, c.b).frames_close += c.last_frame - c.first_frame + 1;
  const auto tie = [&](int a, int b) {
    if (a != b) at(a, b).tied = true;
  };
  for (const auto& it : scene.spatial) tie(it.a, it.b);
  for (const auto& it : scene.temporal) tie(it.a, it.b);
  std::vector<NeighbourPair> out;
  out.reserve(pairs.size());
  for (auto& [key, p] : pairs) {
    p.weight = p.frames_close;
    if (p.tied) {
      const FrameSpan a = scene_frames(scene.characters[p.a], scene.fps),
                      b = scene_frames(scene.characters[p.b], scene.fps);
      p.weight += std::max(0, std::min(a.last, b.last) - std::max(a.first, b.first) + 1);
    }
    out.push_back(p);
  }
  return out;
}

ClipChoiceReport choose_clips(Scene& scene, const LocomotionLibrary& library, const ClipChoiceOptions& o) {
  const int N = static_cast<int>(scene.characters.size());
  std::vector<char> todo(static_cast<std::size_t>(N), 0);
  bool any = false;
  for (int c = 0; c < N; ++c) {
    todo[c] = o.replace || scene.characters[c].clip.empty() ? 1 : 0;
    any = any || todo[c] != 0;
  }
  ClipChoiceReport rep;
  if (!any) return rep;
  if (library.clips.empty()) throw base::Error("the locomotion library is empty");

  // The styles each character may play (nullptr: every style).
  const std::vector<std::string> available = library.styles();
  check_styles(o.styles, available, "");
  std::vector<const std::vector<std::string>*> styles_of(static_cast<std::size_t>(N),
                                                         o.styles.empty() ? nullptr : &o.styles);
  if (o.vary) {
    std::unordered_map<long, int> by_id;
    for (int c = 0; c < N; ++c) by_id[scene.characters[c].id] = c;
    for (std::size_t r = 0; r < o.rules.size(); ++r) {
      const StyleRule& rule = o.rules[r];
      const std::string what = "style rule " + std::to_string(r + 1) + ": ";
      if (rule.styles.empty()) throw base::Error(what + "names no style");
      check_styles(rule.styles, available, what);
      for (const long id : rule.ids) {
        const auto it = by_id.find(id);
        if (it == by_id.end()) throw base::Error(what + "the scene has no character with id " + std::to_string(id));
        styles_of[static_cast<std::size_t>(it->second)] = &rule.styles;
      }
      if (rule.region.size() >= 3)
        for (int c = 0; c < N; ++c)
          if (mostly_inside(scene.characters[c], rule.region)) styles_of[static_cast<std::size_t>(c)] = &rule.styles;
      if (rule.ids.empty() && rule.region.size() < 3)
        throw base::Error(what + "names neither characters nor a region of at least 3 points");
    }
  }

  if (!o.vary) {
    rep.assigned = assign_clips(scene, library, o.replace);
  } else {
    // Clip numbers: the library's 0 … L−1, other paths in the scene after them.
    const int L = static_cast<int>(library.clips.size());
    std::unordered_map<std::string, int> number;
    for (int i = 0; i < L; ++i) number.emplace(library.clips[i].path, i);
    std::vector<int> clip_of(static_cast<std::size_t>(N), -1);  // -1: not decided yet
    std::vector<int> uses(static_cast<std::size_t>(L), 0);
    for (int c = 0; c < N; ++c) {
      if (todo[c]) continue;
      const auto [it, added] = number.emplace(scene.characters[c].clip, static_cast<int>(number.size()));
      clip_of[c] = it->second;
      if (it->second < L) ++uses[it->second];
    }
    std::vector<std::vector<std::pair<int, long>>> near(static_cast<std::size_t>(N));  // (neighbour, weight)
    for (const NeighbourPair& p : neighbour_pairs(scene, o.neighbour_distance_m)) {
      near[p.a].push_back({p.b, p.weight});
      near[p.b].push_back({p.a, p.weight});
    }
    std::vector<int> order;
    for (int c = 0; c < N; ++c)
      if (todo[c]) order.push_back(c);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return scene.characters[a].start_frame < scene.characters[b].start_frame; });

    std::vector<int> acceptable;
    std::vector<double> speed_costs(static_cast<std::size_t>(L)), turn_costs(static_cast<std::size_t>(L));
    for (const int c : order) {
      Character& ch = scene.characters[static_cast<std::size_t>(c)];
      const double v = std::max(character_speed(ch, scene.fps), kMinSpeed);
      const double omega = character_turn_rate(ch, scene.fps);
      const auto* styles = styles_of[static_cast<std::size_t>(c)];
      // Its styles' clips within the speed tolerance, then of them those within the turn tolerance (or,
      // when none is, those within the same band around the nearest).
      acceptable.clear();
      for (int i = 0; i < L; ++i) {
        const LocomotionClip& clip = library.clips[i];
        if (styles && std::find(styles->begin(), styles->end(), clip.style) == styles->end()) continue;
        acceptable.push_back(i);  // the styles are checked: some clip has them
        speed_costs[i] = speed_cost(clip, v, o);
        turn_costs[i] = turn_cost(clip, v, omega, o);
      }
      const bool off_speed = within_band(acceptable, speed_costs);
      const bool off_turn = within_band(acceptable, turn_costs);
      if (off_speed || off_turn) ++rep.outside_tolerance;
      // Least weight of neighbours with it, then least used, then the hash.
      int pick = -1;
      std::tuple<long, int, std::uint64_t> best{0, 0, 0};
      for (const int i : acceptable) {
        long conflicts = 0;
        for (const auto& [n, weight] : near[static_cast<std::size_t>(c)]) conflicts += clip_of[n] == i ? weight : 0;
        const std::tuple<long, int, std::uint64_t> key{conflicts, uses[i],
                                                       rank_hash(o.seed, ch.id, library.clips[i].path)};
        if (pick < 0 || key < best) best = key, pick = i;
      }
      const LocomotionClip& clip = library.clips[static_cast<std::size_t>(pick)];
      clip_of[c] = pick;
      ++uses[pick];
      ch.clip = clip.path;
      ch.heading_offset_deg = clip.facing_offset_deg;
      // A phase away from the neighbours that play it too.
      std::vector<double> taken;
      for (const auto& [n, weight] : near[static_cast<std::size_t>(c)])
        if (clip_of[n] == pick && n != c) taken.push_back(scene.characters[n].clip_phase_s);
      ch.clip_phase_s = farthest_phase(taken, clip.loop_seconds());
      ++rep.assigned;
    }
  }

  // The report.
  int walking = 0;
  double off_sum = 0;
  for (int c = 0; c < N; ++c) {
    if (!todo[c]) continue;
    const Character& ch = scene.characters[c];
    const LocomotionClip* clip = library.find(ch.clip);
    if (clip == nullptr) continue;
    const double v = character_speed(ch, scene.fps);
    const double omega = character_turn_rate(ch, scene.fps);
    const double ve = std::max(v, kMinSpeed);
    rep.max_turn_off_deg_s =
        std::max(rep.max_turn_off_deg_s, std::fabs(clip->turn_rate_deg_s() * ve / std::max(clip->speed, 1e-6) - omega));
    if (v < kWalking) continue;
    const double off = std::fabs(clip->speed / v - 1);
    rep.max_speed_off = std::max(rep.max_speed_off, off);
    off_sum += off;
    ++walking;
  }
  rep.mean_speed_off = walking > 0 ? off_sum / walking : 0.0;
  for (const NeighbourPair& p : neighbour_pairs(scene, o.neighbour_distance_m)) {
    const int a = p.a, b = p.b;
    if (!todo[a] && !todo[b]) continue;
    ++rep.neighbour_pairs;
    rep.tied_pairs += p.tied ? 1 : 0;
    const Character &ca = scene.characters[a], &cb = scene.characters[b];
    if (ca.clip != cb.clip) continue;
    ++rep.same_clip_pairs;
    rep.tied_same_clip_pairs += p.tied ? 1 : 0;
    const LocomotionClip* clip = library.find(ca.clip);
    const double loop = clip ? clip->loop_seconds() : 0.0;
    if (phase_distance(ca.clip_phase_s, cb.clip_phase_s, loop) < kSamePhaseFraction * loop || loop == 0)
      ++rep.same_phase_pairs;
  }
  return rep;
}

ClipSummary summarize_clips(const Scene& scene, const LocomotionLibrary* library, const std::vector<int>& selected) {
  ClipSummary s;
  const auto count = [&](const Character& c) {
    ++s.characters;
    if (c.clip.empty()) return;
    ++s.with_clip;
    ++s.per_clip[c.clip];
    std::string gait, style;
    if (const LocomotionClip* l = library ? library->find(c.clip) : nullptr) {
      gait = l->gait;
      style = l->style;
    } else {
      const DatasetName n = parse_dataset_name(std::filesystem::path(c.clip).filename().string());
      gait = locomotion_gait(n.content);
      if (gait.empty()) gait = n.content;
      style = n.style;
    }
    ++s.per_gait[gait];
    ++s.per_style[style];
  };
  if (selected.empty())
    for (const auto& c : scene.characters) count(c);
  else
    for (const int c : selected) count(scene.characters.at(static_cast<std::size_t>(c)));
  return s;
}

}  // namespace troupe::crowd

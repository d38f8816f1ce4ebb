#include "app/crowd_clip_options.h"

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/cli_checks.h"
#include "base/error.h"
#include "base/text.h"

namespace troupe::app {

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(sep, start), text.size());
    out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::vector<std::string> style_list(const std::string& text, const std::string& what) {
  std::vector<std::string> out = split(text, ',');
  for (const auto& s : out)
    if (s.empty())
      throw base::Error(what + ": expected comma-separated styles (e.g. tired,happy), got " + base::quote_token(text));
  return out;
}

// "A:B" → {A, B}, at the first ':'.
std::pair<std::string, std::string> at_colon(const std::string& text, const std::string& what, const char* example) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw base::Error(what + ": expected " + example + ", got " + base::quote_token(text));
  return {text.substr(0, colon), text.substr(colon + 1)};
}

template <typename T>
bool parse_number(const std::string& s, T& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

void add_clip_options(CLI::App& cmd, ClipCliOptions& o) {
  cmd.add_option("--library", o.library,
                 "Locomotion clips: all (every walk, turn, run and dash of every style in the data folder's mocap/) or "
                 "classic (four gaits: walk_old, walk_normal, run_normal, dash_normal)")
      ->capture_default_str();
  cmd.add_option("--match", o.match,
                 "varied: a clip matched to each character's speed and turn rate, neighbours and group members "
                 "given different clips or phases; nearest: the clip of nearest speed")
      ->capture_default_str();
  cmd.add_option("--style", o.styles, "Only clips of these styles, comma-separated (e.g. tired,happy)");
  cmd.add_option("--style-ids", o.style_ids,
                 "IDS:STYLES: these characters (comma-separated ids) only these styles, e.g. 3,17,40:tired "
                 "(repeatable; wins over --style and --style-region)");
  cmd.add_option("--style-region", o.style_regions,
                 "X0,Y0,X1,Y1:STYLES (a rectangle by two corners) or X,Y,X,Y,X,Y,...:STYLES (a polygon), metres: "
                 "characters with most of their path inside it only these styles (repeatable; the last wins; write "
                 "--style-region=-1,... when it starts with a minus)");
  cmd.add_option("--seed", o.choice.seed, "Seed of the varied choice")->capture_default_str();
  add_number(cmd, "--speed-tolerance", o.choice.speed_tolerance,
             "A clip is acceptable for a character when its speed is within this factor of the character's "
             "(0.25: ÷1.25 to ×1.25)",
             above(0, 10, "a relative tolerance"));
  add_number(cmd, "--turn-tolerance", o.choice.turn_tolerance_deg_s,
             "... and its turn rate within this many deg/s of the character's", above(0, 3600, "a turn rate in deg/s"));
  add_number(cmd, "--neighbour-distance", o.choice.neighbour_distance_m,
             "Characters closer than this (metres) in the same frame are neighbours, and get different clips or "
             "phases",
             above(0, 1000, "a distance in metres"));
}

bool styles_given(const ClipCliOptions& o) {
  return !o.styles.empty() || !o.style_ids.empty() || !o.style_regions.empty();
}

crowd::LocomotionOptions library_options(const ClipCliOptions& o, const std::string& command) {
  crowd::LocomotionOptions lo;
  if (o.library == "all")
    lo.library = crowd::LocomotionLibraryKind::all;
  else if (o.library == "classic")
    lo.library = crowd::LocomotionLibraryKind::classic;
  else
    throw base::Error(command + ": --library: expected all or classic, got " + base::quote_token(o.library));
  return lo;
}

crowd::ClipChoiceOptions choice_options(const ClipCliOptions& o, const std::string& command) {
  crowd::ClipChoiceOptions c = o.choice;
  if (o.match == "varied")
    c.vary = true;
  else if (o.match == "nearest")
    c.vary = false;
  else
    throw base::Error(command + ": --match: expected varied or nearest, got " + base::quote_token(o.match));
  if (!c.vary && styles_given(o))
    throw base::Error(command +
                      ": --match nearest does not choose by style; give the styles with --match varied (the "
                      "default)");
  if (!o.styles.empty()) c.styles = style_list(o.styles, command + ": --style");
  for (const auto& item : o.style_ids) {
    const std::string what = command + ": --style-ids";
    const auto [ids, styles] = at_colon(item, what, "IDS:STYLES (e.g. 3,17,40:tired)");
    crowd::StyleRule rule;
    rule.styles = style_list(styles, what);
    for (const auto& id : split(ids, ',')) {
      long v = 0;
      if (!parse_number(id, v))
        throw base::Error(what + ": expected comma-separated character ids before ':', got " + base::quote_token(ids));
      rule.ids.push_back(v);
    }
    c.rules.push_back(std::move(rule));
  }
  for (const auto& item : o.style_regions) {
    const std::string what = command + ": --style-region";
    const auto [points, styles] = at_colon(item, what, "X0,Y0,X1,Y1:STYLES or X,Y,X,Y,X,Y,...:STYLES (metres)");
    crowd::StyleRule rule;
    rule.styles = style_list(styles, what);
    std::vector<double> v;
    for (const auto& n : split(points, ',')) {
      double x = 0;
      if (!parse_number(n, x) || !std::isfinite(x))
        throw base::Error(what + ": expected comma-separated coordinates in metres before ':', got " +
                          base::quote_token(points));
      v.push_back(x);
    }
    if (v.size() == 4) {  // a rectangle by two corners
      const double x0 = std::min(v[0], v[2]), x1 = std::max(v[0], v[2]);
      const double y0 = std::min(v[1], v[3]), y1 = std::max(v[1], v[3]);
      if (!(x1 > x0 && y1 > y0)) throw base::Error(what + ": the rectangle " + points + " has no area");
      rule.region = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    } else if (v.size() >= 6 && v.size() % 2 == 0) {
      for (std::size_t k = 0; k < v.size(); k += 2) rule.region.push_back({v[k], v[k + 1]});
    } else {
      throw base::Error(what + ": expected two corners (4 numbers) or a polygon of at least 3 points, got " +
                        std::to_string(v.size()) + " numbers");
    }
    c.rules.push_back(std::move(rule));
  }
  // Regions first, then ids: an id wins over a region (choose_clips lets the last rule that names a character win).
  std::stable_partition(c.rules.begin(), c.rules.end(), [](const crowd::StyleRule& r) { return r.ids.empty(); });
  return c;
}

namespace {

std::string counts(const std::map<std::string, int>& m) {
  std::vector<std::pair<std::string, int>> v(m.begin(), m.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [k, n] : v) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", k.empty() ? "(none)" : k, n);
  return out;
}

}  // namespace

std::string clip_summary_text(const ClipOutcome& o) {
  const auto& s = o.summary;
  std::string out =
      fmt::format("clips: {} distinct for {} characters{}; gaits {}; styles {}\n", s.distinct(), s.with_clip,
                  s.with_clip < s.characters ? fmt::format(" ({} without)", s.characters - s.with_clip) : std::string(),
                  counts(s.per_gait), counts(s.per_style));
  if (o.chosen) {
    const auto& r = o.report;
    out += fmt::format(
        "  chosen for {} characters: {} neighbour pairs, {} of them with the same clip ({} also at the same phase; "
        "{} of {} group pairs); speed off by {:.0f} % on average, {:.0f} % at most; {} outside the tolerance\n",
        r.assigned, r.neighbour_pairs, r.same_clip_pairs, r.same_phase_pairs, r.tied_same_clip_pairs, r.tied_pairs,
        100 * r.mean_speed_off, 100 * r.max_speed_off, r.outside_tolerance);
  }
  if (o.library)
    out += fmt::format("  library: {} clips ({} skipped) from {}, loaded in {:.1f} s\n", o.library->clips.size(),
                       o.library->skipped.size(), o.library->data_dir, o.library->load_seconds);
  return out;
}

nlohmann::json clip_summary_json(const ClipOutcome& o) {
  const auto& s = o.summary;
  nlohmann::json j{{"distinct", s.distinct()}, {"characters", s.characters}, {"with_clip", s.with_clip},
                   {"per_gait", s.per_gait},   {"per_style", s.per_style},   {"per_clip", s.per_clip}};
  if (o.chosen) {
    const auto& r = o.report;
    j["assigned"] = r.assigned;
    j["outside_tolerance"] = r.outside_tolerance;
    j["neighbour_pairs"] = r.neighbour_pairs;
    j["same_clip_pairs"] = r.same_clip_pairs;
    j["same_phase_pairs"] = r.same_phase_pairs;
    j["tied_pairs"] = r.tied_pairs;
    j["tied_same_clip_pairs"] = r.tied_same_clip_pairs;
    j["max_speed_off"] = r.max_speed_off;
    j["mean_speed_off"] = r.mean_speed_off;
    j["max_turn_off_deg_s"] = r.max_turn_off_deg_s;
  }
  if (o.library) {
    j["library_clips"] = o.library->clips.size();
    j["library_skipped"] = o.library->skipped.size();
    j["library_load_s"] = o.library->load_seconds;
  }
  return j;
}

}  // namespace troupe::app

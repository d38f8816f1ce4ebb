#include "perf/experiments/finding_text.h"

#include <fmt/core.h>

#include <algorithm>

namespace troupe::perf::experiments {

std::string deg(double v) { return fmt::format("{:.2f}°", v); }
std::string cm(double v) { return fmt::format("{:.2f} cm", v); }

std::string ordinal(int n) {
  const char* suffix = n % 10 == 1 && n % 100 != 11   ? "st"
                       : n % 10 == 2 && n % 100 != 12 ? "nd"
                       : n % 10 == 3 && n % 100 != 13 ? "rd"
                                                      : "th";
  return std::to_string(n) + suffix;
}

std::size_t best_row(const Table& t) {
  std::size_t b = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    if (t.real(i, "mjae_deg") < t.real(b, "mjae_deg")) b = i;
  return b;
}

std::size_t worst_row(const Table& t) {
  std::size_t w = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    if (t.real(i, "mjae_deg") > t.real(w, "mjae_deg")) w = i;
  return w;
}

int rank_of(const Table& t, const Row& row) {
  int rank = 1;
  for (const Row& r : t.rows)
    if (t.real(r, "mjae_deg") < t.real(row, "mjae_deg")) ++rank;
  return rank;
}

const Row* best_other(const Table& t, const Row& row) {
  const Row* best = nullptr;
  for (const Row& r : t.rows)
    if (&r != &row && (!best || t.real(r, "mjae_deg") < t.real(*best, "mjae_deg"))) best = &r;
  return best;
}

namespace {

std::string sorted_by(const Table& t, const char* column, std::string (*unit)(double)) {
  std::vector<const Row*> sorted;
  for (const Row& r : t.rows) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [&](const Row* a, const Row* b) { return t.real(*a, column) < t.real(*b, column); });
  std::string s;
  for (const Row* r : sorted) s += (s.empty() ? "" : ", ") + r->label + " " + unit(t.real(*r, column));
  return s;
}

}  // namespace

std::string ranking(const Table& t) { return sorted_by(t, "mjae_deg", deg); }
std::string position_ranking(const Table& t) { return sorted_by(t, "mpjpe_cm", cm); }

std::string protocol(const Outcome& o, const Context& ctx) {
  const int max_frames = frames_per_clip(ctx);
  return fmt::format("{} held-out clips, {} test frames{}", o.test_clips, o.test_frames,
                     max_frames > 0 ? fmt::format(" (at most {} per clip)", max_frames) : "");
}

std::string quick_note(const Context& ctx) {
  return ctx.quick ? " (--quick: a small database, few clips and variants; not the experiment's result)" : "";
}

}  // namespace troupe::perf::experiments

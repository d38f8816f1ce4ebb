// bases (fig. 3.12): kcca with l = 1..10 canonical bases, one database.
// bases.csv: the metrics, then bases (l); a line chart of the joint angle
// error over l.
#include <fmt/core.h>

#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/finding_text.h"

namespace troupe::perf::experiments {

namespace {

std::vector<Trial> trials(const Context& ctx) {
  Trial t = one_database_trial(ctx, "bases");
  perf::PipelineOptions base = ctx.pipeline;
  base.method = perf::Method::kcca;
  const std::vector<int> ls = ctx.quick ? std::vector<int>{1, 5, 10} : std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  for (int l : ls) {
    perf::EvalVariant v{fmt::format("l={}", l), base};
    v.pipeline.model.bases = l;
    t.variants.push_back(std::move(v));
  }
  return {std::move(t)};
}

void charts(const Context&, Outcome& o) {
  Chart c;
  c.kind = Chart::Kind::line;
  c.file = "bases.png";
  c.title = fmt::format("kcca bases: joint angle error ({} test frames)", o.test_frames);
  c.x_label = "canonical bases l";
  c.y_label = "mean joint angle error (°)";
  c.points = true;
  c.series = {{"", "bases", "mjae_deg"}};
  add_chart(o, std::move(c));
}

void row(const Context&, const TrialRun& run, std::size_t v, Row& row) {
  row.cells.emplace_back(static_cast<long long>(run.trial.variants[v].pipeline.model.bases));
}

std::string finding(const Context& ctx, const Outcome& o) {
  const Table& t = o.tables[0];
  auto err = [&](std::size_t i) { return t.real(i, "mjae_deg"); };
  auto l = [&](std::size_t i) { return static_cast<long long>(t.real(i, "bases")); };
  const std::size_t b = best_row(t), last = t.rows.size() - 1;
  int rises = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    if (err(i) > err(i - 1)) ++rises;
  const double range = err(worst_row(t)) - err(b);
  const double range_pct = 100.0 * range / err(b);
  const bool flat = range_pct < 2.0;  // under 2% of the error: within what other settings move
  std::string f = fmt::format(
      "kcca with l canonical bases{} on {} (database of {} frames, k = {} neighbours + the previous frame's): the "
      "error is "
      "lowest at l = {} ({}), and l = {}..{} span {:.2f}° ({:.1f}% of it); {}.",
      quick_note(ctx), protocol(o, ctx), o.db_frames, ctx.pipeline.k, l(b), deg(err(b)), l(0), l(last), range,
      range_pct,
      rises == 0 ? "it falls monotonically with l"
                 : fmt::format("it does not fall monotonically ({} rise{} from one l to the next)", rises,
                               rises == 1 ? "" : "s"));
  const Row* five = t.find("l=5");
  const double e5 = five ? t.real(*five, "mjae_deg") : 0;
  if (flat) {
    f += " The number of bases barely matters here";
    if (five)
      f += fmt::format(" (l = 5: {}, {:+.2f}° from the best; l = {}: {})", deg(e5), e5 - err(b), l(last),
                       deg(err(last)));
    f += ", unlike the thesis, where l = 5 was clearly best and more bases over-fit.";
  } else {
    if (five)
      f += fmt::format(
          " At the thesis's l = 5 it is {} ({:+.2f}° from the best){}", deg(e5), e5 - err(b),
          l(b) == 5 ? ", agreeing with the thesis's choice" : ", so this data's best l is not the thesis's 5");
    if (five && l(last) > 5)
      f += fmt::format("; with l = {} it is {} ({}).", l(last), deg(err(last)),
                       err(last) > e5 ? "more bases over-fit, as the thesis saw above five"
                                      : "no over-fitting above five here, unlike the thesis");
    else
      f += ".";
  }
  return f;
}

}  // namespace

Spec bases_spec() {
  // A spec reads as a table:
  // clang-format off
  return {.name = "bases", .figure = "fig. 3.12",
          .summary = "kcca with l = 1..10 canonical bases",
          .columns = {{"bases", "", Format::integer}},
          .trials = trials, .row = row, .charts = charts, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments

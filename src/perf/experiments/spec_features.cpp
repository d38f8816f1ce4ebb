// features (fig. 3.7): the k-NN query metric's feature types, one database
// per combination of weights, then (not with --quick) the thesis's final
// choice, each weight ∝ 1 / the error of that feature alone. features.csv:
// the metrics, then weights (perf::feature_weights_text), db_frames,
// db_clips and build_s (seconds building that database); a bar chart of
// the joint angle error.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/finding_text.h"

namespace troupe::perf::experiments {

namespace {

struct FeatureCombo {
  std::string label;
  std::string weights;  // parse_feature_weights() text
};

std::vector<FeatureCombo> combos(const Context& ctx) {
  if (ctx.quick) return {{"POS", "p=1"}, {"ANG", "q=1"}, {"POS+ANG", "p=1,q=1"}, {"POS+ANG+VEL", "p=0.6,q=0.2,v=0.2"}};
  return {{"POS", "p=1"},
          {"ANG", "q=1"},
          {"VEL", "v=1"},
          {"ANGVEL", "w=1"},
          {"ACC", "a=1"},
          {"ANGACC", "e=1"},
          {"POS+ANG", "p=1,q=1"},
          {"POS+ANG+VEL", "p=0.6,q=0.2,v=0.2"},
          {"ALL", "p=1,q=1,v=1,w=1,a=1,e=1"}};
}

Trial trial(const Context& ctx, std::shared_ptr<const ClipSet> clips, std::size_t index, const std::string& label,
            const perf::FeatureWeights& w) {
  Trial t;
  t.what = fmt::format("features {}/{} ({})", index + 1, combos(ctx).size() + (ctx.quick ? 0 : 1), label);
  t.clips = std::move(clips);
  t.weights = w;
  t.tests = eval_clips(ctx);
  t.variants = {{label, ctx.pipeline}};
  return t;
}

std::vector<Trial> trials(const Context& ctx) {
  const auto clips = read_clips(ctx, database_clip_files(ctx), "features");
  std::vector<Trial> out;
  for (const auto& c : combos(ctx))
    out.push_back(trial(ctx, clips, out.size(), c.label, perf::parse_feature_weights(c.weights)));
  return out;
}

// The thesis's final choice: each weight ∝ 1 / the error of that feature alone (rows 0..5).
std::vector<Trial> more_trials(const Context& ctx, const std::vector<Trial>& done, const Table& t) {
  if (ctx.quick) return {};
  perf::FeatureWeights w;
  double sum = 0;
  for (int f = 0; f < perf::kFeatureTypes; ++f) sum += 1.0 / t.real(static_cast<std::size_t>(f), "mjae_deg");
  for (int f = 0; f < perf::kFeatureTypes; ++f)
    w.c[static_cast<std::size_t>(f)] =
        std::round(1000.0 / t.real(static_cast<std::size_t>(f), "mjae_deg") / sum) / 1000.0;
  return {trial(ctx, done.front().clips, t.rows.size(), "ALL ∝ 1/error", w)};
}

void row(const Context&, const TrialRun& run, std::size_t, Row& row) {
  row.cells.emplace_back(perf::feature_weights_text(run.trial.weights));
  row.cells.emplace_back(static_cast<long long>(run.db.frames));
  row.cells.emplace_back(static_cast<long long>(run.db.clips.size()));
  row.cells.emplace_back(run.build_s);
}

void charts(const Context& ctx, Outcome& o) {
  add_chart(o,
            angle_bar_chart("features.png", fmt::format("Query-metric features: joint angle error ({}, {} test frames)",
                                                        perf::to_string(ctx.pipeline.method), o.test_frames)));
}

std::string finding(const Context& ctx, const Outcome& o) {
  const Table& t = o.tables[0];
  auto err = [&](const Row& r) { return t.real(r, "mjae_deg"); };
  const Row& best = t.rows[best_row(t)];
  const Row& worst = t.rows[worst_row(t)];
  std::string f = fmt::format(
      "Query-metric feature combinations{} ({}, a database of {} frames from {} clips built per combination, evaluated "
      "on "
      "{} held-out clips, {} test frames): the best is {} at {} mean joint angle error ({}), the worst {} at {}; "
      "ranking: {}.",
      quick_note(ctx), perf::to_string(ctx.pipeline.method), t.field(0, "db_frames"), t.field(0, "db_clips"),
      o.test_clips, o.test_frames, best.label, deg(err(best)), cm(t.real(best, "mpjpe_cm")), worst.label,
      deg(err(worst)), ranking(t));
  const Row* pos = t.find("POS");
  const Row* ang = t.find("ANG");
  const Row* pa = t.find("POS+ANG");
  if (pos && ang && pa) {
    const bool better = err(*pa) < std::min(err(*pos), err(*ang));
    f += fmt::format(
        " Position and orientation together ({}) are {} than position alone ({}) or orientation alone ({}): {} the "
        "thesis, which found the pair more accurate than either.",
        deg(err(*pa)), better ? "better" : "not better", deg(err(*pos)), deg(err(*ang)),
        better ? "this agrees with" : "this differs from");
  }
  const Row* all = t.find("ALL");
  const Row* inv = t.find("ALL ∝ 1/error");
  const Row* def = t.find("POS+ANG+VEL");
  if (all && pa)
    f += fmt::format(" All six signals with equal weights give {} ({:+.2f}° against POS+ANG): {}.", deg(err(*all)),
                     err(*all) - err(*pa),
                     err(*all) < err(*pa)
                         ? "the derivatives help, as the thesis concluded when it chose to use all six signals"
                         : "the derivatives do not help here, although the thesis chose to use all six signals");
  if (inv && def)
    f += fmt::format(
        " The thesis's final weights, each ∝ 1/error of that feature alone ({}), give {}, against {} for its first "
        "setting p=0.6,q=0.2,v=0.2{}. The project's default is POS+ANG (p=1,q=1), chosen by this experiment.",
        t.field(*inv, "weights"), deg(err(*inv)), deg(err(*def)),
        err(*inv) < err(*def) ? ": the thesis's choice helps here" : ": the thesis's choice does not help here");
  f += fmt::format(" The combinations span {:.2f}° from best to worst.", err(worst) - err(best));
  return f;
}

}  // namespace

Spec features_spec() {
  // A spec reads as a table:
  // clang-format off
  return {.name = "features", .figure = "fig. 3.7",
          .summary = "query-metric feature combinations (POS, ANG, VEL, ...), one database each",
          .columns = {{"weights", "", Format::text}, {"db_frames", "frames", Format::integer, 0, true},
                      {"db_clips", "", Format::integer}, {"build_s", "s", Format::fixed, 2}},
          .trials = trials, .more_trials = more_trials, .row = row, .charts = charts, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments

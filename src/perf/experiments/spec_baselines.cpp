// baselines (fig. 3.8): every method on one database, and the per-frame
// error of one clip. baselines.csv: the metrics, then db_frames;
// baselines_frames.csv: frame, then one column per method (mean joint angle
// error of that frame, °) for a punch clip (else the first); a bar chart of
// the methods' joint angle error and a line chart of the per-frame error.
#include <fmt/core.h>

#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/finding_text.h"

namespace troupe::perf::experiments {

namespace {

std::vector<Trial> trials(const Context& ctx) {
  Trial t = one_database_trial(ctx, "baselines");
  t.variants = perf::method_variants(perf::all_methods(), ctx.pipeline);
  return {std::move(t)};
}

// The chart of the methods, and the per-frame error of one clip: a
// boxing-like one (punch) as in the thesis, else the first.
void after_trial(const Context&, const TrialRun& run, Outcome& o) {
  add_chart(o, angle_bar_chart("baselines.png",
                               fmt::format("Methods: joint angle error ({} test frames)", run.eval.test_frames)));

  const auto& r = run.eval;
  const auto& variants = run.trial.variants;
  std::size_t pick = 0;
  for (std::size_t c = 0; c < r.clips.size(); ++c)
    if (content_type(r.clips[c].name) == "punch") {
      pick = c;
      break;
    }
  const perf::ClipEvaluation& ce = r.clips[pick];
  Table frames;
  frames.file = "baselines_frames.csv";
  frames.label_column = "frame";
  std::size_t kcca = variants.size();
  for (std::size_t v = 0; v < variants.size(); ++v) {
    frames.columns.push_back({variants[v].label, "°", Format::fixed, 4});
    if (variants[v].label == "kcca") kcca = v;
  }
  int kcca_lowest = 0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(ce.frames); ++f) {
    Row row{std::to_string(f), {}};
    std::size_t lowest = 0;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      row.cells.emplace_back(ce.frame_error[v][f]);
      if (ce.frame_error[v][f] < ce.frame_error[lowest][f]) lowest = v;
    }
    if (lowest == kcca) ++kcca_lowest;
    frames.add(std::move(row));
  }
  Chart lines;
  lines.kind = Chart::Kind::line;
  lines.file = "baselines_frames.png";
  lines.table = o.tables.size();
  lines.title = "Per-frame joint angle error: " + ce.name;
  lines.x_label = "frame (after the calibration hold)";
  lines.y_label = "mean joint angle error (°)";
  for (const auto& v : variants) lines.series.push_back({v.label, "", v.label});
  add_table(o, std::move(frames));
  add_chart(o, std::move(lines));
  o.texts["frames_clip"] = ce.name;
  o.numbers["frames_clip_frames"] = ce.frames;
  o.numbers["kcca_lowest_frames"] = kcca_lowest;
}

void row(const Context&, const TrialRun& run, std::size_t, Row& row) {
  row.cells.emplace_back(static_cast<long long>(run.db.frames));
}

std::string finding(const Context& ctx, const Outcome& o) {
  const Table& t = o.tables[0];
  std::string f = fmt::format(
      "Every method{} on {} (database of {} frames from {} clips, query weights {}): by mean joint angle error {}.",
      quick_note(ctx), protocol(o, ctx), o.db_frames, o.db_clips, o.db_weights, ranking(t));
  const Row* k = t.find("kcca");
  if (k) {
    const Row* other = best_other(t, *k);
    const double ka = t.real(*k, "mjae_deg"), oa = t.real(*other, "mjae_deg");
    const int rank = rank_of(t, *k);
    f += fmt::format(" kcca is {} ({} against {} for {}, {:+.2f}° or {:+.1f}%)", ordinal(rank), deg(ka), deg(oa),
                     other->label, ka - oa, 100.0 * (ka - oa) / oa);
    f += rank == 1 ? ", as the thesis found (the smallest error of all methods)"
                   : ", unlike the thesis, where it had the smallest error of all methods";
    const double jitter = t.real(*k, "jitter"), truth = t.real(*k, "jitter_truth");
    const double frames = o.numbers.at("frames_clip_frames");
    f += fmt::format(
        "; by joint position error: {}. kcca's jitter is {:.0f} cm/s³, {:.1f}× the ground truth's. On {} (the "
        "per-frame chart) kcca has the lowest error of all methods on {:.0f}% of the {} frames.",
        position_ranking(t), jitter, truth > 0 ? jitter / truth : 0.0, o.texts.at("frames_clip"),
        frames > 0 ? 100.0 * o.numbers.at("kcca_lowest_frames") / frames : 0.0, static_cast<long long>(frames));
  }
  return f;
}

}  // namespace

Spec baselines_spec() {
  // A spec reads as a table:
  // clang-format off
  return {.name = "baselines", .figure = "fig. 3.8",
          .summary = "every method side by side, and the per-frame error of one clip",
          .columns = {{"db_frames", "frames", Format::integer, 0, true}},
          .trials = trials, .row = row, .after_trial = after_trial, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments

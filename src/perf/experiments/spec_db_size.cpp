// db-size (table 3.1): database length vs k-NN query time. Databases of
// growing length (clips in a fixed pseudo-random order, the last one cut)
// up to every database clip; each is timed on queries from the held-out
// clips' true motion (k = 8 and 16 with its k-NN index, k = 8 with an exact
// scan) and evaluated. db-size.csv: the metrics, then db_frames, db_seconds,
// db_clips, build_s (s), knn (the index's back-end), queries, the median and
// mean ms per query of knn_k8, knn_k16 and scan_k8, and recall_k8 (the
// index's share of the exact 8 nearest); line charts of the query times and
// of the joint angle error over the database length.
#include <fmt/core.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "motion/bvh.h"
#include "perf/clip_sampling.h"
#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/finding_text.h"
#include "perf/query_timing.h"

namespace troupe::perf::experiments {

namespace {

std::vector<Trial> trials(const Context& ctx) {
  const auto all = read_clips(ctx, database_clip_files(ctx), "db-size");
  std::vector<long long> sizes =
      ctx.quick ? std::vector<long long>{500, 1500} : std::vector<long long>{1000, 4080, 6750, 11670, 16000, 64000};
  while (!sizes.empty() && sizes.back() >= all->frames) sizes.pop_back();
  sizes.push_back(all->frames);

  // Clips in a fixed pseudo-random order, so a small database holds a spread of content.
  std::vector<std::size_t> order(all->clips.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(2012);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<std::size_t>(rng() % i)]);

  // Query sources: the test clips' true motion (no sensor noise), every frame.
  auto probes = std::make_shared<ClipSet>();
  const auto tests = eval_clips(ctx);
  const int max_frames = frames_per_clip(ctx);
  for (const auto& c : tests) {
    motion::Clip clip = motion::read_bvh_file(c);
    if (max_frames > 0 && clip.frame_count() > max_frames) clip = motion::slice(clip, 0, max_frames);
    probes->clips.push_back(std::move(clip));
  }

  std::vector<Trial> out;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const long long size = sizes[si];
    Trial t;
    t.what = fmt::format("db-size {}/{} ({} frames)", si + 1, sizes.size(), size);
    if (size >= all->frames) {
      t.clips = all;
    } else {
      auto sub = std::make_shared<ClipSet>();
      for (std::size_t i = 0; i < order.size() && sub->frames < size; ++i) {
        const motion::Clip& c = all->clips[order[i]];
        const long long take = std::min<long long>(c.frame_count(), size - sub->frames);
        if (take < 3) break;  // too short for derivatives
        sub->clips.push_back(take == c.frame_count() ? c : motion::slice(c, 0, static_cast<int>(take)));
        sub->names.push_back(all->names[order[i]]);
        sub->frames += take;
      }
      t.clips = std::move(sub);
    }
    t.tests = tests;
    t.variants = {{fmt::format("{} frames", t.clips->frames), ctx.pipeline}};
    t.probes = probes;
    out.push_back(std::move(t));
  }
  return out;
}

// Times the database's k-NN index (and an exact scan) on queries from the
// probes' kinematics, evenly spread over them (at most 200 with --quick, else 2000).
void row(const Context& ctx, const TrialRun& run, std::size_t, Row& row) {
  const perf::MotionDatabase& db = run.db;
  const std::size_t max_queries = ctx.quick ? 200 : 2000;
  const auto kin = perf::clip_kinematics(run.trial.probes->clips, db.site_joints);
  const int D = db.space.query_dim();
  const auto n = static_cast<std::size_t>(db.layout.size());
  const std::size_t available = kin.size() / n;
  std::vector<float> queries;
  const std::size_t Q = std::min(max_queries, available);
  for (std::size_t q = 0; q < Q; ++q) {
    const std::size_t r = Q == 1 ? 0 : q * (available - 1) / (Q - 1);
    std::vector<float> v(static_cast<std::size_t>(D));
    db.space.query(kin.data() + r * n, v.data());
    queries.insert(queries.end(), v.begin(), v.end());
  }
  report(ctx, run.trial.what + ": timing k-NN queries");
  std::vector<perf::Neighbor> by_index, by_scan;
  const perf::QueryTiming k8 = perf::time_queries(*db.index, queries, D, 8, &by_index);
  const perf::QueryTiming k16 = perf::time_queries(*db.index, queries, D, 16, nullptr);
  auto scan = perf::make_knn_index("scan");
  scan->build(db.queries.data(), db.frames, D, {});
  const perf::QueryTiming sc = perf::time_queries(*scan, queries, D, 8, &by_scan);
  double hits = 0;
  for (std::size_t q = 0; q < Q; ++q)
    for (std::size_t a = 0; a < 8; ++a)
      for (std::size_t b = 0; b < 8; ++b) hits += by_index[q * 8 + a].index == by_scan[q * 8 + b].index ? 1 : 0;
  const double recall = Q ? hits / (8.0 * static_cast<double>(Q)) : 0;
  report(ctx, "", true);

  const double db_seconds = static_cast<double>(db.frames) * db.frame_time;
  row.label = fmt::format("{} frames ({:.0f} s)", db.frames, db_seconds);
  const std::vector<Cell> cells = {static_cast<long long>(db.frames),
                                   db_seconds,
                                   static_cast<long long>(db.clips.size()),
                                   run.build_s,
                                   std::string(perf::to_string(db.knn_backend)),
                                   static_cast<long long>(Q),
                                   k8.median,
                                   k8.mean,
                                   k16.median,
                                   k16.mean,
                                   sc.median,
                                   sc.mean,
                                   recall};
  row.cells.insert(row.cells.end(), cells.begin(), cells.end());
}

void charts(const Context& ctx, Outcome& o) {
  const Table& t = o.tables[0];
  Chart times;
  times.kind = Chart::Kind::line;
  times.file = "db-size.png";
  times.title = "Database length vs query time (median of " + t.field(t.rows.size() - 1, "queries") + " queries)";
  times.x_label = "database frames";
  times.y_label = "ms";
  times.log_x = times.log_y = times.points = true;
  times.series = {{"k-NN, k = 8", "db_frames", "knn_k8_ms_median"},
                  {"k-NN, k = 16", "db_frames", "knn_k16_ms_median"},
                  {"exact scan, k = 8", "db_frames", "scan_k8_ms_median"},
                  {"whole pipeline per frame (" + std::string(perf::to_string(ctx.pipeline.method)) + ")", "db_frames",
                   "ms_median"}};
  add_chart(o, std::move(times));
  Chart acc;
  acc.kind = Chart::Kind::line;
  acc.file = "db-size_accuracy.png";
  acc.title = fmt::format("Database length vs accuracy ({}, {} test frames)", perf::to_string(ctx.pipeline.method),
                          o.test_frames);
  acc.x_label = "database frames";
  acc.y_label = "mean joint angle error (°)";
  acc.log_x = acc.points = true;
  acc.series = {{"", "db_frames", "mjae_deg"}};
  add_chart(o, std::move(acc));
}

std::string finding(const Context& ctx, const Outcome& o) {
  const Table& t = o.tables[0];
  const Row& lo = t.rows.front();
  const Row& hi = t.rows.back();
  auto frames = [&](const Row& r) { return static_cast<long long>(t.real(r, "db_frames")); };
  const double lo_k8 = t.real(lo, "knn_k8_ms_median"), hi_k8 = t.real(hi, "knn_k8_ms_median");
  const double hi_k16 = t.real(hi, "knn_k16_ms_median"), hi_scan = t.real(hi, "scan_k8_ms_median");
  std::string f = fmt::format(
      "Database length vs query time{} ({} queries from the held-out clips' true motion, one thread, median): the k-NN "
      "index ({}) takes {:.4f} ms for k = 8 with {} frames and {:.4f} ms with {} frames, ×{:.1f} for ×{:.0f} the "
      "frames; "
      "k = 16 takes {:.4f} ms at the largest size (×{:.2f} of k = 8; thesis 7 vs 4 ms, ×1.75). The exact scan takes "
      "{:.3f} ms there, {:.0f}× the index, with recall@8 {} for the index.",
      quick_note(ctx), t.field(hi, "queries"), t.field(hi, "knn"), lo_k8, frames(lo), hi_k8, frames(hi), hi_k8 / lo_k8,
      static_cast<double>(frames(hi)) / static_cast<double>(frames(lo)), hi_k16, hi_k16 / hi_k8, hi_scan,
      hi_scan / hi_k8, t.field(hi, "recall_k8"));
  std::string thesis_sizes;
  for (const Row& r : t.rows)
    if (frames(r) == 4080 || frames(r) == 6750 || frames(r) == 11670)
      thesis_sizes +=
          (thesis_sizes.empty() ? "" : ", ") +
          fmt::format("{:.4f} ms at {:.0f} s", t.real(r, "knn_k8_ms_median"), static_cast<double>(frames(r)) / 30.0);
  if (!thesis_sizes.empty())
    f += " At the thesis's lengths (136, 225, 389 s at 30 fps, where it measured 2, 3 and 4 ms on a 2012 i7): " +
         thesis_sizes + ".";
  const double ms_frame = t.real(hi, "ms_median");
  f += fmt::format(
      " The whole pipeline ({}) takes a median {:.3f} ms per frame with the largest database ({:.0f} frames per "
      "second; "
      "the thesis ran at about 80). Joint angle error: {} with {} frames, {} with {} ({}).",
      perf::to_string(ctx.pipeline.method), ms_frame, ms_frame > 0 ? 1000.0 / ms_frame : 0.0,
      deg(t.real(lo, "mjae_deg")), frames(lo), deg(t.real(hi, "mjae_deg")), frames(hi),
      t.real(hi, "mjae_deg") < t.real(lo, "mjae_deg") ? "the larger database is more accurate"
                                                      : "the larger database is not more accurate");
  return f;
}

}  // namespace

Spec db_size_spec() {
  // A spec reads as a table:
  // clang-format off
  auto ms = [](const char* name, bool summary) { return Column{name, "ms", Format::fixed, 5, summary}; };
  return {.name = "db-size", .figure = "table 3.1",
          .summary = "database length vs k-NN query time (k = 8, 16), exact scan, per-frame time",
          .columns = {{"db_frames", "frames", Format::integer, 0, true},
                      {"db_seconds", "s", Format::fixed, 1},
                      {"db_clips", "", Format::integer},
                      {"build_s", "s", Format::fixed, 2},
                      {"knn", "", Format::text},
                      {"queries", "", Format::integer},
                      ms("knn_k8_ms_median", true),
                      ms("knn_k8_ms_mean", false),
                      ms("knn_k16_ms_median", true),
                      ms("knn_k16_ms_mean", false),
                      ms("scan_k8_ms_median", true),
                      ms("scan_k8_ms_mean", false),
                      {"recall_k8", "", Format::fixed, 4}},
          .trials = trials, .row = row, .charts = charts, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments

// The chapter-3 experiments kernels, bases and db-size (perf_experiment.h;
// the others are in perf_experiments.cpp, the helpers they share in
// perf_experiment_util.h). CSV columns as in perf_experiments.cpp: label,
// the metrics over all test frames, then the experiment's own columns.
#include "app/perf_experiment.h"
#include "app/perf_experiment_util.h"
#include "base/math.h"
#include "base/clock.h"
#include "app/spread.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "app/perf_cli.h"
#include "app/perf_report.h"
#include "viz/bar_chart.h"
#include "viz/figure_strip.h"
#include "viz/line_chart.h"
#include "motion/bvh.h"
#include "base/error.h"
#include "base/file_io.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "perf/database_build.h"
#include "perf/evaluation.h"
#include "perf/features.h"
#include "perf/knn_index.h"
#include "perf/motion_database.h"
#include "perf/sensor_layout.h"

namespace troupe::app {

namespace fs = std::filesystem;
using namespace experiment;

// ---------------------------------------------------------------------------
// kernels (fig. 3.11): Gaussian widths vs polynomial degrees.

ExperimentResult run_kernels_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const perf::MotionDatabase db = default_database(ctx, "kernels");
  const perf::PipelineOptions base = kcca_pipeline(ctx);
  std::vector<perf::EvalVariant> variants;
  const std::vector<double> sigmas = ctx.quick ? std::vector<double>{1.0} : std::vector<double>{0.5, 1.0, 2.0};
  const std::vector<int> degrees = ctx.quick ? std::vector<int>{1, 5} : std::vector<int>{1, 2, 3, 4, 5, 6, 7};
  for (double s : sigmas) {
    perf::EvalVariant v{fmt::format("gaussian {:g}σ", s), base};
    v.pipeline.model.kernel = perf::KernelType::Gaussian;
    v.pipeline.model.sigma_scale = s * ctx.pipeline.model.sigma_scale;
    variants.push_back(std::move(v));
  }
  for (int p : degrees) {
    perf::EvalVariant v{fmt::format("poly p={}", p), base};
    v.pipeline.model.kernel = perf::KernelType::Polynomial;
    v.pipeline.model.poly_degree = p;
    variants.push_back(std::move(v));
  }
  const perf::EvalResult r = evaluate(ctx, db, clips, variants, "kernels");
  Table t;
  t.extra_columns = {"kernel", "sigma_scale", "poly_degree", "poly_c"};
  t.rows = rows_of(variants, r);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const auto& mo = variants[v].pipeline.model;
    const bool g = mo.kernel == perf::KernelType::Gaussian;
    t.rows[v].extra = {g ? "gaussian" : "polynomial", g ? fmt::format("{:g}", mo.sigma_scale) : "",
                       g ? "" : std::to_string(mo.poly_degree), g ? "" : fmt::format("{:g}", mo.poly_c)};
  }
  write_table(ctx, "kernels.csv", t, res);
  angle_bar_chart(ctx, "kernels.png", fmt::format("kcca kernels: joint angle error ({} test frames)", r.test_frames), t.rows,
                  res);

  const auto& rows = t.rows;
  const std::vector<Row> gauss(rows.begin(), rows.begin() + static_cast<long>(sigmas.size()));
  const std::vector<Row> poly(rows.begin() + static_cast<long>(sigmas.size()), rows.end());
  const Row& bg = gauss[best_row(gauss)];
  const Row& bp = poly[best_row(poly)];
  const double diff = bp.m.mjae_deg - bg.m.mjae_deg;
  const double rel = 100.0 * diff / bg.m.mjae_deg;
  std::string f = fmt::format(
      "kcca with different kernels{} on {} (database of {} frames): by mean joint angle error {}. The best Gaussian ({}, "
      "{}) and the best polynomial kernel ({}, {}) differ by {:+.2f}° ({:+.1f}%): {}.",
      quick_note(ctx), protocol(r, ctx), db.frames, ranking(rows), bg.label, deg(bg.m.mjae_deg), bp.label,
      deg(bp.m.mjae_deg), diff, rel,
      std::abs(rel) < 5 ? "not a significant difference, as the thesis found"
                        : (diff > 0 ? "the Gaussian is clearly better, more than the thesis's 'not significant'"
                                    : "the polynomial is clearly better, unlike the thesis, where the Gaussian worked well in all examples"));
  double low = 0, high = 0;
  int nl = 0, nh = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const int p = variants[sigmas.size() + i].pipeline.model.poly_degree;
    (p < 5 ? low : high) += poly[i].m.mjae_deg;
    ++(p < 5 ? nl : nh);
  }
  if (nl > 0 && nh > 0) {
    low /= nl;
    high /= nh;
    f += fmt::format(" Polynomial degrees below 5 average {}, degrees 5 and up {}: {}.", deg(low), deg(high),
                     low > high ? "the low degrees are worse, as the thesis found"
                                : "the low degrees are not worse, unlike the thesis (slightly worse for p < 5)");
  }
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// bases (fig. 3.12): kcca's number of canonical bases l.

ExperimentResult run_bases_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const perf::MotionDatabase db = default_database(ctx, "bases");
  const perf::PipelineOptions base = kcca_pipeline(ctx);
  std::vector<perf::EvalVariant> variants;
  const std::vector<int> ls = ctx.quick ? std::vector<int>{1, 5, 10} : std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  for (int l : ls) {
    perf::EvalVariant v{fmt::format("l={}", l), base};
    v.pipeline.model.bases = l;
    variants.push_back(std::move(v));
  }
  const perf::EvalResult r = evaluate(ctx, db, clips, variants, "bases");
  Table t;
  t.extra_columns = {"bases"};
  t.rows = rows_of(variants, r);
  for (std::size_t v = 0; v < ls.size(); ++v) t.rows[v].extra = {std::to_string(ls[v])};
  write_table(ctx, "bases.csv", t, res);
  viz::LineChart lc;
  lc.title = fmt::format("kcca bases: joint angle error ({} test frames)", r.test_frames);
  lc.x_label = "canonical bases l";
  lc.y_label = "mean joint angle error (°)";
  lc.points = true;
  viz::Series s;
  for (std::size_t v = 0; v < ls.size(); ++v) {
    s.x.push_back(ls[v]);
    s.y.push_back(t.rows[v].m.mjae_deg);
  }
  lc.series = {s};
  viz::write_line_chart_png(lc, out_path(ctx, "bases.png"));
  res.files.push_back("bases.png");

  const auto& rows = t.rows;
  const std::size_t b = best_row(rows);
  int rises = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].m.mjae_deg > rows[i - 1].m.mjae_deg) ++rises;
  const double range = rows[worst_row(rows)].m.mjae_deg - rows[b].m.mjae_deg;
  const double range_pct = 100.0 * range / rows[b].m.mjae_deg;
  const bool flat = range_pct < 2.0;  // under 2% of the error: within what other settings move
  std::string f = fmt::format(
      "kcca with l canonical bases{} on {} (database of {} frames, k = {} neighbours + the previous frame's): the error is "
      "lowest at l = {} ({}), and l = {}..{} span {:.2f}° ({:.1f}% of it); {}.",
      quick_note(ctx), protocol(r, ctx), db.frames, ctx.pipeline.k, ls[b], deg(rows[b].m.mjae_deg), ls.front(), ls.back(),
      range, range_pct,
      rises == 0 ? "it falls monotonically with l"
                 : fmt::format("it does not fall monotonically ({} rise{} from one l to the next)", rises, rises == 1 ? "" : "s"));
  const Row* five = find_row(rows, "l=5");
  const Row& last = rows.back();
  if (flat) {
    f += " The number of bases barely matters here";
    if (five)
      f += fmt::format(" (l = 5: {}, {:+.2f}° from the best; l = {}: {})", deg(five->m.mjae_deg),
                       five->m.mjae_deg - rows[b].m.mjae_deg, ls.back(), deg(last.m.mjae_deg));
    f += ", unlike the thesis, where l = 5 was clearly best and more bases over-fit.";
  } else {
    if (five)
      f += fmt::format(" At the thesis's l = 5 it is {} ({:+.2f}° from the best){}", deg(five->m.mjae_deg),
                       five->m.mjae_deg - rows[b].m.mjae_deg,
                       ls[b] == 5 ? ", agreeing with the thesis's choice" : ", so this data's best l is not the thesis's 5");
    if (five && ls.back() > 5)
      f += fmt::format("; with l = {} it is {} ({}).", ls.back(), deg(last.m.mjae_deg),
                       last.m.mjae_deg > five->m.mjae_deg ? "more bases over-fit, as the thesis saw above five"
                                                           : "no over-fitting above five here, unlike the thesis");
    else
      f += ".";
  }
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// db-size (table 3.1): database length vs k-NN query time.

namespace {

struct Timing {
  double median = 0, mean = 0;  // ms per query
};

Timing timing_of(std::vector<double> ms) {
  Timing t;
  if (ms.empty()) return t;
  t.mean = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  t.median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  return t;
}

// Times `index` on every query (#Q × D floats), k neighbours each, after a
// short warm-up; the found neighbours (#Q × k) into `found` when given.
Timing time_queries(const perf::KnnIndex& index, const std::vector<float>& queries, int D, int k,
                    std::vector<perf::Neighbor>* found) {
  const std::size_t Q = queries.size() / static_cast<std::size_t>(D);
  const auto uk = static_cast<std::size_t>(k);
  std::vector<perf::Neighbor> out(uk);
  if (found) found->assign(Q * uk, {});
  for (std::size_t q = 0; q < std::min<std::size_t>(Q, 20); ++q) index.query(queries.data() + q * static_cast<std::size_t>(D), k, out.data());
  std::vector<double> ms;
  ms.reserve(Q);
  for (std::size_t q = 0; q < Q; ++q) {
    const auto t0 = Clock::now();
    index.query(queries.data() + q * static_cast<std::size_t>(D), k, out.data());
    ms.push_back(base::ms_since(t0));
    if (found) std::copy(out.begin(), out.end(), found->begin() + static_cast<long>(q * uk));
  }
  return timing_of(std::move(ms));
}

// The body-frame kinematics (#n per frame) of every frame of the clips from
// the third on (complete backward differences), like the database's.
std::vector<perf::SiteKinematics> clip_kinematics(const std::vector<motion::Clip>& clips, const std::vector<int>& site_joints) {
  const auto n = site_joints.size();
  std::vector<perf::SiteKinematics> out, k(n);
  std::vector<motion::Transform> sites(n);
  perf::KinematicsTracker tracker;
  for (const auto& c : clips) {
    tracker.reset(static_cast<int>(n));
    for (int f = 0; f < c.frame_count(); ++f) {
      const auto g = motion::forward_kinematics(c.skeleton, c.pose(f));
      perf::site_transforms(site_joints, g, sites.data());
      if (tracker.update(sites.data(), c.frame_time, k.data()) >= 3) out.insert(out.end(), k.begin(), k.end());
    }
  }
  return out;
}

}  // namespace

ExperimentResult run_db_size_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const ClipSet all = read_clips(database_clip_files(ctx), "db-size");
  std::vector<long long> sizes = ctx.quick ? std::vector<long long>{500, 1500}
                                           : std::vector<long long>{1000, 4080, 6750, 11670, 16000, 64000};
  while (!sizes.empty() && sizes.back() >= all.frames) sizes.pop_back();
  sizes.push_back(all.frames);
  const std::size_t max_queries = ctx.quick ? 200 : 2000;

  // Clips in a fixed pseudo-random order, so a small database holds a spread of content.
  std::vector<std::size_t> order(all.clips.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(2012);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<std::size_t>(rng() % i)]);

  // Query sources: the test clips' true motion (no sensor noise), every frame.
  std::vector<motion::Clip> test;
  for (const auto& c : clips) {
    motion::Clip clip = motion::read_bvh_file(c);
    if (ctx.max_frames > 0 && clip.frame_count() > ctx.max_frames) clip = motion::slice(clip, 0, ctx.max_frames);
    test.push_back(std::move(clip));
  }

  Table t;
  t.extra_columns = {"db_frames",          "db_seconds",         "db_clips",           "build_s",
                     "knn",                "queries",            "knn_k8_ms_median",   "knn_k8_ms_mean",
                     "knn_k16_ms_median",  "knn_k16_ms_mean",    "scan_k8_ms_median",  "scan_k8_ms_mean",
                     "recall_k8"};
  struct Measured {
    long long frames;
    Timing k8, k16, scan;
    double ms_frame;
  };
  std::vector<Measured> measured;
  std::vector<perf::SiteKinematics> kin;
  long long test_frames = 0;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const long long size = sizes[si];
    const std::string what = fmt::format("db-size {}/{} ({} frames)", si + 1, sizes.size(), size);
    ClipSet sub;
    if (size >= all.frames) {
      sub = all;
    } else {
      for (std::size_t i = 0; i < order.size() && sub.frames < size; ++i) {
        const motion::Clip& c = all.clips[order[i]];
        const long long take = std::min<long long>(c.frame_count(), size - sub.frames);
        if (take < 3) break;  // too short for derivatives
        sub.clips.push_back(take == c.frame_count() ? c : motion::slice(c, 0, static_cast<int>(take)));
        sub.names.push_back(all.names[order[i]]);
        sub.frames += take;
      }
    }
    const auto t0 = Clock::now();
    const perf::MotionDatabase db = build_db(sub, perf::FeatureWeights{}, what);
    const double build_s = base::seconds_since(t0);

    if (kin.empty()) kin = clip_kinematics(test, db.site_joints);
    const int D = db.space.query_dim();
    const auto n = static_cast<std::size_t>(db.layout.size());
    const std::size_t available = kin.size() / n;
    std::vector<float> queries;
    const std::size_t Q = std::min(max_queries, available);
    for (std::size_t q = 0; q < Q; ++q) {
      const std::size_t row = Q == 1 ? 0 : q * (available - 1) / (Q - 1);
      std::vector<float> v(static_cast<std::size_t>(D));
      db.space.query(kin.data() + row * n, v.data());
      queries.insert(queries.end(), v.begin(), v.end());
    }
    progress_line(what + ": timing k-NN queries");
    std::vector<perf::Neighbor> by_index, by_scan;
    const Timing k8 = time_queries(*db.index, queries, D, 8, &by_index);
    const Timing k16 = time_queries(*db.index, queries, D, 16, nullptr);
    auto scan = perf::make_knn_index(perf::KnnBackend::scan);
    scan->build(db.queries.data(), db.frames, D, {});
    const Timing sc = time_queries(*scan, queries, D, 8, &by_scan);
    double hits = 0;
    for (std::size_t q = 0; q < Q; ++q)
      for (std::size_t a = 0; a < 8; ++a)
        for (std::size_t b = 0; b < 8; ++b) hits += by_index[q * 8 + a].index == by_scan[q * 8 + b].index ? 1 : 0;
    const double recall = Q ? hits / (8.0 * static_cast<double>(Q)) : 0;

    const perf::EvalResult r = evaluate(ctx, db, clips, {{fmt::format("{} frames", db.frames), ctx.pipeline}}, what);
    test_frames = r.test_frames;
    const double db_seconds = static_cast<double>(db.frames) * db.frame_time;
    Row row{fmt::format("{} frames ({:.0f} s)", db.frames, db_seconds), r.overall[0], {}};
    const std::string w = "db-size " + row.label + ": ";
    row.extra = {std::to_string(db.frames),          number(db_seconds, 1, w + "seconds"),
                 std::to_string(db.clips.size()),    number(build_s, 2, w + "build_s"),
                 std::string(perf::to_string(db.knn_backend)), std::to_string(Q),
                 number(k8.median, 5, w + "k8"),     number(k8.mean, 5, w + "k8 mean"),
                 number(k16.median, 5, w + "k16"),   number(k16.mean, 5, w + "k16 mean"),
                 number(sc.median, 5, w + "scan"),   number(sc.mean, 5, w + "scan mean"),
                 number(recall, 4, w + "recall")};
    t.rows.push_back(std::move(row));
    measured.push_back({db.frames, k8, k16, sc, r.overall[0].ms_median});
  }
  write_table(ctx, "db-size.csv", t, res);

  viz::LineChart lc;
  lc.title = "Database length vs query time (median of " + t.rows.back().extra[5] + " queries)";
  lc.x_label = "database frames";
  lc.y_label = "ms";
  lc.log_x = true;
  lc.log_y = true;
  lc.points = true;
  viz::Series s8{"k-NN, k = 8", {}, {}}, s16{"k-NN, k = 16", {}, {}}, ss{"exact scan, k = 8", {}, {}},
      sf{"whole pipeline per frame (" + std::string(perf::to_string(ctx.pipeline.method)) + ")", {}, {}};
  for (const auto& m : measured) {
    for (auto* sr : {&s8, &s16, &ss, &sf}) sr->x.push_back(static_cast<double>(m.frames));
    s8.y.push_back(m.k8.median);
    s16.y.push_back(m.k16.median);
    ss.y.push_back(m.scan.median);
    sf.y.push_back(m.ms_frame);
  }
  lc.series = {s8, s16, ss, sf};
  viz::write_line_chart_png(lc, out_path(ctx, "db-size.png"));
  res.files.push_back("db-size.png");
  viz::LineChart acc;
  acc.title = fmt::format("Database length vs accuracy ({}, {} test frames)", perf::to_string(ctx.pipeline.method),
                          test_frames);
  acc.x_label = "database frames";
  acc.y_label = "mean joint angle error (°)";
  acc.log_x = true;
  acc.points = true;
  viz::Series sa;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    sa.x.push_back(static_cast<double>(measured[i].frames));
    sa.y.push_back(t.rows[i].m.mjae_deg);
  }
  acc.series = {sa};
  viz::write_line_chart_png(acc, out_path(ctx, "db-size_accuracy.png"));
  res.files.push_back("db-size_accuracy.png");

  const Measured& lo = measured.front();
  const Measured& hi = measured.back();
  const std::string backend = t.rows.back().extra[4];
  std::string f = fmt::format(
      "Database length vs query time{} ({} queries from the held-out clips' true motion, one thread, median): the k-NN "
      "index ({}) takes {:.4f} ms for k = 8 with {} frames and {:.4f} ms with {} frames, ×{:.1f} for ×{:.0f} the frames; "
      "k = 16 takes {:.4f} ms at the largest size (×{:.2f} of k = 8; thesis 7 vs 4 ms, ×1.75). The exact scan takes "
      "{:.3f} ms there, {:.0f}× the index, with recall@8 {} for the index.",
      quick_note(ctx), t.rows.back().extra[5], backend, lo.k8.median, lo.frames, hi.k8.median, hi.frames,
      hi.k8.median / lo.k8.median, static_cast<double>(hi.frames) / static_cast<double>(lo.frames), hi.k16.median,
      hi.k16.median / hi.k8.median, hi.scan.median, hi.scan.median / hi.k8.median, t.rows.back().extra[12]);
  std::string thesis_sizes;
  for (const auto& m : measured)
    if (m.frames == 4080 || m.frames == 6750 || m.frames == 11670)
      thesis_sizes += (thesis_sizes.empty() ? "" : ", ") + fmt::format("{:.4f} ms at {:.0f} s", m.k8.median, static_cast<double>(m.frames) / 30.0);
  if (!thesis_sizes.empty())
    f += " At the thesis's lengths (136, 225, 389 s at 30 fps, where it measured 2, 3 and 4 ms on a 2012 i7): " + thesis_sizes + ".";
  f += fmt::format(
      " The whole pipeline ({}) takes a median {:.3f} ms per frame with the largest database ({:.0f} frames per second; "
      "the thesis ran at about 80). Joint angle error: {} with {} frames, {} with {} ({}).",
      perf::to_string(ctx.pipeline.method), hi.ms_frame, hi.ms_frame > 0 ? 1000.0 / hi.ms_frame : 0.0,
      deg(t.rows.front().m.mjae_deg), lo.frames, deg(t.rows.back().m.mjae_deg), hi.frames,
      t.rows.back().m.mjae_deg < t.rows.front().m.mjae_deg ? "the larger database is more accurate"
                                                           : "the larger database is not more accurate");
  res.finding = f;
  return res;
}

}  // namespace troupe::app

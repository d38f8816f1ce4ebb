// The chapter-3 experiments but `sensors` (perf_experiment.h): features,
// baselines, sparse-db, kernels, bases and db-size. Each evaluates variants
// of the pipeline with perf::evaluate_variants() on held-out clips, writes
// NAME.csv and NAME.png (and a few more charts) into ctx.out_dir and returns
// a finding computed from the numbers it measured.
//
// CSV columns, every experiment: label, then the metrics over all test
// frames (perf::Metrics: mjae_deg °, mpjpe_cm cm, mpjve_cm_s cm/s, jitter
// and jitter_truth cm/s³, jitter_ratio, ee_cm cm, ms_median and ms_p99 ms
// per frame, held_frames, frames), then the experiment's own columns.
#include "app/perf_experiment.h"
#include "base/clock.h"
#include "base/spread.h"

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
#include "app/plot.h"
#include "motion/bvh.h"
#include "base/error.h"
#include "base/file_io.h"
#include "motion/fk.h"
#include "perf/clip_sampling.h"
#include "perf/evaluation.h"
#include "perf/features.h"
#include "perf/knn_index.h"
#include "perf/motion_database.h"
#include "perf/query_timing.h"
#include "perf/sensor_layout.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kQuickTestClips = 3;   // --quick: test clips spread over the split
constexpr std::size_t kQuickDbClips = 16;    // --quick: database clips spread over the others



std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

// The content type of a Bandai clip: "dataset-1_slash_normal_001.bvh" → "slash".
std::string content_type(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  const auto a = stem.find('_');
  if (a == std::string::npos) return stem;
  const auto b = stem.find('_', a + 1);
  return stem.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
}

// The test clips an experiment evaluates on: the split, or 3 spread over it with --quick.
std::vector<std::string> eval_clips(const ExperimentContext& ctx) {
  return ctx.quick ? base::spread(ctx.test_clips, kQuickTestClips) : ctx.test_clips;
}

// The clips databases are built from: every non-test clip, or 16 spread over them with --quick.
std::vector<std::string> database_clip_files(const ExperimentContext& ctx) {
  return ctx.quick ? base::spread(ctx.db_files, kQuickDbClips) : ctx.db_files;
}

// Clips in memory, so several databases can be built without reading the files again.
struct ClipSet {
  std::vector<motion::Clip> clips;
  std::vector<std::string> names;  // file names, for the database's clip table
  long long frames = 0;
};

ClipSet read_clips(const std::vector<std::string>& files, const std::string& what) {
  if (files.empty()) throw base::Error(what + ": no database clips to read");
  ClipSet s;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i % 25 == 0) progress_line(fmt::format("{}: reading clip {}/{}", what, i + 1, files.size()));
    s.clips.push_back(motion::read_bvh_file(files[i]));
    s.names.push_back(file_name(files[i]));
    s.frames += s.clips.back().frame_count();
  }
  progress_line("", true);
  return s;
}

perf::MotionDatabase build_db(const ClipSet& set, const perf::FeatureWeights& weights, const std::string& what,
                              const std::string& knn = "") {
  perf::DatabaseBuildOptions bo;
  bo.weights = weights;
  bo.knn_backend = knn;
  bo.progress = [&what](int done, int total) {
    if (done % 50 == 0 || done == total) progress_line(fmt::format("{}: building database, clip {}/{}", what, done, total));
  };
  perf::MotionDatabase db = perf::build_database(set.clips, set.names, perf::default_layout(), bo);
  progress_line("", true);
  return db;
}

perf::EvalResult evaluate(const ExperimentContext& ctx, const perf::MotionDatabase& db, const std::vector<std::string>& clips,
                          const std::vector<perf::EvalVariant>& variants, const std::string& what, bool keep_clips = false) {
  perf::EvalSetup setup;
  setup.test_clips = clips;
  setup.variants = variants;
  setup.performer = ctx.performer;
  setup.max_frames = ctx.max_frames;
  setup.keep_clips = keep_clips;
  setup.progress = [&what](int c, int n, const std::string& clip, const std::string& label) {
    progress_line(fmt::format("{}: evaluating clip {}/{} ({}), {}", what, c + 1, n, clip, label));
  };
  perf::EvalResult r = perf::evaluate_variants(db, setup);
  progress_line("", true);
  return r;
}

// ---------------------------------------------------------------------------
// Output: the CSV table, charts, numbers in text.

struct Row {
  std::string label;
  perf::Metrics m;                 // over all test frames of the experiment
  std::vector<std::string> extra;  // one formatted field per Table::extra_columns
};

struct Table {
  std::vector<std::string> extra_columns;
  std::vector<Row> rows;
};

// A CSV number; a value that is not finite is refused (no NaN in outputs).
std::string number(double v, int decimals, const std::string& what) {
  if (!std::isfinite(v)) throw base::Error(what + " is not a finite number (" + std::to_string(v) + ")");
  return fmt::format("{:.{}f}", v, decimals);
}

std::string out_path(const ExperimentContext& ctx, const std::string& file) { return (fs::path(ctx.out_dir) / file).string(); }

void write_text(const ExperimentContext& ctx, const std::string& file, const std::string& contents, ExperimentResult& res) {
  base::write_file_atomic(out_path(ctx, file), contents);
  res.files.push_back(file);
}

void write_table(const ExperimentContext& ctx, const std::string& file, const Table& t, ExperimentResult& res) {
  std::string s = "label,mjae_deg,mpjpe_cm,mpjve_cm_s,jitter,jitter_truth,jitter_ratio,ee_cm,ms_median,ms_p99,held_frames,frames";
  for (const auto& c : t.extra_columns) s += "," + csv_field(c);
  s += "\n";
  for (const Row& r : t.rows) {
    if (r.extra.size() != t.extra_columns.size())
      throw base::Error(file + ": row '" + r.label + "' has " + std::to_string(r.extra.size()) + " extra fields, the header " +
                          std::to_string(t.extra_columns.size()));
    const std::string w = file + ", row '" + r.label + "': ";
    const perf::Metrics& m = r.m;
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}", csv_field(r.label), number(m.mjae_deg, 4, w + "mjae_deg"),
                     number(m.mpjpe_cm, 4, w + "mpjpe_cm"), number(m.mpjve_cm_s, 3, w + "mpjve_cm_s"),
                     number(m.jitter, 1, w + "jitter"), number(m.jitter_truth, 1, w + "jitter_truth"),
                     number(m.jitter_truth > 0 ? m.jitter / m.jitter_truth : 0.0, 3, w + "jitter_ratio"),
                     number(m.ee_cm, 4, w + "ee_cm"), number(m.ms_median, 4, w + "ms_median"),
                     number(m.ms_p99, 4, w + "ms_p99"), m.held_frames, m.frames);
    for (const auto& e : r.extra) s += "," + csv_field(e);
    s += "\n";
  }
  write_text(ctx, file, s, res);
}

std::vector<Row> rows_of(const std::vector<perf::EvalVariant>& variants, const perf::EvalResult& r) {
  std::vector<Row> rows;
  for (std::size_t v = 0; v < variants.size(); ++v) rows.push_back({variants[v].label, r.overall[v], {}});
  return rows;
}

// A bar chart of each row's mean joint angle error (°).
void angle_bar_chart(const ExperimentContext& ctx, const std::string& file, const std::string& title,
                     const std::vector<Row>& rows, ExperimentResult& res) {
  plot::BarChart c;
  c.title = title;
  c.y_label = "mean joint angle error (°)";
  c.value_labels = true;
  plot::BarSeries s;
  for (const Row& r : rows) {
    c.categories.push_back(r.label);
    s.values.push_back(r.m.mjae_deg);
  }
  c.series = {s};
  plot::write_bar_chart_png(c, out_path(ctx, file));
  res.files.push_back(file);
}

std::string deg(double v) { return fmt::format("{:.2f}°", v); }
std::string cm(double v) { return fmt::format("{:.2f} cm", v); }

std::size_t best_row(const std::vector<Row>& rows) {
  std::size_t b = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].m.mjae_deg < rows[b].m.mjae_deg) b = i;
  return b;
}

std::size_t worst_row(const std::vector<Row>& rows) {
  std::size_t w = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].m.mjae_deg > rows[w].m.mjae_deg) w = i;
  return w;
}

const Row* find_row(const std::vector<Row>& rows, const std::string& label) {
  for (const Row& r : rows)
    if (r.label == label) return &r;
  return nullptr;
}

// 1-based rank of a row by joint angle error (1: lowest).
int rank_of(const std::vector<Row>& rows, const Row& row) {
  int rank = 1;
  for (const Row& r : rows)
    if (r.m.mjae_deg < row.m.mjae_deg) ++rank;
  return rank;
}

std::string ordinal(int n) {
  const char* suffix = n % 10 == 1 && n % 100 != 11 ? "st" : n % 10 == 2 && n % 100 != 12 ? "nd" : n % 10 == 3 && n % 100 != 13 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

// "a (x°), b (y°), ..." sorted by joint angle error.
std::string ranking(const std::vector<Row>& rows) {
  std::vector<const Row*> sorted;
  for (const Row& r : rows) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Row* a, const Row* b) { return a->m.mjae_deg < b->m.mjae_deg; });
  std::string s;
  for (const Row* r : sorted) s += (s.empty() ? "" : ", ") + r->label + " " + deg(r->m.mjae_deg);
  return s;
}

// "a x cm, b y cm, ..." sorted by joint position error.
std::string position_ranking(const std::vector<Row>& rows) {
  std::vector<const Row*> sorted;
  for (const Row& r : rows) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Row* a, const Row* b) { return a->m.mpjpe_cm < b->m.mpjpe_cm; });
  std::string s;
  for (const Row* r : sorted) s += (s.empty() ? "" : ", ") + r->label + " " + cm(r->m.mpjpe_cm);
  return s;
}

// How the evaluation was done, for the findings.
std::string protocol(const perf::EvalResult& r, const ExperimentContext& ctx) {
  return fmt::format("{} held-out clips, {} test frames{}", r.clips.size(), r.test_frames,
                     ctx.max_frames > 0 ? fmt::format(" (at most {} per clip)", ctx.max_frames) : "");
}

std::string quick_note(const ExperimentContext& ctx) {
  return ctx.quick ? " (--quick: a small database, few clips and variants; not the experiment's result)" : "";
}

// ---------------------------------------------------------------------------
// features (fig. 3.7): the k-NN query metric's feature types.

struct FeatureCombo {
  std::string label;
  std::string weights;  // parse_feature_weights() text
};

}  // namespace

ExperimentResult run_features_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const ClipSet set = read_clips(database_clip_files(ctx), "features");
  std::vector<FeatureCombo> combos;
  if (ctx.quick)
    combos = {{"POS", "p=1"}, {"ANG", "q=1"}, {"POS+ANG", "p=1,q=1"}, {"POS+ANG+VEL", "p=0.6,q=0.2,v=0.2"}};
  else
    combos = {{"POS", "p=1"},         {"ANG", "q=1"},
              {"VEL", "v=1"},         {"ANGVEL", "w=1"},
              {"ACC", "a=1"},         {"ANGACC", "e=1"},
              {"POS+ANG", "p=1,q=1"}, {"POS+ANG+VEL", "p=0.6,q=0.2,v=0.2"},
              {"ALL", "p=1,q=1,v=1,w=1,a=1,e=1"}};
  Table t;
  t.extra_columns = {"weights", "db_frames", "db_clips", "build_s"};
  long long test_frames = 0;
  std::size_t test_clips = 0;
  auto run_combo = [&](const std::string& label, const perf::FeatureWeights& w) {
    const std::string what = fmt::format("features {}/{} ({})", t.rows.size() + 1, combos.size() + (ctx.quick ? 0 : 1), label);
    const auto t0 = Clock::now();
    const perf::MotionDatabase db = build_db(set, w, what);
    const double build_s = base::seconds_since(t0);
    const perf::EvalResult r = evaluate(ctx, db, clips, {{label, ctx.pipeline}}, what);
    test_frames = r.test_frames;
    test_clips = r.clips.size();
    t.rows.push_back({label, r.overall[0],
                      {perf::feature_weights_text(w), std::to_string(db.frames), std::to_string(db.clips.size()),
                       fmt::format("{:.2f}", build_s)}});
  };
  for (const auto& c : combos) run_combo(c.label, perf::parse_feature_weights(c.weights));
  // The thesis's final choice: each weight ∝ 1 / the error of that feature alone.
  if (!ctx.quick) {
    perf::FeatureWeights w;
    double sum = 0;
    for (int f = 0; f < perf::kFeatureTypes; ++f) sum += 1.0 / t.rows[static_cast<std::size_t>(f)].m.mjae_deg;
    for (int f = 0; f < perf::kFeatureTypes; ++f)
      w.c[static_cast<std::size_t>(f)] = std::round(1000.0 / t.rows[static_cast<std::size_t>(f)].m.mjae_deg / sum) / 1000.0;
    run_combo("ALL ∝ 1/error", w);
  }
  write_table(ctx, "features.csv", t, res);
  angle_bar_chart(ctx, "features.png",
                  fmt::format("Query-metric features: joint angle error ({}, {} test frames)", ctx.pipeline.method, test_frames),
                  t.rows, res);

  const auto& rows = t.rows;
  const Row& best = rows[best_row(rows)];
  const Row& worst = rows[worst_row(rows)];
  std::string f = fmt::format(
      "Query-metric feature combinations{} ({}, a database of {} frames from {} clips built per combination, evaluated on "
      "{} held-out clips, {} test frames): the best is {} at {} mean joint angle error ({}), the worst {} at {}; "
      "ranking: {}.",
      quick_note(ctx), ctx.pipeline.method, rows[0].extra[1], rows[0].extra[2], test_clips, test_frames, best.label,
      deg(best.m.mjae_deg), cm(best.m.mpjpe_cm), worst.label, deg(worst.m.mjae_deg), ranking(rows));
  const Row* pos = find_row(rows, "POS");
  const Row* ang = find_row(rows, "ANG");
  const Row* pa = find_row(rows, "POS+ANG");
  if (pos && ang && pa) {
    const bool better = pa->m.mjae_deg < std::min(pos->m.mjae_deg, ang->m.mjae_deg);
    f += fmt::format(
        " Position and orientation together ({}) are {} than position alone ({}) or orientation alone ({}): {} the "
        "thesis, which found the pair more accurate than either.",
        deg(pa->m.mjae_deg), better ? "better" : "not better", deg(pos->m.mjae_deg), deg(ang->m.mjae_deg),
        better ? "this agrees with" : "this differs from");
  }
  const Row* all = find_row(rows, "ALL");
  const Row* inv = find_row(rows, "ALL ∝ 1/error");
  const Row* def = find_row(rows, "POS+ANG+VEL");
  if (all && pa)
    f += fmt::format(" All six signals with equal weights give {} ({:+.2f}° against POS+ANG): {}.", deg(all->m.mjae_deg),
                     all->m.mjae_deg - pa->m.mjae_deg,
                     all->m.mjae_deg < pa->m.mjae_deg
                         ? "the derivatives help, as the thesis concluded when it chose to use all six signals"
                         : "the derivatives do not help here, although the thesis chose to use all six signals");
  if (inv && def)
    f += fmt::format(
        " The thesis's final weights, each ∝ 1/error of that feature alone ({}), give {}, against {} for its first "
        "setting p=0.6,q=0.2,v=0.2{}. The project's default is POS+ANG (p=1,q=1), chosen by this experiment.",
        inv->extra[0], deg(inv->m.mjae_deg), deg(def->m.mjae_deg),
        inv->m.mjae_deg < def->m.mjae_deg ? ": the thesis's choice helps here" : ": the thesis's choice does not help here");
  f += fmt::format(" The combinations span {:.2f}° from best to worst.", worst.m.mjae_deg - best.m.mjae_deg);
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// baselines (fig. 3.8): every method, and the per-frame error of one clip.

ExperimentResult run_baselines_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const ClipSet set = read_clips(database_clip_files(ctx), "baselines");
  const perf::MotionDatabase db = build_db(set, perf::FeatureWeights{}, "baselines");
  const auto variants = perf::method_variants(perf::method_names(), ctx.pipeline);
  const perf::EvalResult r = evaluate(ctx, db, clips, variants, "baselines");
  Table t;
  t.extra_columns = {"db_frames"};
  t.rows = rows_of(variants, r);
  for (Row& row : t.rows) row.extra = {std::to_string(db.frames)};
  write_table(ctx, "baselines.csv", t, res);
  angle_bar_chart(ctx, "baselines.png", fmt::format("Methods: joint angle error ({} test frames)", r.test_frames), t.rows, res);

  // Per-frame error of one clip: a boxing-like one (punch) as in the thesis, else the first.
  std::size_t pick = 0;
  for (std::size_t c = 0; c < r.clips.size(); ++c)
    if (content_type(r.clips[c].name) == "punch") {
      pick = c;
      break;
    }
  const perf::ClipEvaluation& ce = r.clips[pick];
  plot::LineChart lc;
  lc.title = "Per-frame joint angle error: " + ce.name;
  lc.x_label = "frame (after the calibration hold)";
  lc.y_label = "mean joint angle error (°)";
  std::string frames_csv = "frame";
  for (const auto& v : variants) frames_csv += "," + csv_field(v.label);
  frames_csv += "\n";
  for (std::size_t v = 0; v < variants.size(); ++v) {
    plot::Series s;
    s.name = variants[v].label;
    for (std::size_t f = 0; f < ce.frame_error[v].size(); ++f) {
      s.x.push_back(static_cast<double>(f));
      s.y.push_back(ce.frame_error[v][f]);
    }
    lc.series.push_back(std::move(s));
  }
  std::size_t kcca = variants.size();
  for (std::size_t v = 0; v < variants.size(); ++v)
    if (variants[v].label == "kcca") kcca = v;
  int kcca_lowest = 0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(ce.frames); ++f) {
    frames_csv += std::to_string(f);
    std::size_t lowest = 0;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      frames_csv += "," + number(ce.frame_error[v][f], 4, "baselines_frames.csv, frame " + std::to_string(f));
      if (ce.frame_error[v][f] < ce.frame_error[lowest][f]) lowest = v;
    }
    if (lowest == kcca) ++kcca_lowest;
    frames_csv += "\n";
  }
  write_text(ctx, "baselines_frames.csv", frames_csv, res);
  plot::write_line_chart_png(lc, out_path(ctx, "baselines_frames.png"));
  res.files.push_back("baselines_frames.png");

  const auto& rows = t.rows;
  std::string f = fmt::format("Every method{} on {} (database of {} frames from {} clips, query weights {}): by mean joint angle error {}.",
                              quick_note(ctx), protocol(r, ctx), db.frames, db.clips.size(),
                              perf::feature_weights_text(db.space.weights), ranking(rows));
  const Row* k = find_row(rows, "kcca");
  if (k) {
    const Row* best_other = nullptr;
    for (const Row& row : rows)
      if (&row != k && (!best_other || row.m.mjae_deg < best_other->m.mjae_deg)) best_other = &row;
    const int rank = rank_of(rows, *k);
    f += fmt::format(" kcca is {} ({} against {} for {}, {:+.2f}° or {:+.1f}%)", ordinal(rank), deg(k->m.mjae_deg),
                     deg(best_other->m.mjae_deg), best_other->label, k->m.mjae_deg - best_other->m.mjae_deg,
                     100.0 * (k->m.mjae_deg - best_other->m.mjae_deg) / best_other->m.mjae_deg);
    f += rank == 1 ? ", as the thesis found (the smallest error of all methods)"
                   : ", unlike the thesis, where it had the smallest error of all methods";
    f += fmt::format("; by joint position error: {}. kcca's jitter is {:.0f} cm/s³, {:.1f}× the ground truth's. On {} (the "
                     "per-frame chart) kcca has the lowest error of all methods on {:.0f}% of the {} frames.",
                     position_ranking(rows), k->m.jitter, k->m.jitter_truth > 0 ? k->m.jitter / k->m.jitter_truth : 0.0,
                     ce.name, ce.frames > 0 ? 100.0 * kcca_lowest / ce.frames : 0.0, ce.frames);
  }
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// sparse-db (fig. 3.9/3.10): extrapolation from an 85-frame database.

ExperimentResult run_sparse_db_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  // The thesis: 45 table-tennis + 40 boxing frames. Here the nearest content
  // types of the data: sword slashes (a swing) and punches (boxing).
  const std::array<std::pair<std::string, int>, 2> parts = {{{"slash", 45}, {"punch", 40}}};
  ClipSet set;
  std::vector<std::string> tests, sources;
  std::vector<int> strides;
  for (const auto& [type, count] : parts) {
    const auto src = std::find_if(ctx.db_files.begin(), ctx.db_files.end(), [&](const std::string& p) { return content_type(p) == type; });
    if (src == ctx.db_files.end())
      throw base::Error("sparse-db: no database clip of content type '" + type +
                          "' (a file named *_" + type + "_*.bvh outside the split) in " + ctx.data + "/mocap");
    int stride = 1;
    set.clips.push_back(perf::subsample_clip(motion::read_bvh_file(*src), count, stride));
    set.names.push_back(file_name(*src));
    set.frames += set.clips.back().frame_count();
    sources.push_back(file_name(*src));
    strides.push_back(stride);
    bool any = false;
    for (const auto& t : ctx.test_clips)
      if (content_type(t) == type) {
        tests.push_back(t);
        any = true;
      }
    if (!any) throw base::Error("sparse-db: the split has no held-out clip of content type '" + type + "' to test on");
  }
  const perf::MotionDatabase db = build_db(set, perf::FeatureWeights{}, "sparse-db", "scan");
  perf::PipelineOptions base = ctx.pipeline;
  base.ik = false;  // thesis: "reconstructed without application of the inverse kinematics method"
  const auto variants = perf::method_variants(perf::method_names(), base);
  const perf::EvalResult r = evaluate(ctx, db, tests, variants, "sparse-db", true);

  // The joints below the pelvis: each method's error there, and that of the
  // nearest database pose per frame (an oracle that knows the truth: the
  // best any method choosing a stored pose could do).
  const std::vector<int> below = perf::joints_below(db.skeleton, db.site_joints[0]);
  double oracle = 0;
  long long oracle_frames = 0;
  for (const auto& ce : r.clips)
    for (int f = 0; f < ce.truth.frame_count(); ++f) {
      double best = 1e300;
      for (const auto& c : set.clips)
        for (int g = 0; g < c.frame_count(); ++g)
          best = std::min(best, perf::mean_angle_deg(ce.truth.pose(f).rotations, c.pose(g).rotations, below));
      oracle += best;
      ++oracle_frames;
    }
  oracle = oracle_frames ? oracle / static_cast<double>(oracle_frames) : 0;
  Table t;
  t.extra_columns = {"angle_below_pelvis_deg", "db_frames", "ik_applied"};
  t.rows = rows_of(variants, r);
  for (Row& row : t.rows) {
    double a = 0;
    for (int j : below) a += row.m.joint_angle_deg[static_cast<std::size_t>(j)];
    a = below.empty() ? 0 : a / static_cast<double>(below.size());
    row.extra = {number(a, 4, "sparse-db " + row.label + " angle below the pelvis"), std::to_string(db.frames),
                 row.label == "ik" ? "1" : "0"};
  }
  write_table(ctx, "sparse-db.csv", t, res);
  angle_bar_chart(ctx, "sparse-db.png",
                  fmt::format("85-frame database, no IK: joint angle error ({} test frames)", r.test_frames), t.rows, res);

  // Poses (fig. 3.9): the truth overlaid with kcca, knn_blend and local_pca
  // at frames spread over the first test clip.
  {
    const perf::ClipEvaluation& ce = r.clips.front();
    const std::vector<std::string> shown = {"kcca", "knn_blend", "local_pca"};
    plot::FigureStrip strip;
    strip.title = "85-frame database, no IK: " + ce.name;
    strip.legend = {"ground truth"};
    std::vector<std::vector<motion::Vec3>> positions = {motion::joint_positions(ce.truth)};
    for (const auto& name : shown)
      for (std::size_t v = 0; v < variants.size(); ++v)
        if (variants[v].label == name) {
          strip.legend.push_back(name);
          positions.push_back(motion::joint_positions(ce.results[v]));
        }
    std::vector<int> parents;
    for (int j = 0; j < db.skeleton.joint_count(); ++j) parents.push_back(db.skeleton.joint(j).parent);
    const auto J = static_cast<std::size_t>(db.skeleton.joint_count());
    const int panels = 5;
    for (int p = 0; p < panels && ce.frames > 0; ++p) {
      const int f = ce.frames == 1 ? 0 : static_cast<int>(static_cast<long long>(p) * (ce.frames - 1) / (panels - 1));
      plot::FigurePanel panel;
      panel.label = fmt::format("frame {}", f);
      for (const auto& pos : positions) {
        plot::StickFigure fig;
        fig.parents = parents;
        fig.joints.assign(pos.begin() + static_cast<long>(static_cast<std::size_t>(f) * J),
                          pos.begin() + static_cast<long>(static_cast<std::size_t>(f + 1) * J));
        panel.figures.push_back(std::move(fig));
      }
      strip.panels.push_back(std::move(panel));
    }
    plot::write_figure_strip_png(strip, out_path(ctx, "sparse-db_poses.png"));
    res.files.push_back("sparse-db_poses.png");
  }

  const auto& rows = t.rows;
  std::string tests_text;
  for (const auto& c : r.clips) tests_text += (tests_text.empty() ? "" : " and ") + c.name;
  std::string f = fmt::format(
      "Extrapolation from an 85-frame database{} ({} frames of {}, every {} frame, and {} of {}, every {}), tested "
      "on the held-out {} ({} frames), every method without IK (the ik baseline is IK alone): by mean joint angle error "
      "{}.",
      quick_note(ctx), set.clips[0].frame_count(), sources[0], ordinal(strides[0]), set.clips[1].frame_count(), sources[1],
      ordinal(strides[1]), tests_text, r.test_frames, ranking(rows));
  const Row* k = find_row(rows, "kcca");
  if (k) {
    const int rank = rank_of(rows, *k);
    const Row* best_other = nullptr;
    for (const Row& row : rows)
      if (&row != k && (!best_other || row.m.mjae_deg < best_other->m.mjae_deg)) best_other = &row;
    f += fmt::format(" kcca is {} ({:+.2f}° against {}){}.", ordinal(rank), k->m.mjae_deg - best_other->m.mjae_deg,
                     best_other->label,
                     rank == 1 ? ", as in the thesis, where kernel CCA extrapolated best from the sparse database"
                               : ", unlike the thesis, where kernel CCA extrapolated best from the sparse database");
    const double k_below = std::stod(k->extra[0]);
    f += fmt::format(
        " On the joints below the pelvis kcca's error is {}; the nearest stored pose of each frame (an oracle that knows "
        "the truth) would have {}: kcca {} the best any choice among the 85 stored poses could do.",
        deg(k_below), deg(oracle), k_below < oracle ? "beats, i.e. extrapolates beyond," : "does not reach");
    f += " By joint position error (where only the ik baseline pins the limbs): " + position_ranking(rows) + ".";
  }
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// kernels (fig. 3.11): Gaussian widths vs polynomial degrees.

ExperimentResult run_kernels_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const ClipSet set = read_clips(database_clip_files(ctx), "kernels");
  const perf::MotionDatabase db = build_db(set, perf::FeatureWeights{}, "kernels");
  perf::PipelineOptions base = ctx.pipeline;
  base.method = "kcca";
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
  const ClipSet set = read_clips(database_clip_files(ctx), "bases");
  const perf::MotionDatabase db = build_db(set, perf::FeatureWeights{}, "bases");
  perf::PipelineOptions base = ctx.pipeline;
  base.method = "kcca";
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
  plot::LineChart lc;
  lc.title = fmt::format("kcca bases: joint angle error ({} test frames)", r.test_frames);
  lc.x_label = "canonical bases l";
  lc.y_label = "mean joint angle error (°)";
  lc.points = true;
  plot::Series s;
  for (std::size_t v = 0; v < ls.size(); ++v) {
    s.x.push_back(ls[v]);
    s.y.push_back(t.rows[v].m.mjae_deg);
  }
  lc.series = {s};
  plot::write_line_chart_png(lc, out_path(ctx, "bases.png"));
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
    perf::QueryTiming k8, k16, scan;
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

    if (kin.empty()) kin = perf::clip_kinematics(test, db.site_joints);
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

    const perf::EvalResult r = evaluate(ctx, db, clips, {{fmt::format("{} frames", db.frames), ctx.pipeline}}, what);
    test_frames = r.test_frames;
    const double db_seconds = static_cast<double>(db.frames) * db.frame_time;
    Row row{fmt::format("{} frames ({:.0f} s)", db.frames, db_seconds), r.overall[0], {}};
    const std::string w = "db-size " + row.label + ": ";
    row.extra = {std::to_string(db.frames),          number(db_seconds, 1, w + "seconds"),
                 std::to_string(db.clips.size()),    number(build_s, 2, w + "build_s"),
                 db.knn_backend,                     std::to_string(Q),
                 number(k8.median, 5, w + "k8"),     number(k8.mean, 5, w + "k8 mean"),
                 number(k16.median, 5, w + "k16"),   number(k16.mean, 5, w + "k16 mean"),
                 number(sc.median, 5, w + "scan"),   number(sc.mean, 5, w + "scan mean"),
                 number(recall, 4, w + "recall")};
    t.rows.push_back(std::move(row));
    measured.push_back({db.frames, k8, k16, sc, r.overall[0].ms_median});
  }
  write_table(ctx, "db-size.csv", t, res);

  plot::LineChart lc;
  lc.title = "Database length vs query time (median of " + t.rows.back().extra[5] + " queries)";
  lc.x_label = "database frames";
  lc.y_label = "ms";
  lc.log_x = true;
  lc.log_y = true;
  lc.points = true;
  plot::Series s8{"k-NN, k = 8", {}, {}}, s16{"k-NN, k = 16", {}, {}}, ss{"exact scan, k = 8", {}, {}},
      sf{"whole pipeline per frame (" + ctx.pipeline.method + ")", {}, {}};
  for (const auto& m : measured) {
    for (auto* sr : {&s8, &s16, &ss, &sf}) sr->x.push_back(static_cast<double>(m.frames));
    s8.y.push_back(m.k8.median);
    s16.y.push_back(m.k16.median);
    ss.y.push_back(m.scan.median);
    sf.y.push_back(m.ms_frame);
  }
  lc.series = {s8, s16, ss, sf};
  plot::write_line_chart_png(lc, out_path(ctx, "db-size.png"));
  res.files.push_back("db-size.png");
  plot::LineChart acc;
  acc.title = fmt::format("Database length vs accuracy ({}, {} test frames)", ctx.pipeline.method, test_frames);
  acc.x_label = "database frames";
  acc.y_label = "mean joint angle error (°)";
  acc.log_x = true;
  acc.points = true;
  plot::Series sa;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    sa.x.push_back(static_cast<double>(measured[i].frames));
    sa.y.push_back(t.rows[i].m.mjae_deg);
  }
  acc.series = {sa};
  plot::write_line_chart_png(acc, out_path(ctx, "db-size_accuracy.png"));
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
      ctx.pipeline.method, hi.ms_frame, hi.ms_frame > 0 ? 1000.0 / hi.ms_frame : 0.0, deg(t.rows.front().m.mjae_deg),
      lo.frames, deg(t.rows.back().m.mjae_deg), hi.frames,
      t.rows.back().m.mjae_deg < t.rows.front().m.mjae_deg ? "the larger database is more accurate"
                                                           : "the larger database is not more accurate");
  res.finding = f;
  return res;
}

}  // namespace troupe::app

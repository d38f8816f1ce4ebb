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

namespace troupe::app::experiment {

namespace fs = std::filesystem;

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
  return ctx.quick ? spread(ctx.test_clips, kQuickTestClips) : ctx.test_clips;
}

// The clips databases are built from: every non-test clip, or 16 spread over them with --quick.
std::vector<std::string> database_clip_files(const ExperimentContext& ctx) {
  return ctx.quick ? spread(ctx.db_files, kQuickDbClips) : ctx.db_files;
}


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
                              std::optional<perf::KnnBackend> knn) {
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

perf::MotionDatabase default_database(const ExperimentContext& ctx, const std::string& what) {
  return build_db(read_clips(database_clip_files(ctx), what), perf::FeatureWeights{}, what);
}

perf::PipelineOptions kcca_pipeline(const ExperimentContext& ctx) {
  perf::PipelineOptions o = ctx.pipeline;
  o.method = perf::Method::kcca;
  return o;
}

perf::EvalResult evaluate(const ExperimentContext& ctx, const perf::MotionDatabase& db, const std::vector<std::string>& clips,
                          const std::vector<perf::EvalVariant>& variants, const std::string& what, bool keep_clips) {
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
  viz::BarChart c;
  c.title = title;
  c.y_label = "mean joint angle error (°)";
  c.value_labels = true;
  viz::BarSeries s;
  for (const Row& r : rows) {
    c.categories.push_back(r.label);
    s.values.push_back(r.m.mjae_deg);
  }
  c.series = {s};
  viz::write_bar_chart_png(c, out_path(ctx, file));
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

}  // namespace troupe::app::experiment

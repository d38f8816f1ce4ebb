#include "perf/experiments/driver.h"

#include "perf/database_build.h"

#include <fmt/core.h>

#include <filesystem>
#include <system_error>

#include "base/clock.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/spread.h"
#include "motion/bvh.h"
#include "perf/sensor_layout.h"

namespace troupe::perf::experiments {

namespace fs = std::filesystem;

void report(const Context& ctx, const std::string& message, bool done) {
  if (ctx.progress) ctx.progress(message, done);
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

std::string content_type(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  const auto a = stem.find('_');
  if (a == std::string::npos) return stem;
  const auto b = stem.find('_', a + 1);
  return stem.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
}

std::vector<std::string> eval_clips(const Context& ctx) {
  return ctx.quick ? base::spread(ctx.test_clips, kQuickTestClips) : ctx.test_clips;
}

std::vector<std::string> database_clip_files(const Context& ctx) {
  return ctx.quick ? base::spread(ctx.db_files, kQuickDbClips) : ctx.db_files;
}

std::shared_ptr<const ClipSet> read_clips(const Context& ctx, const std::vector<std::string>& files,
                                          const std::string& what) {
  if (files.empty()) throw base::Error(what + ": no database clips to read");
  auto s = std::make_shared<ClipSet>();
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i % 25 == 0) report(ctx, fmt::format("{}: reading clip {}/{}", what, i + 1, files.size()));
    s->clips.push_back(motion::read_bvh_file(files[i]));
    s->names.push_back(file_name(files[i]));
    s->frames += s->clips.back().frame_count();
  }
  report(ctx, "", true);
  return s;
}

Trial one_database_trial(const Context& ctx, const std::string& what) {
  Trial t;
  t.what = what;
  t.clips = read_clips(ctx, database_clip_files(ctx), what);
  t.tests = eval_clips(ctx);
  return t;
}

perf::MotionDatabase build_trial_database(const Context& ctx, const Trial& trial) {
  if (!trial.clips) throw base::Error(trial.what + ": no database clips");
  perf::DatabaseBuildOptions bo;
  bo.weights = trial.weights;
  bo.knn_backend = trial.knn;
  bo.progress = [&](int done, int total) {
    if (done % 50 == 0 || done == total)
      report(ctx, fmt::format("{}: building the database, clip {}/{}", trial.what, done, total));
  };
  const perf::SensorLayout full = perf::default_layout();
  perf::MotionDatabase db = perf::build_database(trial.clips->clips, trial.clips->names,
                                                 trial.sensors.empty() ? full : full.subset(trial.sensors), bo);
  report(ctx, "", true);
  return db;
}

void add_table(Outcome& o, Table t) {
  o.files.push_back(t.file);
  o.tables.push_back(std::move(t));
}

void add_chart(Outcome& o, Chart c) {
  o.files.push_back(c.file);
  o.charts.push_back(std::move(c));
}

namespace {

perf::EvalResult evaluate(const Context& ctx, const perf::MotionDatabase& db, const Trial& trial) {
  perf::EvalSetup setup;
  setup.test_clips = trial.tests;
  setup.variants = trial.variants;
  setup.performer = ctx.performer;
  setup.max_frames = frames_per_clip(ctx);
  setup.keep_clips = trial.keep_clips;
  setup.progress = [&](int c, int n, const std::string& clip, const std::string& label) {
    report(ctx, fmt::format("{}: evaluating clip {}/{} ({}), {}", trial.what, c + 1, n, clip, label));
  };
  perf::EvalResult r = perf::evaluate_variants(db, setup);
  report(ctx, "", true);
  return r;
}

void run_trials(const Spec& spec, const Context& ctx, const std::vector<Trial>& trials, Outcome& o) {
  for (const Trial& trial : trials) {
    const auto t0 = base::Clock::now();
    const perf::MotionDatabase db = build_trial_database(ctx, trial);
    const double build_s = base::seconds_since(t0);
    const perf::EvalResult eval = evaluate(ctx, db, trial);
    const TrialRun run{trial, o.tables[0].rows.size(), db, eval, build_s};
    for (std::size_t v = 0; v < trial.variants.size(); ++v) {
      Row row{trial.variants[v].label, spec.metrics ? metric_cells(eval.overall[v]) : std::vector<Cell>{}};
      if (spec.row) spec.row(ctx, run, v, row);
      o.tables[0].add(std::move(row));
    }
    o.test_clips = eval.clips.size();
    o.test_frames = eval.test_frames;
    o.db_frames = db.frames;
    o.db_clips = db.clips.size();
    o.db_weights = perf::feature_weights_text(db.space.weights);
    if (spec.after_trial) spec.after_trial(ctx, run, o);
  }
}

}  // namespace

Outcome run_experiment(const Spec& spec, const Context& ctx) {
  if (ctx.test_clips.empty()) throw base::Error(spec.name + ": no held-out test clips");
  if (ctx.db_files.empty()) throw base::Error(spec.name + ": no database clips");
  if (ctx.out_dir.empty()) throw base::Error(spec.name + ": no output folder");
  Outcome o;
  Table t;
  t.file = spec.name + ".csv";
  t.label_column = spec.label_column;
  if (spec.metrics) t.columns = metric_columns();
  t.columns.insert(t.columns.end(), spec.columns.begin(), spec.columns.end());
  add_table(o, std::move(t));

  const std::vector<Trial> trials = spec.trials(ctx);
  run_trials(spec, ctx, trials, o);
  if (spec.more_trials) run_trials(spec, ctx, spec.more_trials(ctx, trials, o.tables[0]), o);
  if (spec.charts) spec.charts(ctx, o);
  o.finding = spec.finding(ctx, o);
  if (o.finding.empty()) throw base::Error("experiment " + spec.name + " produced no finding");
  o.files.push_back("finding.md");
  return o;
}

void write_tables_and_finding(const Outcome& o, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw base::Error("cannot create the output folder " + dir + (ec ? ": " + ec.message() : ""));
  for (const Table& t : o.tables) base::write_file_atomic((fs::path(dir) / t.file).string(), to_csv(t));
  base::write_file_atomic((fs::path(dir) / "finding.md").string(), o.finding + "\n");
}

std::vector<Column> metric_columns() {
  return {{"mjae_deg", "°", Format::fixed, 4, true},   {"mpjpe_cm", "cm", Format::fixed, 4, true},
          {"mpjve_cm_s", "cm/s", Format::fixed, 3},    {"jitter", "cm/s³", Format::fixed, 1, true},
          {"jitter_truth", "cm/s³", Format::fixed, 1}, {"jitter_ratio", "", Format::fixed, 3},
          {"ee_cm", "cm", Format::fixed, 4, true},     {"ms_median", "ms", Format::fixed, 4, true},
          {"ms_p99", "ms", Format::fixed, 4},          {"held_frames", "frames", Format::integer},
          {"frames", "frames", Format::integer}};
}

std::vector<Cell> metric_cells(const perf::Metrics& m) {
  return {m.mjae_deg,
          m.mpjpe_cm,
          m.mpjve_cm_s,
          m.jitter,
          m.jitter_truth,
          m.jitter_truth > 0 ? m.jitter / m.jitter_truth : 0.0,
          m.ee_cm,
          m.ms_median,
          m.ms_p99,
          static_cast<long long>(m.held_frames),
          static_cast<long long>(m.frames)};
}

}  // namespace troupe::perf::experiments

// troupe perf bench [--json]: the speed table of the performance pipeline
// on a database of all the shared motion capture.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "base/clock.h"
#include "base/stats.h"
#include "app/commands.h"
#include "app/perf_cli.h"
#include "motion/bvh.h"
#include "motion/data_folder.h"
#include "base/error.h"
#include "perf/evaluation.h"
#include "perf/motion_database.h"
#include "perf/synthesis.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

using base::Clock;

using base::ms_since;

using base::percentile;

struct BenchOptions {
  std::string data, knn, db_out;
  int queries = 2000;
  int clips = 12;
  bool held_out = false;
  std::string split;
  bool json = false;
};

void run_bench(const BenchOptions& o) {
  // One core, as the target says: pin this thread to the first allowed CPU.
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) {
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(c, &one);
        sched_setaffinity(0, sizeof one, &one);
        break;
      }
  }
  const std::string data = motion::locate_data_folder(o.data).path;
  // The database: every clip; with --held-out every clip but the split's,
  // whose clips are then the performances timed (queries off the database).
  const std::vector<std::string> test = o.held_out ? held_out_clips(o.split, data) : std::vector<std::string>{};
  const auto files = perf::database_files(data, test);
  const auto& performed = o.held_out ? test : files;

  perf::DatabaseBuildOptions bo;
  bo.knn_backend = o.knn;
  bo.progress = [](int done, int total) { progress_line(fmt::format("building database: clip {}/{}", done, total), done == total); };
  auto t0 = Clock::now();
  perf::MotionDatabase built = perf::build_database(files, perf::default_layout(), bo);
  const double build_ms = ms_since(t0);
  const std::string path = o.db_out.empty() ? (fs::temp_directory_path() / "troupe-bench.db").string() : o.db_out;
  perf::save_database(built, path);
  const auto bytes = fs::file_size(path);
  built = {};
  t0 = Clock::now();
  const perf::MotionDatabase db = perf::load_database(path);
  const double load_ms = ms_since(t0);
  if (o.db_out.empty()) fs::remove(path);

  // k-NN: database rows with a little noise (live queries are never exactly
  // a database frame), the index against an exact scan over the same points.
  progress_line("timing k-NN queries");
  const int D = db.space.query_dim();
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int64_t> row(0, db.frames - 1);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  std::vector<float> queries(static_cast<std::size_t>(o.queries) * static_cast<std::size_t>(D));
  for (int q = 0; q < o.queries; ++q) {
    const float* r = db.query(row(rng));
    for (int d = 0; d < D; ++d) queries[static_cast<std::size_t>(q * D + d)] = r[d] + noise(rng);
  }
  auto scan = perf::make_knn_index("scan");
  scan->build(db.queries.data(), db.frames, D, {});
  // Each back-end in its own loop, so neither runs with the other's data
  // evicted from the caches; then recall@8 from the stored answers.
  const auto Q = static_cast<std::size_t>(o.queries);
  std::vector<perf::Neighbor> a(8 * Q), b(8 * Q);
  std::vector<double> index_ms, scan_ms;
  const auto time_queries = [&](const perf::KnnIndex& index, std::vector<perf::Neighbor>& out, std::vector<double>& ms) {
    for (std::size_t q = 0; q < Q; ++q) {
      const auto t = Clock::now();
      index.query(queries.data() + q * static_cast<std::size_t>(D), 8, out.data() + 8 * q);
      ms.push_back(ms_since(t));
    }
  };
  time_queries(*db.index, a, index_ms);
  time_queries(*scan, b, scan_ms);
  double hits = 0;
  for (std::size_t q = 0; q < Q; ++q)
    for (std::size_t i = 0; i < 8; ++i)
      for (std::size_t k = 0; k < 8; ++k) hits += a[8 * q + i].index == b[8 * q + k].index ? 1 : 0;
  const double index_mean = std::accumulate(index_ms.begin(), index_ms.end(), 0.0) / o.queries;
  const double scan_mean = std::accumulate(scan_ms.begin(), scan_ms.end(), 0.0) / o.queries;
  const double recall = hits / (8.0 * o.queries);

  // Model fit + predict and the whole pipeline, on synthesised performances
  // of a spread of clips.
  std::vector<double> frame_ms;
  std::vector<float> live_queries;          // #L by D: the pipeline's own queries
  std::vector<perf::Neighbor> live_answers;  // #L by 8: what its index answered (with hints)
  double fit_ms_total = 0;
  int fit_count = 0;
  const perf::PerformerOptions po = default_performer();
  for (int c = 0; c < o.clips; ++c) {
    progress_line(fmt::format("timing the pipeline: clip {}/{}", c + 1, o.clips));
    const std::size_t pick = static_cast<std::size_t>(c) * performed.size() / static_cast<std::size_t>(o.clips);
    const motion::Clip clip = motion::read_bvh_file(performed[pick]);
    const auto synth = perf::synthesize_performance(clip, db.layout, db.calibration_pose, po);
    // The pipeline frame by frame (as perf::reconstruct), keeping each
    // frame's k-NN query and answer for the live recall below.
    const perf::Calibration cal = perf::calibrate_stream(db, synth.stream, po.calibration_frames);
    perf::PerformancePipeline pipeline(db, cal, perf::PipelineOptions{});
    for (int f = po.calibration_frames; f < synth.stream.frame_count(); ++f) {
      const double dt = synth.stream.times[static_cast<std::size_t>(f)] - synth.stream.times[static_cast<std::size_t>(f - 1)];
      const auto t = Clock::now();
      pipeline.run(synth.stream.frame(f), dt);
      frame_ms.push_back(ms_since(t));
      if (pipeline.neighbor_count() == 8) {
        live_queries.insert(live_queries.end(), pipeline.query().begin(), pipeline.query().end());
        live_answers.insert(live_answers.end(), pipeline.neighbors(), pipeline.neighbors() + 8);
      }
    }
    // The local model alone on this clip's first frames' neighbourhoods.
    auto model = perf::make_local_model("kcca");
    std::vector<double> tx(16 * 35), ty(16 * 88), y(88), x(35);
    for (int f = 0; f < 50 && f < static_cast<int>(db.frames) - 16; ++f) {
      const std::int64_t base = row(rng);
      for (int i = 0; i < 16; ++i) {
        const std::int64_t rr = std::min<std::int64_t>(base + i, db.frames - 1);
        for (int d = 0; d < 35; ++d) tx[static_cast<std::size_t>(i * 35 + d)] = db.input(rr)[d];
        for (int d = 0; d < 88; ++d) ty[static_cast<std::size_t>(i * 88 + d)] = db.output(rr)[d];
      }
      for (int d = 0; d < 35; ++d) x[static_cast<std::size_t>(d)] = tx[static_cast<std::size_t>(d)];
      const auto t = Clock::now();
      model->fit({16, 35, 88, tx.data(), ty.data()});
      model->predict(x.data(), y.data());
      fit_ms_total += ms_since(t);
      ++fit_count;
    }
  }
  // Recall of the pipeline's k-NN on its own queries (sensor noise,
  // calibration and smoothing included: off the database's rows), against
  // the exact scan, on an even sample of at most --queries of them.
  progress_line("checking the live k-NN answers against the exact scan");
  const std::size_t L = live_answers.size() / 8, sample = std::min<std::size_t>(L, static_cast<std::size_t>(o.queries));
  double live_hits = 0;
  for (std::size_t s = 0; s < sample; ++s) {
    const std::size_t i = sample == 1 ? 0 : s * (L - 1) / (sample - 1);
    perf::Neighbor exact[8];
    scan->query(live_queries.data() + i * static_cast<std::size_t>(D), 8, exact);
    for (std::size_t a2 = 0; a2 < 8; ++a2)
      for (const auto& e : exact) live_hits += live_answers[8 * i + a2].index == e.index ? 1 : 0;
  }
  const double live_recall = sample ? live_hits / (8.0 * static_cast<double>(sample)) : 0;
  progress_line("", true);
  const double frame_mean = std::accumulate(frame_ms.begin(), frame_ms.end(), 0.0) / static_cast<double>(frame_ms.size());
  const double fps = 1000.0 / frame_mean;
  const double median = percentile(frame_ms, 0.5), p99 = percentile(frame_ms, 0.99);
  const double fit_ms = fit_ms_total / std::max(fit_count, 1);

  if (o.json) {
    nlohmann::json j{{"db_frames", db.frames},        {"db_clips", db.clips.size()},
                     {"db_bytes", bytes},             {"build_s", build_ms / 1000},
                     {"load_s", load_ms / 1000},      {"knn", db.knn_backend},
                     {"knn_ms", index_mean},          {"scan_ms", scan_mean},
                     {"knn_speedup", scan_mean / index_mean}, {"recall_at_8", recall},
                     {"live_recall_at_8", live_recall}, {"live_queries_checked", sample},
                     {"held_out", o.held_out},
                     {"model_fit_predict_ms", fit_ms}, {"frames_timed", frame_ms.size()},
                     {"ms_median", median},           {"ms_p99", p99},
                     {"fps", fps}};
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("troupe perf bench: one core, database of {}\n\n",
             o.held_out ? "all shared motion capture but the held-out split, performances of the split"
                        : "all shared motion capture");
  fmt::print("  database frames            {:>10}   ({} clips, {:.1f} MB)\n", db.frames, db.clips.size(),
             static_cast<double>(bytes) / 1e6);
  fmt::print("  build                      {:>10.2f} s\n", build_ms / 1000);
  fmt::print("  load                       {:>10.3f} s\n", load_ms / 1000);
  fmt::print("  k-NN query, k=8 ({})     {:>10.4f} ms   recall@8 {:.4f} on noisy database rows\n", db.knn_backend,
             index_mean, recall);
  fmt::print("  exact scan query           {:>10.4f} ms   ratio {:.1f}x\n", scan_mean, scan_mean / index_mean);
  fmt::print("  k-NN recall@8, live        {:>10.4f}      the pipeline's own queries ({} checked), previous neighbours as hints\n",
             live_recall, sample);
  fmt::print("  kcca fit + predict (m=16)  {:>10.4f} ms\n", fit_ms);
  fmt::print("  per frame, median          {:>10.4f} ms   ({} frames of {} clips)\n", median, frame_ms.size(), o.clips);
  fmt::print("  per frame, p99             {:>10.4f} ms\n", p99);
  fmt::print("  frames per second          {:>10.0f}\n", fps);
}

}  // namespace

void register_perf_bench(CLI::App& perf) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = perf.add_subcommand("bench", "Time the pipeline on one core with a database of all the shared mocap.");
  cmd->add_option("--data", o->data, "Data folder (default: $TROUPE_DATA, else ../shared/data)");
  cmd->add_option("--knn", o->knn, "k-NN back-end (default: the benchmark's choice)");
  cmd->add_option("--queries", o->queries, "k-NN queries to time")->capture_default_str();
  cmd->add_option("--clips", o->clips, "Clips whose synthesised performance is timed")->capture_default_str();
  cmd->add_option("--keep-db", o->db_out, "Keep the database built for the benchmark in this file");
  cmd->add_flag("--held-out", o->held_out,
                "Leave the split's clips out of the database and time performances of them (live queries off the database)");
  cmd->add_option("--split", o->split, "With --held-out: the split file (default: splits/perf-default.txt)");
  cmd->add_flag("--json", o->json, "Print one JSON object (db_frames, fps, ms_median, ms_p99, knn_speedup, ...)");
  cmd->footer("Example:\n  troupe perf bench");
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace troupe::app

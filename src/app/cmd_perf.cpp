// troupe perf build-db | reconstruct | eval
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/perf_cli.h"
#include "base/clock.h"
#include "base/error.h"
#include "motion/bvh.h"
#include "motion/data_folder.h"
#include "motion/units.h"
#include "perf/database_build.h"
#include "perf/evaluation.h"
#include "perf/motion_database.h"
#include "perf/sensor_layout.h"
#include "perf/sensor_stream.h"
#include "perf/synthesis.h"
#include "perf_viz/eval_report.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) { return base::seconds_since(t0); }

// ---------------------------------------------------------------------------
struct BuildDbOptions {
  std::string data, split, layout, weights = "p=1,q=1", out;
  std::optional<perf::KnnBackend> knn;
  std::vector<std::string> files;
  bool mirror = false;
  bool all = false;
  bool json = false;
  double units_per_metre = 0;  // 0: guessed from the skeleton's height
};

perf::MotionDatabase build_db(const BuildDbOptions& o, const std::vector<std::string>& files) {
  const perf::SensorLayout layout = o.layout.empty() ? perf::default_layout() : perf::read_layout_file(o.layout);
  perf::DatabaseBuildOptions bo;
  bo.weights = perf::parse_feature_weights(o.weights);
  bo.mirror = o.mirror;
  bo.knn_backend = o.knn;
  bo.units_per_metre = o.units_per_metre;
  bo.progress = [](int done, int total) {
    progress_line(fmt::format("building database: clip {}/{}", done, total), done == total);
  };
  return perf::build_database(files, layout, bo);
}

void run_build_db(const BuildDbOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> files = o.files;
  std::string data;
  if (files.empty()) {
    data = motion::locate_data_folder(o.data).path;
    files = perf::database_files(data, o.all ? std::vector<std::string>{} : held_out_clips(o.split, data));
  }
  const perf::MotionDatabase db = build_db(o, files);
  const double build_s = seconds_since(t0);
  perf::save_database(db, o.out);
  const auto size = fs::file_size(o.out);
  if (o.json) {
    nlohmann::json j{{"db", o.out},
                     {"clips", db.clips.size()},
                     {"db_frames", db.frames},
                     {"query_dim", db.space.query_dim()},
                     {"knn", std::string(perf::to_string(db.knn_backend))},
                     {"build_s", build_s},
                     {"bytes", size},
                     {"units_per_metre", db.units_per_metre()},
                     {"weights", perf::feature_weights_text(db.space.weights)}};
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else {
    fmt::print(
        "wrote {}: {} frames from {} clips{}, {} sensors, query dimension {}, k-NN index '{}', {:.1f} MB, built in "
        "{:.1f} s\n",
        o.out, db.frames, db.clips.size(), o.mirror ? " (with mirrored copies)" : "", db.layout.size(),
        db.space.query_dim(), perf::to_string(db.knn_backend), static_cast<double>(size) / 1e6, build_s);
    fmt::print("units: {:.4g} to a metre{}\n", db.units_per_metre(),
               o.units_per_metre > 0 ? "" : " (from the skeleton's standing height; --units-per-metre sets them)");
  }
}

// ---------------------------------------------------------------------------
struct ReconstructOptions {
  std::string db, sensors, from_bvh, out, sensors_out;
  double calibration_s = 1.0;
  double mounting_s = 0;
  bool json = false;
  perf::PerformerOptions performer = default_performer();
  perf::PipelineOptions pipeline;
};

void run_reconstruct(const ReconstructOptions& o) {
  if (o.sensors.empty() == o.from_bvh.empty())
    throw base::Error("give exactly one of --sensors FILE.csv or --from-bvh CLIP.bvh");
  const perf::MotionDatabase db = perf::load_database(o.db);
  perf::SensorStream stream;
  motion::Clip truth;
  int calibration_frames = 0, mounting_frames = 0;
  if (!o.from_bvh.empty()) {
    const motion::Clip clip = motion::read_bvh_file(o.from_bvh);
    auto synth = perf::synthesize_performance(clip, db.layout, db.calibration_pose, o.performer, db.units_per_metre());
    stream = std::move(synth.stream);
    calibration_frames = o.performer.calibration_frames;
    mounting_frames = o.performer.mounting_frames;
    truth = motion::slice(synth.truth, calibration_frames + mounting_frames, synth.truth.frame_count());
    const std::string sensors_out =
        o.sensors_out.empty() ? fs::path(o.out).replace_extension(".sensors.csv").string() : o.sensors_out;
    perf::write_sensor_csv(stream, sensors_out);
    if (!o.json)
      fmt::print("synthesised sensors: {} ({} frames, calibration hold {} frames{})\n", sensors_out,
                 stream.frame_count(), calibration_frames,
                 mounting_frames > 0 ? fmt::format(", then the mounting pose {} frames", mounting_frames) : "");
  } else {
    stream = perf::read_sensor_csv(o.sensors);
    const double dt =
        stream.frame_count() > 1 ? (stream.times.back() - stream.times.front()) / (stream.frame_count() - 1) : 1;
    calibration_frames = std::max(1, static_cast<int>(std::lround(o.calibration_s / dt)));
    mounting_frames = o.mounting_s > 0 ? std::max(1, static_cast<int>(std::lround(o.mounting_s / dt))) : 0;
  }
  const perf::Reconstruction r = perf::reconstruct(db, stream, calibration_frames, o.pipeline, mounting_frames);
  motion::write_bvh_file(r.clip, o.out);
  nlohmann::json j{{"out", o.out},
                   {"frames", r.clip.frame_count()},
                   {"method", std::string(perf::to_string(o.pipeline.method))},
                   {"held_frames", r.held_frames}};
  if (truth.frame_count() == r.clip.frame_count()) {
    const perf::Metrics m = perf::evaluate(truth, r.clip, db.site_joints, r.frame_ms, db.units_per_metre());
    j["metrics"] = {
        {"mjae_deg", m.mjae_deg},         {"mpjpe_cm", m.mpjpe_cm}, {"mpjve_cm_s", m.mpjve_cm_s}, {"jitter", m.jitter},
        {"jitter_truth", m.jitter_truth}, {"ee_cm", m.ee_cm},       {"ms_median", m.ms_median},   {"ms_p99", m.ms_p99}};
    if (!o.json)
      fmt::print(
          "errors against the clip: joint angle {:.2f}°, joint position {:.2f} cm, end effectors {:.2f} cm, "
          "jitter {:.0f} (truth {:.0f}) cm/s³; {:.3f} ms/frame median, {:.3f} p99\n",
          m.mjae_deg, m.mpjpe_cm, m.ee_cm, m.jitter, m.jitter_truth, m.ms_median, m.ms_p99);
  }
  if (o.json)
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  else
    fmt::print("wrote {}: {} frames ({}{})\n", o.out, r.clip.frame_count(), perf::to_string(o.pipeline.method),
               r.held_frames ? fmt::format(", {} frames held for missing sensors", r.held_frames) : "");
}

// ---------------------------------------------------------------------------
struct EvalOptions {
  std::string data, split, db, weights = "p=1,q=1";
  std::optional<perf::KnnBackend> knn;
  std::vector<perf::Method> methods;
  std::string report;
  int max_frames = 0;
  double rate_hz = 0;
  bool json = false;
  perf::PerformerOptions performer = default_performer();
  perf::PipelineOptions pipeline;
};

void run_eval(const EvalOptions& o) {
  const std::string data = motion::locate_data_folder(o.data).path;
  perf::EvalSetup setup;
  setup.test_clips = held_out_clips(o.split, data);
  perf::MotionDatabase db;
  if (!o.db.empty()) {
    db = perf::load_database(o.db);
  } else {
    BuildDbOptions bo;
    bo.weights = o.weights;
    bo.knn = o.knn;
    db = build_db(bo, perf::database_files(data, setup.test_clips));
  }
  setup.variants = perf::method_variants(o.methods.empty() ? perf::all_methods() : o.methods, o.pipeline);
  setup.performer = o.performer;
  setup.max_frames = o.max_frames;
  setup.rate_hz = o.rate_hz;
  setup.keep_clips = !o.report.empty();
  setup.progress = [](int c, int n, const std::string& clip, const std::string& label) {
    progress_line(fmt::format("evaluating clip {}/{} ({}), {}", c + 1, n, clip, label));
  };
  const perf::EvalResult r = perf::evaluate_variants(db, setup);
  progress_line("", true);

  nlohmann::json out{{"db_frames", db.frames},
                     {"test_frames", r.test_frames},
                     {"test_clips", r.clips.size()},
                     {"units_per_metre", db.units_per_metre()},
                     {"performer",
                      {{"rate_hz", o.rate_hz},
                       {"position_noise_cm", o.performer.position_noise_cm},
                       {"orientation_noise_deg", o.performer.orientation_noise_deg},
                       {"drift_cm_per_s", o.performer.drift_cm_per_s},
                       {"drift_deg_per_s", o.performer.drift_deg_per_s},
                       {"dropouts_per_s", o.performer.dropouts_per_s}}}};
  nlohmann::json jm = nlohmann::json::object();
  if (!o.json)
    fmt::print(
        "database {} frames, test {} frames from {} held-out clips\n\n{:<14} {:>9} {:>9} {:>11} {:>10} {:>9} {:>8} "
        "{:>8} {:>9} {:>8}\n",
        db.frames, r.test_frames, r.clips.size(), "method", "angle °", "pos cm", "vel cm/s", "jitter", "÷truth*",
        "ee cm", "lag ms", "ms med", "ms p99");
  for (std::size_t v = 0; v < setup.variants.size(); ++v) {
    const perf::Metrics& m = r.overall[v];
    jm[setup.variants[v].label] = {{"mjae_deg", m.mjae_deg},
                                   {"mpjpe_cm", m.mpjpe_cm},
                                   {"mpjve_cm_s", m.mpjve_cm_s},
                                   {"jitter", m.jitter},
                                   {"ee_cm", m.ee_cm},
                                   {"lag_ms", m.lag_ms},
                                   {"jitter_ratio_clip_median", m.jitter_ratio_clip_median},
                                   {"ms_median", m.ms_median},
                                   {"ms_p99", m.ms_p99},
                                   {"held_frames", m.held_frames}};
    if (!o.json)
      fmt::print("{:<14} {:>9.2f} {:>9.2f} {:>11.1f} {:>10.0f} {:>9.2f} {:>8.2f} {:>8.0f} {:>9.3f} {:>8.3f}\n",
                 setup.variants[v].label, m.mjae_deg, m.mpjpe_cm, m.mpjve_cm_s, m.jitter, m.jitter_ratio_clip_median,
                 m.ee_cm, m.lag_ms, m.ms_median, m.ms_p99);
  }
  out["methods"] = jm;
  out["jitter_truth"] = r.truth_jitter;
  if (!o.report.empty()) {
    perf_viz::ReportInfo info;
    info.command = "troupe perf eval --report " + o.report;
    info.db_frames = db.frames;
    perf_viz::write_eval_report(o.report, db, setup.variants, r, info);
    out["report"] = (fs::path(o.report) / "report.md").string();
  }
  if (o.json) {
    fmt::print("{}\n", out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("{:<14} {:>9} {:>9} {:>11} {:>10.0f}\n", "ground truth", "", "", "", r.truth_jitter);
  fmt::print(
      "\n* the median over clips of a clip's jitter ÷ its truth's; lag: how far the end effectors trail theirs\n");
  if (!o.report.empty()) fmt::print("\nreport: {}\n", (fs::path(o.report) / "report.md").string());
}

}  // namespace

void register_perf(CLI::App& app) {
  auto* perf = app.add_subcommand("perf", "Performance animation from sparse 6-DOF sensors (thesis chapter 3).");
  perf->require_subcommand(1);

  {
    auto o = std::make_shared<BuildDbOptions>();
    auto* cmd =
        perf->add_subcommand("build-db", "Build a motion database (features, poses, k-NN index) from BVH clips.");
    cmd->add_option("--data", o->data, "Data folder (default: $TROUPE_DATA, else ../shared/data)");
    cmd->add_option("--split", o->split,
                    "Split file of held-out clips to leave out (default: splits/perf-default.txt)");
    cmd->add_flag("--all", o->all, "Use every clip under mocap/, ignoring the split");
    cmd->add_option("--files", o->files, "Build from these BVH files instead of the data folder");
    cmd->add_option("--layout", o->layout, "Sensor layout JSON (default: pelvis, hands, ankles)");
    cmd->add_option("--weights", o->weights, "Query metric weights c_p…c_e as p=…,q=…,v=…,w=…,a=…,e=…")
        ->capture_default_str();
    cmd->add_flag("--mirror", o->mirror, "Also add every clip mirrored left/right");
    cmd->add_option("--units-per-metre", o->units_per_metre,
                    "The clips' units to a metre: 100 for centimetres, 1 for metres, 39.37 for inches (default: "
                    "from the skeleton's standing height)")
        ->check(above(0, 1e6, "units per metre"));
    cmd->add_option_function<std::string>(
        "--units", [o](const std::string& unit) { o->units_per_metre = motion::units_per_metre_of(unit); },
        "The clips' unit by name: mm, cm, in, dm, ft or m (the same as --units-per-metre)");
    add_knn_option(*cmd, o->knn);
    cmd->add_option("--out", o->out, "Database file to write")->required();
    cmd->add_flag("--json", o->json, "Print a JSON summary");
    cmd->footer("Example:\n  troupe perf build-db --out perf.db");
    cmd->callback([o] { run_build_db(*o); });
  }
  {
    auto o = std::make_shared<ReconstructOptions>();
    auto* cmd = perf->add_subcommand("reconstruct", "Reconstruct full-body motion from sensors and write BVH.");
    cmd->add_option("--db", o->db, "Motion database (troupe perf build-db)")->required();
    cmd->add_option("--sensors", o->sensors,
                    "Sensor stream CSV (time,sensor,px,py,pz,qw,qx,qy,qz,valid); starts with the calibration hold");
    add_number(*cmd, "--calibration-seconds", o->calibration_s,
               "Length of the calibration hold at the start of --sensors",
               above(0, 600, "a calibration hold in seconds"));
    add_number(*cmd, "--mounting-seconds", o->mounting_s,
               "Length of the mounting-pose hold after the T-pose in --sensors (0: none; docs/perf.md)",
               between(0, 600, "a mounting hold in seconds"));
    cmd->add_option("--from-bvh", o->from_bvh, "Synthesise the sensors of a performer acting out this clip");
    cmd->add_option("--sensors-out", o->sensors_out,
                    "Where to write the synthesised sensors (default: OUT.sensors.csv)");
    cmd->add_option("--out", o->out, "Reconstructed BVH to write")->required();
    cmd->add_flag("--json", o->json, "Print a JSON summary (with errors against the clip for --from-bvh)");
    add_pipeline_options(*cmd, o->pipeline);
    add_performer_options(*cmd, o->performer);
    cmd->footer("Example:\n  troupe perf reconstruct --db perf.db --from-bvh walk.bvh --out walk_kcca.bvh");
    cmd->callback([o] { run_reconstruct(*o); });
  }
  {
    auto o = std::make_shared<EvalOptions>();
    auto* cmd = perf->add_subcommand(
        "eval", "Evaluate every method on the held-out clips of a split (the protocol of docs/perf.md).");
    cmd->add_option("--data", o->data, "Data folder (default: $TROUPE_DATA, else ../shared/data)");
    cmd->add_option("--split", o->split, "Split file (default: splits/perf-default.txt)");
    cmd->add_option("--db", o->db, "Use this database (built without the split's clips) instead of building one");
    add_methods_option(*cmd, o->methods);
    cmd->add_option("--weights", o->weights, "Query metric weights when building the database")->capture_default_str();
    cmd->add_flag("--json", o->json, "Print one JSON object: db_frames, test_frames, methods.{name}.{mjae_deg,...}");
    cmd->add_option("--report", o->report, "Write a report folder: report.md, CSVs, PNG plots and pose pictures");
    add_number(*cmd, "--rate", o->rate_hz,
               "Tracker rate: resample the held-out clips to this many frames per second (default: theirs)",
               between(0, 1000, "a rate in Hz"));
    add_number(*cmd, "--max-frames", o->max_frames, "Use at most this many frames of each clip (0: all)",
               between(0, 1e9, "a number of frames (0: all)"));
    add_pipeline_options(*cmd, o->pipeline);
    add_performer_options(*cmd, o->performer);
    cmd->footer("Examples:\n  troupe perf eval --json\n  troupe perf eval --db perf.db --report eval-report");
    cmd->callback([o] { run_eval(*o); });
  }
  register_perf_run(*perf);
  register_perf_send(*perf);
  register_perf_live(*perf);
  register_perf_bench(*perf);
  register_perf_experiment(*perf);
}

}  // namespace troupe::app

#include "app/perf_cli.h"
#include "app/cli_checks.h"

#include <fmt/core.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "base/error.h"
#include "perf/evaluation.h"
#include "perf/tracker_noise.h"

namespace troupe::app {

perf::PerformerOptions default_performer() {
  perf::PerformerOptions o;
  o.scale = 1.05;
  o.heading_deg = 30;
  o.room_offset = {120, 0, -60};
  o.mount_rotation_deg = 10;
  o.mount_offset_cm = 2;
  o.position_noise_cm = 0.5;
  o.orientation_noise_deg = 1.0;
  o.calibration_frames = 30;
  return o;
}

std::vector<std::string> held_out_clips(const std::string& split, const std::string& data) {
  std::string path = split;
  if (path.empty()) {
    for (const std::string& c :
         {std::string(TROUPE_SOURCE_DIR) + "/splits/perf-default.txt", std::string("splits/perf-default.txt")})
      if (std::filesystem::exists(c)) {
        path = c;
        break;
      }
    if (path.empty())
      throw base::Error("no split file: give one with --split (the project ships splits/perf-default.txt)");
  }
  return perf::read_split_file(path, data);
}

void add_performer_options(CLI::App& cmd, perf::PerformerOptions& o) {
  // Before the single settings, so that those given as well apply on top of the preset.
  cmd.add_option_function<std::string>(
      "--noise", [&o](const std::string& name) { perf::apply_tracker_noise(perf::parse_tracker_noise(name), o); },
      "Tracker noise preset: optical, lighthouse, noisy (the default's 0.5 cm, 1°) or imu (docs/perf.md)");
  add_number(cmd, "--noise-cm", o.position_noise_cm, "Sensor position noise, σ in cm",
             between(0, 100, "a noise σ in cm"));
  add_number(cmd, "--noise-deg", o.orientation_noise_deg, "Sensor orientation noise, σ in degrees",
             between(0, 90, "a noise σ in degrees"));
  add_number(cmd, "--performer-scale", o.scale, "Performer size ÷ character size", between(0.01, 100, "a size ratio"));
  add_number(cmd, "--performer-heading", o.heading_deg, "Performer's heading in the room, degrees",
             between(-360, 360, "a heading in degrees"));
  add_number(cmd, "--mount-deg", o.mount_rotation_deg, "Random sensor mounting rotation, degrees",
             between(0, 180, "a mounting rotation in degrees"));
  add_number(cmd, "--mount-cm", o.mount_offset_cm, "Random sensor mounting offset, cm",
             between(0, 100, "a mounting offset in cm"));
  add_number(cmd, "--drift-cm-s", o.drift_cm_per_s, "Sensor position drift, cm/s", between(0, 100, "a drift in cm/s"));
  add_number(cmd, "--drift-deg-s", o.drift_deg_per_s, "Sensor yaw drift, degrees/s",
             between(0, 90, "a drift in degrees/s"));
  add_number(cmd, "--dropouts-per-s", o.dropouts_per_s, "Tracking losses per second per sensor",
             between(0, 100, "a rate per second"));
  add_number(cmd, "--latency-frames", o.latency_frames, "Sensor latency, frames",
             between(0, 1000, "a latency in frames"));
  cmd.add_option("--seed", o.seed, "Random seed of the synthetic performer")->capture_default_str();
  cmd.add_flag_callback(
      "--mounting-hold", [&o] { o.mounting_frames = o.calibration_frames; },
      "After the T-pose the performer holds the mounting pose (arms lowered 80°, toes out 30°) as long, and the "
      "calibration finds the sensors' offsets from both holds (docs/perf.md, \"Mounting calibration\")");
}

void add_pipeline_options(CLI::App& cmd, perf::PipelineOptions& o) {
  cmd.add_option_function<std::string>(
         "--method", [&o](const std::string& name) { o.method = perf::parse_method(name); },
         "kcca (default), knn_blend, local_pca, local_linear, global_linear or ik")
      ->default_str(std::string(perf::to_string(o.method)));
  add_number(cmd, "-k,--neighbors", o.k, "Nearest database frames per query (1-8)",
             between(1, 8, "a number of neighbours"));
  add_number(cmd, "--bases", o.model.bases, "Kernel CCA bases / PCA components", between(1, 100, "a number of bases"));
  add_number(cmd, "--sigma-scale", o.model.sigma_scale, "Gaussian kernel width ÷ the spread of the training inputs",
             above(0, 100, "a kernel width ratio"));
  add_number(cmd, "--kcca-reg", o.model.kcca_regularization, "Kernel CCA regularisation κ (relative)",
             between(0, 10, "a relative regularisation"));
  add_number(cmd, "--ridge", o.model.ridge, "Ridge λ of the least-squares steps (relative)",
             between(0, 10, "a relative ridge"));
  cmd.add_flag("!--no-filter", o.filter, "Skip the temporal filter (eq. 3.6)");
  add_number(cmd, "--alpha", o.filter_options.alpha, "Temporal filter α: weight of the prediction",
             between(0, 1, "a filter weight"));
  add_number(cmd, "--beta", o.filter_options.beta, "Temporal filter β: share of the last step predicted",
             between(0, 1, "a share of the last step"));
  cmd.add_flag("!--no-ik", o.ik, "Skip pinning the limbs to the sensors");
  cmd.add_flag("!--no-previous", o.previous_neighbors, "Do not train on the previous frame's neighbours");
  cmd.add_flag("!--no-smoothing", o.smoothing.enabled, "Do not smooth the sensors before use");
  cmd.add_flag("!--no-noise-adaptation", o.smoothing.adapt_to_noise,
               "Keep the one-euro settings as given whatever noise the calibration hold measures");
  cmd.add_option("--smoothing", o.smoothing.method, "Sensor smoothing filter: kalman or one_euro")
      ->transform(CLI::CheckedTransformer(std::map<std::string, perf::SmoothingMethod>{
          {"kalman", perf::SmoothingMethod::kalman}, {"one_euro", perf::SmoothingMethod::one_euro}}))
      ->default_str("one_euro");
  add_number(cmd, "--smooth-noise-cm", o.smoothing.noise_cm, "Kalman: sensor position noise σ assumed, cm",
             above(0, 100, "a noise σ in cm"));
  add_number(cmd, "--smooth-jerk-cm", o.smoothing.jerk_cm,
             "Kalman: motion's jerk noise √q, cm/s^2.5 (higher: less lag, more noise)",
             above(0, 1e7, "a jerk noise in cm/s^2.5"));
  add_number(cmd, "--smooth-noise-deg", o.smoothing.noise_deg, "Kalman: sensor orientation noise σ assumed, degrees",
             above(0, 90, "a noise σ in degrees"));
  add_number(cmd, "--smooth-jerk-deg", o.smoothing.jerk_deg, "Kalman: angular jerk noise √q, deg/s^2.5",
             above(0, 1e7, "a jerk noise in deg/s^2.5"));
  add_number(cmd, "--smooth-cutoff", o.smoothing.min_cutoff_hz, "One Euro: sensor smoothing cutoff at rest, Hz",
             above(0, 1000, "a cutoff in Hz"));
  add_number(cmd, "--smooth-beta", o.smoothing.beta, "Sensor smoothing cutoff growth, Hz per cm/s",
             between(0, 100, "a cutoff growth in Hz per cm/s"));
  add_number(cmd, "--smooth-cutoff-rot", o.smoothing.min_cutoff_rot_hz, "Orientation smoothing cutoff at rest, Hz",
             above(0, 1000, "a cutoff in Hz"));
  add_number(cmd, "--smooth-beta-rot", o.smoothing.beta_rot, "Orientation smoothing cutoff growth, Hz per rad/s",
             between(0, 100, "a cutoff growth in Hz per rad/s"));
  cmd.add_flag("!--no-pose-smoothing", o.pose_smoothing.enabled, "Do not smooth the model's joint rotations before IK");
  add_number(cmd, "--pose-cutoff", o.pose_smoothing.min_cutoff_hz, "Pose smoothing: cutoff of a joint at rest, Hz",
             above(0, 1000, "a cutoff in Hz"));
  add_number(cmd, "--pose-beta", o.pose_smoothing.beta, "Pose smoothing: cutoff growth, Hz per rad/s",
             between(0, 100, "a cutoff growth in Hz per rad/s"));
  add_number(cmd, "--smooth-stages", o.smoothing.stages, "Cascaded smoothing stages (1 or 2)",
             between(1, 2, "a number of stages"));
}

void add_knn_option(CLI::App& cmd, std::optional<perf::KnnBackend>& knn) {
  std::string names;
  for (const auto& n : perf::knn_index_names()) names += (names.empty() ? "" : ", ") + n;
  cmd.add_option_function<std::string>(
      "--knn", [&knn](const std::string& name) { knn = perf::parse_knn_backend(name); },
      "k-NN back-end: " + names + " (default: " + std::string(perf::default_knn_index()) + ", the benchmark's choice)");
}

void add_methods_option(CLI::App& cmd, std::vector<perf::Method>& methods) {
  cmd.add_option_function<std::vector<std::string>>(
      "--methods",
      [&methods](const std::vector<std::string>& names) {
        methods.clear();
        for (const auto& n : names) methods.push_back(perf::parse_method(n));
      },
      "Methods to compare (default: all)");
}

void add_avatar_send_options(CLI::App& cmd, AvatarSendOptions& o) {
  cmd.add_option("--send", o.send,
                 "Send the poses to a VMC receiver (VSeeFace, Warudo, EVMC4U, VMC4B), HOST:PORT, e.g. "
                 "127.0.0.1:39539");
  cmd.add_option("--retarget", o.retarget,
                 "Humanoid bone map {\"bones\": {JOINT: HumanBodyBone}} (default: from the joint names)")
      ->check(CLI::ExistingFile);
}

bool is_terminal_stderr() {
  static const bool tty = ::isatty(STDERR_FILENO) != 0;
  return tty;
}

void progress_line(const std::string& message, bool done) {
  if (!is_terminal_stderr()) return;
  fmt::print(stderr, "\r\033[K{}", message);
  if (done) fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace troupe::app

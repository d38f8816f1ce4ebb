// troupe data check [--data DIR] [--json] [--round-trip]
#include <fmt/core.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "base/error.h"
#include "crowd/data_check.h"
#include "motion/data_folder.h"

namespace troupe::app {

namespace {

struct DataCheckCliOptions {
  std::string data;
  bool json = false;
  bool round_trip = false;
};

// Thrown after printing the report so main() exits non-zero without another message.
[[noreturn]] void exit_with_failures() { throw CLI::RuntimeError(1); }

void run_check(const DataCheckCliOptions& o) {
  const motion::DataFolder folder = motion::locate_data_folder(o.data);
  crowd::DataCheckOptions opts;
  opts.round_trip = o.round_trip;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty)
    opts.progress = [](int done, int total, const std::string& file) {
      fmt::print(stderr, "\r\033[Kchecking {}/{} {}", done, total, file);
      if (done == total) fmt::print(stderr, "\r\033[K");
      std::fflush(stderr);
    };
  const crowd::DataCheckReport r = crowd::check_data_folder(folder.path, opts);

  if (o.json) {
    nlohmann::json j;
    j["data"] = r.folder;
    j["found_by"] = folder.source;
    j["bvh_files"] = r.bvh_files;
    j["frames"] = r.frames;
    j["motion_seconds"] = r.seconds_of_motion;
    j["trajectory_files"] = r.trajectory_files;
    j["observations"] = r.observations;
    j["pedestrians"] = r.pedestrians;
    j["group_files"] = r.group_files;
    j["groups"] = r.groups;
    if (o.round_trip) {
      j["round_tripped"] = r.round_tripped;
      j["max_round_trip_error"] = r.max_round_trip_error;
    }
    nlohmann::json f = nlohmann::json::array();
    for (const auto& x : r.failures) f.push_back({{"file", x.file}, {"reason", x.reason}});
    j["failures"] = std::move(f);
    j["seconds"] = r.seconds;
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  } else {
    fmt::print("data folder       {} (found by {})\n", r.folder, folder.source);
    fmt::print("BVH files         {}, {} frames ({:.1f} min of motion)\n", r.bvh_files, r.frames,
               r.seconds_of_motion / 60.0);
    if (o.round_trip)
      fmt::print("round trip        {} files written and read back, largest joint difference {:.3g}\n", r.round_tripped,
                 r.max_round_trip_error);
    fmt::print("trajectory files  {} (obsmat), {} observations of {} pedestrians\n", r.trajectory_files, r.observations,
               r.pedestrians);
    fmt::print("group files       {}, {} groups\n", r.group_files, r.groups);
    fmt::print("failures          {}\n", r.failures.size());
    for (const auto& x : r.failures) fmt::print("  {}: {}\n", x.file, x.reason);
    fmt::print("checked in {:.1f} s\n", r.seconds);
  }
  if (r.bvh_files + r.trajectory_files == 0)
    throw base::Error("no BVH or trajectory files under " + r.folder +
                      " (expected mocap/**/*.bvh, crowd/**/obsmat.txt)");
  if (!r.failures.empty()) exit_with_failures();
}

}  // namespace

void register_data(CLI::App& app) {
  auto* data = app.add_subcommand("data", "Inspect the data folder (mocap BVH and crowd trajectories).");
  data->require_subcommand(1);
  auto o = std::make_shared<DataCheckCliOptions>();
  auto* check =
      data->add_subcommand("check", "Find the data folder, count and validate every BVH and trajectory file.");
  check->add_option("--data", o->data, "Data folder (default: $TROUPE_DATA, else ../shared/data beside the project)");
  check->add_flag("--json", o->json,
                  "Print one JSON object (keys bvh_files, trajectory_files, frames, failures: [{file, reason}], ...)");
  check->add_flag("--round-trip", o->round_trip,
                  "Also write every BVH back out (in memory), read it again and compare joint positions (limit 1e-4)");
  check->footer("Exits with status 1 when any file fails.\nExample:\n  troupe data check --round-trip");
  check->callback([o] { run_check(*o); });
}

}  // namespace troupe::app

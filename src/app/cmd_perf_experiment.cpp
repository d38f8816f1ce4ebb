// troupe perf experiment NAME: the thesis's chapter-3 experiments
// (perf/experiments/experiments.h). This file is the command: it finds the
// data and the split, makes the experiment's Context, runs its spec, writes
// the tables, charts and finding.md, and prints the table (or JSON) from the
// same typed table the CSV is written from.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/perf_cli.h"
#include "base/clock.h"
#include "base/error.h"
#include "motion/data_folder.h"
#include "perf/evaluation.h"
#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf_viz/experiment_charts.h"

namespace troupe::app {

namespace fs = std::filesystem;
namespace ex = perf::experiments;

namespace {

struct ExperimentOptions {
  std::string name, data, split, out;
  bool quick = false;
  bool json = false;
  int max_frames = 0;
  CLI::Option* max_frames_option = nullptr;  // to tell whether --max-frames was given
  perf::PipelineOptions pipeline;
};

void run_experiment(const ExperimentOptions& o) {
  const ex::Spec* spec = ex::find_spec(o.name);
  if (!spec)
    throw base::Error("unknown experiment '" + o.name + "': expected one of " + ex::names_text() +
                      " (troupe perf experiment --help)");
  const auto t0 = base::Clock::now();

  ex::Context ctx;
  ctx.data = motion::locate_data_folder(o.data).path;
  ctx.test_clips = held_out_clips(o.split, ctx.data);
  ctx.db_files = perf::database_files(ctx.data, ctx.test_clips);
  if (ctx.db_files.empty())
    throw base::Error("no database clips: every BVH file under " + ctx.data + "/mocap is in the split");
  ctx.out_dir = o.out.empty() ? (fs::path("experiments") / o.name).string() : o.out;
  std::error_code ec;
  fs::create_directories(ctx.out_dir, ec);
  if (ec || !fs::is_directory(ctx.out_dir))
    throw base::Error("cannot create the output folder " + ctx.out_dir + (ec ? ": " + ec.message() : ""));
  ctx.quick = o.quick;
  if (o.max_frames_option != nullptr && o.max_frames_option->count() > 0) ctx.max_frames = o.max_frames;
  ctx.performer = default_performer();
  ctx.pipeline = o.pipeline;
  ctx.progress = [](const std::string& message, bool done) { progress_line(message, done); };

  const ex::Outcome r = ex::run_experiment(*spec, ctx);
  ex::write_tables_and_finding(r, ctx.out_dir);
  perf_viz::write_experiment_charts(r, ctx.out_dir);
  const double seconds = base::seconds_since(t0);

  const ex::Table& table = r.tables.front();
  if (o.json) {
    const nlohmann::json j{{"experiment", o.name}, {"out_dir", ctx.out_dir},          {"quick", o.quick},
                           {"files", r.files},     {"rows", ex::to_json_rows(table)}, {"finding", r.finding},
                           {"seconds", seconds}};
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("{}\n", ex::to_terminal(table));
  fmt::print("{}\n\n", r.finding);
  std::string files;
  for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + f;
  fmt::print("wrote {} into {} ({:.1f} s)\n", files, ctx.out_dir, seconds);
}

}  // namespace

void register_perf_experiment(CLI::App& perf) {
  auto o = std::make_shared<ExperimentOptions>();
  auto* cmd =
      perf.add_subcommand("experiment", "Run one of the thesis's chapter-3 experiments: CSV, PNG chart and finding.");
  cmd->add_option("name", o->name, "Experiment: " + ex::names_text())->required();
  cmd->add_option("--data", o->data, "Data folder (default: $TROUPE_DATA, else ../shared/data)");
  cmd->add_option("--split", o->split, "Split file of held-out test clips (default: splits/perf-default.txt)");
  cmd->add_option("--out", o->out, "Output folder (default: experiments/NAME)");
  cmd->add_flag("--quick", o->quick, "A few clips and frames, fewer variants and a small database (for tests)");
  cmd->add_flag("--json", o->json, "Print one JSON object: experiment, rows [{label, metrics...}], finding, files");
  o->max_frames_option =
      cmd->add_option(
             "--max-frames", o->max_frames,
             fmt::format("Use at most this many frames of each test clip (0: all; --quick: {})", ex::kQuickFrames))
          ->check(between(0, 1e9, "a number of frames (0: all)"));
  add_pipeline_options(*cmd, o->pipeline);
  std::string footer = "Experiments:\n";
  for (const auto& e : ex::all_specs()) footer += fmt::format("  {:<10} {}: {}\n", e.name, e.figure, e.summary);
  footer +=
      "\nEach writes NAME.csv (one row per variant), NAME.png and finding.md into --out.\n"
      "Examples:\n  troupe perf experiment baselines\n  troupe perf experiment kernels --quick --json --out "
      "/tmp/kernels";
  cmd->footer(footer);
  cmd->callback([o] { run_experiment(*o); });
}

}  // namespace troupe::app

// troupe perf experiment NAME: the thesis's chapter-3 experiments
// (perf_experiment.h). This file is the command: it finds the data and the
// split, makes the ExperimentContext, runs the experiment, writes finding.md
// and prints the table (or JSON, whose rows are read back from NAME.csv so
// that the two always agree).
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "base/clock.h"
#include "app/perf_cli.h"
#include "app/perf_experiment.h"
#include "motion/data_folder.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"
#include "perf/evaluation.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

struct ExperimentInfo {
  const char* name;
  const char* summary;  // one line for --help
  ExperimentResult (*run)(const ExperimentContext&);
};

const std::vector<ExperimentInfo>& experiments() {
  static const std::vector<ExperimentInfo> list = {
      {"sensors", "fig. 3.6: the 31 non-empty subsets of the five sensors", run_sensors_experiment},
      {"features", "fig. 3.7: query-metric feature combinations (POS, ANG, VEL, ...), one database each",
       run_features_experiment},
      {"baselines", "fig. 3.8: every method side by side, and the per-frame error of one clip", run_baselines_experiment},
      {"sparse-db", "fig. 3.9/3.10: an 85-frame database (45 slash + 40 punch frames), no IK, every method",
       run_sparse_db_experiment},
      {"kernels", "fig. 3.11: kcca with Gaussian kernels (width x0.5, 1, 2) vs polynomial degrees 1-7",
       run_kernels_experiment},
      {"bases", "fig. 3.12: kcca with l = 1..10 canonical bases", run_bases_experiment},
      {"db-size", "table 3.1: database length vs k-NN query time (k = 8, 16), exact scan, per-frame time",
       run_db_size_experiment},
  };
  return list;
}

std::string names_text() {
  std::string s;
  for (const auto& e : experiments()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

// Splits CSV text into rows of fields ("" quoted fields with "" escapes).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !field.empty()) {
        row.push_back(std::move(field));
        rows.push_back(std::move(row));
      }
      row.clear();
      field.clear();
      any = false;
    } else {
      field += c;
      any = true;
    }
  }
  if (any || !field.empty()) {
    row.push_back(std::move(field));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The rows of the experiment's CSV as JSON objects keyed by the header; a
// field that is an integer or a finite number becomes a number, an empty one
// null.
nlohmann::json csv_rows_json(const std::vector<std::vector<std::string>>& csv) {
  nlohmann::json rows = nlohmann::json::array();
  if (csv.empty()) return rows;
  const auto& header = csv.front();
  for (std::size_t r = 1; r < csv.size(); ++r) {
    nlohmann::json row = nlohmann::json::object();
    for (std::size_t c = 0; c < header.size() && c < csv[r].size(); ++c) {
      const std::string& f = csv[r][c];
      double v = 0;
      const std::string key = c == 0 ? std::string("label") : header[c];
      const bool integer = !f.empty() && f.size() < 16 &&
                           std::all_of(f.begin() + (f[0] == '-' ? 1 : 0), f.end(), [](char ch) { return ch >= '0' && ch <= '9'; }) &&
                           f != "-";
      if (c > 0 && f.empty()) row[key] = nullptr;
      else if (c > 0 && integer) row[key] = std::stoll(f);
      else if (c > 0 && base::parse_finite_double(f, v)) row[key] = v;
      else row[key] = f;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

struct ExperimentOptions {
  std::string name, data, split, out;
  bool quick = false;
  bool json = false;
  int max_frames = 0;
  CLI::Option* max_frames_option = nullptr;  // to tell whether --max-frames was given
  perf::PipelineOptions pipeline;
};

void run_experiment(const ExperimentOptions& o) {
  const auto& list = experiments();
  const auto it = std::find_if(list.begin(), list.end(), [&](const ExperimentInfo& e) { return o.name == e.name; });
  if (it == list.end())
    throw base::Error("unknown experiment '" + o.name + "': expected one of " + names_text() +
                        " (troupe perf experiment --help)");
  const auto t0 = std::chrono::steady_clock::now();

  ExperimentContext ctx;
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
  const bool max_given = o.max_frames_option != nullptr && o.max_frames_option->count() > 0;
  ctx.max_frames = max_given ? o.max_frames : (o.quick ? 150 : 0);
  ctx.performer = default_performer();
  ctx.pipeline = o.pipeline;

  ExperimentResult r = it->run(ctx);
  if (r.finding.empty()) throw base::Error("experiment " + o.name + " produced no finding");
  if (std::find(r.files.begin(), r.files.end(), "finding.md") == r.files.end()) {
    base::write_file_atomic((fs::path(ctx.out_dir) / "finding.md").string(), r.finding + "\n");
    r.files.push_back("finding.md");
  }
  const double seconds = base::seconds_since(t0);

  std::vector<std::vector<std::string>> csv;
  const fs::path csv_path = fs::path(ctx.out_dir) / (o.name + ".csv");
  if (fs::exists(csv_path)) csv = parse_csv(base::read_file(csv_path.string()));

  if (o.json) {
    const nlohmann::json j{{"experiment", o.name},   {"out_dir", ctx.out_dir}, {"quick", o.quick},
                           {"files", r.files},       {"rows", csv_rows_json(csv)},
                           {"finding", r.finding},   {"seconds", seconds}};
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  // The table: the label, the main metrics and any median time column.
  if (!csv.empty()) {
    const auto& header = csv.front();
    std::vector<std::size_t> cols = {0};
    for (std::size_t c = 1; c < header.size(); ++c) {
      const std::string& h = header[c];
      const bool timing = h.size() > 10 && h.compare(h.size() - 10, 10, "_ms_median") == 0;
      if (h == "mjae_deg" || h == "mpjpe_cm" || h == "jitter" || h == "ee_cm" || h == "ms_median" || h == "db_frames" ||
          timing)
        cols.push_back(c);
    }
    std::size_t label_width = 5;
    for (const auto& row : csv) label_width = std::max(label_width, row.empty() ? 0 : row[0].size());
    for (std::size_t r2 = 0; r2 < csv.size(); ++r2) {
      std::string line;
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const std::string f = cols[k] < csv[r2].size() ? csv[r2][cols[k]] : "";
        const std::string shown = r2 == 0 && k == 0 ? std::string("label") : f;
        line += k == 0 ? fmt::format("{:<{}}", shown, label_width) : fmt::format(" {:>{}}", shown, std::max<std::size_t>(header[cols[k]].size(), 8));
      }
      fmt::print("{}\n", line);
    }
    fmt::print("\n");
  }
  fmt::print("{}\n\n", r.finding);
  std::string files;
  for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + f;
  fmt::print("wrote {} into {} ({:.1f} s)\n", files, ctx.out_dir, seconds);
}

}  // namespace

std::vector<std::string> experiment_names() {
  std::vector<std::string> out;
  for (const auto& e : experiments()) out.emplace_back(e.name);
  return out;
}

void register_perf_experiment(CLI::App& perf) {
  auto o = std::make_shared<ExperimentOptions>();
  auto* cmd = perf.add_subcommand("experiment", "Run one of the thesis's chapter-3 experiments: CSV, PNG chart and finding.");
  cmd->add_option("name", o->name, "Experiment: " + names_text())->required();
  cmd->add_option("--data", o->data, "Data folder (default: $TROUPE_DATA, else ../shared/data)");
  cmd->add_option("--split", o->split, "Split file of held-out test clips (default: splits/perf-default.txt)");
  cmd->add_option("--out", o->out, "Output folder (default: experiments/NAME)");
  cmd->add_flag("--quick", o->quick, "A few clips and frames, fewer variants and a small database (for tests)");
  cmd->add_flag("--json", o->json, "Print one JSON object: experiment, rows [{label, metrics...}], finding, files");
  o->max_frames_option = cmd->add_option("--max-frames", o->max_frames, "Use at most this many frames of each test clip (0: all; --quick: 150)")
                             ->check(between(0, 1e9, "a number of frames (0: all)"));
  add_pipeline_options(*cmd, o->pipeline);
  std::string footer = "Experiments:\n";
  for (const auto& e : experiments()) footer += fmt::format("  {:<10} {}\n", e.name, e.summary);
  footer +=
      "\nEach writes NAME.csv (one row per variant), NAME.png and finding.md into --out.\n"
      "Examples:\n  troupe perf experiment baselines\n  troupe perf experiment kernels --quick --json --out /tmp/kernels";
  cmd->footer(footer);
  cmd->callback([o] { run_experiment(*o); });
}

}  // namespace troupe::app

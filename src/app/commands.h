// The `troupe` subcommands. Each register_* adds one subcommand (with its
// options and --help) to the CLI11 app; its callback does the work and throws
// base::Error on failure, which main() reports.
#pragma once

namespace CLI {
class App;
}

namespace troupe::app {

void register_info(CLI::App& app);
void register_convert(CLI::App& app);
void register_data(CLI::App& app);
void register_perf(CLI::App& app);
void register_crowd(CLI::App& app);
// `edit`: the interactive crowd editor (src/gui).
void register_edit(CLI::App& app);
// `view`: the performance viewer (src/gui).
void register_view(CLI::App& app);
// Add `generate` (benchmark scenes) and `render` (PNG pictures) to the `crowd` subcommand.
void register_crowd_generate(CLI::App& crowd);
void register_crowd_render(CLI::App& crowd);
void register_crowd_edit(CLI::App& crowd);
void register_crowd_bench(CLI::App& crowd);
// Adds `clips` (varied locomotion clips for a scene; the library) to the `crowd` subcommand.
void register_crowd_clips(CLI::App& crowd);
// Adds `export` (full-body BVH / glTF, paths CSV) to the `crowd` subcommand.
void register_crowd_export(CLI::App& crowd);
// Adds `bench` to the `perf` subcommand.
void register_perf_bench(CLI::App& perf);
// Adds `run` (a live session from a sensor stream) to the `perf` subcommand.
void register_perf_run(CLI::App& perf);
// Adds `send` (a sensor stream out as VMC tracker messages) to the `perf` subcommand.
void register_perf_send(CLI::App& perf);
// Adds `live` (a live performance from VMC trackers) to the `perf` subcommand.
void register_perf_live(CLI::App& perf);
// Adds `experiment` (the thesis's chapter-3 experiments) to the `perf` subcommand.
void register_perf_experiment(CLI::App& perf);

}  // namespace troupe::app

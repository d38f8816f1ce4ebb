// The one driver of every experiment spec (spec.h): reads the clips, builds
// each trial's database, evaluates its variants with perf::evaluate_variants
// on the held-out clips and fills the typed table; then the spec's charts and
// finding. Writing the tables and the finding is here too; the charts are
// drawn by perf_viz (perf_viz/experiment_charts.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "perf/experiments/context.h"
#include "perf/experiments/spec.h"

namespace troupe::perf::experiments {

// Runs the spec. Throws base::Error for a context without test clips,
// database clips or output folder, and whatever reading, building or
// evaluating throws. Writes nothing.
Outcome run_experiment(const Spec& spec, const Context& ctx);

// Writes every table of the outcome (CSV) and finding.md into dir (created).
void write_tables_and_finding(const Outcome& o, const std::string& dir);

// The test clips an experiment evaluates on: the split, or kQuickTestClips spread over it with --quick.
std::vector<std::string> eval_clips(const Context& ctx);

// The clips databases are built from: every non-test clip, or kQuickDbClips spread over them with --quick.
std::vector<std::string> database_clip_files(const Context& ctx);

// Reads BVH files into memory (`what` for progress and errors); throws base::Error for none.
std::shared_ptr<const ClipSet> read_clips(const Context& ctx, const std::vector<std::string>& files,
                                          const std::string& what);

// A trial on one database of database_clip_files() (default weights), tested on eval_clips(); no variants yet.
Trial one_database_trial(const Context& ctx, const std::string& what);

// Builds the database of a trial (its clips, weights, k-NN back-end and sensors).
perf::MotionDatabase build_trial_database(const Context& ctx, const Trial& trial);

// Reports progress through ctx.progress, if set.
void report(const Context& ctx, const std::string& message, bool done = false);

// The content type of a Bandai clip: "dataset-1_slash_normal_001.bvh" → "slash".
std::string content_type(const std::string& path);

// The file name of a path: "/data/mocap/a.bvh" → "a.bvh".
std::string file_name(const std::string& path);

}  // namespace troupe::perf::experiments

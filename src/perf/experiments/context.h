// What every experiment of `troupe perf experiment NAME` is given: the data,
// the split, the output folder and the evaluation protocol.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "perf/pipeline.h"
#include "perf/synthesis.h"

namespace troupe::perf::experiments {

// --quick, the same in every experiment: a few test clips of at most
// kQuickFrames frames each, a small database, fewer variants. (The sensors
// experiment, which builds a database per subset, takes fewer clips still:
// spec_sensors.cpp.)
constexpr int kQuickFrames = 150;           // frames per test clip unless max_frames is given
constexpr std::size_t kQuickTestClips = 3;  // test clips spread over the split
constexpr std::size_t kQuickDbClips = 16;   // database clips spread over the others

struct Context {
  std::string data;                     // data folder
  std::vector<std::string> test_clips;  // held-out BVH files (the split)
  std::vector<std::string> db_files;    // BVH files the databases may use (never a test clip)
  std::string out_dir;                  // where the tables, charts and finding go
  bool quick = false;                   // fewer clips, frames and variants: for tests
  std::optional<int> max_frames;     // frames of each test clip used (0: all); unset: kQuickFrames with quick, else all
  perf::PerformerOptions performer;  // the evaluation protocol's synthetic performer
  perf::PipelineOptions pipeline;    // base pipeline options the variants change
  // Progress of long steps ("\r<message>" on a terminal); done = true ends the line. May be empty.
  std::function<void(const std::string& message, bool done)> progress;
};

// The frames of each test clip an experiment uses (0: all).
inline int frames_per_clip(const Context& ctx) {
  return ctx.max_frames ? *ctx.max_frames : (ctx.quick ? kQuickFrames : 0);
}

}  // namespace troupe::perf::experiments

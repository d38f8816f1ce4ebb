// sensors (thesis fig. 3.6): the reconstruction error of every non-empty
// subset of the five sensors (pelvis PEL, hands LH and RH, ankles LA and RA),
// each with its own database and kcca.
//
// For each of the 31 subsets (4 with --quick) a database with that layout
// (perf::default_layout().subset) is built from every kDatabaseStride-th clip
// of the database clips (kSensorsQuickDbClips with --quick) and kcca is
// evaluated on the held-out clips (kSensorsQuickTestClips with --quick).
// Written into the output folder:
//
//   sensors.csv           sensors,count,mjae_deg,mpjpe_cm,ee_cm,jitter: one
//                         row per subset (by sensor count, then layout order);
//                         mjae_deg °, mpjpe_cm cm (pelvis aligned), ee_cm the
//                         mean world-space error (cm) of the four end
//                         effectors (both hands, both ankles) whether or not
//                         they carry a sensor, jitter the mean jerk, cm/s³
//   sensors_motions.csv   sensors,count,motion,clips,frames,mjae_deg,mpjpe_cm:
//                         the same per kind of motion (walking; striking:
//                         punch and slash, the nearest to the thesis's boxing)
//   sensors.png           bar chart, subsets sorted by joint angle error
//   finding.md            the finding: best subset of each size, how the
//                         error falls with more sensors, the thesis's picks
#include <fmt/core.h>

#include <algorithm>
#include <array>

#include "base/spread.h"
#include "motion/fk.h"
#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/sensor_subsets.h"
#include "perf/sensor_layout.h"

namespace troupe::perf::experiments {

namespace {

constexpr std::size_t kDatabaseStride = 3;         // databases from every 3rd database clip (31 builds)
constexpr std::size_t kSensorsQuickDbClips = 12;   // --quick: database clips spread over the others (4 builds)
constexpr std::size_t kSensorsQuickTestClips = 2;  // --quick: test clips spread over the split

std::vector<Trial> trials(const Context& ctx) {
  // The subsets, by sensor count, then in layout order of their masks.
  std::vector<Mask> masks;
  if (ctx.quick) {
    masks = {kPelvis, kRightHand, kHands, kAll};
  } else {
    for (Mask m = 1; m <= kAll; ++m) masks.push_back(m);
    std::stable_sort(masks.begin(), masks.end(), [](Mask a, Mask b) { return count_of(a) < count_of(b); });
  }
  // Database clips, read once.
  std::vector<std::string> files;
  if (ctx.quick) {
    files = base::spread(ctx.db_files, kSensorsQuickDbClips);
  } else {
    for (std::size_t i = 0; i < ctx.db_files.size(); i += kDatabaseStride) files.push_back(ctx.db_files[i]);
  }
  const auto clips = read_clips(ctx, files, "sensors");
  perf::PipelineOptions kcca = ctx.pipeline;
  kcca.method = perf::Method::kcca;
  std::vector<Trial> out;
  for (std::size_t s = 0; s < masks.size(); ++s) {
    Trial t;
    t.what = fmt::format("sensors: subset {}/{} ({})", s + 1, masks.size(), label_of(masks[s]));
    t.clips = clips;
    t.sensors = names_of(masks[s]);
    t.tests = ctx.quick ? base::spread(ctx.test_clips, kSensorsQuickTestClips) : ctx.test_clips;
    t.variants = {{"kcca", kcca}};
    t.variants.front().label = label_of(masks[s]);
    t.keep_clips = true;  // for the error of the end effectors without a sensor
    out.push_back(std::move(t));
  }
  return out;
}

// Mean world-space distance (cm) of the `joints` of result and truth over all
// frames (#F·|joints| distances), and the count.
std::pair<double, long long> joint_distance_sum(const motion::Clip& truth, const motion::Clip& result,
                                                const std::vector<int>& joints) {
  const auto pt = motion::joint_positions(truth), pr = motion::joint_positions(result);
  const auto J = static_cast<std::size_t>(truth.joint_count());
  double sum = 0;
  long long n = 0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(truth.frame_count()); ++f)
    for (const int j : joints) {
      sum += motion::distance(pt[f * J + static_cast<std::size_t>(j)], pr[f * J + static_cast<std::size_t>(j)]);
      ++n;
    }
  return {sum, n};
}

// count, mjae_deg, mpjpe_cm, ee_cm (the four end effectors, sensed or not), jitter.
void row(const Context&, const TrialRun& run, std::size_t, Row& row) {
  std::vector<int> effectors;
  for (const auto& site : perf::default_layout().sites) {
    const int j = run.db.skeleton.find(site.joint);
    if (j >= 0 && j != run.db.pelvis) effectors.push_back(j);
  }
  double ee = 0;
  long long ee_n = 0;
  for (const auto& ce : run.eval.clips) {
    const auto [sum, count] = joint_distance_sum(ce.truth, ce.results.front(), effectors);
    ee += sum;
    ee_n += count;
  }
  const perf::Metrics& m = run.eval.overall.front();
  row.cells = {static_cast<long long>(count_of(mask_of(row.label))), m.mjae_deg, m.mpjpe_cm,
               ee_n > 0 ? ee / static_cast<double>(ee_n) : 0.0, m.jitter};
}

// The subset's rows of sensors_motions.csv: frame-weighted errors over the clips of each kind of motion.
void after_trial(const Context&, const TrialRun& run, Outcome& o) {
  if (o.tables.size() < 2) {
    Table t;
    t.file = "sensors_motions.csv";
    t.label_column = "sensors";
    t.columns = {{"count", "", Format::integer},      {"motion", "", Format::text},
                 {"clips", "", Format::integer},      {"frames", "frames", Format::integer},
                 {"mjae_deg", "°", Format::fixed, 4}, {"mpjpe_cm", "cm", Format::fixed, 4}};
    add_table(o, std::move(t));
  }
  std::array<double, kMotions> mjae{}, mpjpe{};
  std::array<long long, kMotions> frames{};
  std::array<long long, kMotions> clips{};
  for (std::size_t c = 0; c < run.eval.clips.size(); ++c) {
    const auto& ce = run.eval.clips[c];
    const int mo = motion_of(run.trial.tests[c]);
    if (mo < 0) continue;
    const auto u = static_cast<std::size_t>(mo);
    mjae[u] += ce.metrics.front().mjae_deg * ce.frames;
    mpjpe[u] += ce.metrics.front().mpjpe_cm * ce.frames;
    frames[u] += ce.frames;
    ++clips[u];
  }
  const std::string& label = run.trial.variants.front().label;
  for (std::size_t u = 0; u < kMotions; ++u)
    if (frames[u] > 0)
      o.tables[1].add(
          {label,
           {static_cast<long long>(count_of(mask_of(label))), std::string(kMotionNames[u]), clips[u], frames[u],
            mjae[u] / static_cast<double>(frames[u]), mpjpe[u] / static_cast<double>(frames[u])}});
  o.numbers["db_clip_frames"] = static_cast<double>(run.trial.clips->frames);
  o.numbers["db_clip_count"] = static_cast<double>(run.trial.clips->clips.size());
}

void charts(const Context&, Outcome& o) {
  Chart c;
  c.file = "sensors.png";
  c.title = fmt::format("Sensor subsets (thesis fig. 3.6): kcca on {} held-out clips", o.test_clips);
  c.y_label = "error";
  c.series = {{"joint angle error (°)", "", "mjae_deg"}, {"joint position error (cm, pelvis aligned)", "", "mpjpe_cm"}};
  c.sort_by = "mjae_deg";
  c.width = 1400;
  c.height = 700;
  add_chart(o, std::move(c));
}

std::string finding(const Context& ctx, const Outcome& o) {
  const std::string database = ctx.quick ? "a few clips spread over the database clips"
                                         : fmt::format("every {}rd database clip", kDatabaseStride);
  return sensors_finding(subset_results(o), ctx, o, database);
}

}  // namespace

Spec sensors_spec() {
  // A spec reads as a table:
  // clang-format off
  return {.name = "sensors", .figure = "fig. 3.6",
          .summary = "the 31 non-empty subsets of the five sensors", .label_column = "sensors", .metrics = false,
          .columns = {{"count", "", Format::integer},
                      {"mjae_deg", "°", Format::fixed, 4, true},
                      {"mpjpe_cm", "cm", Format::fixed, 4, true},
                      {"ee_cm", "cm", Format::fixed, 4, true},
                      {"jitter", "cm/s³", Format::fixed, 1, true}},
          .trials = trials, .row = row, .after_trial = after_trial, .charts = charts, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments

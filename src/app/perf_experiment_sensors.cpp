// `troupe perf experiment sensors` (thesis fig. 3.6): the reconstruction
// error of every non-empty subset of the five sensors (pelvis PEL, hands LH
// and RH, ankles LA and RA), each with its own database and kcca.
//
// For each of the 31 subsets (4 with ctx.quick) a database with that layout
// (perf::default_layout().subset) is built from every kDatabaseStride-th clip
// of ctx.db_files (a tiny one with ctx.quick) and kcca is evaluated with
// perf::evaluate_variants on the held-out clips. Written into ctx.out_dir:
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
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/perf_cli.h"
#include "app/perf_experiment.h"
#include "base/spread.h"
#include "app/perf_report.h"
#include "app/plot.h"
#include "motion/bvh.h"
#include "base/error.h"
#include "base/file_io.h"
#include "motion/fk.h"
#include "perf/evaluation.h"
#include "perf/motion_database.h"
#include "perf/sensor_layout.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

constexpr int kSensors = 5;                  // the default layout's
constexpr std::size_t kDatabaseStride = 3;   // databases from every 3rd database clip (31 builds)
constexpr std::size_t kQuickDbClips = 12;    // --quick: database clips spread over ctx.db_files
constexpr std::size_t kQuickTestClips = 2;   // --quick: test clips spread over the split
constexpr int kQuickFrames = 120;            // --quick: frames per test clip unless ctx.max_frames

// The thesis's names of the default layout's sensors, in layout order.
const std::array<const char*, kSensors> kSensorNames = {"pelvis", "hand_l", "hand_r", "ankle_l", "ankle_r"};
const std::array<const char*, kSensors> kThesisNames = {"PEL", "LH", "RH", "LA", "RA"};

// A subset: bit i set = sensor i of the default layout.
using Mask = unsigned;
constexpr Mask kAll = (1u << kSensors) - 1;
constexpr Mask kPelvis = 1u, kHands = 2u | 4u, kRightHand = 4u, kAnkles = 8u | 16u;

int count_of(Mask m) {
  int c = 0;
  for (int i = 0; i < kSensors; ++i) c += (m >> i) & 1u ? 1 : 0;
  return c;
}

// "PEL+LH+RH".
std::string label_of(Mask m) {
  std::string s;
  for (int i = 0; i < kSensors; ++i)
    if ((m >> i) & 1u) s += (s.empty() ? "" : "+") + std::string(kThesisNames[static_cast<std::size_t>(i)]);
  return s;
}

std::vector<std::string> names_of(Mask m) {
  std::vector<std::string> out;
  for (int i = 0; i < kSensors; ++i)
    if ((m >> i) & 1u) out.emplace_back(kSensorNames[static_cast<std::size_t>(i)]);
  return out;
}


// The content type of a Bandai clip: "dataset-1_walk-back_angry_001.bvh" → "walk-back".
std::string content_type(const std::string& file) {
  const std::string stem = fs::path(file).stem().string();
  const auto a = stem.find('_');
  if (a == std::string::npos) return stem;
  const auto b = stem.find('_', a + 1);
  return stem.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
}

// The kinds of motion the thesis's fig. 3.6 looks at, by content type.
enum Motion : int { kWalking = 0, kStriking, kMotions };
const std::array<const char*, kMotions> kMotionNames = {"walking", "striking"};
int motion_of(const std::string& file) {
  const std::string t = content_type(file);
  if (t.rfind("walk", 0) == 0) return kWalking;
  if (t == "punch" || t == "slash") return kStriking;
  return -1;
}

struct SubsetResult {
  Mask mask = 0;
  std::string label;
  int count = 0;
  double mjae_deg = 0, mpjpe_cm = 0, ee_cm = 0, jitter = 0;
  long long frames = 0;
  // Per kind of motion: frame-weighted errors over its clips.
  std::array<double, kMotions> motion_mjae{}, motion_mpjpe{};
  std::array<long long, kMotions> motion_frames{};
  std::array<int, kMotions> motion_clips{};
};

std::string number(double v, int decimals, const std::string& what) {
  if (!std::isfinite(v)) throw base::Error("sensors: " + what + " is not a finite number");
  return fmt::format("{:.{}f}", v, decimals);
}

std::string deg(double v) { return fmt::format("{:.2f}°", v); }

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

// Index of the lowest joint angle error among results with `count` sensors
// (count 0: all), over all clips or one kind of motion; -1 when none.
int best_of(const std::vector<SubsetResult>& rs, int count, int motion = -1) {
  int best = -1;
  auto err = [&](const SubsetResult& r) { return motion < 0 ? r.mjae_deg : r.motion_mjae[static_cast<std::size_t>(motion)]; };
  for (std::size_t i = 0; i < rs.size(); ++i) {
    if (count > 0 && rs[i].count != count) continue;
    if (best < 0 || err(rs[i]) < err(rs[static_cast<std::size_t>(best)])) best = static_cast<int>(i);
  }
  return best;
}

const SubsetResult* find_mask(const std::vector<SubsetResult>& rs, Mask m) {
  for (const auto& r : rs)
    if (r.mask == m) return &r;
  return nullptr;
}

// The paragraph of finding.md, from the numbers.
std::string make_finding(const std::vector<SubsetResult>& rs, const ExperimentContext& ctx, std::size_t test_clips,
                         long long test_frames, std::size_t db_clips, long long db_frames, int max_frames) {
  std::string f = fmt::format(
      "Sensor subsets (thesis fig. 3.6), kcca, {} subsets on {} held-out clips ({} test frames{}), each subset with "
      "its own database of {} clips ({} frames: {}){}. ",
      rs.size(), test_clips, test_frames, max_frames > 0 ? fmt::format(", at most {} per clip", max_frames) : "",
      db_clips, db_frames,
      ctx.quick ? "a few clips spread over the database clips" : fmt::format("every {}rd database clip", kDatabaseStride),
      ctx.quick ? " (--quick: a tiny database, few clips and subsets; not the experiment's result)" : "");
  // Best of each size and the mean of each size.
  std::string best, means;
  for (int c = 1; c <= kSensors; ++c) {
    const int b = best_of(rs, c);
    if (b < 0) continue;
    const auto& r = rs[static_cast<std::size_t>(b)];
    best += fmt::format("{}{}: {} ({}, {:.2f} cm)", best.empty() ? "" : "; ", c, r.label, deg(r.mjae_deg), r.mpjpe_cm);
    double sum = 0;
    int n = 0;
    for (const auto& x : rs)
      if (x.count == c) {
        sum += x.mjae_deg;
        ++n;
      }
    means += fmt::format("{}{} with {} sensor{}", means.empty() ? "" : ", ", deg(sum / n), c, c == 1 ? "" : "s");
  }
  f += "Best subset of each size (joint angle, joint position error): " + best + ". ";
  f += "Averaged over the subsets of each size the joint angle error goes " + means + ". ";
  const SubsetResult* all = find_mask(rs, kAll);
  const int best3 = best_of(rs, 3);
  if (all && best3 >= 0) {
    const auto& r3 = rs[static_cast<std::size_t>(best3)];
    const double d = r3.mjae_deg - all->mjae_deg;
    f += fmt::format("The best three ({}) are {:.2f}° {} than all five ({}). ", r3.label, std::fabs(d),
                     d >= 0 ? "worse" : "better", deg(all->mjae_deg));
  }
  int no_pelvis = -1;
  for (std::size_t i = 0; i < rs.size(); ++i)
    if (!(rs[i].mask & kPelvis) && (no_pelvis < 0 || rs[i].mjae_deg < rs[static_cast<std::size_t>(no_pelvis)].mjae_deg))
      no_pelvis = static_cast<int>(i);
  const SubsetResult* pel = find_mask(rs, kPelvis);
  if (pel && no_pelvis >= 0)
    f += fmt::format("The pelvis alone gives {}; the best subset without it is {} ({}). ", deg(pel->mjae_deg),
                     rs[static_cast<std::size_t>(no_pelvis)].label, deg(rs[static_cast<std::size_t>(no_pelvis)].mjae_deg));
  // The thesis's picks, per kind of motion.
  struct Pick {
    int motion;
    Mask mask;
    const char* thesis;
  };
  const std::array<Pick, 2> picks = {Pick{kWalking, kPelvis | kAnkles, "RA+LA+PEL for walking"},
                                     Pick{kStriking, kPelvis | kHands, "RH+LH+PEL for boxing"}};
  f += "The thesis (15 setups) found three well-placed sensors about as good as more";
  for (std::size_t p = 0; p < picks.size(); ++p) {
    const Pick& pk = picks[p];
    f += std::string(p ? "; " : ": ") + pk.thesis;
    const int m = pk.motion;
    const int b = best_of(rs, 3, m);
    const SubsetResult* t = find_mask(rs, pk.mask);
    if (b < 0 || !t || t->motion_frames[static_cast<std::size_t>(m)] == 0) {
      f += fmt::format(" (no {} clip or that subset here)", kMotionNames[static_cast<std::size_t>(m)]);
      continue;
    }
    const auto u = static_cast<std::size_t>(m);
    int rank = 1, rank_cm = 1, of = 0;
    for (const auto& r : rs)
      if (r.count == 3) {
        ++of;
        if (r.motion_mjae[u] < t->motion_mjae[u]) ++rank;
        if (r.motion_mpjpe[u] < t->motion_mpjpe[u]) ++rank_cm;
      }
    const auto& rb = rs[static_cast<std::size_t>(b)];
    f += fmt::format(": on the {} {} clips here the best three are {} ({}, {:.2f} cm); {} ranks {} of {} by joint "
                     "angle ({}) and {} by joint position ({:.2f} cm)",
                     t->motion_clips[u], kMotionNames[u], rb.label, deg(rb.motion_mjae[u]), rb.motion_mpjpe[u], t->label,
                     rank, of, deg(t->motion_mjae[u]), rank_cm, t->motion_mpjpe[u]);
  }
  f += ". ee_cm is the world-space error of both hands and both ankles whether or not they carry a sensor "
       "(it includes the calibration's drift with distance walked); sensors.csv and sensors_motions.csv hold every number.";
  return f;
}

}  // namespace

ExperimentResult run_sensors_experiment(const ExperimentContext& ctx) {
  if (ctx.test_clips.empty()) throw base::Error("sensors: no held-out test clips");
  if (ctx.db_files.empty()) throw base::Error("sensors: no database clips");
  if (ctx.out_dir.empty()) throw base::Error("sensors: no output folder");
  std::error_code ec;
  fs::create_directories(ctx.out_dir, ec);
  if (!fs::is_directory(ctx.out_dir))
    throw base::Error("sensors: cannot create the output folder " + ctx.out_dir + (ec ? ": " + ec.message() : ""));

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
    files = base::spread(ctx.db_files, kQuickDbClips);
  } else {
    for (std::size_t i = 0; i < ctx.db_files.size(); i += kDatabaseStride) files.push_back(ctx.db_files[i]);
  }
  std::vector<motion::Clip> clips;
  std::vector<std::string> names;
  long long db_frames = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i % 25 == 0) progress_line(fmt::format("sensors: reading database clip {}/{}", i + 1, files.size()));
    clips.push_back(motion::read_bvh_file(files[i]));
    names.push_back(fs::path(files[i]).filename().string());
    db_frames += clips.back().frame_count();
  }

  perf::EvalSetup setup;
  setup.test_clips = ctx.quick ? base::spread(ctx.test_clips, kQuickTestClips) : ctx.test_clips;
  perf::PipelineOptions kcca = ctx.pipeline;
  kcca.method = "kcca";
  setup.variants = {{"kcca", kcca}};
  setup.performer = ctx.performer;
  setup.max_frames = ctx.max_frames > 0 ? ctx.max_frames : (ctx.quick ? kQuickFrames : 0);
  setup.keep_clips = true;  // for the error of the end effectors without a sensor

  const perf::SensorLayout full = perf::default_layout();
  std::vector<SubsetResult> results;
  long long test_frames = 0;
  for (std::size_t s = 0; s < masks.size(); ++s) {
    SubsetResult r;
    r.mask = masks[s];
    r.label = label_of(r.mask);
    r.count = count_of(r.mask);
    const std::string what = fmt::format("sensors: subset {}/{} ({})", s + 1, masks.size(), r.label);
    perf::DatabaseBuildOptions bo;
    bo.progress = [&what](int done, int total) {
      if (done % 50 == 0 || done == total) progress_line(fmt::format("{}: building the database, clip {}/{}", what, done, total));
    };
    const perf::MotionDatabase db = perf::build_database(clips, names, full.subset(names_of(r.mask)), bo);
    setup.progress = [&what](int c, int n, const std::string& clip, const std::string&) {
      progress_line(fmt::format("{}: evaluating clip {}/{} ({})", what, c + 1, n, clip));
    };
    const perf::EvalResult e = perf::evaluate_variants(db, setup);
    const perf::Metrics& m = e.overall.front();
    r.mjae_deg = m.mjae_deg;
    r.mpjpe_cm = m.mpjpe_cm;
    r.jitter = m.jitter;
    r.frames = e.test_frames;
    test_frames = e.test_frames;
    // The four end effectors, sensed or not.
    std::vector<int> effectors;
    for (const auto& site : full.sites) {
      const int j = db.skeleton.find(site.joint);
      if (j >= 0 && j != db.pelvis) effectors.push_back(j);
    }
    double ee = 0;
    long long ee_n = 0;
    for (std::size_t c = 0; c < e.clips.size(); ++c) {
      const auto& ce = e.clips[c];
      const auto [sum, count] = joint_distance_sum(ce.truth, ce.results.front(), effectors);
      ee += sum;
      ee_n += count;
      const int mo = motion_of(setup.test_clips[c]);
      if (mo >= 0) {
        const auto u = static_cast<std::size_t>(mo);
        r.motion_mjae[u] += ce.metrics.front().mjae_deg * ce.frames;
        r.motion_mpjpe[u] += ce.metrics.front().mpjpe_cm * ce.frames;
        r.motion_frames[u] += ce.frames;
        ++r.motion_clips[u];
      }
    }
    r.ee_cm = ee_n > 0 ? ee / static_cast<double>(ee_n) : 0;
    for (std::size_t u = 0; u < kMotions; ++u)
      if (r.motion_frames[u] > 0) {
        r.motion_mjae[u] /= static_cast<double>(r.motion_frames[u]);
        r.motion_mpjpe[u] /= static_cast<double>(r.motion_frames[u]);
      }
    // Refuse a non-finite number now rather than after the other subsets.
    number(r.mjae_deg, 4, r.label + " mjae_deg");
    number(r.mpjpe_cm, 4, r.label + " mpjpe_cm");
    number(r.ee_cm, 4, r.label + " ee_cm");
    number(r.jitter, 1, r.label + " jitter");
    results.push_back(r);
  }
  progress_line("", true);

  ExperimentResult res;
  auto out = [&](const std::string& file) { return (fs::path(ctx.out_dir) / file).string(); };

  std::string csv = "sensors,count,mjae_deg,mpjpe_cm,ee_cm,jitter\n";
  for (const auto& r : results)
    csv += fmt::format("{},{},{},{},{},{}\n", csv_field(r.label), r.count, number(r.mjae_deg, 4, r.label + " mjae_deg"),
                       number(r.mpjpe_cm, 4, r.label + " mpjpe_cm"), number(r.ee_cm, 4, r.label + " ee_cm"),
                       number(r.jitter, 1, r.label + " jitter"));
  base::write_file_atomic(out("sensors.csv"), csv);
  res.files.push_back("sensors.csv");

  std::string mcsv = "sensors,count,motion,clips,frames,mjae_deg,mpjpe_cm\n";
  for (const auto& r : results)
    for (std::size_t u = 0; u < kMotions; ++u)
      if (r.motion_frames[u] > 0)
        mcsv += fmt::format("{},{},{},{},{},{},{}\n", csv_field(r.label), r.count, kMotionNames[u], r.motion_clips[u],
                            r.motion_frames[u], number(r.motion_mjae[u], 4, r.label + " mjae_deg"),
                            number(r.motion_mpjpe[u], 4, r.label + " mpjpe_cm"));
  base::write_file_atomic(out("sensors_motions.csv"), mcsv);
  res.files.push_back("sensors_motions.csv");

  // The chart: subsets sorted by joint angle error.
  std::vector<const SubsetResult*> sorted;
  for (const auto& r : results) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const SubsetResult* a, const SubsetResult* b) { return a->mjae_deg < b->mjae_deg; });
  plot::BarChart chart;
  chart.title = fmt::format("Sensor subsets (thesis fig. 3.6): kcca on {} held-out clips", setup.test_clips.size());
  chart.y_label = "error";
  plot::BarSeries angle{"joint angle error (°)", {}}, position{"joint position error (cm, pelvis aligned)", {}};
  for (const auto* r : sorted) {
    chart.categories.push_back(r->label);
    angle.values.push_back(r->mjae_deg);
    position.values.push_back(r->mpjpe_cm);
  }
  chart.series = {angle, position};
  plot::write_bar_chart_png(chart, out("sensors.png"), 1400, 700);
  res.files.push_back("sensors.png");

  res.finding = make_finding(results, ctx, setup.test_clips.size(), test_frames, clips.size(), db_frames, setup.max_frames);
  base::write_file_atomic(out("finding.md"), res.finding + "\n");
  res.files.push_back("finding.md");
  return res;
}

}  // namespace troupe::app

// sparse-db (fig. 3.9/3.10): extrapolation from an 85-frame database (45
// sword-slash and 40 punch frames, evenly spaced in one clip of each), every
// method without IK, tested on the held-out slash and punch clips.
// sparse-db.csv: the metrics, then angle_below_pelvis_deg (mean joint angle
// error of the joints below the pelvis, °), db_frames and ik_applied (1 for
// the ik baseline); a bar chart of the joint angle error and the poses of
// the first test clip (truth, kcca, knn_blend, local_pca) at five frames.
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <utility>

#include "base/error.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "perf/clip_sampling.h"
#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf/experiments/finding_text.h"

namespace troupe::perf::experiments {

namespace {

// The thesis: 45 table-tennis + 40 boxing frames. Here the nearest content
// types of the data: sword slashes (a swing) and punches (boxing).
const std::array<std::pair<const char*, int>, 2> kParts = {{{"slash", 45}, {"punch", 40}}};

std::vector<Trial> trials(const Context& ctx) {
  auto set = std::make_shared<ClipSet>();
  Trial t;
  t.what = "sparse-db";
  for (const auto& [type_name, count] : kParts) {
    const std::string type = type_name;
    const auto src = std::find_if(ctx.db_files.begin(), ctx.db_files.end(),
                                  [&](const std::string& f) { return content_type(f) == type; });
    if (src == ctx.db_files.end())
      throw base::Error("sparse-db: no database clip of content type '" + type + "' (a file named *_" + type +
                        "_*.bvh outside the split) in " + ctx.data + "/mocap");
    int stride = 1;
    set->clips.push_back(perf::subsample_clip(motion::read_bvh_file(*src), count, stride));
    set->names.push_back(file_name(*src));
    set->strides.push_back(stride);
    set->frames += set->clips.back().frame_count();
    bool any = false;
    for (const auto& c : ctx.test_clips)
      if (content_type(c) == type) {
        t.tests.push_back(c);
        any = true;
      }
    if (!any) throw base::Error("sparse-db: the split has no held-out clip of content type '" + type + "' to test on");
  }
  t.clips = std::move(set);
  t.knn = perf::KnnBackend::scan;
  perf::PipelineOptions base = ctx.pipeline;
  base.ik = false;  // thesis: "reconstructed without application of the inverse kinematics method"
  t.variants = perf::method_variants(perf::all_methods(), base);
  t.keep_clips = true;
  return {std::move(t)};
}

std::vector<int> below_pelvis(const perf::MotionDatabase& db) {
  return perf::joints_below(db.skeleton, db.site_joints[0]);
}

void row(const Context&, const TrialRun& run, std::size_t v, Row& row) {
  const std::vector<int> below = below_pelvis(run.db);
  double a = 0;
  for (int j : below) a += run.eval.overall[v].joint_angle_deg[static_cast<std::size_t>(j)];
  a = below.empty() ? 0 : a / static_cast<double>(below.size());
  row.cells.emplace_back(a);
  row.cells.emplace_back(static_cast<long long>(run.db.frames));
  row.cells.emplace_back(row.label == "ik" ? 1LL : 0LL);
}

// The truth overlaid with kcca, knn_blend and local_pca at frames spread
// over the first test clip (fig. 3.9).
Chart poses(const TrialRun& run) {
  const perf::ClipEvaluation& ce = run.eval.clips.front();
  const auto& variants = run.trial.variants;
  Chart c;
  c.kind = Chart::Kind::poses;
  c.file = "sparse-db_poses.png";
  c.title = "85-frame database, no IK: " + ce.name;
  c.poses.legend = {"ground truth"};
  std::vector<std::vector<motion::Vec3>> positions = {motion::joint_positions(ce.truth)};
  for (const std::string name : {"kcca", "knn_blend", "local_pca"})
    for (std::size_t v = 0; v < variants.size(); ++v)
      if (variants[v].label == name) {
        c.poses.legend.push_back(name);
        positions.push_back(motion::joint_positions(ce.results[v]));
      }
  const auto& sk = run.db.skeleton;
  for (int j = 0; j < sk.joint_count(); ++j) c.poses.parents.push_back(sk.joint(j).parent);
  const auto J = static_cast<std::size_t>(sk.joint_count());
  const int panels = 5;
  for (int p = 0; p < panels && ce.frames > 0; ++p) {
    const int f = ce.frames == 1 ? 0 : static_cast<int>(static_cast<long long>(p) * (ce.frames - 1) / (panels - 1));
    PoseStrip::Panel panel;
    panel.label = fmt::format("frame {}", f);
    for (const auto& pos : positions)
      panel.figures.emplace_back(pos.begin() + static_cast<long>(static_cast<std::size_t>(f) * J),
                                 pos.begin() + static_cast<long>(static_cast<std::size_t>(f + 1) * J));
    c.poses.panels.push_back(std::move(panel));
  }
  return c;
}

// The charts, and the error below the pelvis of the nearest database pose
// per frame (an oracle that knows the truth: the best any method choosing a
// stored pose could do).
void after_trial(const Context&, const TrialRun& run, Outcome& o) {
  const std::vector<int> below = below_pelvis(run.db);
  const ClipSet& set = *run.trial.clips;
  double oracle = 0;
  long long oracle_frames = 0;
  for (const auto& ce : run.eval.clips)
    for (int f = 0; f < ce.truth.frame_count(); ++f) {
      double best = 1e300;
      for (const auto& c : set.clips)
        for (int g = 0; g < c.frame_count(); ++g)
          best = std::min(best,
                          perf::mean_angle_deg(ce.truth.pose(f).rotations.data(), c.pose(g).rotations.data(), below));
      oracle += best;
      ++oracle_frames;
    }
  o.numbers["oracle_deg"] = oracle_frames ? oracle / static_cast<double>(oracle_frames) : 0;
  std::string tests;
  for (const auto& c : run.eval.clips) tests += (tests.empty() ? "" : " and ") + c.name;
  o.texts["tests"] = tests;
  o.texts["database"] =
      fmt::format("{} frames of {}, every {} frame, and {} of {}, every {}", set.clips[0].frame_count(), set.names[0],
                  ordinal(set.strides[0]), set.clips[1].frame_count(), set.names[1], ordinal(set.strides[1]));

  add_chart(o,
            angle_bar_chart("sparse-db.png", fmt::format("85-frame database, no IK: joint angle error ({} test frames)",
                                                         run.eval.test_frames)));
  add_chart(o, poses(run));
}

std::string finding(const Context& ctx, const Outcome& o) {
  const Table& t = o.tables[0];
  std::string f = fmt::format(
      "Extrapolation from an 85-frame database{} ({}), tested on the held-out {} ({} frames), every method without IK "
      "(the ik baseline is IK alone): by mean joint angle error {}.",
      quick_note(ctx), o.texts.at("database"), o.texts.at("tests"), o.test_frames, ranking(t));
  const Row* k = t.find("kcca");
  if (k) {
    const int rank = rank_of(t, *k);
    const Row* other = best_other(t, *k);
    f += fmt::format(" kcca is {} ({:+.2f}° against {}){}.", ordinal(rank),
                     t.real(*k, "mjae_deg") - t.real(*other, "mjae_deg"), other->label,
                     rank == 1 ? ", as in the thesis, where kernel CCA extrapolated best from the sparse database"
                               : ", unlike the thesis, where kernel CCA extrapolated best from the sparse database");
    // As the CSV shows it (4 decimals), as the finding has always quoted it.
    const double k_below = t.rounded(*k, "angle_below_pelvis_deg");
    const double oracle = o.numbers.at("oracle_deg");
    f += fmt::format(
        " On the joints below the pelvis kcca's error is {}; the nearest stored pose of each frame (an oracle that "
        "knows "
        "the truth) would have {}: kcca {} the best any choice among the 85 stored poses could do.",
        deg(k_below), deg(oracle), k_below < oracle ? "beats, i.e. extrapolates beyond," : "does not reach");
    f += " By joint position error (where only the ik baseline pins the limbs): " + position_ranking(t) + ".";
  }
  return f;
}

}  // namespace

Spec sparse_db_spec() {
  // A spec reads as a table:
  // clang-format off
  return {.name = "sparse-db", .figure = "fig. 3.9/3.10",
          .summary = "an 85-frame database (45 slash + 40 punch frames), no IK, every method",
          .columns = {{"angle_below_pelvis_deg", "°", Format::fixed, 4},
                      {"db_frames", "frames", Format::integer, 0, true},
                      {"ik_applied", "", Format::integer}},
          .trials = trials, .row = row, .after_trial = after_trial, .finding = finding};
  // clang-format on
}

}  // namespace troupe::perf::experiments

// The chapter-3 experiments features, baselines and sparse-db
// (perf_experiment.h; kernels, bases and db-size are in
// perf_experiments_sweeps.cpp, the helpers they share in
// perf_experiment_util.h). Each evaluates variants
// of the pipeline with perf::evaluate_variants() on held-out clips, writes
// NAME.csv and NAME.png (and a few more charts) into ctx.out_dir and returns
// a finding computed from the numbers it measured.
//
// CSV columns, every experiment: label, then the metrics over all test
// frames (perf::Metrics: mjae_deg °, mpjpe_cm cm, mpjve_cm_s cm/s, jitter
// and jitter_truth cm/s³, jitter_ratio, ee_cm cm, ms_median and ms_p99 ms
// per frame, held_frames, frames), then the experiment's own columns.
#include "app/perf_experiment.h"
#include "app/perf_experiment_util.h"
#include "base/math.h"
#include "base/clock.h"
#include "app/spread.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "app/perf_cli.h"
#include "app/perf_report.h"
#include "viz/bar_chart.h"
#include "viz/figure_strip.h"
#include "viz/line_chart.h"
#include "motion/bvh.h"
#include "base/error.h"
#include "base/file_io.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "perf/database_build.h"
#include "perf/evaluation.h"
#include "perf/features.h"
#include "perf/knn_index.h"
#include "perf/motion_database.h"
#include "perf/sensor_layout.h"

namespace troupe::app {

namespace fs = std::filesystem;
using namespace experiment;

namespace {

// ---------------------------------------------------------------------------
// features (fig. 3.7): the k-NN query metric's feature types.

struct FeatureCombo {
  std::string label;
  std::string weights;  // parse_feature_weights() text
};

}  // namespace

ExperimentResult run_features_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const ClipSet set = read_clips(database_clip_files(ctx), "features");
  std::vector<FeatureCombo> combos;
  if (ctx.quick)
    combos = {{"POS", "p=1"}, {"ANG", "q=1"}, {"POS+ANG", "p=1,q=1"}, {"POS+ANG+VEL", "p=0.6,q=0.2,v=0.2"}};
  else
    combos = {{"POS", "p=1"},         {"ANG", "q=1"},
              {"VEL", "v=1"},         {"ANGVEL", "w=1"},
              {"ACC", "a=1"},         {"ANGACC", "e=1"},
              {"POS+ANG", "p=1,q=1"}, {"POS+ANG+VEL", "p=0.6,q=0.2,v=0.2"},
              {"ALL", "p=1,q=1,v=1,w=1,a=1,e=1"}};
  Table t;
  t.extra_columns = {"weights", "db_frames", "db_clips", "build_s"};
  long long test_frames = 0;
  std::size_t test_clips = 0;
  auto run_combo = [&](const std::string& label, const perf::FeatureWeights& w) {
    const std::string what = fmt::format("features {}/{} ({})", t.rows.size() + 1, combos.size() + (ctx.quick ? 0 : 1), label);
    const auto t0 = Clock::now();
    const perf::MotionDatabase db = build_db(set, w, what);
    const double build_s = base::seconds_since(t0);
    const perf::EvalResult r = evaluate(ctx, db, clips, {{label, ctx.pipeline}}, what);
    test_frames = r.test_frames;
    test_clips = r.clips.size();
    t.rows.push_back({label, r.overall[0],
                      {perf::feature_weights_text(w), std::to_string(db.frames), std::to_string(db.clips.size()),
                       fmt::format("{:.2f}", build_s)}});
  };
  for (const auto& c : combos) run_combo(c.label, perf::parse_feature_weights(c.weights));
  // The thesis's final choice: each weight ∝ 1 / the error of that feature alone.
  if (!ctx.quick) {
    perf::FeatureWeights w;
    double sum = 0;
    for (int f = 0; f < perf::kFeatureTypes; ++f) sum += 1.0 / t.rows[static_cast<std::size_t>(f)].m.mjae_deg;
    for (int f = 0; f < perf::kFeatureTypes; ++f)
      w.c[static_cast<std::size_t>(f)] = std::round(1000.0 / t.rows[static_cast<std::size_t>(f)].m.mjae_deg / sum) / 1000.0;
    run_combo("ALL ∝ 1/error", w);
  }
  write_table(ctx, "features.csv", t, res);
  angle_bar_chart(ctx, "features.png",
                  fmt::format("Query-metric features: joint angle error ({}, {} test frames)",
                              perf::to_string(ctx.pipeline.method), test_frames),
                  t.rows, res);

  const auto& rows = t.rows;
  const Row& best = rows[best_row(rows)];
  const Row& worst = rows[worst_row(rows)];
  std::string f = fmt::format(
      "Query-metric feature combinations{} ({}, a database of {} frames from {} clips built per combination, evaluated on "
      "{} held-out clips, {} test frames): the best is {} at {} mean joint angle error ({}), the worst {} at {}; "
      "ranking: {}.",
      quick_note(ctx), perf::to_string(ctx.pipeline.method), rows[0].extra[1], rows[0].extra[2], test_clips,
      test_frames, best.label, deg(best.m.mjae_deg), cm(best.m.mpjpe_cm), worst.label, deg(worst.m.mjae_deg),
      ranking(rows));
  const Row* pos = find_row(rows, "POS");
  const Row* ang = find_row(rows, "ANG");
  const Row* pa = find_row(rows, "POS+ANG");
  if (pos && ang && pa) {
    const bool better = pa->m.mjae_deg < std::min(pos->m.mjae_deg, ang->m.mjae_deg);
    f += fmt::format(
        " Position and orientation together ({}) are {} than position alone ({}) or orientation alone ({}): {} the "
        "thesis, which found the pair more accurate than either.",
        deg(pa->m.mjae_deg), better ? "better" : "not better", deg(pos->m.mjae_deg), deg(ang->m.mjae_deg),
        better ? "this agrees with" : "this differs from");
  }
  const Row* all = find_row(rows, "ALL");
  const Row* inv = find_row(rows, "ALL ∝ 1/error");
  const Row* def = find_row(rows, "POS+ANG+VEL");
  if (all && pa)
    f += fmt::format(" All six signals with equal weights give {} ({:+.2f}° against POS+ANG): {}.", deg(all->m.mjae_deg),
                     all->m.mjae_deg - pa->m.mjae_deg,
                     all->m.mjae_deg < pa->m.mjae_deg
                         ? "the derivatives help, as the thesis concluded when it chose to use all six signals"
                         : "the derivatives do not help here, although the thesis chose to use all six signals");
  if (inv && def)
    f += fmt::format(
        " The thesis's final weights, each ∝ 1/error of that feature alone ({}), give {}, against {} for its first "
        "setting p=0.6,q=0.2,v=0.2{}. The project's default is POS+ANG (p=1,q=1), chosen by this experiment.",
        inv->extra[0], deg(inv->m.mjae_deg), deg(def->m.mjae_deg),
        inv->m.mjae_deg < def->m.mjae_deg ? ": the thesis's choice helps here" : ": the thesis's choice does not help here");
  f += fmt::format(" The combinations span {:.2f}° from best to worst.", worst.m.mjae_deg - best.m.mjae_deg);
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// baselines (fig. 3.8): every method, and the per-frame error of one clip.

ExperimentResult run_baselines_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  const auto clips = eval_clips(ctx);
  const perf::MotionDatabase db = default_database(ctx, "baselines");
  const auto variants = perf::method_variants(perf::all_methods(), ctx.pipeline);
  const perf::EvalResult r = evaluate(ctx, db, clips, variants, "baselines");
  Table t;
  t.extra_columns = {"db_frames"};
  t.rows = rows_of(variants, r);
  for (Row& row : t.rows) row.extra = {std::to_string(db.frames)};
  write_table(ctx, "baselines.csv", t, res);
  angle_bar_chart(ctx, "baselines.png", fmt::format("Methods: joint angle error ({} test frames)", r.test_frames), t.rows, res);

  // Per-frame error of one clip: a boxing-like one (punch) as in the thesis, else the first.
  std::size_t pick = 0;
  for (std::size_t c = 0; c < r.clips.size(); ++c)
    if (content_type(r.clips[c].name) == "punch") {
      pick = c;
      break;
    }
  const perf::ClipEvaluation& ce = r.clips[pick];
  viz::LineChart lc;
  lc.title = "Per-frame joint angle error: " + ce.name;
  lc.x_label = "frame (after the calibration hold)";
  lc.y_label = "mean joint angle error (°)";
  std::string frames_csv = "frame";
  for (const auto& v : variants) frames_csv += "," + csv_field(v.label);
  frames_csv += "\n";
  for (std::size_t v = 0; v < variants.size(); ++v) {
    viz::Series s;
    s.name = variants[v].label;
    for (std::size_t f = 0; f < ce.frame_error[v].size(); ++f) {
      s.x.push_back(static_cast<double>(f));
      s.y.push_back(ce.frame_error[v][f]);
    }
    lc.series.push_back(std::move(s));
  }
  std::size_t kcca = variants.size();
  for (std::size_t v = 0; v < variants.size(); ++v)
    if (variants[v].label == "kcca") kcca = v;
  int kcca_lowest = 0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(ce.frames); ++f) {
    frames_csv += std::to_string(f);
    std::size_t lowest = 0;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      frames_csv += "," + number(ce.frame_error[v][f], 4, "baselines_frames.csv, frame " + std::to_string(f));
      if (ce.frame_error[v][f] < ce.frame_error[lowest][f]) lowest = v;
    }
    if (lowest == kcca) ++kcca_lowest;
    frames_csv += "\n";
  }
  write_text(ctx, "baselines_frames.csv", frames_csv, res);
  viz::write_line_chart_png(lc, out_path(ctx, "baselines_frames.png"));
  res.files.push_back("baselines_frames.png");

  const auto& rows = t.rows;
  std::string f = fmt::format("Every method{} on {} (database of {} frames from {} clips, query weights {}): by mean joint angle error {}.",
                              quick_note(ctx), protocol(r, ctx), db.frames, db.clips.size(),
                              perf::feature_weights_text(db.space.weights), ranking(rows));
  const Row* k = find_row(rows, "kcca");
  if (k) {
    const Row* best_other = nullptr;
    for (const Row& row : rows)
      if (&row != k && (!best_other || row.m.mjae_deg < best_other->m.mjae_deg)) best_other = &row;
    const int rank = rank_of(rows, *k);
    f += fmt::format(" kcca is {} ({} against {} for {}, {:+.2f}° or {:+.1f}%)", ordinal(rank), deg(k->m.mjae_deg),
                     deg(best_other->m.mjae_deg), best_other->label, k->m.mjae_deg - best_other->m.mjae_deg,
                     100.0 * (k->m.mjae_deg - best_other->m.mjae_deg) / best_other->m.mjae_deg);
    f += rank == 1 ? ", as the thesis found (the smallest error of all methods)"
                   : ", unlike the thesis, where it had the smallest error of all methods";
    f += fmt::format("; by joint position error: {}. kcca's jitter is {:.0f} cm/s³, {:.1f}× the ground truth's. On {} (the "
                     "per-frame chart) kcca has the lowest error of all methods on {:.0f}% of the {} frames.",
                     position_ranking(rows), k->m.jitter, k->m.jitter_truth > 0 ? k->m.jitter / k->m.jitter_truth : 0.0,
                     ce.name, ce.frames > 0 ? 100.0 * kcca_lowest / ce.frames : 0.0, ce.frames);
  }
  res.finding = f;
  return res;
}

// ---------------------------------------------------------------------------
// sparse-db (fig. 3.9/3.10): extrapolation from an 85-frame database.

namespace {

// `count` frames of a clip, evenly spaced by a whole stride s, as a clip of
// frame time s × the original (so velocities keep their units, cm/s).
motion::Clip subsample(const motion::Clip& c, int count, int& stride) {
  const int F = c.frame_count();
  stride = std::max(1, F / count);
  const int used = std::min(count, (F + stride - 1) / stride);
  const int first = (F - ((used - 1) * stride + 1)) / 2;  // centred in the clip
  motion::Clip out;
  out.skeleton = c.skeleton;
  out.frame_time = c.frame_time * stride;
  for (int i = 0; i < used; ++i) out.append(c.pose(first + i * stride));
  return out;
}

// Joints strictly below the pelvis joint (their local rotations do not hold
// the heading, so they compare across clips).
std::vector<int> joints_below(const motion::Skeleton& sk, int pelvis) {
  std::vector<int> out;
  for (int j = 0; j < sk.joint_count(); ++j) {
    if (j == pelvis) continue;
    for (int p = sk.joint(j).parent; p >= 0; p = sk.joint(p).parent)
      if (p == pelvis) {
        out.push_back(j);
        break;
      }
  }
  return out;
}

double mean_angle_deg(const motion::Quat* a, const motion::Quat* b, const std::vector<int>& joints) {
  double s = 0;
  for (int j : joints) s += motion::geodesic_angle(a[j], b[j]);
  return joints.empty() ? 0 : s / static_cast<double>(joints.size()) * 180.0 / kPi;
}

}  // namespace

ExperimentResult run_sparse_db_experiment(const ExperimentContext& ctx) {
  ExperimentResult res;
  // The thesis: 45 table-tennis + 40 boxing frames. Here the nearest content
  // types of the data: sword slashes (a swing) and punches (boxing).
  const std::array<std::pair<std::string, int>, 2> parts = {{{"slash", 45}, {"punch", 40}}};
  ClipSet set;
  std::vector<std::string> tests, sources;
  std::vector<int> strides;
  for (const auto& [type, count] : parts) {
    const auto src = std::find_if(ctx.db_files.begin(), ctx.db_files.end(), [&](const std::string& p) { return content_type(p) == type; });
    if (src == ctx.db_files.end())
      throw base::Error("sparse-db: no database clip of content type '" + type +
                          "' (a file named *_" + type + "_*.bvh outside the split) in " + ctx.data + "/mocap");
    int stride = 1;
    set.clips.push_back(subsample(motion::read_bvh_file(*src), count, stride));
    set.names.push_back(file_name(*src));
    set.frames += set.clips.back().frame_count();
    sources.push_back(file_name(*src));
    strides.push_back(stride);
    bool any = false;
    for (const auto& t : ctx.test_clips)
      if (content_type(t) == type) {
        tests.push_back(t);
        any = true;
      }
    if (!any) throw base::Error("sparse-db: the split has no held-out clip of content type '" + type + "' to test on");
  }
  const perf::MotionDatabase db = build_db(set, perf::FeatureWeights{}, "sparse-db", perf::KnnBackend::scan);
  perf::PipelineOptions base = ctx.pipeline;
  base.ik = false;  // thesis: "reconstructed without application of the inverse kinematics method"
  const auto variants = perf::method_variants(perf::all_methods(), base);
  const perf::EvalResult r = evaluate(ctx, db, tests, variants, "sparse-db", true);

  // The joints below the pelvis: each method's error there, and that of the
  // nearest database pose per frame (an oracle that knows the truth: the
  // best any method choosing a stored pose could do).
  const std::vector<int> below = joints_below(db.skeleton, db.site_joints[0]);
  double oracle = 0;
  long long oracle_frames = 0;
  for (const auto& ce : r.clips)
    for (int f = 0; f < ce.truth.frame_count(); ++f) {
      double best = 1e300;
      for (const auto& c : set.clips)
        for (int g = 0; g < c.frame_count(); ++g)
          best = std::min(best, mean_angle_deg(ce.truth.pose(f).rotations, c.pose(g).rotations, below));
      oracle += best;
      ++oracle_frames;
    }
  oracle = oracle_frames ? oracle / static_cast<double>(oracle_frames) : 0;
  Table t;
  t.extra_columns = {"angle_below_pelvis_deg", "db_frames", "ik_applied"};
  t.rows = rows_of(variants, r);
  for (Row& row : t.rows) {
    double a = 0;
    for (int j : below) a += row.m.joint_angle_deg[static_cast<std::size_t>(j)];
    a = below.empty() ? 0 : a / static_cast<double>(below.size());
    row.extra = {number(a, 4, "sparse-db " + row.label + " angle below the pelvis"), std::to_string(db.frames),
                 row.label == "ik" ? "1" : "0"};
  }
  write_table(ctx, "sparse-db.csv", t, res);
  angle_bar_chart(ctx, "sparse-db.png",
                  fmt::format("85-frame database, no IK: joint angle error ({} test frames)", r.test_frames), t.rows, res);

  // Poses (fig. 3.9): the truth overlaid with kcca, knn_blend and local_pca
  // at frames spread over the first test clip.
  {
    const perf::ClipEvaluation& ce = r.clips.front();
    const std::vector<std::string> shown = {"kcca", "knn_blend", "local_pca"};
    viz::FigureStrip strip;
    strip.title = "85-frame database, no IK: " + ce.name;
    strip.legend = {"ground truth"};
    std::vector<std::vector<motion::Vec3>> positions = {motion::joint_positions(ce.truth)};
    for (const auto& name : shown)
      for (std::size_t v = 0; v < variants.size(); ++v)
        if (variants[v].label == name) {
          strip.legend.push_back(name);
          positions.push_back(motion::joint_positions(ce.results[v]));
        }
    std::vector<int> parents;
    for (int j = 0; j < db.skeleton.joint_count(); ++j) parents.push_back(db.skeleton.joint(j).parent);
    const auto J = static_cast<std::size_t>(db.skeleton.joint_count());
    const int panels = 5;
    for (int p = 0; p < panels && ce.frames > 0; ++p) {
      const int f = ce.frames == 1 ? 0 : static_cast<int>(static_cast<long long>(p) * (ce.frames - 1) / (panels - 1));
      viz::FigurePanel panel;
      panel.label = fmt::format("frame {}", f);
      for (const auto& pos : positions) {
        viz::StickFigure fig;
        fig.parents = parents;
        fig.joints.assign(pos.begin() + static_cast<long>(static_cast<std::size_t>(f) * J),
                          pos.begin() + static_cast<long>(static_cast<std::size_t>(f + 1) * J));
        panel.figures.push_back(std::move(fig));
      }
      strip.panels.push_back(std::move(panel));
    }
    viz::write_figure_strip_png(strip, out_path(ctx, "sparse-db_poses.png"));
    res.files.push_back("sparse-db_poses.png");
  }

  const auto& rows = t.rows;
  std::string tests_text;
  for (const auto& c : r.clips) tests_text += (tests_text.empty() ? "" : " and ") + c.name;
  std::string f = fmt::format(
      "Extrapolation from an 85-frame database{} ({} frames of {}, every {} frame, and {} of {}, every {}), tested "
      "on the held-out {} ({} frames), every method without IK (the ik baseline is IK alone): by mean joint angle error "
      "{}.",
      quick_note(ctx), set.clips[0].frame_count(), sources[0], ordinal(strides[0]), set.clips[1].frame_count(), sources[1],
      ordinal(strides[1]), tests_text, r.test_frames, ranking(rows));
  const Row* k = find_row(rows, "kcca");
  if (k) {
    const int rank = rank_of(rows, *k);
    const Row* best_other = nullptr;
    for (const Row& row : rows)
      if (&row != k && (!best_other || row.m.mjae_deg < best_other->m.mjae_deg)) best_other = &row;
    f += fmt::format(" kcca is {} ({:+.2f}° against {}){}.", ordinal(rank), k->m.mjae_deg - best_other->m.mjae_deg,
                     best_other->label,
                     rank == 1 ? ", as in the thesis, where kernel CCA extrapolated best from the sparse database"
                               : ", unlike the thesis, where kernel CCA extrapolated best from the sparse database");
    const double k_below = std::stod(k->extra[0]);
    f += fmt::format(
        " On the joints below the pelvis kcca's error is {}; the nearest stored pose of each frame (an oracle that knows "
        "the truth) would have {}: kcca {} the best any choice among the 85 stored poses could do.",
        deg(k_below), deg(oracle), k_below < oracle ? "beats, i.e. extrapolates beyond," : "does not reach");
    f += " By joint position error (where only the ik baseline pins the limbs): " + position_ranking(rows) + ".";
  }
  res.finding = f;
  return res;
}

}  // namespace troupe::app

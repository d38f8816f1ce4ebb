// Per-frame cost of the post-processing of the performance-animation loop
// (thesis §3.4.3) on the real 22-joint Bandai skeleton:
//
//   ik/place_root+4_limbs   place the pelvis, then solve both arms and both
//                           legs to positions and orientations (one frame)
//   ik/one_limb             one LimbIkJob
//   filter/22_joints        one TemporalFilter::apply on 22 joints + root
//                           translation (steady state, history full),
//                           including the copy of the frame into the buffer
//
//   bench_ik_filter [benchmark flags] [BVH]
//
// BVH defaults to mocap/bandai1/dataset-1_walk_normal_001.bvh under
// $TROUPE_DATA, else under the project's default data folder
// (TROUPE_BENCH_DATA_DIR, set by CMake). The targets are the clip's own
// poses, applied to a pose whose limbs were turned 20° away, cycling
// through the frames so branch patterns stay realistic.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "motion/bvh.h"
#include "motion/clip.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"
#include "perf/temporal_filter.h"

using namespace troupe::motion;

namespace {

std::string g_bvh_path;

struct Frame {
  Pose perturbed;     // limbs turned away, pelvis displaced
  Transform hips;     // original global pelvis
  Transform ends[4];  // original global hands and feet
};

struct Fixture {
  Clip clip;
  int hips = -1;
  int chain[4][3] = {};
  std::vector<Frame> frames;
};

const Fixture& fixture() {
  static const Fixture fx = [] {
    Fixture f;
    f.clip = read_bvh_file(g_bvh_path);
    const Skeleton& s = f.clip.skeleton;
    f.hips = s.find("Hips");
    const char* names[4][3] = {{"UpperArm_L", "LowerArm_L", "Hand_L"},
                               {"UpperArm_R", "LowerArm_R", "Hand_R"},
                               {"UpperLeg_L", "LowerLeg_L", "Foot_L"},
                               {"UpperLeg_R", "LowerLeg_R", "Foot_R"}};
    for (int l = 0; l < 4; ++l)
      for (int k = 0; k < 3; ++k) f.chain[l][k] = s.find(names[l][k]);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < f.clip.frame_count(); ++i) {
      Frame fr;
      const PoseRef p = f.clip.pose(i);
      fr.perturbed.rotations.assign(p.rotations.begin(), p.rotations.end());
      fr.perturbed.translations.assign(p.translations.begin(), p.translations.end());
      const auto g = forward_kinematics(s, fr.perturbed.ref());
      fr.hips = g[static_cast<std::size_t>(f.hips)];
      for (int l = 0; l < 4; ++l) {
        fr.ends[l] = g[static_cast<std::size_t>(f.chain[l][2])];
        for (int k = 0; k < 2; ++k) {
          Quat& q = fr.perturbed.rotations[static_cast<std::size_t>(f.chain[l][k])];
          q = q * quat_from_axis_angle({n(rng), n(rng), n(rng)}, 20.0 * std::numbers::pi / 180.0);
        }
      }
      fr.perturbed.translations[0] += Vec3{5, 0, -3};
      f.frames.push_back(std::move(fr));
    }
    return f;
  }();
  return fx;
}

troupe::motion::LimbIkJob limb_job(const Fixture& f, Pose& pose, const Frame& fr, int limb) {
  troupe::motion::LimbIkJob job;
  job.skeleton = &f.clip.skeleton;
  job.rotations = pose.rotations;
  job.translations = pose.translations;
  job.upper = f.chain[limb][0];
  job.mid = f.chain[limb][1];
  job.end = f.chain[limb][2];
  job.target_position = fr.ends[limb].translation;
  job.use_target_orientation = true;
  job.target_orientation = fr.ends[limb].rotation;
  return job;
}

void BM_PlaceRootAndFourLimbs(benchmark::State& state) {
  const Fixture& f = fixture();
  // One working pose per frame. After the first pass the poses are solved;
  // re-solving costs the same (no early exit), so nothing is reset between
  // iterations and no copy is timed.
  std::vector<Pose> poses;
  for (const auto& fr : f.frames) poses.push_back(fr.perturbed);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % f.frames.size();
    const Frame& fr = f.frames[k];
    Pose& pose = poses[k];
    benchmark::DoNotOptimize(troupe::motion::place_root(f.clip.skeleton, pose.rotations, pose.translations, f.hips,
                                                        fr.hips.translation, fr.hips.rotation));
    for (int l = 0; l < 4; ++l) benchmark::DoNotOptimize(limb_job(f, pose, fr, l).Run());
    benchmark::ClobberMemory();
  }
}

void BM_OneLimb(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<Pose> poses;
  for (const auto& fr : f.frames) poses.push_back(fr.perturbed);
  std::size_t i = 0;
  for (auto _ : state) {
    // Re-solving a solved pose costs the same (no early exit), so no reset.
    const std::size_t k = i++ % f.frames.size();
    benchmark::DoNotOptimize(limb_job(f, poses[k], f.frames[k], 2).Run());
    benchmark::ClobberMemory();
  }
}

void BM_FilterStep(benchmark::State& state) {
  const Fixture& f = fixture();
  const int J = f.clip.joint_count();
  troupe::perf::TemporalFilter filter;
  filter.reset(J, true);
  std::vector<Quat> y(static_cast<std::size_t>(J));
  Vec3 t;
  std::size_t i = 0;
  for (auto _ : state) {
    // The filter works in place, so each step copies the frame's 22
    // rotations in first (a few ns, included).
    const PoseRef p = f.clip.pose(static_cast<int>(i++ % f.frames.size()));
    std::copy(p.rotations.begin(), p.rotations.end(), y.begin());
    t = p.translations[0];
    benchmark::DoNotOptimize(filter.apply(y, &t));
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK(BM_PlaceRootAndFourLimbs)->Name("ik/place_root+4_limbs");
BENCHMARK(BM_OneLimb)->Name("ik/one_limb");
BENCHMARK(BM_FilterStep)->Name("filter/22_joints");

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (argc > 2) {
    std::fprintf(stderr, "usage: bench_ik_filter [benchmark flags] [BVH]\n");
    return 2;
  }
  if (argc == 2) {
    g_bvh_path = argv[1];
  } else {
    const char* e = std::getenv("TROUPE_DATA");
    const std::string data = e != nullptr && *e != '\0' ? e : TROUPE_BENCH_DATA_DIR;
    g_bvh_path = data + "/mocap/bandai1/dataset-1_walk_normal_001.bvh";
  }
  try {
    fixture();
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_ik_filter: %s\n", ex.what());
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// The sensors experiment's vocabulary (spec_sensors.cpp): subsets of the
// default layout's five sensors as bit masks, the kinds of motion of fig. 3.6,
// the measured subsets read from its tables, and its finding.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "perf/experiments/context.h"
#include "perf/experiments/spec.h"

namespace troupe::perf::experiments {

constexpr int kSensors = 5;  // the default layout's

// A subset: bit i set = sensor i of the default layout.
using Mask = unsigned;
constexpr Mask kAll = (1u << kSensors) - 1;
constexpr Mask kPelvis = 1u, kHands = 2u | 4u, kRightHand = 4u, kAnkles = 8u | 16u;

int count_of(Mask m);
std::string label_of(Mask m);               // "PEL+LH+RH"
Mask mask_of(const std::string& label);     // the inverse of label_of; 0 for an unknown name
std::vector<std::string> names_of(Mask m);  // the layout's site names: "pelvis", "hand_l", ...

// The kinds of motion the thesis's fig. 3.6 looks at, by content type.
enum Motion : int { kWalking = 0, kStriking, kMotions };
inline constexpr std::array<const char*, kMotions> kMotionNames = {"walking", "striking"};
int motion_of(const std::string& file);  // walk*: walking, punch and slash: striking, else -1

struct SubsetResult {
  Mask mask = 0;
  std::string label;
  int count = 0;
  double mjae_deg = 0, mpjpe_cm = 0;
  // Per kind of motion: frame-weighted errors over its clips.
  std::array<double, kMotions> motion_mjae{}, motion_mpjpe{};
  std::array<long long, kMotions> motion_frames{};
  std::array<long long, kMotions> motion_clips{};
};

// The subsets as measured: sensors.csv's rows (tables[0]) with their rows of sensors_motions.csv (tables[1]).
std::vector<SubsetResult> subset_results(const Outcome& o);

// The paragraph of finding.md; `database` says which clips each database holds.
std::string sensors_finding(const std::vector<SubsetResult>& rs, const Context& ctx, const Outcome& o,
                            const std::string& database);

}  // namespace troupe::perf::experiments

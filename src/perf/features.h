// Per-frame features of the sensor sites (thesis §3.4.1, eq. 3.2), in the
// body frame: position p, orientation q, velocity v, angular velocity ω,
// acceleration a and angular acceleration α of each site. Derivatives are
// backward differences over the previous frames (the only ones a realtime
// system has), the same for the database and for live input.
//
// Two vectors are made from them:
//   query  (#D floats): for the k-NN index, each feature type scaled by
//          sqrt(c_type)/σ_type (σ_type: its RMS spread over the database), so
//          the squared distance is eq. 3.2 with comparable units;
//   input  (7n doubles): the local model's input x, body-frame positions in
//          metres and quaternions, hemisphere-aligned to per-site references.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "motion/vec.h"
#include "perf/sensor_layout.h"

namespace troupe::perf {

enum FeatureType : int {
  kPosition = 0,
  kOrientation,
  kVelocity,
  kAngularVelocity,
  kAcceleration,
  kAngularAcceleration
};
inline constexpr int kFeatureTypes = 6;
inline constexpr std::array<int, kFeatureTypes> kFeatureWidth = {3, 4, 3, 3, 3, 3};
inline constexpr std::array<const char*, kFeatureTypes> kFeatureNames = {
    "position", "orientation", "velocity", "angular_velocity", "acceleration", "angular_acceleration"};

struct FeatureWeights {
  // c_p, c_q, c_v, c_ω, c_a, c_α of eq. 3.2. Position and orientation at
  // equal weight: 0.55° lower joint angle error on the default split than
  // the thesis's first setting p=0.6,q=0.2,v=0.2 (`troupe perf experiment
  // features`, docs/perf-experiments.md).
  std::array<double, kFeatureTypes> c = {1, 1, 0, 0, 0, 0};
};

// Parses "p=0.6,q=0.2,v=0.2" (keys p q v w a e); throws base::Error.
FeatureWeights parse_feature_weights(const std::string& text);
std::string feature_weights_text(const FeatureWeights& w);

// One site's kinematics in the body frame: cm, cm/s, cm/s²; rad/s, rad/s².
struct SiteKinematics {
  motion::Vec3 p;
  motion::Quat q;
  motion::Vec3 v, w, a, e;
};

// Turns each frame's character-space joint transforms of the n sites into
// body-frame kinematics. Site 0 anchors the body frame. Stateful (keeps the previous
// two frames); reset() at the start of a clip or stream.
class KinematicsTracker {
 public:
  void reset(int sites);
  // sites: #n world transforms; dt: seconds since the previous frame.
  // Writes #n kinematics to out. Returns how many frames have been seen
  // since reset (derivatives are complete from the third on).
  int update(const motion::Transform* sites, double dt, SiteKinematics* out);
  int sites() const { return n_; }

 private:
  int n_ = 0;
  int seen_ = 0;
  std::array<motion::Vec3, kMaxSensors> prev_p_{};  // world positions at t−1
  std::array<motion::Vec3, kMaxSensors> prev_v_{};  // world velocities at t−1
  std::array<motion::Quat, kMaxSensors> prev_q_{};  // world orientations at t−1
  std::array<motion::Vec3, kMaxSensors> prev_w_{};  // local angular velocities at t−1
};

// Normalisation and layout of the two vectors, fixed when a database is built.
struct FeatureSpace {
  int sites = 0;
  FeatureWeights weights;
  std::array<double, kFeatureTypes> sigma = {1, 1, 1, 1, 1, 1};  // RMS spread of each type over the database
  std::vector<motion::Quat> reference;                           // #n hemisphere references for q
  double input_position_scale = 0.01;                            // cm → m for the model input

  // Feature types with c > 0, in order: the query holds, per site, those
  // types' components.
  int query_dim() const;
  int input_dim() const { return 7 * sites; }
  void query(const SiteKinematics* k, float* out) const;   // #query_dim
  void input(const SiteKinematics* k, double* out) const;  // #7n
};

}  // namespace troupe::perf

// Smoothing of the model's pose before IK: a One Euro filter (Casiez,
// Roussel & Vogel, CHI 2012) on every joint's local rotation.
//
// Why: the local model is refitted every frame on the nearest database
// frames; when one neighbour leaves the set and another enters, the
// prediction steps a little. Those steps are small in angle but arrive at
// the frame rate, so the jerk of the joints (the evaluation's jitter) grows
// well above that of natural motion even with perfect sensors. The One Euro
// filter removes such steps while the joint is slow (cutoff min_cutoff_hz)
// and opens as it turns faster (cutoff + beta·ω), so fast motion keeps
// little lag. IK runs after it, so the limbs with sensors stay pinned.
//
// Per joint j and frame t (dt seconds), with q̂ the filtered rotation:
//   ω_t  = low-pass(angle(q̂_{t−1}, q_t) / dt, derivative_cutoff_hz)   rad/s
//   q̂_t  = slerp(q̂_{t−1}, q_t, a(min_cutoff_hz + beta·ω_t))
//   a(f) = 1 / (1 + 1/(2π f dt))
//
// A constant input is a fixed point; the first frame passes through. State
// is sized by reset(); apply() does not allocate.
#pragma once

#include <span>
#include <vector>

#include "motion/quat.h"

namespace troupe::perf {

struct PoseSmoothingOptions {
  bool enabled = true;
  double min_cutoff_hz = 1.0;         // cutoff of a joint at rest, Hz
  double beta = 0.3;                  // cutoff growth, Hz per rad/s of the joint's angular speed
  double derivative_cutoff_hz = 1.0;  // low-pass of the angular speed estimate, Hz
};

class PoseSmoother {
 public:
  // Forgets the history, sizes the state for #J joints (allocates).
  void reset(int joint_count);
  // In place: #J unit quaternions; dt seconds (> 0). Returns false (writing
  // nothing) when rotations.size() differs from reset()'s #J or dt is not
  // positive.
  bool apply(std::span<motion::Quat> rotations, double dt, const PoseSmoothingOptions& options);

 private:
  struct Joint {
    motion::Quat q;  // filtered rotation
    double w = 0;    // filtered angular speed, rad/s
  };
  std::vector<Joint> joints_;  // #J
  bool primed_ = false;
};

}  // namespace troupe::perf

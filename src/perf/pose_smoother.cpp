#include "perf/pose_smoother.h"

#include <cmath>

namespace troupe::perf {

namespace {

// Smoothing factor of a first-order low-pass with this cutoff at step dt.
double low_pass_alpha(double cutoff_hz, double dt) {
  constexpr double kTwoPi = 6.283185307179586;
  const double tau = 1.0 / (kTwoPi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

}  // namespace

void PoseSmoother::reset(int joint_count) {
  joints_.assign(static_cast<std::size_t>(joint_count > 0 ? joint_count : 0), Joint{});
  primed_ = false;
}

bool PoseSmoother::apply(std::span<motion::Quat> rotations, double dt, const PoseSmoothingOptions& o) {
  if (rotations.size() != joints_.size() || !(dt > 0) || !std::isfinite(dt)) return false;
  if (!o.enabled) return true;
  if (!primed_) {
    for (std::size_t j = 0; j < rotations.size(); ++j) joints_[j] = {rotations[j], 0};
    primed_ = true;
    return true;
  }
  const double a_d = low_pass_alpha(o.derivative_cutoff_hz, dt);
  for (std::size_t j = 0; j < rotations.size(); ++j) {
    Joint& s = joints_[j];
    if (!motion::is_finite(rotations[j])) {  // a missing joint: hold
      rotations[j] = s.q;
      continue;
    }
    const motion::Quat q = motion::align_hemisphere(rotations[j], s.q);
    const double w = motion::geodesic_angle(s.q, q) / dt;
    s.w += (w - s.w) * a_d;
    const double a = low_pass_alpha(o.min_cutoff_hz + o.beta * s.w, dt);
    s.q = motion::normalized(motion::slerp(s.q, q, a));
    rotations[j] = s.q;
  }
  return true;
}

}  // namespace troupe::perf

#include "perf/sensor_smoother.h"

#include <algorithm>
#include <cmath>

#include "motion/quat.h"

namespace troupe::perf {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// Smoothing factor of a first-order low-pass with this cutoff at step dt.
double alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (kTwoPi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

}  // namespace

void SensorSmoother::reset(int sensors) {
  n_ = std::clamp(sensors, 0, kMaxSensors);
  for (auto& s : stages_) s = {};
}

void SensorSmoother::apply(motion::Transform* sensors, double dt, const SmoothingOptions& o) {
  if (!o.enabled || !(dt > 0)) return;
  const int stages = std::clamp(o.stages, 1, 2);
  const double a_d = alpha(o.derivative_cutoff_hz, dt);
  for (int i = 0; i < n_; ++i) {
    motion::Vec3 p = sensors[i].translation;
    motion::Quat q = sensors[i].rotation;
    for (int k = 0; k < stages; ++k) {
      Stage& s = stages_[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      if (!s.primed) {
        s = {true, p, {}, q, 0};
        continue;
      }
      // Position: speed-adaptive cutoff from the filtered velocity.
      const motion::Vec3 v = (p - s.p) / dt;
      s.dp = s.dp + (v - s.dp) * a_d;
      const double a_p = alpha(o.min_cutoff_hz + o.beta * motion::norm(s.dp), dt);
      s.p = s.p + (p - s.p) * a_p;
      // Orientation: the same on the angular speed, slerp toward the input.
      const motion::Quat qa = motion::align_hemisphere(q, s.q);
      const double w = motion::geodesic_angle(s.q, qa) / dt;
      s.w = s.w + (w - s.w) * a_d;
      const double a_q = alpha(o.min_cutoff_rot_hz + o.beta_rot * s.w, dt);
      s.q = motion::slerp(s.q, qa, a_q);
      p = s.p;
      q = s.q;
    }
    sensors[i].translation = p;
    sensors[i].rotation = q;
  }
}

}  // namespace troupe::perf

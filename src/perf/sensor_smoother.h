// Smoothing of calibrated sensor readings before they drive features and IK:
// a One Euro filter (Casiez, Roussel & Vogel, CHI 2012) per sensor, on
// position and orientation. At low speed its cutoff is low (tracker noise,
// ~0.5 cm and ~1° here, disappears); at high speed it rises with the speed
// (little lag on fast punches). Two cascaded stages give a second-order
// roll-off, which is what keeps the jerk of the output near natural motion:
// white noise differentiated three times is dominated by its highest
// frequencies.
#pragma once

#include <array>

#include "motion/vec.h"
#include "perf/sensor_layout.h"

namespace troupe::perf {

struct SmoothingOptions {
  bool enabled = true;
  double min_cutoff_hz = 1.5;      // cutoff at rest
  double beta = 0.1;               // cutoff growth per cm/s of speed (Hz·s/cm)
  double min_cutoff_rot_hz = 1.5;  // the same for orientations
  double beta_rot = 1.0;           // Hz per rad/s
  double derivative_cutoff_hz = 1.0;
  int stages = 2;                  // cascaded filters: 1 or 2
};

class SensorSmoother {
 public:
  void reset(int sensors);
  // In place: #n transforms (position cm, orientation); dt seconds.
  void apply(motion::Transform* sensors, double dt, const SmoothingOptions& options);

 private:
  struct Stage {
    bool primed = false;
    motion::Vec3 p, dp;         // filtered position, filtered velocity (cm/s)
    motion::Quat q;             // filtered orientation
    double w = 0;               // filtered angular speed (rad/s)
  };
  int n_ = 0;
  std::array<std::array<Stage, 2>, kMaxSensors> stages_{};
};

}  // namespace troupe::perf

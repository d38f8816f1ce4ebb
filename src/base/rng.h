// Seeded random numbers that are the same with every standard library:
// std::mt19937_64's bits (specified by the standard) mapped to uniform and
// normal numbers by our own formulas (the standard's distributions are
// not specified bit for bit).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "base/math.h"

namespace troupe::base {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  // [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box–Muller, one of the pair).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace troupe::base

// The one clock troupe times work with: monotonic, milliseconds as double.
#pragma once

#include <chrono>

namespace troupe::base {

using Clock = std::chrono::steady_clock;

// Milliseconds from `a` to `b`.
inline double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Milliseconds elapsed since `t0`.
inline double ms_since(Clock::time_point t0) { return ms_between(t0, Clock::now()); }

// Seconds elapsed since `t0`.
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace troupe::base

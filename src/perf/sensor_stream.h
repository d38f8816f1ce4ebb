// Streams of 6-DOF sensor readings, and their CSV file format.
//
// CSV (one row per sensor per frame, rows of a frame together, frames in
// time order; a header line is required):
//
//   time,sensor,px,py,pz,qw,qx,qy,qz,valid
//   0.000000,pelvis,12.5,93.1,-8.0,0.7071,0,0.7071,0,1
//
// time in seconds, position in cm, orientation as a unit quaternion, valid 1
// or 0 (a sensor the tracker lost). A NaN or infinite value makes that
// sample invalid (it is kept, flagged, and never reaches a pose). Every frame
// must list every sensor named in the first frame, once.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/vec.h"

namespace troupe::perf {

struct SensorSample {
  motion::Vec3 position;     // cm
  motion::Quat orientation;  // unit
  bool valid = true;
};

struct SensorStream {
  std::vector<std::string> names;     // #n sensors
  std::vector<double> times;          // #F seconds, strictly increasing
  std::vector<SensorSample> samples;  // #F·#n, frame-major

  int sensor_count() const { return static_cast<int>(names.size()); }
  int frame_count() const { return static_cast<int>(times.size()); }
  // Frame f's #n samples, in layout order.
  std::span<const SensorSample> frame(int f) const {
    return std::span(samples).subspan(static_cast<std::size_t>(f) * names.size(), names.size());
  }
  std::span<SensorSample> frame(int f) {
    return std::span(samples).subspan(static_cast<std::size_t>(f) * names.size(), names.size());
  }
  // Index of a sensor by name, or −1.
  int find(std::string_view name) const;
};

// The readings at time t (seconds), interpolated between the frames around
// it (positions linearly, orientations by slerp), as a tracker sampling at
// another rate would give them; before the first frame or after the last,
// that frame's. A sample is invalid when either frame's is. Returns false
// (writing nothing) when `out` does not hold #n samples or the stream is empty.
bool sample_stream_at(const SensorStream& stream, double t, std::span<SensorSample> out);

// Throws base::ParseError (file, line, what was expected) for a missing
// header, a wrong column count, a non-numeric field, a frame that lacks or
// repeats a sensor, or time that does not increase.
SensorStream parse_sensor_csv(std::string_view text, const std::string& source_name);
SensorStream read_sensor_csv(const std::string& path);
std::string sensor_csv(const SensorStream& stream);
void write_sensor_csv(const SensorStream& stream, const std::string& path);  // atomic

}  // namespace troupe::perf

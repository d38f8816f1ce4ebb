#include "perf/sensor_stream.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"
#include "motion/quat.h"

namespace troupe::perf {

using base::ParseError;

int SensorStream::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

constexpr const char* kHeader = "time,sensor,px,py,pz,qw,qx,qy,qz,valid";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// A numeric field; "nan"/"inf" (any case) give NaN so the sample is flagged invalid.
bool field_number(std::string_view t, double& v) {
  if (base::parse_finite_double(t, v)) return true;
  std::string low(t);
  for (auto& c : low) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (low == "nan" || low == "-nan" || low == "inf" || low == "-inf" || low == "+inf") {
    v = NAN;
    return true;
  }
  return false;
}

}  // namespace

SensorStream parse_sensor_csv(std::string_view text, const std::string& name) {
  static const char* kColumns[10] = {"time", "sensor", "px", "py", "pz", "qw", "qx", "qy", "qz", "valid"};
  SensorStream s;
  long line = 0;
  std::size_t pos = 0;
  bool header = false;
  bool first_frame_done = false;
  double frame_time = NAN;
  std::vector<bool> seen;  // sensors seen in the current frame (after the first)
  int seen_count = 0;
  long frame_line = 0;  // the last row of the current frame
  auto close_frame = [&](long at) {
    if (!first_frame_done) return;
    if (seen_count != s.sensor_count()) {
      std::string missing;
      for (int i = 0; i < s.sensor_count(); ++i)
        if (!seen[static_cast<std::size_t>(i)])
          missing += (missing.empty() ? "" : ", ") + s.names[static_cast<std::size_t>(i)];
      throw base::ParseError(name, at,
                             "frame at time " + std::to_string(s.times.back()) + " lacks sensor(s) " + missing);
    }
  };
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view l = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line;
    if (l.empty() || l.front() == '#') continue;
    if (!header) {
      std::string compact;
      for (char c : l)
        if (c != ' ' && c != '\t') compact += c;
      if (compact != kHeader) throw base::ParseError(name, line, std::string("expected the header '") + kHeader + "'");
      header = true;
      continue;
    }
    std::string_view f[11];
    std::size_t n = 0, start = 0;
    for (std::size_t i = 0; i <= l.size(); ++i) {
      if (i == l.size() || l[i] == ',') {
        if (n < 11) f[n] = trim(l.substr(start, i - start));
        ++n;
        start = i + 1;
      }
    }
    if (n != 10) throw base::ParseError(name, line, "expected 10 comma-separated fields, got " + std::to_string(n));
    double v[10] = {};
    for (int i = 0; i < 10; ++i) {
      if (i == 1) continue;
      if (!field_number(f[i], v[i]))
        throw base::ParseError(
            name, line, std::string("expected a number for ") + kColumns[i] + ", got " + base::quote_token(f[i]));
    }
    if (!std::isfinite(v[0])) throw base::ParseError(name, line, "expected a finite time");
    // Bounds far beyond any capture, near enough that velocities and accelerations stay finite.
    if (std::fabs(v[0]) > 1e7)
      throw base::ParseError(name, line, "expected a time within ±1e7 s, got " + base::quote_token(f[0]));
    for (int i = 2; i < 5; ++i)
      if (std::isfinite(v[i]) && std::fabs(v[i]) > 1e7)
        throw base::ParseError(
            name, line, std::string("expected ") + kColumns[i] + " within ±1e7 cm, got " + base::quote_token(f[i]));
    if (f[1].empty()) throw base::ParseError(name, line, "expected a sensor name");
    if (!(v[9] == 0 || v[9] == 1))
      throw base::ParseError(name, line, "expected valid to be 0 or 1, got " + base::quote_token(f[9]));
    const std::string sensor(f[1]);

    const bool new_frame = s.times.empty() || v[0] != frame_time;
    if (new_frame) {
      if (!s.times.empty() && !(v[0] > frame_time))
        throw base::ParseError(
            name, line,
            "time " + std::string(f[0]) + " does not increase (previous frame at " + std::to_string(frame_time) + ")");
      if (!s.times.empty() && v[0] - frame_time < 1e-6)
        throw base::ParseError(name, line,
                               "time " + std::string(f[0]) + " is less than a microsecond after the previous frame");
      if (!s.times.empty()) {
        close_frame(frame_line);
        first_frame_done = true;
      }
      frame_time = v[0];
      s.times.push_back(v[0]);
      if (first_frame_done) {
        s.samples.resize(s.samples.size() + s.names.size());
        seen.assign(s.names.size(), false);
        seen_count = 0;
      }
    }
    SensorSample sample;
    sample.position = {v[2], v[3], v[4]};
    sample.orientation = {v[5], v[6], v[7], v[8]};
    const double qn = motion::norm(sample.orientation);
    sample.valid = v[9] == 1 && motion::is_finite(sample.position) && motion::is_finite(sample.orientation) &&
                   std::fabs(qn - 1.0) < 0.05;
    if (sample.valid)
      sample.orientation = motion::normalized(sample.orientation);
    else
      sample.orientation = motion::Quat::identity(), sample.position = {};

    frame_line = line;
    if (!first_frame_done) {
      if (s.find(sensor) >= 0)
        throw base::ParseError(name, line, "sensor '" + sensor + "' appears twice in the first frame");
      if (s.sensor_count() >= 64) throw base::ParseError(name, line, "more than 64 sensors");
      s.names.push_back(sensor);
      s.samples.push_back(sample);
    } else {
      const int k = s.find(sensor);
      if (k < 0) throw base::ParseError(name, line, "sensor '" + sensor + "' is not among the first frame's sensors");
      if (seen[static_cast<std::size_t>(k)])
        throw base::ParseError(name, line,
                               "sensor '" + sensor + "' appears twice in the frame at time " + std::string(f[0]));
      seen[static_cast<std::size_t>(k)] = true;
      ++seen_count;
      s.samples[s.samples.size() - s.names.size() + static_cast<std::size_t>(k)] = sample;
    }
  }
  if (!header) throw base::ParseError(name, 0, std::string("empty file: expected the header '") + kHeader + "'");
  if (s.times.empty()) throw base::ParseError(name, 0, "no sensor rows after the header");
  close_frame(frame_line);
  return s;
}

SensorStream read_sensor_csv(const std::string& path) { return parse_sensor_csv(base::read_file(path), path); }

bool sample_stream_at(const SensorStream& s, double t, std::span<SensorSample> out) {
  if (out.size() != s.names.size() || s.times.empty() || s.samples.size() != s.times.size() * s.names.size())
    return false;
  if (!(t > s.times.front()) || t >= s.times.back()) {  // NaN: the first frame
    const auto frame = s.frame(t >= s.times.back() ? s.frame_count() - 1 : 0);
    std::copy(frame.begin(), frame.end(), out.begin());
    return true;
  }
  const auto upper = std::upper_bound(s.times.begin(), s.times.end(), t);
  const int f1 = static_cast<int>(upper - s.times.begin()), f0 = f1 - 1;
  const double t0 = s.times[static_cast<std::size_t>(f0)], t1 = s.times[static_cast<std::size_t>(f1)];
  const double u = (t - t0) / (t1 - t0);  // in [0, 1): times increase strictly
  const auto a = s.frame(f0), b = s.frame(f1);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (u == 0) {
      out[i] = a[i];
    } else if (!a[i].valid || !b[i].valid) {
      out[i] = {a[i].position, a[i].orientation, false};
    } else {
      out[i] = {a[i].position + (b[i].position - a[i].position) * u,
                motion::slerp(a[i].orientation, b[i].orientation, u), true};
    }
  }
  return true;
}

std::string sensor_csv(const SensorStream& s) {
  std::string out = std::string(kHeader) + "\n";
  char buf[256];
  for (int f = 0; f < s.frame_count(); ++f) {
    const std::span<const SensorSample> row = s.frame(f);
    for (int i = 0; i < s.sensor_count(); ++i) {
      const auto& x = row[i];
      std::snprintf(buf, sizeof buf, "%.6f,%s,%.4f,%.4f,%.4f,%.7f,%.7f,%.7f,%.7f,%d\n",
                    s.times[static_cast<std::size_t>(f)], s.names[static_cast<std::size_t>(i)].c_str(), x.position.x,
                    x.position.y, x.position.z, x.orientation.w, x.orientation.x, x.orientation.y, x.orientation.z,
                    x.valid ? 1 : 0);
      out += buf;
    }
  }
  return out;
}

void write_sensor_csv(const SensorStream& stream, const std::string& path) {
  base::write_file_atomic(path, sensor_csv(stream));
}

}  // namespace troupe::perf

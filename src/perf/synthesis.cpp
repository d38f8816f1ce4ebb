#include "perf/synthesis.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "base/error.h"
#include "base/math.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "perf/t_pose.h"

namespace troupe::perf {

using motion::Quat;
using motion::Vec3;

namespace {

constexpr double kDeg = base::kRadPerDeg;

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double l = motion::norm(v);
    if (l > 1e-6) return v / l;
  }
}

}  // namespace

SynthesizedPerformance synthesize_performance(const motion::Clip& clip, const SensorLayout& layout,
                                              const motion::Pose& calibration_pose, const PerformerOptions& o,
                                              double units_per_metre) {
  const auto joints = layout.joint_indices(clip.skeleton);
  const int n = layout.size();
  const int J = clip.joint_count();
  if (static_cast<int>(calibration_pose.rotations.size()) != J)
    throw base::Error("synthesis: the calibration pose has " + std::to_string(calibration_pose.rotations.size()) +
                      " joints, the clip " + std::to_string(J));
  if (!(o.scale > 0)) throw base::Error("synthesis: performer scale must be positive");
  if (!(units_per_metre > 0) || !std::isfinite(units_per_metre))
    throw base::Error("synthesis: units per metre must be a positive number");
  const double cm = units_per_metre / 100;  // the clip's units in a centimetre
  std::mt19937_64 rng(o.seed);
  std::mt19937_64 mounting_rng(o.seed ^ 0x6d6f756e74696e67ull);  // the mounting hold's noise
  std::normal_distribution<double> mounting_gauss(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);

  SynthesizedPerformance out;
  // Truth: the calibration hold, then the clip.
  out.truth.skeleton = clip.skeleton;
  out.truth.frame_time = clip.frame_time;
  for (int f = 0; f < o.calibration_frames; ++f) out.truth.append(calibration_pose.ref());
  if (o.mounting_frames > 0) {
    const motion::Pose mounting = make_mounting_pose(clip.skeleton, calibration_pose, joints);
    for (int f = 0; f < o.mounting_frames; ++f) out.truth.append(mounting.ref());
  }
  const int holds = o.calibration_frames + std::max(0, o.mounting_frames);
  for (int f = 0; f < clip.frame_count(); ++f) out.truth.append(clip.pose(f));
  const int F = out.truth.frame_count();

  // The performer's mounting of each sensor: the layout's mount composed with
  // a random error.
  for (int i = 0; i < n; ++i) {
    const auto& site = layout.sites[static_cast<std::size_t>(i)];
    out.mount_rotation.push_back(site.rotation *
                                 motion::quat_from_axis_angle(random_unit(rng), o.mount_rotation_deg * kDeg));
    out.mount_offset.push_back(site.offset + random_unit(rng) * o.mount_offset_cm * cm);
  }
  std::vector<Vec3> drift_dir(static_cast<std::size_t>(n));
  std::vector<double> drift_sign(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    drift_dir[static_cast<std::size_t>(i)] = random_unit(rng);
    drift_sign[static_cast<std::size_t>(i)] = uniform(rng) < 0.5 ? -1.0 : 1.0;
  }

  const Quat room = motion::quat_from_axis_angle({0, 1, 0}, o.heading_deg * kDeg);
  out.stream.names = layout.names();
  out.stream.times.resize(static_cast<std::size_t>(F));
  out.stream.samples.resize(static_cast<std::size_t>(F) * static_cast<std::size_t>(n));
  std::vector<int> dropout_left(static_cast<std::size_t>(n), 0);
  const double dt = clip.frame_time;
  std::vector<motion::Transform> globals(static_cast<std::size_t>(J));
  motion::ForwardKinematicsJob fk;
  fk.skeleton = &out.truth.skeleton;
  fk.output = globals;
  for (int f = 0; f < F; ++f) {
    const double t = f * dt;
    out.stream.times[static_cast<std::size_t>(f)] = t;
    fk.pose = out.truth.pose(std::max(0, f - o.latency_frames));
    if (!fk.Run()) throw base::Error("synthesis: frame " + std::to_string(f) + " of the clip is not finite");
    const std::span<SensorSample> row = out.stream.frame(f);
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const motion::Transform& g = globals[static_cast<std::size_t>(joints[ui])];
      // Sensor in character space, then in the room: scaled about the origin,
      // turned by the room heading, moved by the room offset.
      const Vec3 p_char = g.apply(out.mount_offset[ui]);
      const Quat q_char = g.rotation * out.mount_rotation[ui];
      Vec3 p = motion::rotate(room, p_char * o.scale) + o.room_offset * cm;
      Quat q = room * q_char;
      // Drift and noise.
      p += drift_dir[ui] * (o.drift_cm_per_s * cm * t);
      q = motion::quat_from_axis_angle({0, 1, 0}, drift_sign[ui] * o.drift_deg_per_s * kDeg * t) * q;
      // The mounting hold draws its noise from a stream of its own, so that
      // the performance after it is the same draw with or without it.
      const bool mounting_frame = f >= o.calibration_frames && f < holds;
      std::mt19937_64& engine = mounting_frame ? mounting_rng : rng;
      std::normal_distribution<double>& normal = mounting_frame ? mounting_gauss : gauss;
      const auto draw = [&] { return normal(engine); };
      p += Vec3{draw(), draw(), draw()} * (o.position_noise_cm * cm);
      const double s = 0.5 * o.orientation_noise_deg * kDeg;
      q = motion::normalized(motion::oplus(q, Vec3{draw(), draw(), draw()} * s));
      // Dropouts: a Poisson process of losses with exponential lengths;
      // never during the calibration holds.
      bool valid = true;
      if (f >= holds && o.dropouts_per_s > 0) {
        if (dropout_left[ui] == 0 && uniform(rng) < o.dropouts_per_s * dt) {
          std::exponential_distribution<double> len(dt / std::max(o.dropout_mean_s, dt));
          dropout_left[ui] = 1 + static_cast<int>(len(rng));
        }
        if (dropout_left[ui] > 0) {
          --dropout_left[ui];
          valid = false;
        }
      }
      row[i] = valid ? SensorSample{p, q, true} : SensorSample{{}, Quat::identity(), false};
    }
  }
  return out;
}

}  // namespace troupe::perf

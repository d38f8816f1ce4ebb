#include "perf/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "base/error.h"
#include "base/math.h"
#include "base/stats.h"
#include "motion/quat.h"

#include <Eigen/QR>

namespace troupe::perf {

using motion::Quat;
using motion::Vec3;

namespace {
// The least horizontal spread of the sensors (Σ of squared horizontal
// distances to their centroid, cm²), per sensor, from which the heading
// comes from their positions rather than their orientations. The position
// fit's heading error falls as 1/√spread, the orientations' (the mean of the
// sensors' mounting errors) as 1/√n. Measured with the evaluation protocol's
// performer (sensors strapped 2 cm and 10° off their joints), the two are
// equal near 80·n cm²: the pelvis with the ankles (~50 cm² in a T-pose with
// the feet together) is 7° off from positions, 3° from orientations; the
// five sensors (~6,400 cm²) 0.6° from positions, 1.9° from orientations.
constexpr double kMinHeadingSpreadPerSensor = 80.0;

// The mean reading of each sensor (#n) over frames [first, first + count).
struct HoldMeans {
  std::vector<Vec3> position;
  std::vector<Quat> orientation;
};
HoldMeans mean_readings(const SensorStream& stream, int first, int count) {
  const int n = stream.sensor_count();
  HoldMeans out;
  out.position.resize(static_cast<std::size_t>(n));
  out.orientation.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Vec3 sum;
    Quat qsum{0, 0, 0, 0};
    int used = 0;
    Quat ref;
    for (int f = first; f < first + count; ++f) {
      const SensorSample& s = stream.frame(f)[i];
      if (!s.valid) continue;
      if (used == 0) ref = s.orientation;
      sum += s.position;
      qsum = qsum + motion::align_hemisphere(s.orientation, ref);
      ++used;
    }
    if (used == 0)
      throw base::Error("calibration: sensor '" + stream.names[static_cast<std::size_t>(i)] +
                        "' is invalid during the whole calibration hold");
    out.position[static_cast<std::size_t>(i)] = sum / used;
    out.orientation[static_cast<std::size_t>(i)] = motion::normalized(qsum);
  }
  return out;
}

void check_hold(const SensorStream& stream, int first, int count, std::size_t targets) {
  const int n = stream.sensor_count();
  if (targets != static_cast<std::size_t>(n))
    throw base::Error("calibration: the stream has " + std::to_string(n) + " sensors, the layout " +
                      std::to_string(targets));
  if (first < 0 || count < 1 || first + count > stream.frame_count())
    throw base::Error("calibration: frames [" + std::to_string(first) + ", " + std::to_string(first + count) +
                      ") are not inside the stream's " + std::to_string(stream.frame_count()) + " frames");
}
}  // namespace

Calibration calibrate(const SensorStream& stream, int first, int count, const std::vector<motion::Transform>& targets,
                      double units_per_metre) {
  if (!(units_per_metre > 0) || !std::isfinite(units_per_metre))
    throw base::Error("calibration: units per metre must be a positive number");
  const double cm2 = (units_per_metre / 100) * (units_per_metre / 100);  // a cm² in the data's units
  const int n = stream.sensor_count();
  check_hold(stream, first, count, targets.size());
  const HoldMeans means = mean_readings(stream, first, count);
  const std::vector<Vec3>& b = means.position;
  const std::vector<Quat>& qs = means.orientation;

  // The noise: each sensor's spread about its mean over the hold.
  Calibration cal;
  if (count >= 5) {
    std::vector<double> pos, rot;
    for (int i = 0; i < n; ++i) {
      double p2 = 0, r2 = 0;
      int used = 0;
      for (int f = first; f < first + count; ++f) {
        const SensorSample& s = stream.frame(f)[i];
        if (!s.valid) continue;
        p2 += motion::dot(s.position - b[static_cast<std::size_t>(i)], s.position - b[static_cast<std::size_t>(i)]);
        const double a = motion::geodesic_angle(s.orientation, qs[static_cast<std::size_t>(i)]);
        r2 += a * a;
        ++used;
      }
      if (used < 2) continue;
      pos.push_back(std::sqrt(p2 / (3.0 * used)) * 100 / units_per_metre);
      rot.push_back(std::sqrt(r2 / (3.0 * used)) * 180 / base::kPi);
    }
    if (!pos.empty()) {
      cal.position_noise_cm = base::median(pos);
      cal.orientation_noise_deg = base::median(rot);
    }
  }

  // Similarity b = s·R_θ·a + t with R_θ about +Y (closed form).
  Vec3 ma, mb;
  for (int i = 0; i < n; ++i) {
    ma += targets[static_cast<std::size_t>(i)].translation;
    mb += b[static_cast<std::size_t>(i)];
  }
  ma = ma / n;
  mb = mb / n;
  double sxx = 0, sxz = 0, spread_xz = 0, spread = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 a = targets[static_cast<std::size_t>(i)].translation - ma, c = b[static_cast<std::size_t>(i)] - mb;
    sxx += c.x * a.x + c.z * a.z;
    sxz += c.x * a.z - c.z * a.x;
    spread_xz += a.x * a.x + a.z * a.z;
    spread += motion::dot(a, a);
  }
  if (spread_xz >= kMinHeadingSpreadPerSensor * cm2 * n) {
    cal.heading = motion::quat_from_axis_angle({0, 1, 0}, std::atan2(sxz, sxx));
  } else {
    // One sensor, or sensors nearly on a vertical line (the pelvis and one
    // ankle): the heading from the sensors' orientations, each assumed
    // mounted as the layout says (the mean of their yaws).
    Quat sum{0, 0, 0, 0};
    for (int i = 0; i < n; ++i) {
      const Quat w = qs[static_cast<std::size_t>(i)] * motion::conjugate(targets[static_cast<std::size_t>(i)].rotation);
      const double h = std::hypot(w.w, w.y);
      if (h < 1e-9) continue;
      const Quat yaw{w.w / h, 0, w.y / h, 0};
      sum = sum + (motion::dot(yaw, sum) < 0 ? -yaw : yaw);
    }
    const double h = std::hypot(sum.w, sum.y);
    cal.heading = h > 1e-9 ? Quat{sum.w / h, 0, sum.y / h, 0} : Quat::identity();
  }
  double num = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 a = motion::rotate(cal.heading, targets[static_cast<std::size_t>(i)].translation - ma);
    num += motion::dot(b[static_cast<std::size_t>(i)] - mb, a);
  }
  cal.scale = spread > cm2 && num > 0 ? num / spread : 1.0;
  cal.translation = mb - motion::rotate(cal.heading, ma) * cal.scale;

  // Per-sensor mounting.
  const Quat inv_heading = motion::conjugate(cal.heading);
  for (int i = 0; i < n; ++i) {
    const motion::Transform& tj = targets[static_cast<std::size_t>(i)];
    const Vec3 p_char = motion::rotate(inv_heading, b[static_cast<std::size_t>(i)] - cal.translation) / cal.scale;
    cal.mount_rotation.push_back(
        motion::normalized(motion::conjugate(tj.rotation) * inv_heading * qs[static_cast<std::size_t>(i)]));
    cal.mount_offset.push_back(motion::rotate(motion::conjugate(tj.rotation), p_char - tj.translation));
    cal.residual.push_back(motion::distance(p_char, tj.translation) * cal.scale);
  }
  return cal;
}

Calibration calibrate_with_mounting(const SensorStream& stream, const CalibrationHold& t_pose,
                                    const CalibrationHold& mounting, double units_per_metre) {
  Calibration cal = calibrate(stream, t_pose.first, t_pose.count, t_pose.targets, units_per_metre);
  check_hold(stream, mounting.first, mounting.count, mounting.targets.size());
  const int n = stream.sensor_count();
  const auto un = static_cast<std::size_t>(n);
  const HoldMeans held[2] = {mean_readings(stream, t_pose.first, t_pose.count),
                             mean_readings(stream, mounting.first, mounting.count)};
  const std::vector<motion::Transform>* targets[2] = {&t_pose.targets, &mounting.targets};
  // Did any sensor turn between the holds? Without that the offsets and the
  // fit cannot be told apart.
  double turned = 0;
  for (std::size_t i = 0; i < un; ++i)
    turned = std::max(turned, motion::geodesic_angle((*targets[0])[i].rotation, (*targets[1])[i].rotation));
  if (turned < 5 * base::kPi / 180)
    throw base::Error("calibration: no sensor turns between the T-pose and the mounting pose");

  // b_ik = s·R_θ·a_ik + R_θ·Q_ik·w_i + t, w_i = s·m_i: linear in (s, t, w)
  // for a given θ (6n equations, 4 + 3n unknowns). θ minimises what the
  // linear fit leaves (golden-section search within 20° of the T-pose's).
  const int unknowns = 4 + 3 * n;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * n, unknowns);
  Eigen::VectorXd rhs(6 * n), x(unknowns);
  bool ranked = true;
  const auto fit = [&](double theta) {
    const Quat R = motion::quat_from_axis_angle({0, 1, 0}, theta);
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const int row = 3 * (k * n + i);
        const Vec3 ra = motion::rotate(R, (*targets[k])[ui].translation);
        const Quat rq = R * (*targets[k])[ui].rotation;
        const Vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (int c = 0; c < 3; ++c) {
          const Vec3 col = motion::rotate(rq, e[c]);
          A(row + 0, 4 + 3 * i + c) = col.x;
          A(row + 1, 4 + 3 * i + c) = col.y;
          A(row + 2, 4 + 3 * i + c) = col.z;
          A(row + c, 1 + c) = 1;
        }
        A(row + 0, 0) = ra.x;
        A(row + 1, 0) = ra.y;
        A(row + 2, 0) = ra.z;
        const Vec3& b = held[k].position[ui];
        rhs(row + 0) = b.x;
        rhs(row + 1) = b.y;
        rhs(row + 2) = b.z;
      }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < unknowns) ranked = false;
    x = qr.solve(rhs);
    return (A * x - rhs).squaredNorm();
  };
  const double theta0 = 2 * std::atan2(cal.heading.y, cal.heading.w);
  constexpr double kSearch = 20 * base::kPi / 180;
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double lo = theta0 - kSearch, hi = theta0 + kSearch;
  double c = hi - golden * (hi - lo), d = lo + golden * (hi - lo);
  double fc = fit(c), fd = fit(d);
  while (hi - lo > 1e-12) {
    if (fc < fd) {
      hi = d;
      d = c;
      fd = fc;
      c = hi - golden * (hi - lo);
      fc = fit(c);
    } else {
      lo = c;
      c = d;
      fc = fd;
      d = lo + golden * (hi - lo);
      fd = fit(d);
    }
  }
  const double theta = 0.5 * (lo + hi);
  fit(theta);
  if (!ranked)
    throw base::Error("calibration: the T-pose and the mounting pose do not tell the sensors' offsets apart");
  if (!(x(0) > 0) || !x.allFinite())
    throw base::Error(
        "calibration: the second hold does not fit the mounting pose (no positive performer size): was the mounting "
        "pose held?");
  cal.scale = x(0);
  cal.heading = motion::quat_from_axis_angle({0, 1, 0}, theta);
  cal.translation = {x(1), x(2), x(3)};
  cal.mounting = true;
  const Quat inv_heading = motion::conjugate(cal.heading);
  const double cm = 100 / units_per_metre;
  for (std::size_t i = 0; i < un; ++i) {
    const motion::Transform& tj = t_pose.targets[i];
    cal.mount_rotation[i] = motion::normalized(motion::conjugate(tj.rotation) * inv_heading * held[0].orientation[i]);
    cal.mount_offset[i] =
        Vec3{x(4 + 3 * static_cast<long>(i)), x(5 + 3 * static_cast<long>(i)), x(6 + 3 * static_cast<long>(i))} /
        cal.scale;
    double misfit2 = 0;
    for (int k = 0; k < 2; ++k) {
      const motion::Transform& g = (*targets[k])[i];
      const Vec3 model =
          motion::rotate(cal.heading, g.translation + motion::rotate(g.rotation, cal.mount_offset[i])) * cal.scale +
          cal.translation;
      const double miss = motion::distance(model, held[k].position[i]);
      misfit2 += miss * miss;
      if (k == 1 && miss * cm > kMaxMountingMisfitCm) {
        char what[96];
        std::snprintf(what, sizeof what, "' is %.1f cm off the mounting pose (more than %.0f cm)", miss * cm,
                      kMaxMountingMisfitCm);
        throw base::Error("calibration: sensor '" + stream.names[i] + what + ": was the mounting pose held?");
      }
    }
    cal.residual[i] = std::sqrt(misfit2 / 2);
    // The orientation the mounting pose gives the sensor, against its reading.
    const Quat expected = cal.heading * mounting.targets[i].rotation * cal.mount_rotation[i];
    const double turn_deg = motion::geodesic_angle(expected, held[1].orientation[i]) * 180 / base::kPi;
    if (turn_deg > kMaxMountingTurnDeg) {
      char what[112];
      std::snprintf(what, sizeof what, "' is turned %.0f° from the mounting pose (more than %.0f°)", turn_deg,
                    kMaxMountingTurnDeg);
      throw base::Error("calibration: sensor '" + stream.names[i] + what + ": was the mounting pose held?");
    }
  }
  return cal;
}

bool apply_calibration(const Calibration& cal, std::span<const SensorSample> in, std::span<SensorSample> out) {
  if (in.size() != out.size() || in.size() != cal.mount_rotation.size() || in.size() != cal.mount_offset.size())
    return false;
  const Quat inv_heading = motion::conjugate(cal.heading);
  const double inv_scale = 1.0 / cal.scale;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!in[i].valid) {
      out[i] = in[i];
      continue;
    }
    const Quat q = motion::normalized(inv_heading * in[i].orientation * motion::conjugate(cal.mount_rotation[i]));
    const Vec3 p = motion::rotate(inv_heading, in[i].position - cal.translation) * inv_scale -
                   motion::rotate(q, cal.mount_offset[i]);
    out[i] = {p, q, true};
  }
  return true;
}

}  // namespace troupe::perf

#include "perf/features.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "base/error.h"
#include "base/text.h"
#include "motion/quat.h"
#include "perf/body_frame.h"

namespace troupe::perf {

using motion::Quat;
using motion::Vec3;

FeatureWeights parse_feature_weights(const std::string& text) {
  static const char keys[kFeatureTypes] = {'p', 'q', 'v', 'w', 'a', 'e'};
  FeatureWeights w;
  w.c.fill(0);
  std::stringstream ss(text);
  std::string item;
  bool any = false;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    int k = -1;
    if (eq == 1)
      for (int i = 0; i < kFeatureTypes; ++i)
        if (item[0] == keys[i]) k = i;
    double v = 0;
    if (k < 0 || !base::parse_finite_double(std::string_view(item).substr(2), v) || v < 0)
      throw base::Error("feature weights: expected items like p=0.6 (keys p q v w a e, values ≥ 0), got '" + item +
                        "'");
    w.c[static_cast<std::size_t>(k)] = v;
    any = any || v > 0;
  }
  if (!any) throw base::Error("feature weights: at least one weight must be positive, got '" + text + "'");
  return w;
}

std::string feature_weights_text(const FeatureWeights& w) {
  static const char keys[kFeatureTypes] = {'p', 'q', 'v', 'w', 'a', 'e'};
  std::string out;
  char buf[32];
  for (int i = 0; i < kFeatureTypes; ++i) {
    if (w.c[static_cast<std::size_t>(i)] <= 0) continue;
    std::snprintf(buf, sizeof buf, "%s%c=%g", out.empty() ? "" : ",", keys[i], w.c[static_cast<std::size_t>(i)]);
    out += buf;
  }
  return out;
}

void KinematicsTracker::reset(int sites) {
  if (sites < 1 || sites > kMaxSensors) throw base::Error("kinematics: 1 to 8 sites, got " + std::to_string(sites));
  n_ = sites;
  seen_ = 0;
}

int KinematicsTracker::update(const motion::Transform* sites, double dt, SiteKinematics* out) {
  const BodyFrame body = body_frame(sites[0].translation, sites[0].rotation);
  const double inv_dt = dt > 0 ? 1.0 / dt : 0.0;
  for (int i = 0; i < n_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const Vec3 p = sites[i].translation;
    const Quat q = sites[i].rotation;
    Vec3 v, w;  // world velocity, local angular velocity
    if (seen_ >= 1) {
      v = (p - prev_p_[u]) * inv_dt;
      w = motion::ominus(q, prev_q_[u]) * (2.0 * inv_dt);
    }
    Vec3 a, e;
    if (seen_ >= 2) {
      a = (v - prev_v_[u]) * inv_dt;
      e = (w - prev_w_[u]) * inv_dt;
    }
    out[i] = {body.to_body(p), body.to_body(q), body.direction_to_body(v), w, body.direction_to_body(a), e};
    prev_p_[u] = p;
    prev_q_[u] = q;
    prev_v_[u] = v;
    prev_w_[u] = w;
  }
  return ++seen_;
}

int FeatureSpace::query_dim() const {
  int d = 0;
  for (int t = 0; t < kFeatureTypes; ++t)
    if (weights.c[static_cast<std::size_t>(t)] > 0) d += kFeatureWidth[static_cast<std::size_t>(t)];
  return d * sites;
}

namespace {
// Values this small are rounding residue (e.g. the anchor site's own x/z in the
// body frame, the twist part of its body-frame orientation); written as exact
// zeros they keep subnormal floats, which are slow on x86, out of the index.
inline float feature(double v) { return std::fabs(v) < 1e-9 ? 0.0f : static_cast<float>(v); }
}  // namespace

void FeatureSpace::query(const SiteKinematics* k, float* out) const {
  std::array<double, kFeatureTypes> f{};
  for (int t = 0; t < kFeatureTypes; ++t)
    f[static_cast<std::size_t>(t)] =
        std::sqrt(weights.c[static_cast<std::size_t>(t)]) / sigma[static_cast<std::size_t>(t)];
  int o = 0;
  for (int i = 0; i < sites; ++i) {
    const SiteKinematics& s = k[i];
    const Quat q = motion::align_hemisphere(s.q, reference[static_cast<std::size_t>(i)]);
    auto put3 = [&](const Vec3& v, double g) {
      out[o++] = feature(v.x * g);
      out[o++] = feature(v.y * g);
      out[o++] = feature(v.z * g);
    };
    if (weights.c[kPosition] > 0) put3(s.p, f[kPosition]);
    if (weights.c[kOrientation] > 0) {
      out[o++] = feature(q.w * f[kOrientation]);
      out[o++] = feature(q.x * f[kOrientation]);
      out[o++] = feature(q.y * f[kOrientation]);
      out[o++] = feature(q.z * f[kOrientation]);
    }
    if (weights.c[kVelocity] > 0) put3(s.v, f[kVelocity]);
    if (weights.c[kAngularVelocity] > 0) put3(s.w, f[kAngularVelocity]);
    if (weights.c[kAcceleration] > 0) put3(s.a, f[kAcceleration]);
    if (weights.c[kAngularAcceleration] > 0) put3(s.e, f[kAngularAcceleration]);
  }
}

void FeatureSpace::input(const SiteKinematics* k, double* out) const {
  for (int i = 0; i < sites; ++i) {
    const SiteKinematics& s = k[i];
    const Quat q = motion::align_hemisphere(s.q, reference[static_cast<std::size_t>(i)]);
    double* o = out + 7 * i;
    o[0] = s.p.x * input_position_scale;
    o[1] = s.p.y * input_position_scale;
    o[2] = s.p.z * input_position_scale;
    o[3] = q.w;
    o[4] = q.x;
    o[5] = q.y;
    o[6] = q.z;
  }
}

}  // namespace troupe::perf

#include "perf/temporal_filter.h"

#include <cmath>
#include <utility>

namespace troupe::perf {

using motion::Quat;
using motion::Vec3;

namespace {

// A measurement the filter can use: finite and not the zero quaternion.
bool usable(const Quat& q) { return motion::is_finite(q) && motion::dot(q, q) > 1e-24; }

// Bitwise-equal components (after hemisphere alignment). q2⁻¹·q1 of equal
// quaternions is the identity only to rounding (a ~1e-17 vector part), and
// q ⊕ that would move q by an ulp; taking the exact zero instead makes a
// constant input an exact fixed point of the filter.
bool same(const Quat& a, const Quat& b) { return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z; }

bool in_unit_interval(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }

}  // namespace

bool TemporalFilterOptions::Validate() const { return in_unit_interval(alpha) && in_unit_interval(beta); }

Quat temporal_predict(const Quat& y1, const Quat& y2, double beta) {
  // ominus takes the shorter logarithm, so the sign of y2 does not matter.
  if (same(motion::align_hemisphere(y2, y1), y1)) return y1;
  return motion::oplus(y1, motion::ominus(y1, y2) * beta);
}

Quat temporal_filter(const Quat& y, const Quat& y1, const Quat& y2, const TemporalFilterOptions& options) {
  const Quat measured = motion::align_hemisphere(y, y1);
  const Quat predicted = temporal_predict(y1, y2, options.beta);
  if (same(predicted, measured)) return measured;
  return motion::oplus(measured, motion::ominus(predicted, measured) * options.alpha);
}

Vec3 temporal_predict(const Vec3& y1, const Vec3& y2, double beta) { return y1 + (y1 - y2) * beta; }

Vec3 temporal_filter(const Vec3& y, const Vec3& y1, const Vec3& y2, const TemporalFilterOptions& options) {
  const Vec3 predicted = temporal_predict(y1, y2, options.beta);
  return y + (predicted - y) * options.alpha;
}

bool TemporalFilter::reset(int joint_count, bool with_translation) {
  history_ = 0;
  if (joint_count < 0 || !options_.Validate()) {
    joint_count_ = 0;
    with_translation_ = false;
    previous1_.clear();
    previous2_.clear();
    return false;
  }
  joint_count_ = joint_count;
  with_translation_ = with_translation;
  previous1_.assign(static_cast<std::size_t>(joint_count), Quat::identity());
  previous2_.assign(static_cast<std::size_t>(joint_count), Quat::identity());
  previous1_translation_ = previous2_translation_ = Vec3{};
  return true;
}

bool TemporalFilter::set_options(const TemporalFilterOptions& options) {
  if (!options.Validate()) return false;
  options_ = options;
  return true;
}

bool TemporalFilter::sizes_ok(std::span<const Quat> rotations, const Vec3* translation) const {
  return rotations.size() == static_cast<std::size_t>(joint_count_) && previous1_.size() == rotations.size() &&
         (translation != nullptr) == with_translation_;
}

void TemporalFilter::push(std::span<const Quat> rotations, const Vec3* translation) {
  std::swap(previous1_, previous2_);  // O(1), no allocation
  for (int j = 0; j < joint_count_; ++j) previous1_[static_cast<std::size_t>(j)] = rotations[j];
  if (translation != nullptr) {
    previous2_translation_ = previous1_translation_;
    previous1_translation_ = *translation;
  }
  if (history_ < 2) ++history_;
}

bool TemporalFilter::apply(std::span<Quat> rotations, Vec3* translation) {
  if (!sizes_ok(rotations, translation)) return false;
  for (int j = 0; j < joint_count_; ++j) {
    const Quat& y1 = previous1_[static_cast<std::size_t>(j)];
    const Quat& y2 = previous2_[static_cast<std::size_t>(j)];
    Quat& y = rotations[j];
    if (!usable(y)) {
      // Missing measurement for this joint: what predict_only() would give.
      y = history_ == 2 ? motion::normalized(temporal_predict(y1, y2, options_.beta))
                        : (history_ == 1 ? y1 : Quat::identity());
    } else if (history_ == 2) {
      y = temporal_filter(y, y1, y2, options_);
    } else if (history_ == 1) {
      y = motion::align_hemisphere(y, y1);
    }
  }
  if (translation != nullptr) {
    Vec3& p = *translation;
    if (!motion::is_finite(p)) {
      p = history_ == 2 ? temporal_predict(previous1_translation_, previous2_translation_, options_.beta)
                        : (history_ == 1 ? previous1_translation_ : Vec3{});
    } else if (history_ == 2) {
      p = temporal_filter(p, previous1_translation_, previous2_translation_, options_);
    }
  }
  push(rotations, translation);
  return true;
}

bool TemporalFilter::predict_only(std::span<Quat> rotations, Vec3* translation) {
  if (history_ == 0 || !sizes_ok(rotations, translation)) return false;
  for (int j = 0; j < joint_count_; ++j) {
    const Quat& y1 = previous1_[static_cast<std::size_t>(j)];
    // Coasting compounds rounding frame after frame, so renormalise here
    // (apply() needs not: each of its outputs is anchored to a measurement).
    rotations[j] =
        history_ == 2 ? motion::normalized(temporal_predict(y1, previous2_[static_cast<std::size_t>(j)], options_.beta))
                      : y1;
  }
  if (translation != nullptr)
    *translation = history_ == 2 ? temporal_predict(previous1_translation_, previous2_translation_, options_.beta)
                                 : previous1_translation_;
  push(rotations, translation);
  return true;
}

}  // namespace troupe::perf

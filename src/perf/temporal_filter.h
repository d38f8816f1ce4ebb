// Temporal filter of the reconstructed pose (thesis §3.4.3, eq. 3.6;
// docs/perf.md). Per joint, with y_{t−1} and y_{t−2} the filter's own
// two previous OUTPUTS and y_t the new measurement (the regression's pose):
//
//   predicted = y_{t−1} ⊕ β·(y_{t−1} ⊖ y_{t−2})   (damped constant-velocity guess)
//   output    = y_t ⊕ α·(predicted ⊖ y_t)          (pulled toward the guess)
//
// with q ⊕ v = q·exp(v) and q1 ⊖ q2 = log(q2⁻¹·q1) (motion/quat.h). α = 0
// passes the measurement through, α = 1 outputs the prediction; β = 0
// predicts "no motion". The thesis uses α = 0.3, β = 0.4.
//
// The optional root-translation channel (a Vec3, data units = cm) uses the
// same formula with + and − in place of ⊕ and ⊖.
//
// Steady-state lag: for a joint turning at a constant angular velocity ω (or a
// root moving at constant velocity v) the output trails the input by
//   lag = α·(1 − β) / (1 − α)  frames   (0.257 frames for α=0.3, β=0.4),
// i.e. by an angle ω·lag·Δt (a distance v·lag·Δt), and the start-up
// transient decays like (√(α·β))^t. See tests/test_temporal_filter.cpp.
//
// A constant input is an exact fixed point (bitwise), and α = 0 returns the
// measurement bitwise.
//
// Hemisphere: q and −q are the same rotation. Each measurement is first
// moved into the hemisphere of the previous output, so the output sequence is
// continuous (no sign flips) and does not depend on the signs of the input
// quaternions. The very first output keeps the sign of its input.
//
// Style: the state (two previous outputs) is allocated by reset(); apply()
// and predict_only() never allocate and return false (writing nothing) on a
// size mismatch.
#pragma once

#include <span>
#include <vector>

#include "motion/quat.h"
#include "motion/vec.h"

namespace troupe::perf {

struct TemporalFilterOptions {
  double alpha = 0.3;  // weight of the prediction in the output, [0, 1]
  double beta = 0.4;   // fraction of the last step carried into the prediction, [0, 1]

  // Both finite and in [0, 1].
  bool Validate() const;
};

// One joint, one step (no state): the formulas above. `y`, `y1`, `y2` are
// unit quaternions y_t, y_{t−1}, y_{t−2}, any hemisphere; the result lies in
// the hemisphere of y1.
motion::Quat temporal_predict(const motion::Quat& y1, const motion::Quat& y2, double beta);
motion::Quat temporal_filter(const motion::Quat& y, const motion::Quat& y1, const motion::Quat& y2,
                             const TemporalFilterOptions& options);
motion::Vec3 temporal_predict(const motion::Vec3& y1, const motion::Vec3& y2, double beta);
motion::Vec3 temporal_filter(const motion::Vec3& y, const motion::Vec3& y1, const motion::Vec3& y2,
                             const TemporalFilterOptions& options);

class TemporalFilter {
 public:
  TemporalFilter() = default;
  explicit TemporalFilter(const TemporalFilterOptions& options) : options_(options) {}

  // Forgets the history and sizes the state for #J joints (allocates). With
  // `with_translation` the filter also smooths one Vec3 per frame (the root
  // translation) passed to apply()/predict_only(). Returns false (and leaves
  // the filter empty) when joint_count < 0 or the options are invalid.
  bool reset(int joint_count, bool with_translation = false);

  // New options; the history is kept. Returns false (and keeps the old
  // options) when they are invalid.
  bool set_options(const TemporalFilterOptions& options);
  const TemporalFilterOptions& options() const { return options_; }

  int joint_count() const { return joint_count_; }
  bool with_translation() const { return with_translation_; }
  // Number of stored previous outputs, 0, 1 or 2. The filter formula acts
  // once it is 2; before that apply() passes the measurement through.
  int history() const { return history_; }

  // Filters one frame in place.
  //   rotations:   #J local joint rotations (unit quaternions), in: y_t, out:
  //                the filtered pose; #J must equal joint_count().
  //   translation: one Vec3 (cm), in/out; must be non-null exactly when the
  //                filter was reset with_translation.
  // A non-finite input quaternion (or translation) counts as a missing
  // measurement for that joint: its prediction is output instead (the held
  // previous output while history() < 2, identity/zero before any output).
  // No allocation. Returns false, writing nothing, on a size mismatch.
  bool apply(std::span<motion::Quat> rotations, motion::Vec3* translation = nullptr);

  // Bridges a frame without a measurement (sensor dropout): writes the
  // prediction y_{t−1} ⊕ β·(y_{t−1} ⊖ y_{t−2}) — what apply() would output
  // for a measurement equal to it — and records it as this frame's output, so
  // repeated calls coast with a velocity that decays by β per frame. With one
  // previous output it is held; with none the call fails.
  //   rotations:   out, #J; translation: out, one Vec3 (same rule as apply()).
  // No allocation. Returns false, writing nothing, when history() == 0 or on
  // a size mismatch.
  bool predict_only(std::span<motion::Quat> rotations, motion::Vec3* translation = nullptr);

 private:
  bool sizes_ok(std::span<const motion::Quat> rotations, const motion::Vec3* translation) const;
  void push(std::span<const motion::Quat> rotations, const motion::Vec3* translation);

  TemporalFilterOptions options_;
  int joint_count_ = 0;
  bool with_translation_ = false;
  int history_ = 0;
  std::vector<motion::Quat> previous1_;  // #J, y_{t−1}
  std::vector<motion::Quat> previous2_;  // #J, y_{t−2}
  motion::Vec3 previous1_translation_;
  motion::Vec3 previous2_translation_;
};

}  // namespace troupe::perf

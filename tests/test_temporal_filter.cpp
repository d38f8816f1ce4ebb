// Temporal filter of eq. 3.6 (perf/temporal_filter.h): fixed points, the two
// limiting weights, the closed-form lag at constant velocity, hemisphere
// independence, robustness on random input, dropout bridging.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "motion/quat.h"
#include "motion/vec.h"
#include "perf/temporal_filter.h"

using namespace troupe::motion;
using troupe::perf::TemporalFilter;
using troupe::perf::TemporalFilterOptions;

namespace {

constexpr int kJoints = 22;

Quat random_unit_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return normalized(Quat{n(rng), n(rng), n(rng), n(rng)});
}

Vec3 random_vec(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return {n(rng), n(rng), n(rng)};
}

// #F frames of #J joints: a smooth random walk on S³ (each frame turns every
// joint by up to a few degrees), so consecutive frames share a hemisphere.
std::vector<std::vector<Quat>> random_walk(std::mt19937_64& rng, int frames, int joints) {
  std::vector<std::vector<Quat>> seq(static_cast<std::size_t>(frames),
                                     std::vector<Quat>(static_cast<std::size_t>(joints)));
  for (int j = 0; j < joints; ++j) seq[0][static_cast<std::size_t>(j)] = random_unit_quat(rng);
  for (int f = 1; f < frames; ++f)
    for (int j = 0; j < joints; ++j) {
      const auto fj = static_cast<std::size_t>(f), jj = static_cast<std::size_t>(j);
      seq[fj][jj] = oplus(seq[fj - 1][jj], random_vec(rng, 0.02));
    }
  return seq;
}

void expect_bitwise_equal(const Quat& a, const Quat& b) {
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}

// Steady-state lag of the filter at constant velocity, in frames: with
// o_t = c·t − L the recursion o_t = (1−α)·y_t + α·(o_{t−1} + β(o_{t−1} − o_{t−2}))
// with y_t = c·t gives L = α(1 − β)c + αL, so L = α(1 − β)/(1 − α)·c.
double lag_frames(double alpha, double beta) { return alpha * (1 - beta) / (1 - alpha); }

}  // namespace

TEST(TemporalFilter, OptionsValidate) {
  EXPECT_TRUE(TemporalFilterOptions{}.Validate());
  EXPECT_TRUE((TemporalFilterOptions{0.0, 1.0}).Validate());
  EXPECT_FALSE((TemporalFilterOptions{-0.1, 0.4}).Validate());
  EXPECT_FALSE((TemporalFilterOptions{0.3, 1.5}).Validate());
  EXPECT_FALSE((TemporalFilterOptions{NAN, 0.4}).Validate());
  TemporalFilter f(TemporalFilterOptions{2.0, 0.4});
  EXPECT_FALSE(f.reset(kJoints));
  EXPECT_TRUE(f.set_options({}));
  EXPECT_TRUE(f.reset(kJoints));
  EXPECT_FALSE(f.set_options({0.3, -1}));
  EXPECT_EQ(f.options().beta, 0.4);
}

TEST(TemporalFilter, ConstantInputStaysConstantExactly) {
  std::mt19937_64 rng(1);
  std::vector<Quat> pose(kJoints);
  for (auto& q : pose) q = random_unit_quat(rng);
  pose[3] = -pose[3];  // a w < 0 input is kept as it is, too
  const Vec3 root{12.5, 93.0, -4.25};
  TemporalFilter f;
  ASSERT_TRUE(f.reset(kJoints, true));
  for (int frame = 0; frame < 50; ++frame) {
    std::vector<Quat> y = pose;
    Vec3 t = root;
    ASSERT_TRUE(f.apply(y, &t));
    for (int j = 0; j < kJoints; ++j)
      expect_bitwise_equal(y[static_cast<std::size_t>(j)], pose[static_cast<std::size_t>(j)]);
    EXPECT_EQ(t.x, root.x);
    EXPECT_EQ(t.y, root.y);
    EXPECT_EQ(t.z, root.z);
  }
  EXPECT_EQ(f.history(), 2);
}

TEST(TemporalFilter, AlphaZeroPassesTheInputThrough) {
  std::mt19937_64 rng(2);
  const auto seq = random_walk(rng, 40, kJoints);
  TemporalFilter f(TemporalFilterOptions{0.0, 0.4});
  ASSERT_TRUE(f.reset(kJoints, true));
  for (const auto& frame : seq) {
    std::vector<Quat> y = frame;
    const Vec3 in = random_vec(rng, 50.0);
    Vec3 t = in;
    ASSERT_TRUE(f.apply(y, &t));
    for (int j = 0; j < kJoints; ++j)
      expect_bitwise_equal(y[static_cast<std::size_t>(j)], frame[static_cast<std::size_t>(j)]);
    EXPECT_EQ(t.x, in.x);
    EXPECT_EQ(t.y, in.y);
    EXPECT_EQ(t.z, in.z);
  }
}

TEST(TemporalFilter, AlphaOneBetaZeroGivesThePreviousOutput) {
  std::mt19937_64 rng(3);
  const auto seq = random_walk(rng, 30, kJoints);
  TemporalFilter f(TemporalFilterOptions{1.0, 0.0});
  ASSERT_TRUE(f.reset(kJoints, true));
  std::vector<Quat> previous;
  Vec3 previous_t;
  for (std::size_t frame = 0; frame < seq.size(); ++frame) {
    std::vector<Quat> y = seq[frame];
    Vec3 t = random_vec(rng, 50.0);
    const Vec3 in = t;
    ASSERT_TRUE(f.apply(y, &t));
    if (frame < 2) {  // pass-through until two outputs exist
      for (int j = 0; j < kJoints; ++j)
        expect_bitwise_equal(y[static_cast<std::size_t>(j)], seq[frame][static_cast<std::size_t>(j)]);
      EXPECT_EQ(t.x, in.x);
    } else {
      for (int j = 0; j < kJoints; ++j) {
        const Quat& o = y[static_cast<std::size_t>(j)];
        const Quat& p = previous[static_cast<std::size_t>(j)];
        EXPECT_NEAR(o.w, p.w, 1e-15);
        EXPECT_NEAR(o.x, p.x, 1e-15);
        EXPECT_NEAR(o.y, p.y, 1e-15);
        EXPECT_NEAR(o.z, p.z, 1e-15);
      }
      EXPECT_LT(distance(t, previous_t), 1e-12);  // y + (p − y): p to rounding
    }
    previous = y;
    previous_t = t;
  }
}

// A joint turning about a fixed axis at a constant rate θ per frame (and the
// root moving at constant velocity) is reproduced exactly, trailing by
// α(1 − β)/(1 − α) frames once the start-up transient (∝ √(αβ)^t) is gone.
TEST(TemporalFilter, ConstantAngularVelocityLagsByTheClosedForm) {
  struct Case {
    double alpha, beta;
  };
  for (const Case c : {Case{0.3, 0.4}, Case{0.5, 0.8}, Case{0.7, 0.1}, Case{0.3, 0.0}}) {
    SCOPED_TRACE(testing::Message() << "alpha " << c.alpha << " beta " << c.beta);
    const double theta = 0.05;  // rad per frame
    const Vec3 axis = Vec3{1, 2, -2} / 3.0;
    const Quat base = normalized(Quat{0.3, -0.5, 0.7, 0.1});
    const Vec3 velocity{1.5, 0.0, -0.75};  // cm per frame
    const double lag = lag_frames(c.alpha, c.beta);
    TemporalFilter f(TemporalFilterOptions{c.alpha, c.beta});
    ASSERT_TRUE(f.reset(1, true));
    Quat out;
    Vec3 t;
    const int frames = 150;  // 3.6 rad of travel: the input wraps past w < 0
    for (int frame = 0; frame < frames; ++frame) {
      out = base * quat_exp(axis * (0.5 * theta * frame));
      t = velocity * frame;
      ASSERT_TRUE(f.apply({&out, 1}, &t));
      if (frame >= 100) {
        const Quat input = base * quat_exp(axis * (0.5 * theta * frame));
        const Quat expected = base * quat_exp(axis * (0.5 * theta * (frame - lag)));
        EXPECT_NEAR(geodesic_angle(out, input), theta * lag, 1e-10);
        EXPECT_LT(geodesic_angle(out, expected), 1e-10);
        EXPECT_LT(distance(t, velocity * (frame - lag)), 1e-10);
      }
    }
  }
  // The thesis's weights lag by 0.18/0.7 = 0.2571 frames.
  EXPECT_NEAR(lag_frames(0.3, 0.4), 0.257142857142857, 1e-12);
}

TEST(TemporalFilter, HemisphereFlippedInputGivesTheSameOutput) {
  std::mt19937_64 rng(4);
  const auto seq = random_walk(rng, 60, kJoints);
  std::bernoulli_distribution coin(0.5);
  TemporalFilter plain, flipped, all_flipped;
  ASSERT_TRUE(plain.reset(kJoints));
  ASSERT_TRUE(flipped.reset(kJoints));
  ASSERT_TRUE(all_flipped.reset(kJoints));
  std::vector<Quat> previous;
  for (std::size_t frame = 0; frame < seq.size(); ++frame) {
    std::vector<Quat> a = seq[frame], b = seq[frame], c = seq[frame];
    // Random sign flips after the first frame; every quaternion negated in c.
    for (auto& q : b)
      if (frame > 0 && coin(rng)) q = -q;
    for (auto& q : c) q = -q;
    ASSERT_TRUE(plain.apply(a));
    ASSERT_TRUE(flipped.apply(b));
    ASSERT_TRUE(all_flipped.apply(c));
    for (int j = 0; j < kJoints; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      expect_bitwise_equal(b[jj], a[jj]);
      expect_bitwise_equal(c[jj], -a[jj]);  // the same rotations, the first output's sign kept
      if (frame > 0) {
        EXPECT_GT(dot(a[jj], previous[jj]), 0.9) << "output flipped hemisphere";
      }
    }
    previous = a;
  }
}

TEST(TemporalFilter, RandomInputStaysUnitAndFinite) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  std::bernoulli_distribution dropout(0.1);
  TemporalFilter f(TemporalFilterOptions{weight(rng), weight(rng)});
  ASSERT_TRUE(f.reset(kJoints, true));
  std::vector<Quat> y(kJoints);
  for (int frame = 0; frame < 2000; ++frame) {
    if (frame % 100 == 0) {
      ASSERT_TRUE(f.set_options({weight(rng), weight(rng)}));
    }
    // Independent uniform rotations every frame: large jumps, near-antipodal
    // pairs, both hemispheres; now and then a dropped frame.
    Vec3 t = random_vec(rng, 100.0);
    bool ok;
    if (frame > 0 && dropout(rng)) {
      ok = f.predict_only(y, &t);
    } else {
      for (auto& q : y) q = random_unit_quat(rng);
      ok = f.apply(y, &t);
    }
    ASSERT_TRUE(ok);
    for (const Quat& q : y) {
      ASSERT_TRUE(is_finite(q));
      ASSERT_NEAR(norm(q), 1.0, 1e-12);
    }
    ASSERT_TRUE(is_finite(t));
  }
}

TEST(TemporalFilter, PredictOnlyBridgesDropouts) {
  TemporalFilter f;
  ASSERT_TRUE(f.reset(1, true));
  Quat q;
  Vec3 t;
  EXPECT_FALSE(f.predict_only({&q, 1}, &t)) << "nothing to predict from";
  const Vec3 axis{0, 1, 0};
  const double theta = 0.1;
  for (int frame = 0; frame < 60; ++frame) {
    q = quat_exp(axis * (0.5 * theta * frame));
    t = Vec3{2.0, 0, 0} * frame;
    ASSERT_TRUE(f.apply({&q, 1}, &t));
  }
  // Steady state: outputs advance by θ per frame. Each bridged frame then
  // advances by β times the previous step: θβ, θβ², ... (sum θβ/(1 − β)).
  const double beta = f.options().beta;
  const Quat last = q;
  const Vec3 last_t = t;
  double expected_angle = 0, step = theta;
  Vec3 expected_t = last_t;
  Vec3 step_t{2.0, 0, 0};
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE(f.predict_only({&q, 1}, &t));
    step *= beta;
    expected_angle += step;
    step_t = step_t * beta;
    expected_t += step_t;
    EXPECT_NEAR(geodesic_angle(q, last), expected_angle, 1e-9);
    EXPECT_LT(geodesic_angle(q, last * quat_exp(axis * (0.5 * expected_angle))), 1e-9);
    EXPECT_LT(distance(t, expected_t), 1e-9);
  }
  EXPECT_NEAR(expected_angle, theta * beta / (1 - beta), 1e-12);
  // The measurement resumes: apply() filters against the bridged outputs.
  Quat resumed = quat_exp(axis * (0.5 * theta * 100));
  Vec3 resumed_t{200, 0, 0};
  ASSERT_TRUE(f.apply({&resumed, 1}, &resumed_t));
  EXPECT_TRUE(is_finite(resumed));

  // With a single previous output the prediction holds it.
  TemporalFilter g;
  ASSERT_TRUE(g.reset(1));
  Quat first = normalized(Quat{0.2, 0.4, -0.1, 0.9});
  const Quat first_copy = first;
  ASSERT_TRUE(g.apply({&first, 1}));
  Quat held;
  ASSERT_TRUE(g.predict_only({&held, 1}));
  expect_bitwise_equal(held, first_copy);
  EXPECT_EQ(g.history(), 2);
}

TEST(TemporalFilter, NonFiniteJointIsTreatedAsMissing) {
  TemporalFilter f, reference;
  ASSERT_TRUE(f.reset(2));
  ASSERT_TRUE(reference.reset(2));
  std::mt19937_64 rng(6);
  const auto seq = random_walk(rng, 10, 2);
  for (const auto& frame : seq) {
    std::vector<Quat> a = frame, b = frame;
    ASSERT_TRUE(f.apply(a));
    ASSERT_TRUE(reference.apply(b));
  }
  std::vector<Quat> in = {Quat{NAN, 0, 0, 0}, seq.back()[1]};
  std::vector<Quat> predicted(2);
  ASSERT_TRUE(reference.predict_only(predicted));
  ASSERT_TRUE(f.apply(in));
  EXPECT_TRUE(is_finite(in[0]));
  EXPECT_LT(geodesic_angle(in[0], predicted[0]), 1e-15);
  EXPECT_TRUE(is_finite(in[1]));

  // Before any output: identity.
  TemporalFilter g;
  ASSERT_TRUE(g.reset(1));
  Quat bad{0, 0, 0, 0};
  ASSERT_TRUE(g.apply({&bad, 1}));
  expect_bitwise_equal(bad, Quat::identity());
}

TEST(TemporalFilter, SizeMismatchFailsAndWritesNothing) {
  TemporalFilter f;
  ASSERT_TRUE(f.reset(3));
  std::vector<Quat> y(3, Quat{0, 1, 0, 0});
  Vec3 t{1, 2, 3};
  EXPECT_FALSE(f.apply(std::span<Quat>(y).first(2)));
  EXPECT_FALSE(f.apply(y, &t)) << "no translation channel configured";
  EXPECT_FALSE(f.apply({}));
  EXPECT_EQ(f.history(), 0);
  expect_bitwise_equal(y[0], Quat{0, 1, 0, 0});
  ASSERT_TRUE(f.reset(3, true));
  EXPECT_FALSE(f.apply(y)) << "translation channel configured but not given";
  EXPECT_TRUE(f.apply(y, &t));
  EXPECT_EQ(f.history(), 1);
  EXPECT_FALSE(f.reset(-1));
  EXPECT_EQ(f.joint_count(), 0);
}

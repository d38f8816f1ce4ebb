// Collision detection (crowd/collision.h): the 1-s subsampled detection
// against a brute-force evaluation of the same definition, the per-frame
// contacts against brute force and against crowd/proximity.h, and the
// errors.
#include "crowd/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "base/error.h"
#include "crowd/polygon.h"
#include "crowd/proximity.h"

namespace troupe::crowd {
namespace {

// A character walking from `from` at `velocity` (m/s) for `frames` frames
// starting at scene frame `start`; its time track is its own time.
Character walker(long id, Vec2 from, Vec2 velocity, int frames, int start = 0, double fps = 30) {
  Character c;
  c.id = id;
  c.start_frame = start;
  for (int k = 0; k < frames; ++k) {
    const double t = k / fps;
    c.path.push_back({from.x + velocity.x * t, from.y + velocity.y * t});
    c.time.push_back((start + k) / fps);
  }
  return c;
}

// Random wandering characters in a small square, with random lives.
Scene random_scene(std::uint64_t seed, int characters, double side) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  Scene s;
  s.fps = 30;
  for (int c = 0; c < characters; ++c) {
    Character ch;
    ch.id = c + 1;
    ch.start_frame = static_cast<int>(uniform(-20, 60));
    const int n = 2 + static_cast<int>(uniform(0, 150));
    Vec2 p{uniform(0, side), uniform(0, side)};
    Vec2 v{uniform(-1.5, 1.5), uniform(-1.5, 1.5)};
    for (int k = 0; k < n; ++k) {
      ch.path.push_back(p);
      ch.time.push_back((ch.start_frame + k) / s.fps);
      v = v + Vec2{uniform(-0.2, 0.2), uniform(-0.2, 0.2)};
      p = p + (1.0 / s.fps) * v;
    }
    s.characters.push_back(ch);
  }
  return s;
}

Vec2 at(const Character& c, int f) { return c.path[static_cast<std::size_t>(f - c.start_frame)]; }
int last(const Character& c) { return c.start_frame + static_cast<int>(c.path.size()) - 1; }

// Brute force of the per-frame definition: maximal runs of frames at which
// a pair is closer than r, as (a, b, first frame, last frame).
std::vector<std::tuple<int, int, int, int>> brute_force_contacts(const Scene& s, double r) {
  std::vector<std::tuple<int, int, int, int>> out;
  const int n = static_cast<int>(s.characters.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const Character& ca = s.characters[a];
      const Character& cb = s.characters[b];
      int open = std::numeric_limits<int>::min();
      const int f0 = std::max(ca.start_frame, cb.start_frame), f1 = std::min(last(ca), last(cb));
      for (int f = f0; f <= f1 + 1; ++f) {
        const bool close = f <= f1 && norm(at(ca, f) - at(cb, f)) < r;
        if (close && open == std::numeric_limits<int>::min()) open = f;
        if (!close && open != std::numeric_limits<int>::min()) {
          out.emplace_back(a, b, open, f - 1);
          open = std::numeric_limits<int>::min();
        }
      }
    }
  std::sort(out.begin(), out.end(), [](const auto& u, const auto& v) {
    return std::make_tuple(std::get<2>(u), std::get<0>(u), std::get<1>(u)) <
           std::make_tuple(std::get<2>(v), std::get<0>(v), std::get<1>(v));
  });
  return out;
}

// Brute force of the subsampled definition: every pair, every window
// [k·step, (k+1)·step], the relative motion between the positions at the
// ends of the frames both are alive in, no broad phase.
struct BruteSegments {
  std::vector<std::tuple<int, int, int, int>> sure;  // closer than r beyond doubt
  int uncertain = 0;                                 // not closer than r by the samples, but within their tolerance
};

BruteSegments brute_force_segments(const Scene& s, double r, int step) {
  BruteSegments out;
  int first = std::numeric_limits<int>::max(), final = std::numeric_limits<int>::min();
  for (const Character& c : s.characters) first = std::min(first, c.start_frame), final = std::max(final, last(c));
  const int base = static_cast<int>(std::floor(static_cast<double>(first) / step)) * step;
  const int n = static_cast<int>(s.characters.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int w = base; w < final; w += step) {
        const Character& ca = s.characters[a];
        const Character& cb = s.characters[b];
        const int f0 = std::max({w, ca.start_frame, cb.start_frame});
        const int f1 = std::min({w + step, last(ca), last(cb)});
        if (f0 > f1 || (f0 == f1 && f1 == w + step && w + step < final)) continue;
        const Vec2 w0 = at(ca, f0) - at(cb, f0), w1 = at(ca, f1) - at(cb, f1);
        const double move = norm(w1 - w0);
        if (norm(w0) - move > r + 1e-9) continue;  // |w(t)| ≥ |w0| − t·|w1 − w0|
        // Dense sampling of t: within move/(2·64) of the exact minimum.
        constexpr int kSamples = 64;
        double best = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= kSamples; ++k)
          best = std::min(best, norm(w0 + (static_cast<double>(k) / kSamples) * (w1 - w0)));
        if (best < r)
          out.sure.emplace_back(a, b, f0, f1);
        else if (best < r + move / (2.0 * kSamples) + 1e-9)
          ++out.uncertain;
      }
  std::sort(out.sure.begin(), out.sure.end());
  return out;
}

TEST(CollisionDetection, HeadOnPairCollidesOnceAtTheMeetingTime) {
  Scene s;
  s.fps = 30;
  // 10 m apart, 1.25 m/s each, 0.2 m to the side of each other: they meet
  // after 4 s, 0.2 m apart.
  s.characters.push_back(walker(1, {0, 0}, {1.25, 0}, 300));
  s.characters.push_back(walker(2, {10, 0.2}, {-1.25, 0}, 300));
  // The meeting falls on frame 120, a sample: the end of window 90..120
  // (t_min clamped to 1) and the start of window 120..150 (t_min = 0).
  const auto cs = detect_collisions(s, {0.5, 0});
  ASSERT_EQ(cs.size(), 2u);
  for (const Collision& c : cs) {
    EXPECT_EQ(c.a, 0);
    EXPECT_EQ(c.b, 1);
    EXPECT_NEAR(c.frame, 120, 1e-9);
    EXPECT_NEAR(c.distance, 0.2, 1e-9);
  }
  EXPECT_EQ(cs[0].frame0, 90);
  EXPECT_EQ(cs[0].frame1, 120);
  EXPECT_EQ(cs[1].frame0, 120);
  EXPECT_EQ(cs[1].frame1, 150);
  // Consecutive windows of one pair make one contact.
  EXPECT_EQ(count_collisions(s, 0.5, false), 1);
  // Per frame: closer than 0.5 m while |x_a − x_b| < √(0.25 − 0.04) m.
  EXPECT_EQ(count_collisions(s, 0.5, true), 1);
  const auto fc = frame_contacts(s, 0.5);
  ASSERT_EQ(fc.size(), 1u);
  EXPECT_EQ(fc[0].frame, 120);
  EXPECT_NEAR(fc[0].distance, 0.2, 1e-9);
  // 2.5 m/s closing speed: |Δx| < 0.458 m for 0.366 s, 11 frames.
  EXPECT_EQ(fc[0].frame1 - fc[0].frame0 + 1, 11);
  EXPECT_NEAR(min_separation(s), 0.2, 1e-9);
}

TEST(CollisionDetection, ClosestApproachBetweenSamplesIsFound) {
  Scene s;
  s.fps = 30;
  // They meet half-way between the samples at 4 s and 5 s (4.5 s), 0.1 m
  // apart; at the samples themselves they are 1.25 m apart.
  s.characters.push_back(walker(1, {0, 0}, {1.25, 0}, 301));
  s.characters.push_back(walker(2, {11.25, 0.1}, {-1.25, 0}, 301));
  const auto cs = detect_collisions(s, {0.5, 0});
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].frame0, 120);
  EXPECT_EQ(cs[0].frame1, 150);
  EXPECT_NEAR(cs[0].frame, 135, 1e-9);
  EXPECT_NEAR(cs[0].distance, 0.1, 1e-9);
  EXPECT_NEAR(cs[0].pa.x, 5.625, 1e-9);
  EXPECT_NEAR(cs[0].pb.x, 5.625, 1e-9);
  EXPECT_NEAR(cs[0].pb.y, 0.1, 1e-12);
}

TEST(CollisionDetection, ClampedClosestTimeUsesTheVertexDistance) {
  Scene s;
  s.fps = 30;
  // Approaching over the last window of both lives: the closest point of
  // the relative line lies past the end (t_min > 1), so the distance is
  // the one at the last shared frame.
  s.characters.push_back(walker(1, {0, 0}, {1, 0}, 31));
  s.characters.push_back(walker(2, {1.45, 0}, {0, 0}, 31));
  const auto cs = detect_collisions(s, {0.5, 0});
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].frame, 30.0);
  EXPECT_NEAR(cs[0].distance, 0.45, 1e-9);
  const Collision c = closest_approach(s, 0, 1, 0, 30);
  EXPECT_NEAR(c.distance, 0.45, 1e-9);
}

TEST(CollisionDetection, OnlySimultaneousPositionsCount) {
  Scene s;
  s.fps = 30;
  // The second walks the first's path 5 s later: same places, other times.
  s.characters.push_back(walker(1, {0, 0}, {1.2, 0}, 240));
  s.characters.push_back(walker(2, {0, 0}, {1.2, 0}, 240, 150));
  EXPECT_TRUE(detect_collisions(s, {0.5, 0}).empty());
  EXPECT_EQ(count_collisions(s, 0.5, true), 0);
  EXPECT_NEAR(min_separation(s), 6.0, 1e-9);
  // Side by side 1 m apart: no collision at r = 0.5, one at r = 1.2.
  Scene p;
  p.fps = 30;
  p.characters.push_back(walker(1, {0, 0}, {1.2, 0}, 240));
  p.characters.push_back(walker(2, {0, 1}, {1.2, 0}, 240));
  EXPECT_EQ(count_collisions(p, 0.5, true), 0);
  EXPECT_EQ(count_collisions(p, 0.5, false), 0);
  EXPECT_EQ(count_collisions(p, 1.2, true), 1);
  EXPECT_EQ(count_collisions(p, 1.2, false), 1);
  EXPECT_EQ(detect_collisions(p, {1.2, 0}).size(), 8u);  // every 1-s window of the 8 s
}

TEST(CollisionDetection, SubsampledDetectionMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Scene s = random_scene(seed, 30, 7.0);
    for (const double r : {0.3, 0.5, 1.0})
      for (const int step : {30, 7, 1}) {
        const auto brute = brute_force_segments(s, r, step);
        const auto cs = detect_collisions(s, {r, step});
        std::vector<std::tuple<int, int, int, int>> got;
        for (const Collision& c : cs) {
          EXPECT_LT(c.a, c.b);
          EXPECT_LT(c.distance, r);
          EXPECT_GE(c.frame, c.frame0);
          EXPECT_LE(c.frame, c.frame1);
          // pa, pb are the subsampled positions at t_min, distance apart.
          EXPECT_NEAR(norm(c.pa - c.pb), c.distance, 1e-9);
          got.emplace_back(c.a, c.b, c.frame0, c.frame1);
        }
        std::sort(got.begin(), got.end());
        // Every brute-force collision is found; the only extra ones are
        // within the brute force's tolerance of r.
        for (const auto& b : brute.sure)
          EXPECT_TRUE(std::binary_search(got.begin(), got.end(), b))
              << "seed " << seed << " r " << r << " step " << step << ": missed pair " << std::get<0>(b) << "-"
              << std::get<1>(b) << " at frames " << std::get<2>(b) << ".." << std::get<3>(b);
        EXPECT_LE(got.size(), brute.sure.size() + static_cast<std::size_t>(brute.uncertain))
            << "seed " << seed << " r " << r << " step " << step;
        EXPECT_FALSE(brute.sure.empty()) << "the random scenes are meant to be crowded";
      }
  }
}

TEST(CollisionDetection, PerFrameCountMatchesBruteForceAndProximity) {
  for (std::uint64_t seed = 11; seed <= 18; ++seed) {
    const Scene s = random_scene(seed, 30, 6.0);
    for (const double r : {0.25, 0.5, 0.9}) {
      const auto brute = brute_force_contacts(s, r);
      EXPECT_EQ(count_collisions(s, r, true), static_cast<long long>(brute.size())) << "seed " << seed << " r " << r;
      const auto fc = frame_contacts(s, r);
      ASSERT_EQ(fc.size(), brute.size());
      for (std::size_t k = 0; k < fc.size(); ++k) {
        EXPECT_EQ(std::make_tuple(fc[k].a, fc[k].b, fc[k].frame0, fc[k].frame1), brute[k]);
        EXPECT_NEAR(norm(fc[k].pa - fc[k].pb), fc[k].distance, 1e-12);
      }
      // The same contacts as the renderer's (crowd/proximity.h).
      const auto pc = find_contacts(s, r);
      ASSERT_EQ(pc.size(), fc.size());
      for (std::size_t k = 0; k < fc.size(); ++k) {
        EXPECT_EQ(pc[k].a, fc[k].a);
        EXPECT_EQ(pc[k].b, fc[k].b);
        EXPECT_EQ(pc[k].first_frame, fc[k].frame0);
        EXPECT_EQ(pc[k].last_frame, fc[k].frame1);
        EXPECT_EQ(pc[k].closest_frame, static_cast<int>(fc[k].frame));
        EXPECT_NEAR(pc[k].distance, fc[k].distance, 1e-12);
      }
    }
    // min_separation is the smallest per-frame distance: nothing closer,
    // something at it.
    const double m = min_separation(s);
    EXPECT_EQ(count_collisions(s, m, true), 0);
    EXPECT_GT(count_collisions(s, m * (1 + 1e-9) + 1e-12, true), 0);
  }
}

TEST(CollisionDetection, EmptyAndSingleCharacterScenesHaveNone) {
  Scene s;
  EXPECT_TRUE(detect_collisions(s).empty());
  EXPECT_EQ(count_collisions(s, 0.5), 0);
  EXPECT_EQ(min_separation(s), std::numeric_limits<double>::infinity());
  s.characters.push_back(walker(1, {0, 0}, {1, 0}, 10));
  EXPECT_TRUE(detect_collisions(s).empty());
  EXPECT_EQ(count_collisions(s, 0.5, false), 0);
}

TEST(CollisionDetection, BadRadiusOrStepIsRefused) {
  Scene s;
  s.characters.push_back(walker(1, {0, 0}, {1, 0}, 10));
  s.characters.push_back(walker(2, {0, 0.1}, {1, 0}, 10));
  for (const double r : {0.0, -0.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      (void)detect_collisions(s, {r, 0});
      ADD_FAILURE() << "radius " << r << " accepted";
    } catch (const troupe::base::Error& e) {
      EXPECT_NE(std::string(e.what()).find("collision radius r must be a positive finite number"), std::string::npos)
          << e.what();
    }
    EXPECT_THROW((void)count_collisions(s, r, true), troupe::base::Error);
    EXPECT_THROW((void)frame_contacts(s, r), troupe::base::Error);
  }
  try {
    (void)detect_collisions(s, {0.5, -3});
    ADD_FAILURE() << "negative step accepted";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("step must be ≥ 1 frame"), std::string::npos) << e.what();
  }
  try {
    (void)closest_approach(s, 0, 5, 0, 10);
    ADD_FAILURE() << "character 5 accepted";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("character 5 does not exist (the scene has 2)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace troupe::crowd
